"""The QA bot's categories and the paper's first step: "tell the category by certain words zeta" (Wu et al. 2019,
Section III-C). :data:`CUES` are the words and phrases of each category; :func:`keyword_category` returns the
category whose cues match the question best (a phrase weighs its number of words, so "what time" beats "time"
alone), or None when no cue matches (then the trained classifier decides).
"""

from __future__ import annotations

import re

# the paper's 8 QA functions
CATEGORIES: tuple[str, ...] = ("information_retrieval", "weather", "time", "news", "related_topics", "map", "music", "photo")

CUES: dict[str, tuple[str, ...]] = {
    "weather": ("weather", "forecast", "rain", "raining", "rainy", "snow", "snowing", "sunny", "cloudy", "windy", "storm",
                "umbrella", "humid", "typhoon", "temperature outside", "how hot", "how cold", "degrees outside"),
    "time": ("what time", "the time", "what day", "what date", "the date", "today's date", "what year", "which month",
             "which day", "clock", "what hour", "time is it"),
    "news": ("news", "headline", "headlines", "top stories", "breaking", "newspaper", "current events", "trending"),
    "related_topics": ("related", "similar", "more like this", "topics like", "connected to", "other topics", "other subjects"),
    "map": ("map", "directions", "direction", "how do i get", "how can i get", "how far", "navigate", "route",
            "where is the nearest", "where is the closest", "nearest", "closest", "distance to", "which way", "locate"),
    "music": ("music", "song", "sing", "tune", "melody", "lullaby", "jazz", "waltz", "play some", "play a", "play me", "hum"),
    "photo": ("photo", "picture", "camera", "snapshot", "selfie", "photograph", "what do you see", "what you see",
              "what can you see", "looking at", "capture", "what is around you", "in front of you"),
    "information_retrieval": ("what is", "what are", "who is", "tell me about", "explain", "define", "meaning of",
                              "know about", "learn about", "describe", "information about", "look up"),
}
_PATTERNS = {c: [(re.compile(r"\b" + re.escape(p) + r"\b"), len(p.split())) for p in ps] for c, ps in CUES.items()}
# information retrieval is the fallback category: its cues ("what is") also open most other questions
_PRIORITY = {c: (0 if c == "information_retrieval" else 1) for c in CATEGORIES}


def keyword_scores(text: str) -> dict[str, int]:
    """Per category the summed length (in words) of its matching cues."""
    low = " ".join(re.findall(r"[a-z0-9']+", text.lower()))
    return {c: sum(n for pat, n in pats if pat.search(low)) for c, pats in _PATTERNS.items()}


def keyword_category(text: str) -> str | None:
    """The best-matching category by cue words, or None when none matches. A specific category (any but
    information retrieval) wins over information retrieval whenever one of its cues matches."""
    s = keyword_scores(text)
    hits = [c for c in CATEGORIES if s[c] > 0]
    if not hits:
        return None
    return max(hits, key=lambda c: (_PRIORITY[c], s[c], -CATEGORIES.index(c)))


def cue_words() -> set[str]:
    """Every word of every cue (left out of the keyword query)."""
    return {w for ps in CUES.values() for p in ps for w in p.split()}
