"""The robot's mood selects the style of what it says (Wu et al. 2019, Sections III-B and III-C, eq. 4).

Eq. (4): ``v = sum_i w_i d_i - mu * st_encouragement + epsilon * beta_emotion``; the mood is positive iff
``v <= eta`` (0.44). :func:`style_for_mood` turns a mood (its value ``v``, or an already decided
``"positive"`` / ``"negative"`` label, or a boolean "is positive") into the target style of
``StyleTranslator.transfer``; :func:`speak` transfers a chit-chat answer into the robot's mood (Section III-C:
"the style representation of the current mood of robot will be inputted to the generator").
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from irobotics.envs.homeostatic.mood import NEGATIVE, POSITIVE, mood_label
from irobotics.errors import ConfigError


def style_for_mood(mood, eta: float = 0.44) -> str:
    """``"positive"`` or ``"negative"`` for a mood value (eq. 4: positive iff ``v <= eta``), a label or a bool."""
    if isinstance(mood, str):
        m = mood.strip().lower()
        if m in (POSITIVE, NEGATIVE):
            return m
        raise ConfigError(f"mood: unknown mood {mood!r}; expected a number (eq. 4's v), 'positive' or 'negative'")
    if isinstance(mood, (bool, np.bool_)):
        return POSITIVE if mood else NEGATIVE
    try:
        v = float(mood)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"mood: cannot read {mood!r} as a mood value") from exc
    if not np.isfinite(v):
        raise ConfigError(f"mood: the mood value must be finite, got {v}")
    return mood_label(v, eta)


def speak(translator, sentences: Sequence[str], mood, eta: float = 0.44) -> list[str]:
    """The sentences in the style the mood selects (batched)."""
    return translator.transfer(list(sentences), style_for_mood(mood, eta))
