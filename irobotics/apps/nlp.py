"""Tokens, part-of-speech tags, named entities and the keyword query of a QA question (Wu et al. 2019,
Section III-C and Fig. 4).

The paper runs NLTK's word tokenizer, POS tagger and named-entity chunker and builds the keyword query so:
every word with a named-entity label joins the query; of the words without one, those with a *useful* POS
tag (nouns, proper nouns, adjectives, numbers, gerunds) join it too. NLTK's tagger and chunker need data
files that NLTK downloads at run time (``averaged_perceptron_tagger``, ``maxent_ne_chunker``, ``words``) and
that no registry here ships, and spaCy's English pipelines are not on PyPI either; so this module is a small
rule-based tagger that runs offline and fast (tens of microseconds a question):

* :func:`tokenize`: lower-cased word, number and clock-time tokens (``"3:30"``, ``"don't"`` -> ``do``
  ``n't``), punctuation dropped, at most :data:`MAX_TOKENS` tokens.
* :func:`pos_tag`: Penn-Treebank tags from a closed-class lexicon (determiners, pronouns, prepositions,
  auxiliaries, wh-words...), lists of common verbs and adjectives, then suffix rules (``-ing`` VBG, ``-ly``
  RB, ``-ous`` JJ, ``-s`` NNS...), capitalisation inside the sentence (NNP) and NN otherwise.
* :func:`entities`: gazetteer named entities (GPE places, DATE / TIME words and clock times, music genres as
  GENRE, the knowledge base's topic titles as TOPIC; in that order of precedence) plus runs of capitalised words inside
  the sentence as PERSON-or-ORG ``NAME``.
* :func:`keyword_query`: the paper's Fig. 4 rule over those two.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Callable, Iterable, Sequence

MAX_TOKENS = 64
_SENTENCE = re.compile(r"(?<=[.!?])\s+")
_TOKEN = re.compile(r"\d{1,2}:\d{2}|\d+(?:\.\d+)?|[A-Za-z]+(?:'[a-z]+)?|n't")

_CLOSED: dict[str, str] = {}
for _tag, _words in {
    "DT": "the a an this that these those every each some any no all both another",
    "PRP": "i you he she it we they me him her us them myself yourself itself",
    "PRP$": "my your his its our their mine yours",
    "WP": "what who whom whose",
    "WRB": "where when why how",
    "WDT": "which",
    "IN": "in on at of for about with from near by into onto over under between like than after before "
          "around through during without within across behind beside against among upon",
    "TO": "to",
    "CC": "and or but nor so yet",
    "MD": "can could will would shall should may might must",
    "VBZ": "is has does 's",
    "VBP": "are am have do 're 've 'm",
    "VBD": "was were had did",
    "VB": "be",
    "VBN": "been",
    "RB": "not n't very too also just now then here there again please really always never still soon",
    "UH": "hello hi hey thanks thank yes no okay ok wow oh bye goodbye",
    "EX": "there",
}.items():
    for _w in _words.split():
        _CLOSED.setdefault(_w, _tag)
_CLOSED["there"] = "EX"

_VERBS = set((
    "tell show play take give find search know say look want like sing dance make let go get see help "
    "read explain describe define shoot snap capture find navigate drive walk reach get open learn mean "
    "need love hate think feel talk ask answer hear listen put turn stop start give bring check recommend"
).split())
_ADJECTIVES = set((
    "good bad new old big small little large hot cold warm cool happy sad nice great best worst latest "
    "current nearest near far long short high low early late fast slow quick famous popular interesting "
    "funny boring beautiful ugly rainy sunny cloudy windy snowy red green blue yellow white black orange "
    "purple related similar other same next last first local"
).split())
_NUMBERS = set("zero one two three four five six seven eight nine ten eleven twelve twenty hundred thousand".split())
USEFUL_POS = ("NN", "NNS", "NNP", "NNPS", "JJ", "JJR", "JJS", "CD", "VBG", "FW")

# gazetteers (lower case); multi-word entries are matched greedily, longest first
PLACES = (
    "taipei", "taiwan", "tainan", "taichung", "kaohsiung", "hsinchu", "tokyo", "japan", "kyoto", "osaka", "seoul",
    "korea", "beijing", "shanghai", "hong kong", "china", "singapore", "bangkok", "hanoi", "manila", "jakarta",
    "delhi", "mumbai", "india", "sydney", "melbourne", "australia", "london", "paris", "berlin", "munich",
    "madrid", "barcelona", "rome", "milan", "vienna", "zurich", "geneva", "amsterdam", "brussels", "prague",
    "warsaw", "stockholm", "oslo", "copenhagen", "helsinki", "dublin", "lisbon", "athens", "istanbul", "moscow",
    "cairo", "nairobi", "lagos", "cape town", "new york", "boston", "chicago", "seattle", "san francisco",
    "los angeles", "washington", "toronto", "vancouver", "montreal", "mexico city", "sao paulo", "buenos aires",
    "lima", "europe", "asia", "africa", "america", "england", "france", "germany", "spain", "italy", "canada",
    "brazil", "mexico", "the station", "the airport", "the library", "the hospital", "the park", "the museum",
)
DATE_WORDS = ("today", "tomorrow", "yesterday", "tonight", "monday", "tuesday", "wednesday", "thursday", "friday",
              "saturday", "sunday", "weekend", "this week", "next week", "morning", "afternoon", "evening")
GENRES = ("jazz", "classical", "rock", "pop", "blues", "folk", "lullaby", "waltz", "march", "happy", "sad")


@dataclass
class Analysis:
    """One question, analysed: tokens, their POS tags, named entities ``(text, label)`` and the keyword query."""

    text: str
    tokens: list[str]
    tags: list[str]
    entities: list[tuple[str, str]] = field(default_factory=list)
    keywords: list[str] = field(default_factory=list)

    def entity(self, *labels: str) -> str | None:
        """The first entity with one of ``labels`` (e.g. ``"GPE"``), or None."""
        return next((t for t, lab in self.entities if lab in labels), None)

    def to_dict(self) -> dict:
        return {"tokens": self.tokens, "pos": self.tags, "entities": [list(e) for e in self.entities], "keywords": self.keywords}


def raw_tokens(text: str) -> list[str]:
    """Case-preserving tokens (for capitalisation cues), at most :data:`MAX_TOKENS`."""
    return _TOKEN.findall(text)[:MAX_TOKENS]


def tokenize(text: str) -> list[str]:
    """Lower-cased tokens of ``text``: words (with their clitic: ``"what's"`` -> ``what`` ``'s``), numbers, clock times."""
    out = []
    for t in raw_tokens(text):
        low = t.lower()
        if "'" in low and not low.startswith("'"):
            head, tail = low.split("'", 1)
            if tail == "t" and head.endswith("n"):
                out += [head[:-1], "n't"] if head[:-1] else [low]
            else:
                out += [head, "'" + tail]
        else:
            out.append(low)
    return out[:MAX_TOKENS]


def _tag_word(w: str, prev: str | None, capitalised: bool, first: bool) -> str:
    if w in _CLOSED:
        if w == "that" and prev in ("is", "was", "'s"):
            return "DT"
        if w == "like" and prev in ("i", "you", "we", "they", "would", "do", "n't"):
            return "VBP"
        if w in ("thank",):
            return "VBP"
        return _CLOSED[w]
    if re.fullmatch(r"\d{1,2}:\d{2}|\d+(?:\.\d+)?", w) or w in _NUMBERS:
        return "CD"
    if capitalised and not first:
        return "NNP"
    if w in _VERBS:
        return "VBP" if prev in ("i", "you", "we", "they") else "VB"
    if w in _ADJECTIVES:
        return "JJ"
    if w.endswith("ing") and len(w) > 4:
        return "VBG"
    if w.endswith("ed") and len(w) > 4:
        return "VBD"
    if w.endswith("ly") and len(w) > 4:
        return "RB"
    if w.endswith(("ous", "ful", "able", "ible", "ive", "less", "ical", "ish")) and len(w) > 5:
        return "JJ"
    if w.endswith("s") and not w.endswith(("ss", "us", "is")) and len(w) > 3:
        return "NNS"
    return "NN"


def _sentences(text: str) -> list[tuple[list[str], list[bool]]]:
    """Per sentence its tokens (as :func:`tokenize`) and whether each was written with a capital letter."""
    out = []
    for sentence in _SENTENCE.split(text):
        caps = []
        for t in raw_tokens(sentence):  # align capitalisation with the split clitics of tokenize
            caps += [t[:1].isupper() and not t.isupper() or (t.isupper() and len(t) > 1)] * len(tokenize(t))
        toks = tokenize(sentence)
        out.append((toks, (caps + [False] * len(toks))[:len(toks)]))
    return out


def capitalised(text: str) -> list[bool]:
    """Per token of ``tokenize(text)``: written with a capital letter inside its sentence (a sentence's first word
    gives no cue)."""
    out: list[bool] = []
    for toks, caps in _sentences(text):
        out += [c and i > 0 for i, c in enumerate(caps)]
    return out[:MAX_TOKENS]


def pos_tag(text: str) -> list[tuple[str, str]]:
    """``[(token, Penn tag), ...]`` of ``text`` (tokens lower-cased as by :func:`tokenize`); the first word of each
    sentence gives no capitalisation cue."""
    out: list[tuple[str, str]] = []
    for toks, caps in _sentences(text):
        prev = None
        for i, (w, cap) in enumerate(zip(toks, caps)):
            out.append((w, _tag_word(w, prev, cap, i == 0)))
            prev = w
    return out[:MAX_TOKENS]


def _gazetteer_matches(tokens: Sequence[str], entries: Iterable[str]) -> list[tuple[int, int, str]]:
    """(start, end, entry) of entries found as whole token runs, longest first, non-overlapping."""
    by_len = sorted({tuple(e.split()) for e in entries}, key=len, reverse=True)
    taken = [False] * len(tokens)
    found = []
    for entry in by_len:
        n = len(entry)
        for i in range(len(tokens) - n + 1):
            if tuple(tokens[i:i + n]) == entry and not any(taken[i:i + n]):
                found.append((i, i + n, " ".join(entry)))
                for j in range(i, i + n):
                    taken[j] = True
    return sorted(found)


PlaceMatcher = Callable[[Sequence[str], Sequence[bool]], "list[tuple[int, int, str]]"]


def entities(text: str, topics: Iterable[str] = (), places: PlaceMatcher | None = None) -> list[tuple[str, str]]:
    """Named entities ``(text, label)`` in order: GPE, DATE, TIME, TOPIC (one of ``topics``), GENRE, NAME.

    ``places(tokens, capitalised)``: more GPE places (``(start, end, name)`` spans; e.g. the countries and cities of
    :meth:`irobotics.apps.geo.Gazetteer.match`), found before the small built-in list :data:`PLACES`."""
    toks = tokenize(text)
    labelled: list[tuple[int, int, str, str]] = []
    used = [False] * len(toks)
    extra = places(toks, capitalised(text)) if places is not None else []
    for label, entries in (("GPE", None), ("GPE", PLACES), ("DATE", DATE_WORDS), ("GENRE", GENRES),
                           ("TOPIC", [t.lower() for t in topics])):
        for s, e, entry in (extra if entries is None else _gazetteer_matches(toks, entries)):
            if not any(used[s:e]):
                labelled.append((s, e, entry, label))
                for j in range(s, e):
                    used[j] = True
    for i, w in enumerate(toks):
        if not used[i] and re.fullmatch(r"\d{1,2}:\d{2}", w):
            labelled.append((i, i + 1, w, "TIME"))
            used[i] = True
    tags = pos_tag(text)
    i = 0
    while i < len(toks):  # runs of in-sentence capitalised words not already labelled: a person or an organisation
        if tags[i][1] == "NNP" and not used[i]:
            j = i
            while j < len(toks) and tags[j][1] == "NNP" and not used[j]:
                j += 1
            labelled.append((i, j, " ".join(toks[i:j]), "NAME"))
            i = j
        else:
            i += 1
    return [(t, lab) for _, _, t, lab in sorted(labelled)]


def keyword_query(text: str, topics: Iterable[str] = (), stop: Iterable[str] = (), places: PlaceMatcher | None = None) -> Analysis:
    """The paper's Fig. 4 keyword query: named entities first, then the words without an entity label whose POS
    tag is useful (:data:`USEFUL_POS`); ``stop`` words (e.g. the category cue words) are left out, and so is an
    entity that is one of them. ``places``: more GPE places (see :func:`entities`)."""
    topics = list(topics)
    tagged = pos_tag(text)
    ents = entities(text, topics, places)
    stop = set(stop)
    in_entity = set()
    for ent, _ in ents:
        in_entity.update(ent.split())
    keywords = [e for e, _ in ents if e not in stop]
    for w, t in tagged:
        if w not in in_entity and t in USEFUL_POS and w not in stop and w not in keywords:
            keywords.append(w)
    return Analysis(text, [w for w, _ in tagged], [t for _, t in tagged], ents, keywords)
