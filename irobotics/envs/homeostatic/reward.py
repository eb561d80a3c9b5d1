"""Internal reward of Wu et al. (2019), eq. (2), and the external reward of eq. (3).

Eq. (2), read as the reading guide fixes it: for an action that targets motivation i,

    r = kappa * (1 + m_i - m_i_upper)         if m_i is in its desired range or m_i_prev > m_i_upper
    r = lambda * (1 - (m_i - m_i_upper))      otherwise,

with m_i the intensity *after* the action and m_i_prev before it. For standing by,
r = +1 if more than ``nu`` motivations are in range, else -1. Eq. (3): +1 / -1 / 0 user feedback.
Worked example of the paper: range [0.4, 0.6] and m = 0.5 give 0.9 * kappa.
"""

from __future__ import annotations

import numpy as np


def in_desired_range(m: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Boolean ``lower <= m <= upper``, elementwise over ``(..., 6)``."""
    return (m >= lower) & (m <= upper)


def internal_reward(
    m_prev: np.ndarray,
    m: np.ndarray,
    target: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    kappa: float,
    lam: float,
    nu: int,
) -> np.ndarray:
    """Eq. (2) for a batch: ``m_prev, m`` are ``(N, 6)``, ``target`` ``(N,)`` with -1 for standing by."""
    m_prev, m = np.atleast_2d(m_prev), np.atleast_2d(m)
    target = np.atleast_1d(np.asarray(target))
    rows = np.arange(m.shape[0])
    idx = np.where(target >= 0, target, 0)
    m_i, prev_i, hi = m[rows, idx], m_prev[rows, idx], upper[idx]
    ok = in_desired_range(m_i, lower[idx], hi) | (prev_i > hi)
    acted = np.where(ok, kappa * (1.0 + m_i - hi), lam * (1.0 - (m_i - hi)))
    n_in_range = in_desired_range(m, lower, upper).sum(axis=-1)
    stood_by = np.where(n_in_range > nu, 1.0, -1.0)
    return np.where(target >= 0, acted, stood_by)


def external_reward(u: np.ndarray, p_positive: np.ndarray, p_negative: np.ndarray, present: np.ndarray) -> np.ndarray:
    """Eq. (3): a present user answers +1 with ``p_positive``, -1 with ``p_negative``, else 0."""
    r = np.where(u < p_positive, 1.0, np.where(u < p_positive + p_negative, -1.0, 0.0))
    return np.where(present, r, 0.0)
