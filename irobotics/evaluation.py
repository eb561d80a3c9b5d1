"""What every evaluation shares: which checkpoint is evaluated, and how the targets are scored.

Checkpoint policy (one for all experiments):

* An experiment declares the kind of checkpoint it evaluates in ``eval.checkpoint_kind``; ``null`` means
  it evaluates analytic controllers and takes no checkpoint (giving one is an error, not ignored).
* The evaluated checkpoint is ``checkpoint=PATH`` when given, else the published
  ``<paths.checkpoints>/<experiment>/``. A missing folder, or one whose ``meta.json`` names another
  experiment or another kind, is a :class:`~irobotics.errors.CheckpointError` naming both.

Targets are data (``eval.targets`` in the experiment YAML, :class:`irobotics.config.TargetConfig`):
:func:`score_targets` reads each one's metric from the metrics dict and compares.
"""

from __future__ import annotations

import logging
import math
import operator
from pathlib import Path
from typing import Any, Callable, Mapping, Optional

from irobotics.checkpoint import read_meta, resolve_checkpoint_dir
from irobotics.config import RunConfig, TargetConfig
from irobotics.errors import CheckpointError, ConfigError, one_line

log = logging.getLogger(__name__)

_OPS = {">=": operator.ge, ">": operator.gt, "<=": operator.le, "<": operator.lt}
NO_CHECKPOINT = "none (analytic controller)"


def checkpoint_path(cfg: RunConfig, checkpoint: str | Path | None = None) -> Optional[Path]:
    """The checkpoint folder this evaluation uses (see the module docstring), checked; None when the
    experiment takes none."""
    given = checkpoint if checkpoint not in (None, "") else cfg.checkpoint
    kind = cfg.eval.checkpoint_kind
    if kind is None:
        if given not in (None, ""):
            raise CheckpointError(f"checkpoint: experiment {cfg.experiment} evaluates analytic controllers and takes "
                                  f"no checkpoint, got checkpoint={given}")
        return None
    path = Path(given) if given not in (None, "") else Path(cfg.paths.checkpoints) / cfg.experiment
    try:
        d = resolve_checkpoint_dir(path)
    except CheckpointError as exc:
        raise CheckpointError(f"checkpoint: {exc} (experiment {cfg.experiment} evaluates a {kind} checkpoint; "
                              f"train one: python train.py experiment={cfg.experiment})") from None
    meta = read_meta(d)  # the weights are verified when the task loads them
    found_kind, found_exp = meta.get("kind"), meta.get("experiment")
    if found_kind != kind or found_exp != cfg.experiment:
        raise CheckpointError(f"checkpoint: {d} holds a {one_line(found_kind, 80)} checkpoint of experiment {one_line(found_exp, 80)}, but experiment "
                              f"{cfg.experiment} evaluates a {kind} checkpoint of experiment {cfg.experiment}")
    return d


def get_metric(metrics: Mapping[str, Any], path: str) -> Any:
    """``metrics`` at a dotted ``path``; keys may contain dots (the longest existing key wins at each
    level). Raises ``KeyError`` naming the path when it is absent."""
    parts = path.split(".")

    def walk(node: Any, rest: list[str]) -> Any:
        if not rest:
            return node
        if isinstance(node, Mapping):
            for i in range(len(rest), 0, -1):
                key = ".".join(rest[:i])
                if key in node:
                    try:
                        return walk(node[key], rest[i:])
                    except KeyError:
                        continue
        raise KeyError(path)

    return walk(metrics, parts)


def score_targets(metrics: Mapping[str, Any], targets: list[TargetConfig]) -> list[dict]:
    """One row per target: name, the measured value, the comparison, the threshold, met (bool). A required
    target whose metric is absent (a misnamed ``metric`` / ``ref``) is logged as an error and not met."""
    rows = []
    for t in targets:
        try:
            measured = float(get_metric(metrics, t.metric))
            threshold = float(t.value) if t.ref is None else float(get_metric(metrics, t.ref))
        except KeyError as exc:
            if not t.required:
                continue
            # a misnamed metric: said in one line, scored as not met; the evaluation's figures are kept
            log.error("eval.targets.%s: metric %r is not in this evaluation's metrics", t.name, exc.args[0])
            measured = threshold = math.nan
        met = not (math.isnan(measured) or math.isnan(threshold)) and bool(_OPS[t.op](measured, threshold))
        rows.append({"name": t.name, "metric": t.metric, "measured": measured, "op": t.op,
                     "threshold": threshold, "against": t.ref or f"{t.value:g}", "met": met})
    return rows


def targets_met(rows: list[dict]) -> dict[str, bool]:
    """``metrics["targets"]``: target name -> met."""
    return {r["name"]: r["met"] for r in rows}


def baseline_policies(names, builders: Mapping[str, Callable[[], Any]]) -> tuple[dict, list[str]]:
    """The baselines of ``eval.baselines`` (``names``, in order), each built by its builder: a builder returns the
    policy (its ``act``), or a string, the note that says why it is skipped here. An unknown name is a
    ``ConfigError`` that lists the known ones."""
    policies, notes = {}, []
    for name in names:
        if name not in builders:
            raise ConfigError(f"eval.baselines: unknown baseline {name!r}; known: {', '.join(builders)}")
        built = builders[name]()
        if isinstance(built, str):
            notes.append(built)
        else:
            policies[name] = built
    return policies, notes
