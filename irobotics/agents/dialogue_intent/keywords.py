"""The QA bot's categories and the paper's first step: "tell the category by certain words zeta" (Wu et al. 2019,
Section III-C). :data:`CUES` are the words and phrases of each category; :func:`keyword_category` returns the
category whose cues match the question best (a phrase weighs its number of words, so "what time" beats "time"
alone), or None when no cue matches (then the trained classifier decides).

:data:`FACT_CUES` are the frames of a factual question (a capital, a population, a currency, a language, a
continent, the country of a city, a time zone, what a word means, the robot's own facts): such a question is
information retrieval whatever other cue it holds ("what time zone is london in", "how many people live in
germany"), unless it names another function outright (:data:`FUNCTION_NOUNS`: "show me the capital of peru on a
map"); what a word means is always information retrieval ("what does forecast mean").
"""

from __future__ import annotations

import functools
import re

# the paper's 8 QA functions
CATEGORIES: tuple[str, ...] = ("information_retrieval", "weather", "time", "news", "related_topics", "map", "music", "photo")

CUES: dict[str, tuple[str, ...]] = {
    "weather": ("weather", "forecast", "rain", "raining", "rainy", "snow", "snowing", "sunny", "cloudy", "windy", "storm",
                "umbrella", "humid", "humidity", "typhoon", "temperature outside", "how hot", "how cold", "degrees outside"),
    "time": ("what time", "the time", "what day", "what date", "the date", "today's date", "what year", "which month",
             "which day", "clock", "what hour", "time is it", "current time", "local time", "time right now", "time now"),
    "news": ("news", "headline", "headlines", "top stories", "breaking", "newspaper", "current events", "trending"),
    "related_topics": ("related", "similar", "more like this", "topics like", "connected to", "other topics", "other subjects",
                       "related to", "linked to", "topics related", "subjects related", "topics linked", "topics connected", "ideas linked", "topics close to"),
    "map": ("map", "directions", "direction", "how do i get", "how can i get", "how far", "navigate", "route",
            "where is the nearest", "where is the closest", "nearest", "closest", "distance to", "which way", "locate"),
    "music": ("music", "song", "sing", "tune", "melody", "lullaby", "jazz", "waltz", "play some", "play a", "play me", "hum"),
    "photo": ("photo", "picture", "camera", "snapshot", "selfie", "photograph", "what do you see", "what you see",
              "what can you see", "looking at", "capture", "what is around you", "in front of you"),
    "information_retrieval": ("what is", "what are", "who is", "tell me about", "explain", "define", "meaning of",
                              "know about", "learn about", "describe", "information about", "look up"),
}
FACT_CUES: tuple[str, ...] = (
    r"capital(?: city)? of", r"capital city", r"(?:'s|s) capital\b", r"\bis the capital\b", r"\bthe capital\b", r"population", r"how (?:populous|populated)",
    r"how many (?:people|inhabitants|residents|citizens|persons)", r"currenc(?:y|ies)", r"what money", r"(?:which|what) money",
    r"languages? (?:is |are )?(?:spoken|do they speak|do people speak|of)\b", r"official languages?", r"(?:which|what) languages? (?:do|does|is|are)",
    r"continent", r"(?:which|what) country (?:is|are|does)\b", r"in (?:which|what) country\b", r"is (?:in|located in|part of) (?:which|what) country",
    r"time ?zones?", r"utc offset", r"what is the word", r"(?:who|where) (?:made|built|created|designed) you",
    r"where were you (?:made|built|born|created|designed)", r"your name", r"who are you", r"how (?:tall|old|big|heavy) are you",
    r"what are you made of", r"how (?:tall|high|deep|old|long|wide|heavy) (?:is|are|was)\b", r"which countries (?:border|neighbou?r)",
    r"neighbou?ring countries", r"(?:which|what) countries border",
)
DEFINITION_CUES: tuple[str, ...] = (r"what (?:does|do|did) (?:the word |the term )?[a-z' -]+ mean\b", r"meaning of", r"definition of",
                                    r"^define\b", r"\bdefine (?:the word|the term)\b", r"what [a-z' -]+ means$")
FUNCTION_NOUNS = frozenset("map maps weather forecast photo picture camera song music tune news headlines".split())
_FACTS = [re.compile(r"(?:^|\b)" + p) for p in FACT_CUES]
_DEFINITIONS = [re.compile(r"(?:^|\b)" + p) for p in DEFINITION_CUES]
_PATTERNS = {c: [(re.compile(r"\b" + re.escape(p) + r"\b"), len(p.split())) for p in ps] for c, ps in CUES.items()}
# information retrieval is the fallback category: its cues ("what is") also open most other questions
_PRIORITY = {c: (0 if c == "information_retrieval" else 1) for c in CATEGORIES}


def keyword_scores(text: str) -> dict[str, int]:
    """Per category the summed length (in words) of its matching cues."""
    low = " ".join(re.findall(r"[a-z0-9']+", text.lower()))
    return {c: sum(n for pat, n in pats if pat.search(low)) for c, pats in _PATTERNS.items()}


def is_factual(text: str) -> bool:
    """Whether ``text`` has the frame of a factual question (:data:`FACT_CUES`)."""
    low = " ".join(re.findall(r"[a-z0-9']+", text.lower()))
    if any(p.search(low) for p in _DEFINITIONS):
        return True
    return any(p.search(low) for p in _FACTS) and not FUNCTION_NOUNS & set(low.split())


def keyword_category(text: str) -> str | None:
    """The best-matching category by cue words, or None when none matches. A factual question
    (:func:`is_factual`) is information retrieval; otherwise a specific category (any but information retrieval)
    wins over information retrieval whenever one of its cues matches."""
    if is_factual(text):
        return "information_retrieval"
    s = keyword_scores(text)
    hits = [c for c in CATEGORIES if s[c] > 0]
    if not hits:
        return None
    return max(hits, key=lambda c: (_PRIORITY[c], s[c], -CATEGORIES.index(c)))


@functools.cache
def cue_words() -> frozenset[str]:
    """Every word of every cue (left out of the keyword query); one set shared by every QA bot."""
    return frozenset(w for ps in CUES.values() for p in ps for w in p.split())
