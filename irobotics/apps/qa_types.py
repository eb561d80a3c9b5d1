"""The QA bot's question, answer and context, and the provider interface (Wu et al. 2019, Section III-C): one small
module that every provider module (:mod:`irobotics.apps.qa`, :mod:`irobotics.apps.services`) shares.

A provider is any object with ``answer(question: Question, context: QAContext) -> Answer``.
"""

from __future__ import annotations

import datetime as dt
from dataclasses import dataclass, field
from typing import Any, Callable, Protocol

from irobotics.apps.nlp import Analysis


@dataclass
class Question:
    text: str
    category: str
    analysis: Analysis
    detector: str  # "keywords", "classifier" or "default"
    confidence: float | None = None


@dataclass
class Answer:
    text: str
    category: str
    offline: bool = False  # a web function that could not reach its service
    data: dict[str, Any] = field(default_factory=dict)  # extra results: "image" (data URL), "wav" (bytes), "topics", "source"...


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
