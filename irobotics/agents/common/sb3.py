"""stable-baselines3 helpers of the reinforcement-learning agents of Wu et al., iRobotics 2(3) 2019 (the SB3 DQN
baseline of the homeostatic robot and the SAC residual of the omni-directional robot): a progress callback and
resumable training.

:func:`progress_callback` is one SB3 callback for both: a tqdm bar over the whole budget (SB3's own bar needs
``rich``), the returns of finished episodes, optional scalars (``log(name, value, step)``) and an optional
wall-clock cap; it survives several ``learn`` calls (resumable chunks) and a resume (:meth:`state` /
:meth:`restore`).

:func:`learn_resumable` runs one ``model.learn`` with a callback that, every ``save_every``
transitions and at the end, writes ``model.zip`` (SB3's own format: weights, optimizer, entropy
coefficient, counters), ``replay_buffer.pkl`` and ``progress.json`` (timesteps done, the caller's
extra state) to ``state_dir`` in one atomic directory swap (as SB3's ``CheckpointCallback`` does,
plus the atomic swap and the caller's state). Called again on the same ``state_dir`` it loads the
snapshot and learns the remaining transitions with ``reset_num_timesteps=False``, so SB3's schedules
(exploration, learning rate) still run over the whole budget; a finished snapshot returns at once.
A resumed run is not bit-identical to an uninterrupted one (the env restarts its episodes), but no
saved work is lost and the budget is the same; without a kill, snapshots change nothing.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Any, Callable

from irobotics.checkpoint import write_dir_atomically
from irobotics.errors import CheckpointError

MODEL, BUFFER, PROGRESS = "model.zip", "replay_buffer.pkl", "progress.json"


def load_snapshot(algo_cls, state_dir: Path, env) -> tuple[Any, dict] | None:
    """``(model, progress)`` from ``state_dir``, or None when there is no snapshot."""
    state_dir = Path(state_dir)
    if not (state_dir / PROGRESS).exists():
        return None
    try:
        progress = json.loads((state_dir / PROGRESS).read_text())
        model = algo_cls.load(str(state_dir / MODEL), env=env, device="cpu")
        if (state_dir / BUFFER).exists():
            model.load_replay_buffer(str(state_dir / BUFFER))
    except Exception as exc:  # a truncated zip, a bad pickle, an unreadable json
        raise CheckpointError(f"resume: the SB3 snapshot in {state_dir} is corrupt: {exc}") from exc
    return model, progress


def save_snapshot(model, state_dir: Path, progress: dict) -> None:
    write_dir_atomically(Path(state_dir), {
        MODEL: lambda p: model.save(str(p)),
        BUFFER: lambda p: _save_buffer(model, p),
        PROGRESS: json.dumps(progress).encode(),
    })


def _save_buffer(model, path: Path) -> None:
    model.save_replay_buffer(str(path))
    produced = path.with_name(path.name + ".pkl")  # SB3 appends .pkl to a name without that suffix
    if produced.exists() and not path.exists():
        produced.replace(path)


def _snapshot_callback(state_dir: Path, save_every: int, extra_state):
    from stable_baselines3.common.callbacks import BaseCallback

    class Snapshot(BaseCallback):
        def _on_training_start(self) -> None:
            self.last = self.model.num_timesteps

        def _on_step(self) -> bool:
            if self.model.num_timesteps - self.last >= save_every:
                self.save(stopped=False)
            return True

        def save(self, stopped: bool) -> None:
            self.last = self.model.num_timesteps
            save_snapshot(self.model, state_dir, {"timesteps": int(self.model.num_timesteps), "stopped": stopped,
                                                  "extra": extra_state() if extra_state is not None else {}})

    return Snapshot()


def progress_callback(total: int, desc: str, progress: bool = True, *, time_limit_s: float = math.inf, log=None,
                      log_every: int = 10_000):
    """An SB3 callback: progress bar up to ``total`` timesteps, episode returns (from ``info["episode"]``), every
    ``log_every`` timesteps ``log(f"{desc}/episode_return", mean of the last 64, timesteps)`` when ``log`` is given,
    and training stops once ``time_limit_s`` seconds (resumed runs included) have passed."""
    from stable_baselines3.common.callbacks import BaseCallback
    from tqdm.auto import tqdm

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
            if log is not None and self.num_timesteps - self.last_log >= log_every and self.returns:
                self.last_log = self.num_timesteps
                log(f"{desc}/episode_return", sum(self.returns[-64:]) / len(self.returns[-64:]), self.num_timesteps)
            if self.model.num_timesteps >= total:
                self.close()
            return self.elapsed < time_limit_s

        def close(self) -> None:
            if self.bar is not None:
                self.bar.close()

    return Progress()


def learn_resumable(make_model: Callable[[], Any], algo_cls, env, total_timesteps: int, state_dir: Path | None,
                    callback=None, save_every: int = 40_000, extra_state: Callable[[], dict] | None = None,
                    on_resume: Callable[[dict], None] | None = None) -> tuple[Any, dict]:
    """Train to ``total_timesteps`` with snapshots in ``state_dir`` (None: no snapshots, a plain ``learn``).

    ``make_model()`` builds a fresh model when there is no snapshot. ``callback`` is any SB3 callback
    (returning False stops training for good: the final snapshot is marked stopped). ``extra_state()``
    returns JSON-able state of the caller (e.g. episode returns) saved with each snapshot and
    ``on_resume(extra)`` hands it back before a resumed run continues. Returns ``(model, progress)``
    with ``progress["resumed_at"]``, the timesteps it resumed at (0 for a fresh run).
    """
    from stable_baselines3.common.callbacks import CallbackList

    if state_dir is None:
        model = make_model()
        model.learn(total_timesteps=total_timesteps, callback=callback)
        return model, {"timesteps": int(model.num_timesteps), "extra": {}, "resumed_at": 0}
    loaded = load_snapshot(algo_cls, state_dir, env)
    if loaded is None:
        model, progress = make_model(), {"extra": {}}
    else:
        model, progress = loaded
        if on_resume is not None:
            on_resume(progress.get("extra", {}))
    resumed_at = int(model.num_timesteps)
    if resumed_at < total_timesteps and not progress.get("stopped"):
        snap = _snapshot_callback(Path(state_dir), save_every, extra_state)
        model.learn(total_timesteps=total_timesteps - resumed_at, reset_num_timesteps=resumed_at == 0,
                    callback=CallbackList([c for c in (callback, snap) if c is not None]))
        snap.save(stopped=model.num_timesteps < total_timesteps)
        progress = json.loads((Path(state_dir) / PROGRESS).read_text())
    return model, dict(progress, resumed_at=resumed_at)
