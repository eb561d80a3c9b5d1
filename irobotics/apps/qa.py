"""The QA bot (Wu et al. 2019, Section III-C, Fig. 4): category detection, keyword-query extraction and the paper's
8 QA functions behind one provider interface.

A question goes through three steps: the category (the cue words of
:func:`irobotics.agents.dialogue_intent.keywords.keyword_category` first, as in the paper, and the trained
classifier of :mod:`irobotics.agents.dialogue_intent.model` when no cue word matches), the keyword query
(:func:`irobotics.apps.nlp.keyword_query`: named entities, then the words with a useful part-of-speech tag),
then the category's :class:`Provider`.

Providers (one per function; :data:`FUNCTIONS`):

| function | provider | offline? |
|---|---|---|
| information retrieval | :class:`RetrievalProvider`: BM25 over the local knowledge base | yes |
| related topics | :class:`RelatedTopicsProvider`: the knowledge base's related articles | yes |
| time | :class:`TimeProvider`: the clock (a named city's time zone from the system's tz database) | yes |
| taking a photo | :class:`PhotoProvider`: the robot's current camera frame, described from the VQG's perception | yes |
| playing music | :class:`MusicProvider`: a short tune synthesized for the robot's mood | yes |
| weather, news, maps | :class:`OfflineProvider`: a clear "offline" answer | needs a web service |

A provider is any object with ``answer(question: Question, context: QAContext) -> Answer``. Replace one in
configuration with ``"package.module:Class"`` (built with no arguments; e.g. ``python -m irobotics.apps.serve
--provider weather=mypkg.weather:OpenMeteo``) or by passing an object (``Robot(providers={"weather": obj})``).
"""

from __future__ import annotations

import datetime as dt
import importlib
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Protocol

from irobotics.agents.dialogue_intent.keywords import CATEGORIES, cue_words, keyword_category
from irobotics.apps.knowledge import KnowledgeBase
from irobotics.apps.nlp import Analysis, keyword_query
from irobotics.apps.speech import tune
from irobotics.errors import ConfigError

FUNCTIONS = CATEGORIES
OFFLINE_FUNCTIONS = ("weather", "news", "map")
LABELS = {"information_retrieval": "information retrieval", "weather": "weather", "time": "time", "news": "news",
          "related_topics": "related topics", "map": "maps", "music": "playing music", "photo": "taking a photo"}
CITY_ZONES = {
    "taipei": "Asia/Taipei", "taiwan": "Asia/Taipei", "tainan": "Asia/Taipei", "taichung": "Asia/Taipei",
    "kaohsiung": "Asia/Taipei", "hsinchu": "Asia/Taipei", "tokyo": "Asia/Tokyo", "japan": "Asia/Tokyo",
    "kyoto": "Asia/Tokyo", "osaka": "Asia/Tokyo", "seoul": "Asia/Seoul", "korea": "Asia/Seoul",
    "beijing": "Asia/Shanghai", "shanghai": "Asia/Shanghai", "china": "Asia/Shanghai", "hong kong": "Asia/Hong_Kong",
    "singapore": "Asia/Singapore", "bangkok": "Asia/Bangkok", "delhi": "Asia/Kolkata", "mumbai": "Asia/Kolkata",
    "india": "Asia/Kolkata", "sydney": "Australia/Sydney", "melbourne": "Australia/Melbourne", "london": "Europe/London",
    "england": "Europe/London", "dublin": "Europe/Dublin", "paris": "Europe/Paris", "france": "Europe/Paris",
    "berlin": "Europe/Berlin", "munich": "Europe/Berlin", "germany": "Europe/Berlin", "madrid": "Europe/Madrid",
    "rome": "Europe/Rome", "vienna": "Europe/Vienna", "zurich": "Europe/Zurich", "amsterdam": "Europe/Amsterdam",
    "moscow": "Europe/Moscow", "cairo": "Africa/Cairo", "new york": "America/New_York", "boston": "America/New_York",
    "washington": "America/New_York", "toronto": "America/Toronto", "chicago": "America/Chicago",
    "seattle": "America/Los_Angeles", "san francisco": "America/Los_Angeles", "los angeles": "America/Los_Angeles",
    "vancouver": "America/Vancouver", "sao paulo": "America/Sao_Paulo",
}


@dataclass
class Question:
    text: str
    category: str
    analysis: Analysis
    detector: str  # "keywords" or "classifier"
    confidence: float | None = None


@dataclass
class Answer:
    text: str
    category: str
    offline: bool = False
    data: dict[str, Any] = field(default_factory=dict)  # extra results: "image" (data URL), "wav" (bytes), "topics"...


@dataclass
class QAContext:
    """What a provider may use of the robot asking: the clock, the camera, the mood and the last topic."""

    now: Callable[[], dt.datetime] = lambda: dt.datetime.now().astimezone()
    camera: Any = None  # irobotics.apps.body.Camera
    mood: str = "positive"
    last_topic: str | None = None
    seed: int = 0


class Provider(Protocol):
    def answer(self, question: Question, context: QAContext) -> Answer: ...


def _join(items: list[str]) -> str:
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


class RetrievalProvider:
    """Information retrieval: the best BM25 article of the keyword query (entities and useful words)."""

    def __init__(self, kb: KnowledgeBase):
        self.kb = kb

    def answer(self, q: Question, ctx: QAContext) -> Answer:
        query = q.analysis.keywords or q.analysis.tokens
        hits = self.kb.search(query, k=3)
        if not hits:
            what = " ".join(q.analysis.keywords) or "that"
            return Answer(f"I do not know anything about {what} yet.", q.category, data={"articles": []})
        art = hits[0][0]
        ctx.last_topic = art.title
        return Answer(art.text, q.category, data={"topic": art.title, "articles": [a.title for a, _ in hits]})


class RelatedTopicsProvider:
    """Related topics: the listed and nearest articles of the question's topic (else of the last topic)."""

    def __init__(self, kb: KnowledgeBase):
        self.kb = kb

    def answer(self, q: Question, ctx: QAContext) -> Answer:
        query = [w for w in q.analysis.keywords if w not in ("topics", "topic", "subjects", "related")]
        hits = self.kb.search(query, k=1) if query else []
        title = hits[0][0].title if hits else ctx.last_topic
        if title is None:
            return Answer("Related to what? Ask me about a topic first, for example: what is a robot?", q.category,
                          data={"topics": []})
        topics = self.kb.related(title)
        ctx.last_topic = title
        return Answer(f"Topics related to {title}: {_join(topics)}.", q.category, data={"topic": title, "topics": topics})


class TimeProvider:
    """Time and date from the robot's clock; a city or country the question names picks its time zone."""

    def answer(self, q: Question, ctx: QAContext) -> Answer:
        now = ctx.now()
        place = q.analysis.entity("GPE")
        where = ""
        if place and place in CITY_ZONES:
            try:
                from zoneinfo import ZoneInfo

                now = now.astimezone(ZoneInfo(CITY_ZONES[place]))
                where = f" in {place.title()}"
            except Exception:  # noqa: BLE001 - no tz database: answer in the robot's own zone
                pass
        clock = now.strftime("%I:%M %p").lstrip("0")
        text = f"It is {clock}{where} on {now.strftime('%A')}, {now.day} {now.strftime('%B %Y')}."
        return Answer(text, q.category, data={"iso": now.isoformat(timespec="seconds"), "place": place})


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


class OfflineProvider:
    """A web-only function (weather, news, maps) without a configured service: says so clearly."""

    def __init__(self, function: str):
        self.function = function

    def answer(self, q: Question, ctx: QAContext) -> Answer:
        place = q.analysis.entity("GPE")
        about = place.title() if place else " ".join(q.analysis.keywords[:3])
        what = {"weather": "the weather", "news": "the news", "map": "maps and directions"}.get(self.function, self.function)
        text = (f"I am offline, so I cannot look up {what}" + (f" for {about}" if about else "") +
                f". A {LABELS.get(self.function, self.function)} service can be configured with "
                f"--provider {self.function}=package.module:Class.")
        return Answer(text, q.category, offline=True, data={"keywords": q.analysis.keywords})


def build_provider(spec: Any) -> Provider:
    """A provider from an object with ``answer`` or a ``"package.module:Class"`` string (built without arguments)."""
    if hasattr(spec, "answer"):
        return spec
    if not isinstance(spec, str) or ":" not in spec:
        raise ConfigError(f"provider: expected 'package.module:Class' or an object with answer(), got {spec!r}")
    module, attr = spec.split(":", 1)
    try:
        obj = getattr(importlib.import_module(module), attr)()
    except (ImportError, AttributeError, TypeError) as exc:
        raise ConfigError(f"provider: cannot build {spec!r}: {exc}") from exc
    if not hasattr(obj, "answer"):
        raise ConfigError(f"provider: {spec!r} has no answer(question, context) method")
    return obj


def default_providers(kb: KnowledgeBase) -> dict[str, Provider]:
    return {"information_retrieval": RetrievalProvider(kb), "related_topics": RelatedTopicsProvider(kb),
            "time": TimeProvider(), "photo": PhotoProvider(), "music": MusicProvider(),
            **{f: OfflineProvider(f) for f in OFFLINE_FUNCTIONS}}


class QABot:
    """Category detection, keyword query and the providers of the 8 functions."""

    def __init__(self, kb: KnowledgeBase, classifier=None, providers: Mapping[str, Any] | None = None):
        self.kb = kb
        self.classifier = classifier
        self.providers = default_providers(kb)
        for name, spec in (providers or {}).items():
            if name not in FUNCTIONS:
                raise ConfigError(f"provider: unknown QA function {name!r}; known: {list(FUNCTIONS)}")
            self.providers[name] = build_provider(spec)
        self._stop = cue_words()
        self._topics = kb.titles

    def question(self, text: str) -> Question:
        category, detector, conf = keyword_category(text), "keywords", None
        if category is None and self.classifier is not None:
            category, conf = self.classifier.classify(text)
            detector = "classifier"
        if category is None:
            category, detector = "information_retrieval", "default"
        return Question(text, category, keyword_query(text, self._topics, self._stop), detector, conf)

    def answer(self, text: str, context: QAContext | None = None) -> tuple[Question, Answer]:
        q = self.question(text)
        a = self.providers[q.category].answer(q, context or QAContext())
        if not isinstance(a, Answer):
            raise TypeError(f"provider of {q.category!r} returned {type(a).__name__}, expected irobotics.apps.qa.Answer")
        return q, a
