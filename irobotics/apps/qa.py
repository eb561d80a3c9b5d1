"""The QA bot (Wu et al. 2019, Section III-C, Fig. 2 and Fig. 4): category detection, keyword-query extraction and the
paper's 8 QA functions behind one provider interface.

A question goes through three steps: the category (the cue words of
:func:`irobotics.agents.dialogue_intent.keywords.keyword_category` first, as in the paper, and the trained
classifier of :mod:`irobotics.agents.dialogue_intent.model` when no cue word matches), the keyword query
(:func:`irobotics.apps.nlp.keyword_query`: named entities, with the countries and cities of the gazetteer as
places, then the words with a useful part-of-speech tag), then the category's :class:`Provider`.

Providers (one per function; :data:`FUNCTIONS`), each answer naming its source:

| function | provider | source |
|---|---|---|
| information retrieval | :class:`RetrievalProvider` | :class:`irobotics.apps.facts.Facts`: GeoNames, WordNet, the persona, the project's articles |
| related topics | :class:`RelatedTopicsProvider` | the same: neighbours, capital and continent; broader and narrower words; related articles |
| time | :class:`TimeProvider` | the clock; a place's IANA time zone from the gazetteer, with :mod:`zoneinfo` |
| taking a photo | :class:`PhotoProvider` | the robot's current camera frame, described from the VQG's perception |
| playing music | :class:`MusicProvider` | a short tune synthesized for the robot's mood |
| weather | :class:`irobotics.apps.services.WeatherProvider` | Open-Meteo (web) |
| news | :class:`irobotics.apps.services.NewsProvider` | an RSS feed (web) |
| maps | :class:`irobotics.apps.services.MapProvider` | OpenStreetMap links and a locator map drawn offline; Nominatim (web) for other places |

A provider is any object with ``answer(question: Question, context: QAContext) -> Answer``. Replace one in
configuration with ``"package.module:Class"`` (built with no arguments; e.g. ``python -m irobotics.apps.serve
--provider weather=mypkg.weather:Service``), set a built-in one's options with a mapping (``{"url": ...,
"timeout": 2}``; ``{"class": "package.module:Class", **options}`` builds another class with them), or pass an
object (``QABot(kb, providers={"weather": obj})``).
"""

from __future__ import annotations

import datetime as dt
import importlib
import logging
import re
from typing import Any, Mapping

from irobotics.agents.dialogue_intent.keywords import CATEGORIES, cue_words, keyword_category
from irobotics.apps.facts import Facts, default_facts, utc_offset
from irobotics.apps.geo import City, Country, Gazetteer
from irobotics.apps.knowledge import KnowledgeBase
from irobotics.apps.nlp import keyword_query
from irobotics.apps.qa_types import Answer, Provider, QAContext, Question
from irobotics.apps.services import MapProvider, NewsProvider, WeatherProvider
from irobotics.apps.speech import tune
from irobotics.errors import ConfigError

__all__ = ["FUNCTIONS", "WEB_FUNCTIONS", "LABELS", "Answer", "Provider", "QAContext", "Question", "QABot", "RetrievalProvider",
           "RelatedTopicsProvider", "TimeProvider", "PhotoProvider", "MusicProvider", "WeatherProvider", "NewsProvider", "MapProvider",
           "build_provider", "default_providers"]

log = logging.getLogger(__name__)

FUNCTIONS = CATEGORIES
WEB_FUNCTIONS = ("weather", "news", "map")
LABELS = {"information_retrieval": "information retrieval", "weather": "weather", "time": "time", "news": "news",
          "related_topics": "related topics", "map": "maps", "music": "playing music", "photo": "taking a photo"}
KNOWS = "I can tell you about countries and cities, what words mean, and about myself."


def _join(items: list[str]) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


class RetrievalProvider:
    """Information retrieval: the fact the question asks for (:meth:`irobotics.apps.facts.Facts.answer`)."""

    def __init__(self, kb: KnowledgeBase | None = None, facts: Facts | None = None):
        self.facts = facts or default_facts(kb)

    def answer(self, q: Question, ctx: QAContext) -> Answer:
        fact = self.facts.answer(q.text, q.analysis.keywords)
        if fact is None:
            what = " ".join(q.analysis.keywords[:4]) or "that"
            return Answer(f"I don't know about {what} yet. {KNOWS}", q.category, data={"source": None})
        if fact.topic:
            ctx.last_topic = fact.topic
        return Answer(fact.text, q.category, data={"source": fact.source, "topic": fact.topic, "relation": fact.relation, **fact.data})


RELATED_PATTERNS = [re.compile(p) for p in (
    r"(?:related|similar|connected|linked|close) (?:to|with) (?P<x>.+)$", r"(?:topics|subjects|things|words) (?:like|about|around|on|of|for|near) (?P<x>.+)$",
    r"^more (?:like|about|on) (?P<x>.+)$", r"^(?P<x>.+?) (?:related|similar) (?:topics|subjects|things|words)$",
    r"^(?:related|similar) (?:topics|subjects|things|words)(?: of| for| on| about| to)? (?P<x>.+)$", r"^what goes with (?P<x>.+)$")]
_FILLER = {"any", "some", "other", "more", "what", "which", "are there", "there", "interesting", "good", "new", "are", "is"}
_THIS = {"this", "that", "it", "them", "these", "those", "this topic", "that topic", "the topic", "the last topic", "what you said", "the last one"}


class RelatedTopicsProvider:
    """Related topics of the question's subject, else of the last topic asked about
    (:meth:`irobotics.apps.facts.Facts.related`)."""

    def __init__(self, kb: KnowledgeBase | None = None, facts: Facts | None = None):
        self.facts = facts or default_facts(kb)

    def subject(self, q: Question) -> str | None:
        from irobotics.apps.facts import normalise

        text = normalise(q.text)
        for pat in RELATED_PATTERNS:
            m = pat.search(text)
            if m:
                x = re.sub(r"^(?:(?:are there|is there|any|some|other|more|the|a|an|what|which|give me|tell me|show me|list)\s+)+", "",
                           m.group("x").strip()).strip()
                return None if not x or x in _THIS or x in _FILLER else x
        skip = {"topics", "topic", "subjects", "subject", "related", "similar", "other", "things", "more", "any", "interesting"}
        words = [w for w in q.analysis.keywords if w not in skip]
        return " ".join(words) or None

    def answer(self, q: Question, ctx: QAContext) -> Answer:
        subject = self.subject(q)
        fact = self.facts.related(subject) if subject else None
        if fact is None and subject and len(subject.split()) > 1:  # "topics related to big robots": the words one by one
            fact = next((f for w in reversed(subject.split()) if (f := self.facts.related(w)) is not None), None)
        if fact is None and ctx.last_topic:
            fact = self.facts.related(ctx.last_topic)
        if fact is None:
            if subject:
                return Answer(f"I know no topics related to {subject}. {KNOWS}", q.category, data={"topics": []})
            return Answer("Related to what? Ask me about a topic first, for example: what is the capital of Kenya?", q.category,
                          data={"topics": []})
        ctx.last_topic = fact.topic
        return Answer(fact.text, q.category, data={"source": fact.source, "topic": fact.topic, **fact.data})


class TimeProvider:
    """The date and time from the robot's clock; a place the question names gives its time zone (the gazetteer's
    IANA zone of a city; of a country, its capital's)."""

    def __init__(self, geo: Gazetteer | None = None):
        self._geo = geo

    @property
    def geo(self) -> Gazetteer | None:
        from irobotics.apps.geo import default_gazetteer

        return self._geo or default_gazetteer()

    def answer(self, q: Question, ctx: QAContext) -> Answer:
        from zoneinfo import ZoneInfo, ZoneInfoNotFoundError

        now = ctx.now()
        names = [t for t, lab in q.analysis.entities if lab == "GPE"]
        geo = self.geo if names else None
        place = next((p for n in names if geo is not None and (p := geo.place(n)) is not None), None)
        if place is None:
            text = f"It is {_clock(now)}."
            if names:
                text = f"I don't know where {names[0].title()} is; here it is {_clock(now)}."
            return Answer(text, q.category, data={"iso": now.isoformat(timespec="seconds"), "place": None})
        tz = geo.timezone(place)
        try:
            there = now.astimezone(ZoneInfo(tz))
        except (ZoneInfoNotFoundError, ValueError, TypeError):
            return Answer(f"I don't know the time zone of {place.name}; here it is {_clock(now)}.", q.category,
                          data={"iso": now.isoformat(timespec="seconds"), "place": place.name})
        off = utc_offset(tz, now)
        where = place.name if isinstance(place, City) else f"{place.name} (in {place.capital})" if isinstance(place, Country) and \
            place.capital and len(place.timezones) > 1 else place.name
        text = f"It is {_clock(there, f' in {where} ({tz}, {off})')}."
        if re.search(r"\btime ?zones?\b", q.text.lower()):
            text = f"{place.name} is in the {tz} time zone ({off}); it is {_clock(there, ' there')}."
        return Answer(text, q.category, data={"iso": there.isoformat(timespec="seconds"), "place": place.name, "timezone": tz,
                                              "utc_offset": off, "source": "GeoNames"})


def _clock(t: dt.datetime, where: str = "") -> str:
    """``"11:05 PM in Tokyo on Monday, 3 June 2019"``."""
    return f"{t.strftime('%I:%M %p').lstrip('0')}{where} on {t.strftime('%A')}, {t.day} {t.strftime('%B %Y')}"


class PhotoProvider:
    """Taking a photo: the current camera frame and what the VQG's perception sees in it."""

    def answer(self, q: Question, ctx: QAContext) -> Answer:
        if ctx.camera is None:
            return Answer("I have no camera to take a photo with.", q.category)
        return Answer(ctx.camera.describe(), q.category, data={"image": ctx.camera.data_url(), "frame": ctx.camera.frame.index})


class MusicProvider:
    """Playing music: a short synthesized tune, happy (major) or sad (minor) as asked, else as the mood is."""

    def answer(self, q: Question, ctx: QAContext) -> Answer:
        words = set(q.analysis.tokens)
        happy = False if words & {"sad", "blues", "lullaby", "slow"} else True if words & {"happy", "cheerful"} else ctx.mood == "positive"
        seed = ctx.seed + sum(map(ord, q.text))
        kind = "happy" if happy else "sad"
        return Answer(f"Here is a little {kind} tune I made for you.", q.category,
                      data={"wav": tune(seed, happy), "tune": kind})


DEFAULT_CLASSES = {"weather": WeatherProvider, "news": NewsProvider, "map": MapProvider, "time": TimeProvider,
                   "photo": PhotoProvider, "music": MusicProvider}


def _import(spec: str):
    module, attr = spec.split(":", 1)
    try:
        return getattr(importlib.import_module(module), attr)
    except (ImportError, AttributeError, ValueError) as exc:
        raise ConfigError(f"provider: cannot build {spec!r}: {exc}") from exc


def build_provider(spec: Any, function: str | None = None) -> Provider:
    """A provider from an object with ``answer``, a ``"package.module:Class"`` string (built without arguments), or a
    mapping of options: ``{"url": ..., "timeout": ...}`` for the built-in provider of ``function``, or
    ``{"class": "package.module:Class", **options}``."""
    if hasattr(spec, "answer"):
        return spec
    if isinstance(spec, Mapping):
        opts = dict(spec)
        cls_spec = opts.pop("class", None)
        if cls_spec is not None and (not isinstance(cls_spec, str) or ":" not in cls_spec):
            raise ConfigError(f"provider: 'class' must be 'package.module:Class', got {cls_spec!r}")
        cls = _import(cls_spec) if cls_spec else DEFAULT_CLASSES.get(function or "")
        if cls is None:
            raise ConfigError(f"provider {function}: options {sorted(opts)} need a 'class' (no built-in provider takes them)")
        try:
            obj = cls(**opts)
        except TypeError as exc:
            raise ConfigError(f"provider {function}: bad options {sorted(opts)} for {cls.__name__}: {exc}") from exc
    elif isinstance(spec, str) and ":" in spec:
        cls = _import(spec)
        try:
            obj = cls()
        except TypeError as exc:
            raise ConfigError(f"provider: cannot build {spec!r}: {exc}") from exc
    else:
        raise ConfigError(f"provider: expected 'package.module:Class', a mapping of options or an object with answer(), got {spec!r}")
    if not hasattr(obj, "answer"):
        raise ConfigError(f"provider: {spec!r} has no answer(question, context) method")
    return obj


def default_providers(kb: KnowledgeBase | None = None, facts: Facts | None = None) -> dict[str, Provider]:
    facts = facts or default_facts(kb)
    return {"information_retrieval": RetrievalProvider(facts=facts), "related_topics": RelatedTopicsProvider(facts=facts),
            "time": TimeProvider(facts.geo), "photo": PhotoProvider(), "music": MusicProvider(),
            "weather": WeatherProvider(geo=facts.geo), "news": NewsProvider(), "map": MapProvider(geo=facts.geo)}


class QABot:
    """Category detection, keyword query and the providers of the 8 functions."""

    def __init__(self, kb: KnowledgeBase | None = None, classifier=None, providers: Mapping[str, Any] | None = None,
                 facts: Facts | None = None):
        self.kb = kb
        self.classifier = classifier
        self.facts = facts or default_facts(kb)
        self.providers = default_providers(facts=self.facts)
        for name, spec in (providers or {}).items():
            if name not in FUNCTIONS:
                raise ConfigError(f"provider: unknown QA function {name!r}; known: {list(FUNCTIONS)}")
            self.providers[name] = build_provider(spec, name)
        self._stop = cue_words()
        self._topics = kb.titles if kb is not None else []
        geo, wn = self.facts.geo, self.facts.wordnet
        common = wn.is_common_word if wn is not None else None
        self._places = (lambda toks, caps: geo.match(toks, caps, common)) if geo is not None else None

    def question(self, text: str) -> Question:
        category, detector, conf = keyword_category(text), "keywords", None
        if category is None and self.classifier is not None:
            category, conf = self.classifier.classify(text)
            detector = "classifier"
        if category is None:
            category, detector = "information_retrieval", "default"
        return Question(text, category, keyword_query(text, self._topics, self._stop, self._places), detector, conf)

    def answer(self, text: str, context: QAContext | None = None) -> tuple[Question, Answer]:
        """The question, analysed, and its answer; a provider that fails is logged and answered in one line."""
        q = self.question(text)
        try:
            a = self.providers[q.category].answer(q, context or QAContext())
            if not isinstance(a, Answer):
                raise TypeError(f"provider of {q.category!r} returned {type(a).__name__}, expected irobotics.apps.qa.Answer")
        except Exception:  # noqa: BLE001 - a person gets one line, the log gets the traceback
            log.exception("QA provider %s failed on %r", type(self.providers[q.category]).__name__, text[:200])
            a = Answer(f"Sorry, I could not answer that ({LABELS[q.category]} failed).", q.category, data={"error": True})
        return q, a
