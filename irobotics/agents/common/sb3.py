"""stable-baselines3 helpers of the reinforcement-learning agents of Wu et al., iRobotics 2(3) 2019 (the SB3 DQN
baseline of the homeostatic robot and the SAC residual of the omni-directional robot): a progress callback, a
quiet logger and resumable training whose snapshots are never unpickled.

:func:`progress_callback` is one SB3 callback for both: a tqdm bar over the whole budget (SB3's own bar needs
``rich``), the returns of finished episodes, optional scalars (``log(name, value, step)``) every ``log_every``
timesteps (``logger.log_every``; SB3's own TensorBoard scalars are written at the same interval), an optional
wall-clock cap and the divergence guard (:func:`irobotics.agents.common.guard.check_finite_module`); it survives
several ``learn`` calls (resumable chunks) and a resume (:meth:`state` / :meth:`restore`).

:func:`save_snapshot` / :func:`load_snapshot` write and read a model's whole training state without pickle
(SB3's ``model.zip`` and ``save_replay_buffer`` pickle, so a crafted run folder would run code on resume):

* ``state.safetensors``: the policy's weights (actor, critics and their targets / Q-net and target), every
  optimiser's state (``_get_torch_save_params``, the same list SB3's own ``save`` uses), the entropy
  coefficient and the torch RNG state;
* ``state.json``: the skeleton of those optimiser states, the counters (timesteps, updates, episodes, DQN's
  target-update calls and exploration rate), the buffer position and the numpy / Python / action-space RNG
  states;
* ``replay_buffer.npz``: the buffer arrays, read back with ``allow_pickle=False``;
* ``progress.json``: timesteps done and the caller's extra state.

A folder holding SB3's pickle files (``model.zip``, ``*.pkl``) is refused with a clear error and nothing in it
is opened.

:func:`learn_resumable` runs one ``model.learn`` with a callback that, every ``save_every`` transitions and at
the end, writes a snapshot to ``state_dir`` in one atomic directory swap. Called again on the same ``state_dir``
it loads the snapshot into a fresh model and learns the remaining transitions with ``reset_num_timesteps=False``,
so SB3's schedules (exploration, learning rate) still run over the whole budget; a finished snapshot returns at
once. A resumed run is not bit-identical to an uninterrupted one (the env restarts its episodes), but no saved
work is lost, the budget is the same, and a snapshot resumed twice trains to the same weights; without a kill,
snapshots change nothing.
"""

from __future__ import annotations

import json
import math
import random
import time
from collections import deque
from pathlib import Path
from typing import Any, Callable

import numpy as np

from irobotics.checkpoint import write_dir_atomically
from irobotics.errors import CheckpointError

STATE_TENSORS, STATE_JSON, BUFFER, PROGRESS = "state.safetensors", "state.json", "replay_buffer.npz", "progress.json"
PICKLED = ("model.zip", "replay_buffer.pkl")  # SB3's own snapshot files: never opened
BUFFER_ARRAYS = ("observations", "next_observations", "actions", "rewards", "dones", "timeouts")
COUNTERS = ("num_timesteps", "_n_updates", "_episode_num", "_n_calls", "exploration_rate", "_current_progress_remaining")
FORMAT = "irobotics-sb3-snapshot"


def quiet_logger(model, tb_dir: str | Path | None = None) -> None:
    """Give ``model`` a logger that writes TensorBoard scalars into ``tb_dir`` (or nothing at all): SB3's default
    logger otherwise creates a ``/tmp/SB3-<date>`` folder per run."""
    from stable_baselines3.common.logger import Logger, configure

    model.set_logger(configure(str(tb_dir), ["tensorboard"]) if tb_dir is not None else Logger(folder=None, output_formats=[]))


def _rng_state(model) -> dict:
    legacy = np.random.get_state()
    py = random.getstate()
    return {"numpy": [legacy[0], legacy[1].tolist(), int(legacy[2]), int(legacy[3]), float(legacy[4])],
            "python": [py[0], list(py[1]), py[2]],
            "action_space": model.action_space.np_random.bit_generator.state}


def _set_rng_state(model, st: dict) -> None:
    n = st["numpy"]
    np.random.set_state((n[0], np.asarray(n[1], dtype=np.uint32), n[2], n[3], n[4]))
    p = st["python"]
    random.setstate((p[0], tuple(p[1]), p[2]))
    model.action_space.np_random.bit_generator.state = st["action_space"]


def _torch_parts(model) -> dict:
    from stable_baselines3.common.save_util import recursive_getattr

    names, variables = model._get_torch_save_params()
    parts = {f"state_dict:{n}": recursive_getattr(model, n).state_dict() for n in names}
    parts.update({f"variable:{n}": recursive_getattr(model, n) for n in variables})
    return parts


def save_snapshot(model, state_dir: Path, progress: dict) -> None:
    """Write ``model``'s training state and ``progress`` (JSON) to ``state_dir`` (atomically; nothing pickled)."""
    import torch
    from safetensors.torch import save_file

    from irobotics.run import split_state

    parts = _torch_parts(model)
    parts["torch_rng"] = torch.get_rng_state()
    tensors, skeleton = split_state(parts)
    tensors = {k: v.clone() for k, v in tensors.items()}  # no shared storage (safetensors refuses it)
    buf = model.replay_buffer
    arrays = {k: getattr(buf, k) for k in BUFFER_ARRAYS if getattr(buf, k, None) is not None}
    state = {"format": FORMAT, "algo": type(model).__name__, "torch": skeleton,
             "counters": {k: _plain_number(getattr(model, k)) for k in COUNTERS if hasattr(model, k)},
             "ep_info_buffer": [dict(e) for e in (model.ep_info_buffer or [])],
             "ep_success_buffer": [float(x) for x in (model.ep_success_buffer or [])],
             "buffer": {"pos": int(buf.pos), "full": bool(buf.full), "arrays": sorted(arrays)},
             "rng": _rng_state(model)}

    def write_buffer(path: Path) -> None:
        with open(path, "wb") as f:
            np.savez(f, **arrays)

    write_dir_atomically(Path(state_dir), {
        STATE_TENSORS: lambda p: save_file(tensors, str(p)),
        STATE_JSON: json.dumps(state, default=_plain_number).encode(),
        BUFFER: write_buffer,
        PROGRESS: json.dumps(progress).encode(),
    })


def _plain_number(x):
    if isinstance(x, np.generic):
        return x.item()
    return x


def read_progress(state_dir: Path) -> dict | None:
    """The snapshot's ``progress.json``, None when there is none; a folder with SB3's pickles is refused."""
    state_dir = Path(state_dir)
    pickled = [n for n in PICKLED if (state_dir / n).exists()] + sorted(p.name for p in state_dir.glob("*.pkl") if p.name not in PICKLED)
    if pickled and not (state_dir / STATE_JSON).exists():
        raise CheckpointError(f"resume: {state_dir} holds an SB3 snapshot in pickle format ({', '.join(pickled)}), which is "
                              "never loaded (a pickle can run code); resume needs the safetensors snapshot of this version")
    if not (state_dir / PROGRESS).exists():
        return None
    try:
        return json.loads((state_dir / PROGRESS).read_text())
    except (OSError, ValueError) as exc:
        raise CheckpointError(f"resume: {state_dir / PROGRESS} is corrupt: {exc}") from exc


def load_snapshot(model, state_dir: Path) -> dict | None:
    """Load the snapshot in ``state_dir`` into ``model`` (a fresh model of the same settings); return its progress,
    or None when there is no snapshot. Nothing is unpickled; a corrupt or mismatched file is a ``CheckpointError``."""
    import torch
    from safetensors.torch import load_file
    from stable_baselines3.common.save_util import recursive_getattr

    from irobotics.run import join_state

    state_dir = Path(state_dir)
    progress = read_progress(state_dir)
    if progress is None:
        return None
    where = state_dir / STATE_JSON
    try:
        state = json.loads(where.read_text())
        if not isinstance(state, dict) or state.get("format") != FORMAT:
            raise ValueError(f"not an {FORMAT}")
        if state.get("algo") != type(model).__name__:
            raise ValueError(f"a {state.get('algo')} snapshot, not {type(model).__name__}")
        where = state_dir / STATE_TENSORS
        parts = join_state(load_file(str(where)), state["torch"])
        for key, value in parts.items():
            kind, _, name = key.partition(":")
            if kind == "state_dict":
                recursive_getattr(model, name).load_state_dict(value)
            elif kind == "variable":
                with torch.no_grad():
                    recursive_getattr(model, name).copy_(value)
        where = state_dir / BUFFER
        buf = model.replay_buffer
        with np.load(where, allow_pickle=False) as z:
            if sorted(z.files) != sorted(state["buffer"]["arrays"]):
                raise ValueError(f"holds {sorted(z.files)}, expected {state['buffer']['arrays']}")
            for k in z.files:
                ref, arr = getattr(buf, k), z[k]
                if ref is None or arr.shape != ref.shape or arr.dtype != ref.dtype:
                    raise ValueError(f"{k}: {arr.dtype}{list(arr.shape)} does not fit the buffer's "
                                     f"{getattr(ref, 'dtype', None)}{list(getattr(ref, 'shape', []))}")
                setattr(buf, k, arr.copy())
        where = state_dir / STATE_JSON
        buf.pos, buf.full = int(state["buffer"]["pos"]), bool(state["buffer"]["full"])
        for k, v in state["counters"].items():
            if k in COUNTERS:
                setattr(model, k, v)
        model.ep_info_buffer = deque(state.get("ep_info_buffer", []), maxlen=model._stats_window_size)
        model.ep_success_buffer = deque(state.get("ep_success_buffer", []), maxlen=model._stats_window_size)
        torch.set_rng_state(parts["torch_rng"])
        _set_rng_state(model, state["rng"])
    except CheckpointError:
        raise
    except Exception as exc:  # a truncated file, a wrong shape, an object array, a missing key
        raise CheckpointError(f"resume: the snapshot file {where} is corrupt or does not fit this model: {exc}") from exc
    model._last_obs = None  # learn() resets the env: its episodes restart
    return progress


def _snapshot_callback(state_dir: Path, save_every: int, extra_state):
    from stable_baselines3.common.callbacks import BaseCallback

    from irobotics.agents.common.guard import check_finite_params

    class Snapshot(BaseCallback):
        def _on_training_start(self) -> None:
            self.last = self.model.num_timesteps

        def _on_step(self) -> bool:
            if self.model.num_timesteps - self.last >= save_every:
                self.save(stopped=False)
            return True

        def save(self, stopped: bool) -> None:
            self.last = self.model.num_timesteps
            check_finite_params(self.model.policy, f"{type(self.model).__name__} policy", self.model.num_timesteps)
            save_snapshot(self.model, state_dir, {"timesteps": int(self.model.num_timesteps), "stopped": stopped,
                                                  "extra": extra_state() if extra_state is not None else {}})

    return Snapshot()


# the losses SB3's off-policy algorithms record after each update (DQN: loss; SAC: actor, critic, entropy coefficient)
LOSS_KEYS = ("train/loss", "train/actor_loss", "train/critic_loss", "train/ent_coef_loss", "train/ent_coef")


def progress_callback(total: int, desc: str, progress: bool = True, *, time_limit_s: float = math.inf, log=None,
                      log_every: int = 1000):
    """An SB3 callback: progress bar up to ``total`` timesteps, episode returns (from ``info["episode"]``), every
    ``log_every`` timesteps ``log(f"{desc}/episode_return", mean of the last 64, timesteps)`` when ``log`` is given
    and a dump of SB3's own logger (its TensorBoard scalars, when it has them), training stops once
    ``time_limit_s`` seconds (resumed runs included) have passed, and a non-finite loss (or, at the end, weight)
    stops it with :class:`irobotics.errors.DivergenceError`."""
    from stable_baselines3.common.callbacks import BaseCallback
    from tqdm.auto import tqdm

    from irobotics.agents.common.guard import check_finite_params, check_finite_values

    class Progress(BaseCallback):
        bar = None
        returns: list[float]
        elapsed_before = 0.0  # wall-clock of the runs before a resume

        def restore(self, extra: dict) -> None:
            self.returns = list(extra.get("episode_returns", []))
            self.elapsed_before = float(extra.get("elapsed_s", 0.0))

        def state(self) -> dict:
            return {"episode_returns": [float(r) for r in self.returns], "elapsed_s": self.elapsed}

        def _on_training_start(self) -> None:
            if self.bar is None:  # first chunk of this process
                self.t0 = time.perf_counter() - self.elapsed_before
                self.bar = tqdm(total=total, initial=self.model.num_timesteps, desc=desc, unit="step", disable=not progress,
                                mininterval=5)
                if not hasattr(self, "returns"):
                    self.returns = []
                self.last_log = self.model.num_timesteps

        @property
        def elapsed(self) -> float:
            return time.perf_counter() - self.t0

        def _on_step(self) -> bool:
            self.bar.update(self.training_env.num_envs)
            for info in self.locals.get("infos", []):
                if "episode" in info:
                    self.returns.append(info["episode"]["r"])
            values = self.model.logger.name_to_value
            check_finite_values({k: values[k] for k in LOSS_KEYS if k in values}, desc, self.num_timesteps)
            if self.num_timesteps - self.last_log >= log_every:
                self.last_log = self.num_timesteps
                if log is not None and self.returns:
                    log(f"{desc}/episode_return", sum(self.returns[-64:]) / len(self.returns[-64:]), self.num_timesteps)
                if self.model.logger.output_formats:
                    self.model.dump_logs()
            if self.model.num_timesteps >= total:
                self.close()
            return self.elapsed < time_limit_s

        def _on_training_end(self) -> None:
            check_finite_params(self.model.policy, desc, self.num_timesteps)

        def close(self) -> None:
            if self.bar is not None:
                self.bar.close()

    return Progress()


def learn_resumable(make_model: Callable[[], Any], total_timesteps: int, state_dir: Path | None,
                    callback=None, save_every: int = 40_000, extra_state: Callable[[], dict] | None = None,
                    on_resume: Callable[[dict], None] | None = None, tb_dir: str | Path | None = None) -> tuple[Any, dict]:
    """Train to ``total_timesteps`` with snapshots in ``state_dir`` (None: no snapshots, a plain ``learn``).

    ``make_model()`` builds a fresh model (the snapshot, if any, is loaded into it). ``callback`` is any SB3
    callback (returning False stops training for good: the final snapshot is marked stopped). ``extra_state()``
    returns JSON-able state of the caller (e.g. episode returns) saved with each snapshot and
    ``on_resume(extra)`` hands it back before a resumed run continues. SB3's scalars go to TensorBoard in
    ``tb_dir`` (None: nowhere; no temporary folder either). Returns ``(model, progress)`` with
    ``progress["resumed_at"]``, the timesteps it resumed at (0 for a fresh run).
    """
    from stable_baselines3.common.callbacks import CallbackList

    progress = read_progress(state_dir) if state_dir is not None else None  # pickles refused before any work
    model = make_model()
    quiet_logger(model, tb_dir)
    if state_dir is None:
        model.learn(total_timesteps=total_timesteps, callback=callback, log_interval=None)
        return model, {"timesteps": int(model.num_timesteps), "extra": {}, "resumed_at": 0}
    if progress is None:
        progress = {"extra": {}}
    else:
        load_snapshot(model, state_dir)
        if on_resume is not None:
            on_resume(progress.get("extra", {}))
    resumed_at = int(model.num_timesteps)
    if resumed_at < total_timesteps and not progress.get("stopped"):
        snap = _snapshot_callback(Path(state_dir), save_every, extra_state)
        model.learn(total_timesteps=total_timesteps - resumed_at, reset_num_timesteps=resumed_at == 0, log_interval=None,
                    callback=CallbackList([c for c in (callback, snap) if c is not None]))
        snap.save(stopped=model.num_timesteps < total_timesteps)
        progress = json.loads((Path(state_dir) / PROGRESS).read_text())
    return model, dict(progress, resumed_at=resumed_at)
