"""A run directory and its artefacts.

``runs/<experiment>/<date_time>/`` holds ``config.yaml`` (resolved), ``tb/`` (TensorBoard),
``checkpoint/`` (see :mod:`irobotics.checkpoint`), ``train_state/`` (what ``resume=`` needs besides
the weights: optimiser, replay buffer, RNG, counters), ``metrics.json``, ``report.md`` and PNG plots.

One process writes a run folder: a :class:`Run` takes the folder's lock (``.lock``, :func:`irobotics.config.claim_run`)
with its first write and keeps it until :meth:`Run.close`; a second writer, or a second ``resume=`` of the same run,
is refused in one line naming the holder (pid, host). The holder alone repairs what an interrupted save left
(:func:`irobotics.checkpoint.recover_dir`); everyone else reads read-only.
"""

from __future__ import annotations

import json
import os
import weakref
from collections import OrderedDict
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

import yaml

from irobotics.checkpoint import _plain, read_files, readable_version, recover_dir, write_dir_atomically
from irobotics.config import STATE_JSON, STATE_JSON_LIMIT, STATE_TENSORS, claim_run, find_run_dir, holds_run, release_run
from irobotics.errors import CheckpointError, machine_memory, one_line

if TYPE_CHECKING:  # imported where states are split and joined: configuring a run does not load torch
    import torch


def resolve_run_dir(path: str | Path) -> Path:
    """A run folder from itself or from its ``checkpoint/`` / ``train_state/`` subfolder, checked to hold a train
    state; read-only (:func:`irobotics.config.find_run_dir`)."""
    return find_run_dir(path)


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
    """Inverse of :func:`split_state`. A skeleton that refers to a tensor ``tensors`` lacks, or that is malformed,
    is a one-line :class:`CheckpointError`."""
    import torch

    def walk(o: Any) -> Any:
        if isinstance(o, dict):
            if "__tensor__" in o:
                key = o["__tensor__"]
                if not isinstance(key, str) or key not in tensors:
                    raise CheckpointError(f"the saved state refers to tensor {key!r:.60}, which its tensors file does not hold")
                return tensors[key]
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

    try:
        return walk(skeleton)
    except CheckpointError:
        raise
    except RecursionError:
        raise CheckpointError("the saved state is nested deeper than Python can read") from None
    except (TypeError, ValueError, AttributeError, RuntimeError) as exc:
        raise CheckpointError(f"the saved state is malformed: {one_line(exc, 200)}") from None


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
        self._release = None  # set while this Run holds the folder's lock
        if config is not None:
            self.claim()
            (self.dir / "config.yaml").write_text(yaml.safe_dump(self.config, sort_keys=False))

    # -- the one writer of the folder ----------------------------------------------------------
    def claim(self) -> None:
        """Take the run folder's lock (done by the first write): a one-line :class:`CheckpointError` naming the
        process that holds it otherwise. Then repair what an interrupted save of the run left (this process alone
        writes here now)."""
        if self._release is not None:
            return
        claim_run(self.dir)
        self._release = weakref.finalize(self, release_run, str(self.dir))
        state = self.state_dir
        parts = {q.name[1:].split(".old-")[0].split(".tmp-")[0] for q in state.glob(".*.*-*")} if state.is_dir() else set()
        for folder in (state, self.checkpoint_dir, *(state / name for name in sorted(parts))):
            recover_dir(folder, owner=True)

    # -- logging -------------------------------------------------------------------------------
    def scalar(self, tag: str, value: float, step: int) -> None:
        if not self._tensorboard:
            return
        if self._writer is None:
            from torch.utils.tensorboard import SummaryWriter

            self.claim()
            self._writer = SummaryWriter(log_dir=str(self.dir / "tb"))
        self._writer.add_scalar(tag, float(value), int(step))

    def tb_dir(self, name: str) -> Path | None:
        """A folder of ``tb/`` for a library's own TensorBoard writer (SB3's), None when TensorBoard is off."""
        return self.dir / "tb" / name if self._tensorboard else None

    def close(self) -> None:
        """Close the TensorBoard writer and give the folder's lock back."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        if self._release is not None:
            self._release()
            self._release = None

    # -- metrics and report --------------------------------------------------------------------
    def write_metrics(self, metrics: Mapping[str, Any], name: str = "metrics.json") -> Path:
        self.claim()
        path = self.dir / name
        tmp = path.with_suffix(".json.tmp")
        tmp.write_text(json.dumps(_plain(metrics), indent=2, default=float) + "\n")
        tmp.replace(path)
        return path

    def write_report(self, markdown: str, name: str = "report.md") -> Path:
        self.claim()
        path = self.dir / name
        path.write_text(markdown)
        return path

    # -- resumable training state --------------------------------------------------------------
    def save_train_state(self, state: Mapping[str, Any]) -> None:
        from safetensors.torch import save_file

        self.claim()
        tensors, skeleton = split_state(dict(state))
        write_dir_atomically(self.state_dir, {
            STATE_TENSORS: lambda p: save_file(tensors, str(p)),
            STATE_JSON: json.dumps(skeleton).encode(),
        }, owner=True)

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
        """The saved training state, None when there is none. Read-only unless this process holds the run (then
        what an interrupted save left is repaired first); read as one version even while a writer replaces it. A
        damaged or crafted state is a one-line :class:`CheckpointError` naming the file."""
        from safetensors.torch import load

        if holds_run(self.dir):
            recover_dir(self.state_dir, owner=True)
        version = readable_version(self.state_dir)
        if version is None or not os.path.lexists(version / STATE_JSON):
            return None
        got = read_files(version, (STATE_JSON, STATE_TENSORS), {STATE_JSON: STATE_JSON_LIMIT, STATE_TENSORS: max(machine_memory() // 2, 1 << 20)},
                         missing="resume: {folder} is incomplete: {name} is missing")
        if got is None:
            return None
        folder, data = got
        where = folder / STATE_JSON
        try:
            skeleton = json.loads(data[STATE_JSON])
        except (ValueError, UnicodeDecodeError, RecursionError) as exc:
            raise CheckpointError(f"resume: {where} is corrupt: {type(exc).__name__} {one_line(exc, 160)}") from None
        if not (isinstance(skeleton, dict) and isinstance(skeleton.get("__dict__"), list)):
            raise CheckpointError(f"resume: {where} must hold a saved mapping (as Run.save_train_state writes it), "
                                  f"got {type(skeleton).__name__} {json.dumps(skeleton)[:60]}")
        try:
            tensors = load(data[STATE_TENSORS])
        except Exception as exc:  # safetensors' own error types
            raise CheckpointError(f"resume: {folder / STATE_TENSORS} is corrupt: {one_line(exc, 200)}") from None
        try:
            return join_state(tensors, skeleton)
        except CheckpointError as exc:
            raise CheckpointError(f"resume: {where}: {exc}") from None
