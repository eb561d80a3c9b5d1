"""Episodes of many RA605 arms at once (:class:`~irobotics.envs.arm.batch.ArmBatch`) and their contact metrics.

Metrics per arm (Tsai et al. Sections VII-B and VIII-A scenarios under a mismatch condition):

* ``force_rmse_N``: RMS of the true contact force minus the target over the regulation window (force: the
  hold after the press; surface: the circle phase);
* ``peak_force_N``: the largest true contact force of the episode;
* ``position_rmse_mm`` (surface): RMS of the in-plane TCP error from the circle over the circle phase;
* ``ik_failed``: the arm's IK found no branch at some tick (the episode is then scored as failed).
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from irobotics.envs.arm.batch import ArmBatch
from irobotics.envs.arm.config import ArmForceConfig


def rollout(config, conditions: list, policy: Callable | None = None, loop_gains: dict | None = None,
            record: bool = False, batch: ArmBatch | None = None) -> dict:
    """One episode of ``len(conditions)`` arms. ``policy(obs (N, D)) -> actions (N, 3)`` (None: zero residual).
    Returns a dict of (N,) metric arrays, plus ``t`` (T,) and ``force`` / ``xy_error_mm`` (T, N) when ``record``."""
    n = len(conditions)
    b = batch if batch is not None and batch.n == n else ArmBatch(config, n, shadow=False)  # scores only: no relative reward
    obs = b.reset(conditions, loop_gains=loop_gains)
    force_env = isinstance(config, ArmForceConfig)
    F, E, T = [], [], []
    done = False
    zero = np.zeros((n, 3))
    while not done:
        a = zero if policy is None else np.clip(np.asarray(policy(obs), float), -1.0, 1.0)
        obs, _, done, info = b.step(a)
        F.append(b.contact_force())
        E.append(np.zeros(n) if force_env else info["xy_error_m"] * 1e3)
        T.append(b.t)
    F, E, T = np.array(F), np.array(E), np.array(T)
    window = T > b.t_press_end
    fd = config.target_force
    out = {"force_rmse_N": np.sqrt(np.mean((F[window] - fd) ** 2, axis=0)), "peak_force_N": F.max(axis=0),
           "ik_failed": b.ik_failed.copy()}
    if not force_env:
        out["position_rmse_mm"] = np.sqrt(np.mean(E[window] ** 2, axis=0))
    if record:
        out.update(t=T, force=F, xy_error_mm=E)
    return out
