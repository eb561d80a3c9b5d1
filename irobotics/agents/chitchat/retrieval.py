"""The retrieval baseline of the chit-chat (beside the paper's seq2seq, Section III-C): the reply of the training
prompt nearest to the user's utterance, by cosine similarity of TF-IDF vectors (scikit-learn's
``TfidfVectorizer`` over the data's own tokens: smoothed idf ``log((1 + N) / (1 + df)) + 1``, l2-normalised,
sparse, so a corpus of 100,000 prompts fits in memory). Ties go to the first prompt; an utterance sharing no word
with any prompt gets the reply of the first prompt."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from irobotics.datasets.dialogue import tokenize


class RetrievalBot:
    def __init__(self, prompts: Sequence[str], replies: Sequence[str], max_tokens: int = 30):
        from sklearn.feature_extraction.text import TfidfVectorizer

        if not prompts or len(prompts) != len(replies):
            raise ValueError("RetrievalBot: needs one reply per prompt and at least one prompt")
        self.replies, self.max_tokens = list(replies), max_tokens
        self.vectorizer = TfidfVectorizer(tokenizer=lambda s: tokenize(s, max_tokens), lowercase=False, token_pattern=None)
        self.matrix = self.vectorizer.fit_transform(list(prompts)).tocsr()

    def nearest(self, utterances: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
        """Index of the nearest training prompt and its cosine similarity, per utterance."""
        sim = (self.vectorizer.transform(list(utterances)) @ self.matrix.T).toarray()
        idx = sim.argmax(1)
        return idx, sim[np.arange(len(idx)), idx]

    def reply(self, utterances: Sequence[str]) -> list[str]:
        if isinstance(utterances, str):
            raise TypeError("reply: pass a list of utterances, not a single string")
        utterances = list(utterances)
        if not utterances:
            return []
        out = []
        for i in range(0, len(utterances), 256):
            idx, _ = self.nearest(utterances[i:i + 256])
            out += [" ".join(tokenize(self.replies[j])) for j in idx]
        return out
