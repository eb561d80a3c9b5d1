"""What the robot says in its mood (Wu et al. 2019, Sections III-B and III-C, eq. 4).

The chit-chat answer is rewritten by the style-transfer model into the style that the robot's mood selects:
positive iff the mood value ``v <= eta`` (eq. 4). The paper's rule for a user in a negative emotion: the robot
cheers the user up, i.e. replies in the positive style whatever its own mood. :func:`intended_style` decides the
style, :func:`style_reply` rewrites one reply with any translator that has ``transfer(list[str], style)`` (the
``style_transfer`` checkpoints); both are reusable outside the environment (e.g. a web front end).
"""

from __future__ import annotations

import math

from irobotics.envs.homeostatic.mood import NEGATIVE, POSITIVE, mood_label
from irobotics.errors import ConfigError

STYLES = (NEGATIVE, POSITIVE)


def intended_style(mood, user_emotion: float = 0.0, eta: float = 0.44, cheer_up: bool = True) -> str:
    """``"positive"`` / ``"negative"``: the style of the robot's reply.

    ``mood`` is eq. (4)'s value ``v`` (positive iff ``v <= eta``) or an already decided ``"positive"`` /
    ``"negative"``; ``user_emotion`` is the user's observed emotion (< 0: negative). With ``cheer_up`` (the
    paper's rule) a user in a negative emotion always gets the positive style.
    """
    if isinstance(mood, str):
        style = mood.strip().lower()
        if style not in STYLES:
            raise ConfigError(f"mood: unknown mood {mood!r}; expected a number (eq. 4's v), 'positive' or 'negative'")
    else:
        try:
            v = float(mood)
        except (TypeError, ValueError) as exc:
            raise ConfigError(f"mood: cannot read {mood!r} as a mood value") from exc
        if not math.isfinite(v):
            raise ConfigError(f"mood: the mood value must be finite, got {v}")
        style = mood_label(v, eta)
    try:
        e = float(user_emotion)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"user_emotion: cannot read {user_emotion!r} as a number") from exc
    if cheer_up and e < 0:
        return POSITIVE
    return style


def style_reply(translator, reply: str, mood, user_emotion: float = 0.0, eta: float = 0.44, cheer_up: bool = True) -> tuple[str, str]:
    """``(styled reply, style)``: ``reply`` rewritten by ``translator`` in the style of :func:`intended_style`."""
    if not isinstance(reply, str):
        raise TypeError(f"reply: expected str, got {type(reply).__name__}")
    style = intended_style(mood, user_emotion, eta, cheer_up)
    return translator.transfer([reply], style)[0], style
