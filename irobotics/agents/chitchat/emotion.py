"""The person's emotion (Wu et al. 2019, eq. 4: ``beta_emotion``, the user's emotion that moves the robot's mood)
read from what they say, in three classes: negative (-1), neutral (0), positive (+1).

:class:`EmotionReader` is a softmax regression on the MiniLM sentence vector of the utterance joined with the four
VADER scores (Hutto and Gilbert 2014, ``vaderSentiment``, MIT: negative, neutral, positive, compound), trained with
cross-entropy (full batch, AdamW) on utterances of the Chit-Chat Challenge conversations labelled by an annotator
(``data/emotion/``); the epoch with the best dev accuracy is kept. VADER alone (compound >= 0.05 positive,
<= -0.05 negative, its authors' thresholds) is the lexicon baseline it is measured against. It also reads the
style of the robot's own replies for the style editor (:mod:`irobotics.dialogue.style`).
"""

from __future__ import annotations

import copy
from dataclasses import asdict
from pathlib import Path
from typing import Sequence

import numpy as np
import torch
from torch import nn

from irobotics.agents.chitchat.config import EmotionConfig
from irobotics.agents.chitchat.encoder import DIM, ReadsSentences, SentenceEncoder
from irobotics.checkpoint import repo_path
from irobotics.errors import DataError

KIND = "person_emotion"
LABELS = ("negative", "neutral", "positive")
VALUE = {"negative": -1, "neutral": 0, "positive": 1}


def read_labelled(path: str | Path) -> tuple[list[str], np.ndarray]:
    """``(texts, labels)`` of a ``id<TAB>label<TAB>text`` file (labels as indices into :data:`LABELS`)."""
    p = repo_path(path)
    texts, labels = [], []
    try:
        lines = Path(p).read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise DataError(f"{p}: cannot read the labelled utterances: {exc}") from exc
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        parts = line.split("\t")
        if len(parts) != 3 or parts[1] not in LABELS:
            raise DataError(f"{p}:{n}: expected id<TAB>label<TAB>text with a label in {list(LABELS)}")
        texts.append(parts[2])
        labels.append(LABELS.index(parts[1]))
    return texts, np.array(labels, np.int64)


_VADER = None


def vader_scores(texts: Sequence[str]) -> np.ndarray:
    """``(N, 4)`` VADER negative, neutral, positive and compound scores."""
    global _VADER
    if _VADER is None:
        from vaderSentiment.vaderSentiment import SentimentIntensityAnalyzer

        _VADER = SentimentIntensityAnalyzer()
    out = np.zeros((len(texts), 4), np.float32)
    for i, t in enumerate(texts):
        s = _VADER.polarity_scores(t)
        out[i] = [s["neg"], s["neu"], s["pos"], s["compound"]]
    return out


def vader_labels(texts: Sequence[str]) -> np.ndarray:
    c = vader_scores(texts)[:, 3]
    return np.where(c >= 0.05, 2, np.where(c <= -0.05, 0, 1))


def features(texts: Sequence[str], encoder: SentenceEncoder) -> np.ndarray:
    return np.concatenate([encoder.encode(list(texts)), vader_scores(texts)], 1).astype(np.float32)


class EmotionReader(ReadsSentences):
    """``proba(texts) -> (N, 3)`` and ``read(texts) -> [-1 | 0 | 1]``; what ``irobotics.load_checkpoint`` returns."""

    kind = KIND

    def __init__(self, linear: nn.Linear, cfg: EmotionConfig, encoder: SentenceEncoder | None = None):
        self.linear, self.cfg, self._encoder = linear.eval(), cfg, encoder

    def to(self, device) -> "EmotionReader":
        return self  # a 388 x 3 matrix: the CPU whatever the device

    @torch.no_grad()
    def proba(self, texts: Sequence[str]) -> np.ndarray:
        if isinstance(texts, str):
            raise TypeError("proba: pass a list of texts, not a single string")
        if not len(texts):
            return np.zeros((0, 3), np.float32)
        return torch.softmax(self.linear(torch.from_numpy(features(texts, self.encoder))), -1).numpy()

    def read(self, texts: Sequence[str]) -> list[int]:
        return [VALUE[LABELS[i]] for i in self.proba(texts).argmax(1)]

    def save(self, directory, experiment: str, step: int, metrics: dict | None = None, extra_meta: dict | None = None) -> Path:
        from irobotics.checkpoint import save_checkpoint

        return save_checkpoint(directory, self.linear.state_dict(), {"agent": asdict(self.cfg), "labels": list(LABELS)}, kind=KIND,
                               experiment=experiment, step=step, metrics=metrics, extra_meta=extra_meta)

    @classmethod
    def from_checkpoint(cls, ckpt) -> "EmotionReader":
        if list(ckpt.config.get("labels", [])) != list(LABELS):
            raise ValueError(f"labels {ckpt.config.get('labels')} differ from {list(LABELS)}")
        linear = nn.Linear(DIM + 4, len(LABELS))
        linear.load_state_dict(ckpt.tensors)
        return cls(linear, EmotionConfig(**ckpt.config["agent"]))


def train_reader(x: np.ndarray, y: np.ndarray, dev_x: np.ndarray, dev_y: np.ndarray, cfg: EmotionConfig, seed: int,
                 scalar=None) -> tuple[nn.Linear, list[dict]]:
    """Full-batch AdamW on the cross-entropy, classes weighted by (1 / frequency) ** ``cfg.balance``; the best dev
    accuracy's weights (first one on ties)."""
    from irobotics.agents.common.guard import check_finite_values

    torch.manual_seed(seed)
    lin = nn.Linear(x.shape[1], len(LABELS))
    opt = torch.optim.AdamW(lin.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    tx, ty, dx = torch.from_numpy(x), torch.from_numpy(y), torch.from_numpy(dev_x)
    freq = np.maximum(np.bincount(y, minlength=len(LABELS)), 1).astype(np.float64)
    w = (freq.sum() / freq) ** cfg.balance
    loss_fn = nn.CrossEntropyLoss(weight=torch.tensor(w / w.mean(), dtype=torch.float32))
    best, best_state, history = -1.0, copy.deepcopy(lin.state_dict()), []
    for epoch in range(1, cfg.epochs + 1):
        loss = loss_fn(lin(tx), ty)
        check_finite_values({"loss": float(loss.detach())}, "person_emotion", epoch)
        opt.zero_grad()
        loss.backward()
        opt.step()
        if epoch % cfg.dev_every == 0 or epoch == cfg.epochs:
            with torch.no_grad():
                acc = float((lin(dx).argmax(1).numpy() == dev_y).mean())
            history.append({"epoch": epoch, "loss": float(loss.detach()), "dev_accuracy": acc})
            if scalar is not None:
                scalar("emotion/dev_accuracy", acc, epoch)
                scalar("emotion/loss", float(loss.detach()), epoch)
            if acc > best:
                best, best_state = acc, copy.deepcopy(lin.state_dict())
    lin.load_state_dict(best_state)
    return lin, history
