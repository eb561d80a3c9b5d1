"""Mood of the robot, Wu et al. (2019) eq. (4).

    v = sum_i w_i d_i - mu * st_encouragement + epsilon * beta_emotion,   sum_i w_i = 1,
    mood = positive if v <= eta else negative            (eta = 0.44 in the paper).

``beta_emotion`` is the observed emotion of the human in {-1, 0, +1} (0 when nobody is present).
"""

from __future__ import annotations

import numpy as np

POSITIVE, NEGATIVE = "positive", "negative"


def mood_value(drives: np.ndarray, encouraged: np.ndarray, emotion: np.ndarray, weights, mu: float, epsilon: float) -> np.ndarray:
    """The mood value ``v`` of eq. (4) over leading batch dims; ``drives`` is ``(..., 6)``."""
    # elementwise sum rather than BLAS, so a batch gives bit-identical values to single robots
    return (np.asarray(drives) * np.asarray(weights, dtype=float)).sum(-1) - mu * np.asarray(encouraged, float) + epsilon * np.asarray(emotion, float)


def is_positive(v: np.ndarray | float, eta: float = 0.44) -> np.ndarray:
    """Eq. (4): the mood is positive iff ``v <= eta``."""
    return np.asarray(v) <= eta


def mood_label(v: float, eta: float = 0.44) -> str:
    """``"positive"`` or ``"negative"``: the target style handed to text style transfer."""
    return POSITIVE if float(v) <= eta else NEGATIVE
