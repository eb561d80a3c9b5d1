"""The reply in the style of the robot's mood (Wu et al. 2019, Section III-C and eq. 4: a positive mood speaks in a
positive style, a negative mood in a negative one, and a person in a negative emotion is cheered up with the
positive style), by edits that keep what the reply says.

The paper rewrites the chit-chat's answer with a style-transfer model trained on Yelp reviews; on dialogue such a
model swaps content words ("what's your name?" -> "Great feeling like"). :class:`StyleEditor` instead only *adds*
the mood around the reply: an interjection before it, a remark of the robot about its own mood after it, or a
livelier / flatter end of the sentence (:data:`EDITS`). Every word of the reply is kept in order, and the added
words speak of the robot's feeling, not of the reply's subject, so no edit can flip what the reply means. Among
the edits allowed for the reply's own tone (a sad reply is never prefixed with "Yay!"), the editor picks one that
the person-emotion reader (:mod:`irobotics.agents.chitchat.emotion`, trained on dialogue sentences) reads as the
intended style most strongly, drawn from the best few by the session's generator so the robot does not say the
same remark every turn. A reply that already reads clearly in the intended style (probability at least
``already``) goes out unchanged (``reason="already"``), and so does one that no edit makes more so
(``reason="no_edit"``); the report counts both.

The choice was made on the dev prompts by blind ratings (``data/chat_eval/style_dev/``): the fewest added words
that the reader accepts (an earlier rule) left 29 % of the replies unedited and a short "Oh, " or ":)" that raters
mostly heard as neutral (read as intended 0.62); the strongest edit was read as intended 1.00 with the same
sensibleness (0.81) and self-BLEU 58.6 to the raw reply.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

NEG, NEU, POS = 0, 1, 2
STYLES = ("negative", "positive")

# (prefix, suffix, tone of replies it may go with: "any", "not_negative" or "negative")
EDITS: dict[str, list[tuple[str, str, str]]] = {
    "positive": [
        ("Oh, ", "", "not_negative"), ("Ooh, ", "", "not_negative"), ("Yay, ", "", "not_negative"), ("Aw, ", "", "any"),
        ("", " :)", "not_negative"), ("", " That makes me happy!", "not_negative"), ("", " I'm in a great mood today!", "not_negative"),
        ("", " I love chatting with you!", "not_negative"), ("Oh, ", " I'm so happy you're here!", "not_negative"),
        ("", " I'm glad you told me.", "negative"),
        ("", " I hope things get better soon!", "negative"), ("Aw, ", " Sending you a big robot hug!", "negative"),
        ("Great, ", "", "not_negative"),
    ],
    "negative": [
        ("Hmm. ", "", "any"), ("Well... ", "", "any"), ("Sigh. ", "", "any"), ("Meh. ", "", "not_negative"),
        ("", " I'm feeling a bit down today, though.", "any"), ("", " Sorry, I'm in a gloomy mood.", "any"),
        ("Sigh. ", " I'm feeling sad and a bit gloomy today.", "any"), ("Hmm... ", " Sorry, I'm not in a good mood today.", "any"),
        ("", " Not that I'm in the mood for much.", "not_negative"), ("Sigh. ", " I'm not feeling great today.", "any"),
        ("", " I'm tired and a little sad today.", "any"), ("Honestly, ", " I'm a bit grumpy today.", "any"),
    ],
}


_LOWER_AFTER_COMMA = re.compile(r"^(The|A|An|It|It's|That|That's|This|There|There's|Yes|No|Well|So|My|We|You|Your|You're|You've|What|How|Why|When|Where|"
                                r"Who|Which|Do|Does|Did|Can|Could|Are|Is|Have|Let's|Maybe|Not|Never|Sure|Okay|Ok|Thanks|Thank)\b")


_INTERJECTION = re.compile(r"^\W*\w+(\.\.\.|[,!.])\s")  # "Hmm, ...", "Yes! ...", "Well... ..."


def _end(text: str, style: str) -> str:
    """The last sentence's end: ``!`` for the positive style, ``...`` for the negative one (questions are kept)."""
    t = text.rstrip()
    if t.endswith("?"):
        return t
    t = t.rstrip(".!")
    return t + ("!" if style == "positive" else "...")


def candidates(reply: str, style: str, tone: int) -> list[str]:
    """Every edit of ``reply`` allowed for a reply of ``tone`` (NEG / NEU / POS), the reply itself first."""
    allowed = {"any", "negative" if tone == NEG else "not_negative"}
    out = [reply, _end(reply, style)]
    for prefix, suffix, kind in EDITS[style]:
        if kind not in allowed:
            continue
        body = reply
        if prefix.rstrip().endswith(","):
            if _INTERJECTION.match(body):
                continue  # "Great, hmm, ..." / "Oh, yes! ..." read as two interjections in a row
            if _LOWER_AFTER_COMMA.match(body):
                body = body[0].lower() + body[1:]
        out.append(prefix + body + suffix)
        if suffix and not reply.rstrip().endswith("?"):
            out.append(prefix + _end(body, style) + suffix)
    seen, uniq = set(), []
    for c in out:
        if c not in seen:
            seen.add(c)
            uniq.append(c)
    return uniq


@dataclass
class Styled:
    text: str
    applied: bool
    reason: str  # "edited", "already" (read in the style as it was) or "no_edit" (no edit got there)
    p_target: float  # the reader's probability of the intended style for the text said


class StyleEditor:
    """``editor(reply, style, rng) -> Styled``; ``proba(texts) -> (N, 3)`` is the emotion reader's (neg, neu, pos).

    The edits that make the intended style more likely than in the reply as it was are ranked by that probability;
    one of the best ``choose_among`` is said."""

    def __init__(self, proba: Callable[[Sequence[str]], np.ndarray], already: float = 0.85, choose_among: int = 3):
        self.proba, self.already, self.choose_among = proba, already, choose_among

    def __call__(self, reply: str, style: str, rng: np.random.Generator | None = None, person: int = 0) -> Styled:
        """``person``: the emotion read from what the person just told (-1, 0, +1); after a negative statement only the
        edits allowed for a negative reply are said ("Aw, ...", "I hope things get better soon!"), never "Yay, ...",
        so a neutral reply to bad news ("What happened?") is not made cheerful."""
        if style not in STYLES:
            raise ValueError(f"style: expected one of {list(STYLES)}, got {style!r}")
        target = POS if style == "positive" else NEG
        p_raw = self.proba([reply])[0]
        tone = int(p_raw.argmax())
        if tone == target and p_raw[target] >= self.already:
            return Styled(reply, False, "already", float(p_raw[target]))
        cands = candidates(reply, style, NEG if person < 0 else tone)[1:]
        p = self.proba(cands)[:, target]
        ok = [i for i in range(len(cands)) if p[i] > p_raw[target]]
        if not ok:
            return Styled(reply, False, "no_edit", float(p_raw[target]))
        best = sorted(ok, key=lambda i: -p[i])[:self.choose_among]
        pick = best[int(rng.integers(len(best)))] if rng is not None else best[0]
        return Styled(cands[pick], True, "edited", float(p[pick]))
