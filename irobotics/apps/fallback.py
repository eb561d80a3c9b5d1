"""A retrieval chit-chat over the ChatterBot English corpus (``chatterbot-corpus``, BSD-3-Clause, a project
dependency), used only when no trained chit-chat checkpoint (``checkpoints/chitchat``) is present.

It is not the paper's model (Wu et al. 2019, Section III-C: a sequence-to-sequence chat-bot with attention):
it answers with the reply of the corpus prompt that best matches what the person said (BM25 over the
prompts' content words), the reply following the prompt in the corpus conversation (replies of fewer than two
words are left out). ``reply(list[str]) ->
list[str]`` is the interface of the trained chit-chat, so the robot uses either.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from pathlib import Path
from typing import Sequence

import yaml

from irobotics.apps.knowledge import words

NO_MATCH = "tell me more about that."


def corpus_pairs() -> list[tuple[str, str]]:
    """(prompt, reply) pairs of every English conversation of the installed ChatterBot corpus."""
    import chatterbot_corpus

    root = Path(chatterbot_corpus.__file__).parent / "data" / "english"
    pairs = []
    for path in sorted(root.glob("*.yml")):
        doc = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
        for conv in doc.get("conversations", []):
            texts = [str(t).strip() for t in conv if isinstance(t, (str, int, float))]
            pairs += [(a, b) for a, b in zip(texts, texts[1:]) if a and len(re.findall(r"[A-Za-z]+", b)) >= 2]
    return pairs


class CorpusChitChat:
    """BM25 retrieval of a corpus reply (k1 = 1.2, b = 0.75 over prompts); ties go to the earlier pair."""

    name = "retrieval over the ChatterBot corpus (fallback)"

    def __init__(self, pairs: Sequence[tuple[str, str]] | None = None):
        self.pairs = list(pairs) if pairs is not None else corpus_pairs()
        self.docs = [Counter(words(p)) for p, _ in self.pairs]
        self.lengths = [max(1, sum(d.values())) for d in self.docs]
        self.avg = sum(self.lengths) / max(1, len(self.lengths))
        df = Counter(w for d in self.docs for w in d)
        n = len(self.docs)
        self.idf = {w: math.log(1 + (n - f + 0.5) / (f + 0.5)) for w, f in df.items()}
        self.index: dict[str, list[int]] = {}
        for i, d in enumerate(self.docs):
            for w in d:
                self.index.setdefault(w, []).append(i)

    def _best(self, text: str) -> int | None:
        scores: dict[int, float] = {}
        for w in set(words(text)):
            for i in self.index.get(w, ()):
                f, n = self.docs[i][w], self.lengths[i]
                scores[i] = scores.get(i, 0.0) + self.idf[w] * f * 2.2 / (f + 1.2 * (0.25 + 0.75 * n / self.avg))
        return min(scores, key=lambda i: (-scores[i], i)) if scores else None

    def reply(self, texts: Sequence[str]) -> list[str]:
        if isinstance(texts, str):
            raise TypeError("reply: pass a list of utterances, not a single string")
        out = []
        for t in texts:
            i = self._best(t)
            out.append(self.pairs[i][1] if i is not None else NO_MATCH)
        return out
