"""The robot's persona as data (``data/persona/persona.yaml``): who Iris is, what its body and drives are (Wu et al.
2019, Section III-A: the homeostatic drives; Section III-C: chatting, asking, singing and dancing), and how it
answers what people ask of it.

The file lists *intents*, each with example utterances and a few replies. :class:`Persona` embeds every example
with the chit-chat's sentence encoder; :meth:`Persona.match` returns the intents whose examples are nearest to
what the person said (cosine similarity of the MiniLM vectors) so that the dialogue manager can weigh them
against the ranked corpus replies. Replies may hold ``{mood_phrase}`` / ``{drive_phrase}``, filled from the
robot's body at the time of the turn (:func:`fill`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import yaml

from irobotics.checkpoint import repo_path
from irobotics.errors import DataError

DEFAULT_PATH = "data/persona/persona.yaml"
PLACEHOLDERS = ("mood_phrase", "drive_phrase")
_FIELD = re.compile(r"\{([a-z_]+)\}")


@dataclass(frozen=True)
class Intent:
    name: str
    examples: tuple[str, ...]
    replies: tuple[str, ...]


def load_intents(path: str | Path = DEFAULT_PATH) -> tuple[dict, list[Intent]]:
    """``(robot facts, intents)`` of the persona file; a :class:`DataError` names what is wrong."""
    p = repo_path(path)
    try:
        doc = yaml.safe_load(Path(p).read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError, UnicodeDecodeError) as exc:
        raise DataError(f"{p}: not a readable persona file: {exc}") from exc
    if not isinstance(doc, dict) or not isinstance(doc.get("intents"), list):
        raise DataError(f"{p}: expected a mapping with an 'intents' list")
    intents, seen = [], set()
    for i, item in enumerate(doc["intents"]):
        where = f"{p}: intents[{i}]"
        if not isinstance(item, dict) or not isinstance(item.get("name"), str):
            raise DataError(f"{where}: needs a name")
        name = item["name"]
        if name in seen:
            raise DataError(f"{where}: the name {name!r} is used twice")
        seen.add(name)
        ex, rep = item.get("examples"), item.get("replies")
        if not (isinstance(ex, list) and ex and all(isinstance(e, str) and e.strip() for e in ex)):
            raise DataError(f"{where} ({name}): examples must be a non-empty list of texts")
        if not (isinstance(rep, list) and rep and all(isinstance(r, str) and r.strip() for r in rep)):
            raise DataError(f"{where} ({name}): replies must be a non-empty list of texts")
        for r in rep:
            bad = [f for f in _FIELD.findall(r) if f not in PLACEHOLDERS]
            if bad:
                raise DataError(f"{where} ({name}): unknown placeholder {{{bad[0]}}} in {r!r}; allowed: {list(PLACEHOLDERS)}")
        intents.append(Intent(name, tuple(e.strip() for e in ex), tuple(r.strip() for r in rep)))
    return dict(doc.get("robot") or {}), intents


DRIVE_PHRASES = {"energy": "my battery is getting low", "rest": "I could do with a rest", "belonging": "I'd like some company",
                 "esteem": "I'd love a little praise", "social interaction": "I'd love to chat", "curiosity": "I'm curious about everything"}


def body_phrases(mood: str | None = None, drives: Mapping[str, float] | None = None) -> dict[str, str]:
    """The placeholders' values from the robot's state: ``mood`` ``"positive"`` / ``"negative"`` (None: neither) and
    the drives' levels (the most pressing one over 0.5 is named)."""
    mood_phrase = {"positive": "I'm in a good mood", "negative": "I feel a bit low"}.get(mood or "", "I'm doing fine")
    name, level = max(drives.items(), key=lambda kv: kv[1]) if drives else ("energy", 0.0)
    return {"mood_phrase": mood_phrase, "drive_phrase": DRIVE_PHRASES.get(name, "I'm fine") if level > 0.5 else "all my drives are fine"}


def fill(reply: str, values: Mapping[str, str]) -> str:
    """``reply`` with its placeholders replaced (a value not given: :func:`body_phrases`'s neutral one)."""
    neutral = body_phrases()
    out = _FIELD.sub(lambda m: values.get(m.group(1)) or neutral.get(m.group(1), ""), reply)
    return re.sub(r"\s+([,.!?])", r"\1", re.sub(r"\s{2,}", " ", out)).strip()


class Persona:
    """The intents and their example vectors; ``match(vector)`` -> ``[(intent, similarity)]`` best first."""

    def __init__(self, intents: Sequence[Intent], facts: Mapping | None = None, encoder=None):
        self.intents, self.facts = list(intents), dict(facts or {})
        self.owner = np.array([i for i, it in enumerate(self.intents) for _ in it.examples])
        self.examples = [e for it in self.intents for e in it.examples]
        self._encoder = encoder
        self._vectors: np.ndarray | None = None
        self.by_name = {it.name: it for it in self.intents}

    @classmethod
    def load(cls, path: str | Path = DEFAULT_PATH, encoder=None) -> "Persona":
        facts, intents = load_intents(path)
        return cls(intents, facts, encoder)

    @property
    def name(self) -> str:
        return str(self.facts.get("name", "Iris"))

    @property
    def vectors(self) -> np.ndarray:
        if self._vectors is None:
            if self._encoder is None:
                from irobotics.agents.chitchat.encoder import SentenceEncoder

                self._encoder = SentenceEncoder.shared()
            self._vectors = self._encoder.encode(self.examples)
        return self._vectors

    def match(self, query: np.ndarray, k: int = 3) -> list[tuple[Intent, float]]:
        """The ``k`` intents with the most similar example to the unit vector ``query``."""
        sims = self.vectors @ np.asarray(query, np.float32)
        best: dict[int, float] = {}
        for j in np.argsort(-sims):
            o = int(self.owner[j])
            if o not in best:
                best[o] = float(sims[j])
                if len(best) == k:
                    break
        return [(self.intents[o], s) for o, s in best.items()]
