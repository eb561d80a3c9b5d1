"""A small trained category classifier of QA-bot questions (Wu et al. 2019, Section III-C, Fig. 4; the paper names
the categories, not the classifier): multinomial logistic regression over sparse text features.

Features (:func:`features`): lower-cased word unigrams and bigrams and the character 4-grams of every word
padded with ``<`` and ``>`` (so "raining" shares "<rai" with "rain"), each counted once, the vector scaled to
unit L2 norm. ``irobotics.load_checkpoint("checkpoints/dialogue_intent")`` returns an :class:`IntentClassifier`
with ``proba(texts)`` (N, 8), ``predict(texts)`` and ``classify(text) -> (category, probability)``; the
vocabulary and the category names are in the checkpoint's config, the weights in ``model.safetensors``.
Features outside the vocabulary are ignored; an empty question gives the bias-only (prior) probabilities.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Sequence

import numpy as np
import torch

from irobotics.agents.dialogue_intent.keywords import CATEGORIES
from irobotics.errors import CheckpointError

KIND = "dialogue_intent"
_WORD = re.compile(r"[a-z0-9']+")


def features(text: str) -> list[str]:
    """The distinct feature names of ``text`` (see the module docstring)."""
    toks = _WORD.findall(text.lower())[:64]
    out = [f"w:{t}" for t in toks] + [f"b:{a}_{b}" for a, b in zip(toks, toks[1:])]
    for t in toks:
        p = f"<{t}>"
        out += [f"c:{p[i:i + 4]}" for i in range(max(1, len(p) - 3))]
    return list(dict.fromkeys(out))


class IntentClassifier:
    kind = KIND

    def __init__(self, vocab: Sequence[str], weight: torch.Tensor, bias: torch.Tensor, labels: Sequence[str] = CATEGORIES,
                 config: dict | None = None):
        self.vocab = list(vocab)
        self.index = {f: i for i, f in enumerate(self.vocab)}
        self.labels = tuple(labels)
        if weight.shape != (len(self.labels), len(self.vocab)) or bias.shape != (len(self.labels),):
            raise CheckpointError(f"dialogue_intent: weight {tuple(weight.shape)} / bias {tuple(bias.shape)} do not fit "
                                  f"{len(self.labels)} labels x {len(self.vocab)} features")
        self.weight = weight.detach().float().numpy()
        self.bias = bias.detach().float().numpy()
        self.config = dict(config or {})

    def matrix(self, texts: Sequence[str]) -> np.ndarray:
        x = np.zeros((len(texts), len(self.vocab)), np.float32)
        for r, t in enumerate(texts):
            idx = [self.index[f] for f in features(t) if f in self.index]
            if idx:
                x[r, idx] = 1.0 / np.sqrt(len(idx))
        return x

    def proba(self, texts: Sequence[str]) -> np.ndarray:
        if isinstance(texts, str):
            raise TypeError("proba: pass a list of questions, not a single string")
        logits = self.matrix(list(texts)) @ self.weight.T + self.bias
        logits -= logits.max(-1, keepdims=True)
        p = np.exp(logits)
        return p / p.sum(-1, keepdims=True)

    def predict(self, texts: Sequence[str]) -> list[str]:
        return [self.labels[int(i)] for i in self.proba(texts).argmax(-1)]

    def classify(self, text: str) -> tuple[str, float]:
        p = self.proba([text])[0]
        i = int(p.argmax())
        return self.labels[i], float(p[i])

    # -- checkpoint -------------------------------------------------------------------------------
    def save(self, directory: str | Path, *, experiment: str = "dialogue_intent", metrics: dict | None = None,
             extra_meta: dict | None = None) -> Path:
        from irobotics.checkpoint import save_checkpoint

        tensors = {"weight": torch.from_numpy(self.weight), "bias": torch.from_numpy(self.bias)}
        config = {**self.config, "labels": list(self.labels), "vocab": self.vocab}
        return save_checkpoint(directory, tensors, config, kind=KIND, experiment=experiment, step=0, metrics=metrics,
                               extra_meta=extra_meta)

    @classmethod
    def from_checkpoint(cls, ckpt) -> "IntentClassifier":
        cfg = ckpt.config
        if "vocab" not in cfg or "labels" not in cfg:
            raise CheckpointError(f"{ckpt.path}/config.yaml lacks 'vocab' / 'labels'")
        rest = {k: v for k, v in cfg.items() if k not in ("vocab", "labels")}
        return cls(cfg["vocab"], ckpt.tensors["weight"], ckpt.tensors["bias"], cfg["labels"], rest)
