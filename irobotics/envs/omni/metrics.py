"""Metrics of a closed-loop run (arrays of shape (T, N, 3), sampled every dt, ZOH between samples).

* ISE, Yu and Chen eq. (31): E_I = int_0^10 e(t)' e(t) dt with e = r - y the velocity tracking error of (12)
  (rectangle rule on the control grid, the same sum the env's reward uses).
* control energy: int u(t)' u(t) dt.
* chattering: total variation of u, sum_k sum_axes |u_{k+1} - u_k| (u piecewise constant).
* settling time: the first time after which ||e(t)||_2 stays within ``band`` x ||e(0)||_2 (2 % by
  default; an absolute floor of 1e-3); NaN when the error is outside the band at the end.
"""

from __future__ import annotations

import numpy as np


def ise(e: np.ndarray, dt: float) -> np.ndarray:
    return (np.asarray(e) ** 2).sum(axis=(0, 2)) * dt


def ise_curve(e: np.ndarray, dt: float) -> np.ndarray:
    """Running ISE (Fig. 13), (T, N)."""
    return np.cumsum((np.asarray(e) ** 2).sum(-1), axis=0) * dt


def control_energy(u: np.ndarray, dt: float) -> np.ndarray:
    return (np.asarray(u) ** 2).sum(axis=(0, 2)) * dt


def chattering(u: np.ndarray) -> np.ndarray:
    return np.abs(np.diff(np.asarray(u), axis=0)).sum(axis=(0, 2))


def settling_time(e: np.ndarray, dt: float, band: float = 0.02) -> np.ndarray:
    n = np.linalg.norm(np.asarray(e), axis=-1)  # (T, N)
    thr = np.maximum(band * n[0], 1e-3)
    out = n > thr
    T = n.shape[0]
    last = T - 1 - np.argmax(out[::-1], axis=0)  # index of the last sample outside the band
    t = (last + 1) * dt
    t = np.where(out.any(0), t, 0.0)
    return np.where(out[-1], np.nan, t)


def summarize(trace: dict, dt: float) -> dict:
    e = trace["r"] - trace["v"]
    return {"ise": ise(e, dt), "energy": control_energy(trace["u"], dt), "chattering": chattering(trace["u"]),
            "settling_time": settling_time(e, dt)}
