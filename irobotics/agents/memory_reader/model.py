"""A trained reader of what a person told the robot about themselves (Wu et al. 2019, Section III-C leaves the
chit-chat without memory; the rules of :mod:`irobotics.dialogue.memory` read the phrasings they were written for,
this reader the ones they were not).

Two multinomial logistic regressions on all-MiniLM-L6-v2 (:class:`irobotics.agents.chitchat.encoder.SentenceEncoder`,
the encoder the chit-chat already holds):

* **Asker** -- is an utterance a question about one of the person's facts, and which? Classes ``none`` and the five
  slots of :data:`SLOTS`; features: the sentence vector (384) and four counts (first-person words, second-person
  words, a question mark, length / 10). A linear read of these does not part "where do i live?" from "where do you
  live?" (both read as ``home``): the session memory asks it only about utterances with a first-person word.
* **Tagger** -- which word of an earlier utterance is the value of a slot? Same six classes per word; features: the
  word's contextual vector (the mean of its WordPiece states in the encoder's last layer, 384), the utterance's mean
  state (384) and seven shape features (capitalised inside the sentence, capitalised, a WordPiece word, split into
  pieces, relative position, first word, a number).

``irobotics.load_checkpoint("checkpoints/memory_reader")`` returns a :class:`MemoryReader`: ``ask(texts)`` (N, 6)
probabilities and ``find(utterances, slot) -> (value, probability, index)`` (the value's words, its probability,
the utterance it came from).
"""

from __future__ import annotations

import re
import threading
from pathlib import Path
from typing import Sequence

import numpy as np
import torch

from irobotics.agents.chitchat.encoder import DIM, MODEL_NAME, ReadsSentences, SentenceEncoder, known_words, sentence_matrix
from irobotics.errors import CheckpointError

KIND = "memory_reader"
SLOTS = ("name", "pet", "home", "likes", "job")
LABELS = ("none", *SLOTS)
WORD = re.compile(r"[A-Za-z0-9][A-Za-z0-9'\-]*")
_FIRST = re.compile(r"\b(i|my|me|mine|i'm|im|i've|we|our|us)\b", re.I)
_SECOND = re.compile(r"\b(you|your|u|ur|you're|yours|youre)\b", re.I)
ASK_DIM = DIM + 4
SHAPE = 7
TAG_DIM = 2 * DIM + SHAPE


def _softmax(z: np.ndarray) -> np.ndarray:
    z = z - z.max(-1, keepdims=True)
    p = np.exp(z)
    return p / p.sum(-1, keepdims=True)


class MemoryReader(ReadsSentences):
    kind = KIND
    labels = LABELS

    def __init__(self, ask_weight: torch.Tensor, ask_bias: torch.Tensor, tag_weight: torch.Tensor, tag_bias: torch.Tensor,
                 config: dict | None = None, encoder: SentenceEncoder | None = None):
        shapes = {"ask_weight": (tuple(ask_weight.shape), (len(LABELS), ASK_DIM)), "ask_bias": (tuple(ask_bias.shape), (len(LABELS),)),
                  "tag_weight": (tuple(tag_weight.shape), (len(LABELS), TAG_DIM)), "tag_bias": (tuple(tag_bias.shape), (len(LABELS),))}
        for name, (got, want) in shapes.items():
            if got != want:
                raise CheckpointError(f"memory_reader: {name} has shape {got}, expected {want}")
        self.ask_w, self.ask_b = ask_weight.detach().float().numpy(), ask_bias.detach().float().numpy()
        self.tag_w, self.tag_b = tag_weight.detach().float().numpy(), tag_bias.detach().float().numpy()
        self.config = dict(config or {})
        self._encoder = encoder
        self._tagged: dict[str, tuple[list[str], np.ndarray]] = {}
        self._tagged_lock = threading.Lock()  # the server answers sessions from several threads

    # -- features ---------------------------------------------------------------------------------
    def ask_features(self, texts: Sequence[str]) -> np.ndarray:
        texts = [str(t) for t in texts]
        x = np.zeros((len(texts), ASK_DIM), np.float32)
        x[:, :DIM] = sentence_matrix(self.encoder, texts)
        for i, t in enumerate(texts):
            x[i, DIM:] = [len(_FIRST.findall(t)), len(_SECOND.findall(t)), t.strip().endswith("?"), len(t.split()) / 10]
        return x

    def word_features(self, texts: Sequence[str]) -> list[tuple[list[str], np.ndarray]]:
        """Per text, its words and their ``(n_words, 775)`` features (one batched pass of the encoder)."""
        if isinstance(texts, str):
            raise TypeError("word_features: pass a list of texts, not a single string")
        texts = [str(t) for t in texts]
        states = self.encoder.token_states(texts) if texts else []
        vocab = known_words()
        out = []
        for text, (offsets, h) in zip(texts, states):
            words = [(m.start(), m.end(), m.group()) for m in WORD.finditer(text)]
            x = np.zeros((len(words), TAG_DIM), np.float32)
            sent = h[1:-1].mean(0) if len(h) > 2 else h.mean(0)
            for i, (s, e, w) in enumerate(words):
                pieces = [k for k, (a, c) in enumerate(offsets) if c > a and a >= s and c <= e]
                if pieces:
                    x[i, :DIM] = h[pieces].mean(0)
                x[i, DIM:2 * DIM] = sent
                x[i, 2 * DIM:] = [w[:1].isupper() and s > 0, w[:1].isupper(), w.lower() in vocab, len(pieces) > 1,
                                  i / len(words), i == 0, w.isdigit()]
            out.append(([w for _, _, w in words], x))
        return out

    # -- reading ----------------------------------------------------------------------------------
    def ask(self, texts: Sequence[str]) -> np.ndarray:
        """``(N, 6)``: the probability that each text asks about none of the facts, or about each slot."""
        if isinstance(texts, str):
            raise TypeError("ask: pass a list of utterances, not a single string")
        return _softmax(self.ask_features(texts) @ self.ask_w.T + self.ask_b)

    def tag(self, texts: Sequence[str]) -> list[tuple[list[str], np.ndarray]]:
        """Per text, its words and their ``(n_words, 6)`` label probabilities (remembered for the last 256 texts:
        a conversation's utterances are read again at every recall)."""
        if isinstance(texts, str):
            raise TypeError("tag: pass a list of texts, not a single string")
        texts = [str(t) for t in texts]
        with self._tagged_lock:
            known = {t: self._tagged[t] for t in texts if t in self._tagged}
        todo = [t for t in dict.fromkeys(texts) if t not in known]
        for t, (words, x) in zip(todo, self.word_features(todo)):
            known[t] = (words, _softmax(x @ self.tag_w.T + self.tag_b) if len(words) else np.zeros((0, len(LABELS)), np.float32))
        with self._tagged_lock:
            self._tagged.update((t, known[t]) for t in todo)
            for t in list(self._tagged)[:max(0, len(self._tagged) - 256)]:
                del self._tagged[t]
        return [known[t] for t in texts]

    def find(self, utterances: Sequence[str], slot: str) -> tuple[str, float, int] | None:
        """The value of ``slot`` in ``utterances`` (oldest first): the most probable word (of two within 0.05, the
        later: a person who corrects themselves is believed the second time); neighbours at least half as probable
        join it ("New York"). ``(value, probability, index of its utterance)``; None when there are no words."""
        if slot not in SLOTS:
            raise ValueError(f"find: slot {slot!r} is not one of {SLOTS}")
        c = LABELS.index(slot)
        tagged = [(j, *wp) for j, wp in enumerate(self.tag(list(utterances)))]
        cands = [(float(p[k, c]), j, k) for j, words, p in tagged for k in range(len(words))]
        if not cands:
            return None
        top = max(x[0] for x in cands)
        prob, j, k = max((x for x in cands if x[0] >= top - 0.05), key=lambda x: (x[1], x[0]))
        words, p = tagged[j][1], tagged[j][2][:, c]
        lo = hi = k
        while lo > 0 and p[lo - 1] >= prob / 2:
            lo -= 1
        while hi + 1 < len(words) and p[hi + 1] >= prob / 2:
            hi += 1
        return " ".join(words[lo:hi + 1]), prob, j

    # -- checkpoint -------------------------------------------------------------------------------
    def save(self, directory: str | Path, *, experiment: str = "memory_reader", metrics: dict | None = None,
             extra_meta: dict | None = None) -> Path:
        from irobotics.checkpoint import save_checkpoint

        tensors = {"ask_weight": torch.from_numpy(self.ask_w), "ask_bias": torch.from_numpy(self.ask_b),
                   "tag_weight": torch.from_numpy(self.tag_w), "tag_bias": torch.from_numpy(self.tag_b)}
        config = {**self.config, "labels": list(LABELS), "encoder": MODEL_NAME}
        return save_checkpoint(directory, tensors, config, kind=KIND, experiment=experiment, step=0, metrics=metrics,
                               extra_meta=extra_meta)

    @classmethod
    def from_checkpoint(cls, ckpt) -> "MemoryReader":
        cfg = ckpt.config
        if list(cfg.get("labels", [])) != list(LABELS):
            raise CheckpointError(f"{ckpt.path}/config.yaml: labels {cfg.get('labels')!r} are not {list(LABELS)}")
        if cfg.get("encoder") != MODEL_NAME:
            raise CheckpointError(f"{ckpt.path}/config.yaml: encoder {cfg.get('encoder')!r} is not {MODEL_NAME!r}")
        missing = [k for k in ("ask_weight", "ask_bias", "tag_weight", "tag_bias") if k not in ckpt.tensors]
        if missing:
            raise CheckpointError(f"{ckpt.path}/model.safetensors lacks {missing}")
        t = ckpt.tensors
        return cls(t["ask_weight"], t["ask_bias"], t["tag_weight"], t["tag_bias"],
                   {k: v for k, v in cfg.items() if k not in ("labels", "encoder")})
