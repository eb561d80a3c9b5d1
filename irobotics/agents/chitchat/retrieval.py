"""The retrieval baseline of the chit-chat (beside the paper's seq2seq, Section III-C): the reply of the training
prompt nearest to the user's utterance, by cosine similarity of TF-IDF vectors (smoothed idf
``log((1 + N) / (1 + df)) + 1``, l2-normalised, as scikit-learn's default). Ties go to the first prompt; an
utterance sharing no word with any prompt gets the reply of the first prompt (the most common greeting)."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from irobotics.datasets.dialogue import tokenize


class RetrievalBot:
    def __init__(self, prompts: Sequence[str], replies: Sequence[str], max_tokens: int = 30):
        if not prompts or len(prompts) != len(replies):
            raise ValueError("RetrievalBot: needs one reply per prompt and at least one prompt")
        self.replies, self.max_tokens = list(replies), max_tokens
        docs = [tokenize(p, max_tokens) for p in prompts]
        self.index = {w: i for i, w in enumerate(sorted({w for d in docs for w in d}))}
        df = np.zeros(len(self.index))
        for d in docs:
            for w in set(d):
                df[self.index[w]] += 1
        self.idf = np.log((1 + len(docs)) / (1 + df)) + 1
        self.matrix = np.stack([self._vector(d) for d in docs])

    def _vector(self, toks: Sequence[str]) -> np.ndarray:
        v = np.zeros(len(self.index))
        for w in toks:
            if w in self.index:
                v[self.index[w]] += 1
        v *= self.idf
        n = np.linalg.norm(v)
        return v / n if n > 0 else v

    def nearest(self, utterances: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
        """Index of the nearest training prompt and its cosine similarity, per utterance."""
        q = np.stack([self._vector(tokenize(u, self.max_tokens)) for u in utterances])
        sim = q @ self.matrix.T
        idx = sim.argmax(1)
        return idx, sim[np.arange(len(idx)), idx]

    def reply(self, utterances: Sequence[str]) -> list[str]:
        if isinstance(utterances, str):
            raise TypeError("reply: pass a list of utterances, not a single string")
        utterances = list(utterances)
        if not utterances:
            return []
        idx, _ = self.nearest(utterances)
        return [" ".join(tokenize(self.replies[i])) for i in idx]
