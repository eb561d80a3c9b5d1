"""A run directory and its artefacts.

``runs/<experiment>/<date_time>/`` holds ``config.yaml`` (resolved), ``tb/`` (TensorBoard),
``checkpoint/`` (see :mod:`irobotics.checkpoint`), ``train_state/`` (what ``resume=`` needs besides
the weights: optimiser, replay buffer, RNG, counters), ``metrics.json``, ``report.md`` and PNG plots.
"""

from __future__ import annotations

import json
from collections import OrderedDict
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

import yaml

from irobotics.checkpoint import _plain, recover_dir, write_dir_atomically
from irobotics.errors import CheckpointError

if TYPE_CHECKING:  # imported where states are split and joined: configuring a run does not load torch
    import torch

STATE_TENSORS, STATE_JSON = "state.safetensors", "state.json"


def resolve_run_dir(path: str | Path) -> Path:
    """A run folder from itself or from its ``checkpoint/`` / ``train_state/`` subfolder."""
    p = Path(path).expanduser()
    if p.name in ("checkpoint", "train_state"):
        p = p.parent
    if not p.is_dir():
        raise CheckpointError(f"resume: run directory not found: {p}")
    state = p / "train_state"
    for folder in (state, p / "checkpoint"):  # what a kill in the middle of a save left behind
        recover_dir(folder)
    if state.is_dir():  # the SB3 parts' snapshot folders inside train_state/
        for name in {q.name[1:].split(".old-")[0].split(".tmp-")[0] for q in state.glob(".*.*-*")}:
            recover_dir(state / name)
    # the run's own state (state.json), or SB3 snapshots of its parts (train_state/PART/progress.json, irobotics.agents.common.sb3)
    if not ((state / STATE_JSON).exists() or any(state.glob("*/progress.json"))):
        raise CheckpointError(f"resume: {p} has no train_state/ to resume from (was it started with this version?)")
    return p


# what a resumed run may change: how it reports and where it writes, the evaluation after training, and its
# training budget (the schedules then run over the new budget; a budget already spent ends the run at once)
RESUME_FREE = ("resume", "progress", "num_threads", "device", "logger", "paths", "eval", "checkpoint")
RESUME_BUDGET = ("agent.total_frames", "agent.total_timesteps", "agent.steps")


def _flat(d: Any, prefix: str = "") -> dict[str, Any]:
    if isinstance(d, Mapping):
        out: dict[str, Any] = {}
        for k, v in d.items():
            out.update(_flat(v, f"{prefix}{k}."))
        return out
    return {prefix.rstrip("."): d}


def resume_changes(saved: Mapping[str, Any], new: Mapping[str, Any]) -> tuple[list[str], list[str]]:
    """(refused, budget): the settings a resume would change against the run's saved ``config.yaml``. The budget
    keys may change (listed in ``budget`` as ``key old -> new``); any other change is refused."""
    a, b = _flat(saved), _flat(new)
    refused, budget = [], []
    for key in sorted(set(a) | set(b)):
        if key.split(".")[0] in RESUME_FREE or a.get(key) == b.get(key):
            continue
        if key in RESUME_BUDGET and isinstance(a.get(key), int) and isinstance(b.get(key), int):
            budget.append(f"{key} {a[key]} -> {b[key]}")
        else:
            refused.append(f"{key}: {a.get(key, '(absent)')!r} in the run, {b.get(key, '(absent)')!r} now")
    return refused, budget


def split_state(obj: Any, prefix: str = "") -> tuple[dict[str, torch.Tensor], Any]:
    """Split a nested structure into (tensors, JSON skeleton with ``{"__tensor__": key}`` leaves)."""
    import torch

    tensors: dict[str, torch.Tensor] = {}

    def walk(o: Any, key: str) -> Any:
        if isinstance(o, torch.Tensor):
            tensors[key] = o.detach().cpu().contiguous()
            return {"__tensor__": key}
        if isinstance(o, torch.Size):
            return {"__size__": list(o)}
        if isinstance(o, torch.device):
            return {"__device__": str(o)}
        if isinstance(o, Mapping):
            out = {"__dict__": [[walk(k, f"{key}.k{i}") if isinstance(k, torch.Tensor) else k, walk(v, f"{key}.{i}")]
                                for i, (k, v) in enumerate(o.items())],
                   "ordered": isinstance(o, OrderedDict)}
            if hasattr(o, "_metadata"):  # torch / tensordict state dicts carry their structure here
                out["metadata"] = walk(dict(o._metadata), f"{key}.meta")
            return out
        if isinstance(o, (list, tuple)):
            return {"__list__": [walk(v, f"{key}.{i}") for i, v in enumerate(o)], "tuple": isinstance(o, tuple)}
        return _plain(o)

    return tensors, walk(obj, prefix or "s")


def join_state(tensors: Mapping[str, torch.Tensor], skeleton: Any) -> Any:
    """Inverse of :func:`split_state`."""
    import torch

    def walk(o: Any) -> Any:
        if isinstance(o, dict):
            if "__tensor__" in o:
                return tensors[o["__tensor__"]]
            if "__size__" in o:
                return torch.Size(o["__size__"])
            if "__device__" in o:
                return torch.device(o["__device__"])
            if "__dict__" in o:
                items = [(k, walk(v)) for k, v in o["__dict__"]]
                out = OrderedDict(items) if o.get("ordered") else dict(items)
                if "metadata" in o:
                    out._metadata = OrderedDict(walk(o["metadata"]))
                return out
            if "__list__" in o:
                items = [walk(v) for v in o["__list__"]]
                return tuple(items) if o.get("tuple") else items
            return {k: walk(v) for k, v in o.items()}
        return o

    return walk(skeleton)


class Run:
    """Artefact writer for one train or eval run."""

    def __init__(self, directory: str | Path, config: Mapping[str, Any] | None = None, *, tensorboard: bool = True,
                 log_every: int = 1000):
        self.dir = Path(directory)
        self.log_every = int(log_every)  # logger.log_every: steps between TensorBoard scalars, for every trainer
        self.dir.mkdir(parents=True, exist_ok=True)
        self.checkpoint_dir = self.dir / "checkpoint"
        self.state_dir = self.dir / "train_state"
        self.config = _plain(config or {})
        self._tensorboard = tensorboard
        self._writer = None
        if config is not None:
            (self.dir / "config.yaml").write_text(yaml.safe_dump(self.config, sort_keys=False))

    # -- logging -------------------------------------------------------------------------------
    def scalar(self, tag: str, value: float, step: int) -> None:
        if not self._tensorboard:
            return
        if self._writer is None:
            from torch.utils.tensorboard import SummaryWriter

            self._writer = SummaryWriter(log_dir=str(self.dir / "tb"))
        self._writer.add_scalar(tag, float(value), int(step))

    def tb_dir(self, name: str) -> Path | None:
        """A folder of ``tb/`` for a library's own TensorBoard writer (SB3's), None when TensorBoard is off."""
        return self.dir / "tb" / name if self._tensorboard else None

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None

    # -- metrics and report --------------------------------------------------------------------
    def write_metrics(self, metrics: Mapping[str, Any], name: str = "metrics.json") -> Path:
        path = self.dir / name
        tmp = path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(_plain(metrics), indent=2, default=float) + "\n")
        tmp.replace(path)
        return path

    def write_report(self, markdown: str, name: str = "report.md") -> Path:
        path = self.dir / name
        path.write_text(markdown)
        return path

    # -- resumable training state --------------------------------------------------------------
    def save_train_state(self, state: Mapping[str, Any]) -> None:
        from safetensors.torch import save_file

        tensors, skeleton = split_state(dict(state))
        write_dir_atomically(self.state_dir, {
            STATE_TENSORS: lambda p: save_file(tensors, str(p)),
            STATE_JSON: json.dumps(skeleton).encode(),
        })

    def resume_state(self) -> dict[str, Any]:
        """The saved training state to resume from (``resume=true``); a one-line error when there is none."""
        state = self.load_train_state()
        if state is None:
            raise CheckpointError(f"resume: nothing to resume in {self.dir}")
        return state

    def require_resumable(self, path: Path | None = None) -> None:
        """For a trainer that keeps its own resumable state under ``path`` (default ``state_dir``): a one-line error
        when ``resume=true`` finds none."""
        path = self.state_dir if path is None else Path(path)
        if not path.exists():
            raise CheckpointError(f"resume: nothing to resume in {self.dir} (no {path.relative_to(self.dir)}/)")

    def load_train_state(self) -> dict[str, Any] | None:
        from safetensors.torch import load_file

        recover_dir(self.state_dir)
        if not (self.state_dir / STATE_JSON).exists():
            return None
        try:
            skeleton = json.loads((self.state_dir / STATE_JSON).read_text())
            tensors = load_file(str(self.state_dir / STATE_TENSORS))
        except Exception as exc:
            raise CheckpointError(f"resume: {self.state_dir} is corrupt: {exc}") from exc
        return join_state(tensors, skeleton)
