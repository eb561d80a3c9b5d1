"""A small trained category classifier of QA-bot questions (Wu et al. 2019, Section III-C, Fig. 4; the paper names
the categories, not the classifier): multinomial logistic regression on the sentence vector of the question.

The features are the all-MiniLM-L6-v2 sentence vector (384 floats, unit length;
:class:`irobotics.agents.chitchat.encoder.SentenceEncoder`, the encoder the chit-chat already holds), so "what am i
holding" lands near "what do you see" although they share no word. ``irobotics.load_checkpoint("checkpoints/dialogue_intent")``
returns an :class:`IntentClassifier` with ``proba(texts)`` (N, 8), ``predict(texts)`` and
``classify(text) -> (category, probability)``; the category names and the encoder's name are in the checkpoint's
config, the weights (8 x 384) and the bias in ``model.safetensors``. An empty question gives the bias-only (prior)
probabilities.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
import torch

from irobotics.agents.chitchat.encoder import DIM, MODEL_NAME, ReadsSentences, SentenceEncoder, sentence_matrix
from irobotics.agents.dialogue_intent.keywords import CATEGORIES
from irobotics.errors import CheckpointError

KIND = "dialogue_intent"


class IntentClassifier(ReadsSentences):
    kind = KIND

    def __init__(self, weight: torch.Tensor, bias: torch.Tensor, labels: Sequence[str] = CATEGORIES, config: dict | None = None,
                 encoder: SentenceEncoder | None = None):
        self.labels = tuple(labels)
        if tuple(weight.shape) != (len(self.labels), DIM) or tuple(bias.shape) != (len(self.labels),):
            raise CheckpointError(f"dialogue_intent: weight {tuple(weight.shape)} / bias {tuple(bias.shape)} do not fit "
                                  f"{len(self.labels)} labels x {DIM} sentence-vector dimensions")
        self.weight = weight.detach().float().numpy()
        self.bias = bias.detach().float().numpy()
        self.config = dict(config or {})
        self._encoder = encoder

    def matrix(self, texts: Sequence[str]) -> np.ndarray:
        """``(N, 384)`` sentence vectors; an empty question is the zero vector (the prior)."""
        return sentence_matrix(self.encoder, texts)

    def logits(self, x: np.ndarray) -> np.ndarray:
        return x @ self.weight.T + self.bias

    def proba(self, texts: Sequence[str]) -> np.ndarray:
        if isinstance(texts, str):
            raise TypeError("proba: pass a list of questions, not a single string")
        logits = self.logits(self.matrix(list(texts)))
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
        config = {**self.config, "labels": list(self.labels), "encoder": MODEL_NAME}
        return save_checkpoint(directory, tensors, config, kind=KIND, experiment=experiment, step=0, metrics=metrics,
                               extra_meta=extra_meta)

    @classmethod
    def from_checkpoint(cls, ckpt) -> "IntentClassifier":
        cfg = ckpt.config
        if "labels" not in cfg:
            raise CheckpointError(f"{ckpt.path}/config.yaml lacks 'labels'")
        if cfg.get("encoder") != MODEL_NAME:
            raise CheckpointError(f"{ckpt.path}/config.yaml: encoder {cfg.get('encoder')!r} is not {MODEL_NAME!r}, the "
                                  "sentence encoder this classifier reads")
        rest = {k: v for k, v in cfg.items() if k not in ("labels", "encoder")}
        return cls(ckpt.tensors["weight"], ckpt.tensors["bias"], cfg["labels"], rest)
