"""Robot Secure Rate, Wu et al. (2019) eq. (5): the share of time steps at which every drive < 0.9."""

from __future__ import annotations

import numpy as np

SECURE_LIMIT = 0.9


def is_secure(drives: np.ndarray, limit: float = SECURE_LIMIT) -> np.ndarray:
    """se(t) of eq. (5): True where all drives of a robot are below ``limit``; ``drives`` is ``(..., 6)``."""
    return np.all(np.asarray(drives) < limit, axis=-1)


def robot_secure_rate(drive_trace: np.ndarray, limit: float = SECURE_LIMIT) -> float:
    """RSR = (1/N) sum_t se(t) over a trace ``(T, 6)`` or a stack of traces ``(..., T, 6)``."""
    trace = np.asarray(drive_trace, dtype=float)
    if trace.ndim < 2 or trace.shape[-1] != 6 or trace.size == 0:
        raise ValueError(f"drive_trace must have shape (..., T, 6) with T > 0, got {trace.shape}")
    return float(is_secure(trace, limit).mean())
