"""Text as the robot shows it."""

from __future__ import annotations

import re


def pretty(sentence: str) -> str:
    """A model's tokenized, lower-cased sentence as a person writes it: no space before punctuation or inside
    clitics, "i" as "I", each sentence capitalised (``"i do n't know ."`` -> ``"I don't know."``)."""
    s = " ".join(sentence.split())
    s = re.sub(r" (n't|'s|'re|'m|'ve|'ll|'d)\b", r"\1", s)
    s = re.sub(r" ([.,!?;:%)])", r"\1", s)
    s = re.sub(r"\( ", "(", s)
    s = re.sub(r"\bi\b", "I", s)
    return re.sub(r"(^|[.!?] )([a-z])", lambda m: m.group(1) + m.group(2).upper(), s)
