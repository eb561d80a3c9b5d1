"""Structured configs (dataclasses) registered with Hydra's ConfigStore.

Every YAML in ``configs/<group>/`` extends one schema here through its defaults list, so a wrong key
or a wrong type fails while Hydra composes the config; :func:`validate` then builds the dataclasses
(``OmegaConf.to_object``), whose ``__post_init__`` checks values (ranges, signs) and raises
:class:`irobotics.errors.ConfigError` naming the field. Both happen before any work starts.

Systems add their schemas with :func:`register_schema` (in :mod:`irobotics.schemas`); ``train.py`` /
``eval.py`` call :func:`irobotics.schemas.register_all` once before composing.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

from omegaconf import MISSING, DictConfig, OmegaConf

from irobotics.errors import ConfigError, check


@dataclass
class PathsConfig:
    run_root: str = "runs"  # runs go to <run_root>/<experiment>/<date_time>/
    checkpoints: str = "checkpoints"  # published checkpoints, <checkpoints>/<experiment>/


@dataclass
class LoggerConfig:
    name: str = "tensorboard"
    enabled: bool = True
    log_every: int = 1000  # environment steps (or optimisation steps) between scalar writes

    def __post_init__(self) -> None:
        check(self.name in ("tensorboard", "none"), "logger.name", f"must be 'tensorboard' or 'none', got {self.name!r}")
        check(self.log_every >= 1, "logger.log_every", f"must be >= 1, got {self.log_every}")


TARGET_OPS = (">=", ">", "<=", "<")
SEED_LIMIT = 2**63  # every seed, of a run, an evaluation or an env: 0 <= seed < 2**63


def check_seed(value: int, field: str, note: str = "") -> None:
    check(0 <= int(value) < SEED_LIMIT, field, f"seeds must be in [0, 2**63), got {value}{note}")


@dataclass
class TargetConfig:
    """One target of an experiment (``eval.targets``): ``metric OP value`` or ``metric OP ref``.

    ``metric`` and ``ref`` are paths into ``metrics.json`` (``rsr.ddqn``, ``ise.tracking.smc``: keys may
    themselves contain dots; the longest key that exists is taken at each level). A target whose metric
    is absent is logged as an error and not met, unless ``required`` is false (targets on optional
    baselines), in which case it is left out.
    """

    name: str = MISSING
    metric: str = MISSING
    op: str = ">="
    value: Optional[float] = None
    ref: Optional[str] = None
    required: bool = True

    def __post_init__(self) -> None:
        check(self.op in TARGET_OPS, f"eval.targets.{self.name}.op", f"must be one of {TARGET_OPS}, got {self.op!r}")
        check((self.value is None) != (self.ref is None), f"eval.targets.{self.name}",
              "give exactly one of value (a threshold) and ref (another metric)")


@dataclass
class EvalConfig:
    checkpoint_kind: Optional[str] = None  # the kind of checkpoint this experiment evaluates; null: none (analytic)
    paper: dict[str, Any] = field(default_factory=dict)  # the paper's figures, reported next to the measured ones
    targets: list[TargetConfig] = field(default_factory=list)
    episodes: int = 100
    seeds: list[int] = field(default_factory=list)  # one per episode; empty -> seed_base + range(episodes)
    seed: Optional[int] = None  # the evaluation seed; when set it replaces seed_base
    seed_base: int = 1_000_000  # evaluation seeds never overlap training seeds (< 1e6 by convention)
    baselines: list[str] = field(default_factory=list)
    baseline_checkpoints: dict[str, str] = field(default_factory=dict)  # e.g. {sb3_dqn: checkpoints/...}
    plot_episode: int = 0  # which evaluation episode the time-series figure shows

    def __post_init__(self) -> None:
        check(self.episodes >= 1, "eval.episodes", f"must be >= 1, got {self.episodes}")
        check(not self.seeds or len(self.seeds) == self.episodes, "eval.seeds",
              f"needs one seed per episode ({self.episodes}), got {len(self.seeds)}")
        check(0 <= self.plot_episode < self.episodes, "eval.plot_episode", f"must be in [0, {self.episodes}), got {self.plot_episode}")
        for name, value in (("eval.seed", self.seed), ("eval.seed_base", self.seed_base), *((f"eval.seeds[{i}]", v) for i, v in enumerate(self.seeds))):
            if value is not None:
                check_seed(value, name)
        if not self.seeds:
            check_seed(self.base_seed() + self.episodes - 1, "eval.seed" if self.seed is not None else "eval.seed_base",
                       f" (its {self.episodes} episodes go up to that)")

    def base_seed(self) -> int:
        """``eval.seed`` when given, else ``eval.seed_base``: where held-out episodes / conditions / data start."""
        return int(self.seed) if self.seed is not None else int(self.seed_base)

    def episode_seeds(self) -> list[int]:
        return list(self.seeds) if self.seeds else [self.base_seed() + i for i in range(self.episodes)]


@dataclass
class RunConfig:
    """The root of every train / eval config."""

    experiment: str = MISSING  # names the run folder and the published checkpoint folder
    task: str = MISSING  # key of irobotics.tasks.TASKS: which train / evaluate functions run
    seed: int = 0
    resume: Optional[str] = None  # a run directory (or its checkpoint/) whose training continues
    checkpoint: Optional[str] = None  # eval: the checkpoint to evaluate (published one by default)
    device: str = "cpu"
    num_threads: int = 2  # torch intra-op threads
    progress: bool = True  # progress bars
    paths: PathsConfig = field(default_factory=PathsConfig)
    logger: LoggerConfig = field(default_factory=LoggerConfig)
    eval: EvalConfig = field(default_factory=EvalConfig)
    env: Any = None
    agent: Any = None
    data: Any = None  # the `dataset` group, placed at `data` (override fields as data.FIELD=...)

    def __post_init__(self) -> None:
        check(self.num_threads >= 1, "num_threads", f"must be >= 1, got {self.num_threads}")
        check_seed(self.seed, "seed")
        check(self.device in ("cpu", "cuda", "auto") or self.device.startswith("cuda:"), "device",
              f"must be cpu, cuda, cuda:N or auto, got {self.device!r}")


def _swept_keys(sweep_dir: str) -> set[str] | None:
    """The keys a sweep varies (``seed=0,1,2``, ``agent.lr=range(...)``), read from the sweep's ``multirun.yaml``
    (written before any point starts, on every launcher); None when it cannot be read."""
    from pathlib import Path

    try:
        from hydra.core.override_parser.overrides_parser import OverridesParser

        saved = OmegaConf.load(Path(sweep_dir) / "multirun.yaml")
        overrides = OverridesParser.create().parse_overrides(list(saved.hydra.overrides.task))
        return {o.key_or_group for o in overrides if o.is_sweep_override()}
    except Exception:
        return None


def sweep_subdir(num: Any, overrides: Any, sweep_dir: str, override_dirname: str, limit: int = 120) -> str:
    """The folder of one sweep point: ``NUM_KEY=VALUE,...`` of the overrides the sweep varies (``seed=0,1,2`` gives
    ``0_seed=0``, ``1_seed=1``, ...), else Hydra's ``hydra.job.override_dirname`` (the run plumbing excluded by
    ``hydra.job.config.override_dirname.exclude_keys``); ``/`` made ``_``; names longer than ``limit`` keep their
    start and a short hash of the whole."""
    import hashlib

    swept = _swept_keys(sweep_dir)
    if swept:
        items = sorted(str(o) for o in overrides if str(o).split("=", 1)[0].lstrip("+~") in swept)
        name = ",".join(items)
    else:
        name = str(override_dirname)
    name = name.replace("/", "_") or "default"
    if len(name) > limit:
        name = name[:limit] + "-" + hashlib.sha256(name.encode()).hexdigest()[:8]
    return f"{num}_{name}"


def register_resolvers() -> None:
    """The resolvers of ``configs/train.yaml`` / ``eval.yaml`` defined here (``sweep_subdir``); idempotent."""
    if not OmegaConf.has_resolver("sweep_subdir"):
        OmegaConf.register_new_resolver("sweep_subdir", sweep_subdir)


SCHEMAS: dict[tuple[str, str], type] = {}


def register_schema(group: str, name: str, node: type) -> None:
    """Declare ``node`` as the schema ``<name>_schema`` of config group ``group`` (env, agent, dataset)."""
    SCHEMAS[(group, name)] = node


def _unknown_keys(node: Any, prefix: str = "") -> list[str]:
    """Keys of a structured node that its dataclass does not have (``+agent.x=1`` adds them past the schema)."""
    import dataclasses

    if not isinstance(node, DictConfig):
        return []
    out = []
    kind = OmegaConf.get_type(node)
    fields = {f.name for f in dataclasses.fields(kind)} if dataclasses.is_dataclass(kind) else None
    for key in node.keys():
        if fields is not None and key not in fields:
            out.append(f"{prefix}{key}")
        elif not OmegaConf.is_missing(node, key) and not OmegaConf.is_interpolation(node, key):
            out += _unknown_keys(node._get_node(key), f"{prefix}{key}.")
    return out


def _non_finite(obj: Any, prefix: str = "") -> list[tuple[str, float]]:
    """(path, value) of every float in a config tree that is NaN or infinite (no setting takes one)."""
    import dataclasses
    import math

    if isinstance(obj, float):
        return [] if math.isfinite(obj) else [(prefix.rstrip("."), obj)]
    if dataclasses.is_dataclass(obj):
        items = ((f.name, getattr(obj, f.name)) for f in dataclasses.fields(obj))
    elif isinstance(obj, dict):
        items = obj.items()
    elif isinstance(obj, (list, tuple)):
        items = ((str(i), v) for i, v in enumerate(obj))
    else:
        return []
    return [bad for key, value in items for bad in _non_finite(value, f"{prefix}{key}.")]


def validate(cfg: DictConfig) -> RunConfig:
    """Build the dataclasses (running every ``__post_init__`` check); return the typed config. A key that
    no schema has (``+agent.learning_rate=...``) is refused like a misspelt one."""
    unknown = [k for k in _unknown_keys(cfg) if k != "hydra"]
    if unknown:
        raise ConfigError(f"{unknown[0]}: not a field of its schema" + (f" (also: {', '.join(unknown[1:])})" if unknown[1:] else "")
                          + "; python train.py --cfg job shows the fields")
    try:
        obj = OmegaConf.to_object(cfg)
    except ConfigError:
        raise
    except Exception as exc:  # omegaconf's ValidationError and friends name the key already
        raise ConfigError(str(exc)) from exc
    if not isinstance(obj, RunConfig):
        raise ConfigError("the root config must extend run_schema")
    bad = _non_finite(obj)
    if bad:
        raise ConfigError(f"{bad[0][0]}: must be a finite number, got {bad[0][1]}")
    for group in ("env", "agent"):
        node = getattr(obj, group)
        if isinstance(node, dict):
            raise ConfigError(f"{group}: the YAML for this group must extend a schema (defaults: [<name>_schema])")
    return obj
