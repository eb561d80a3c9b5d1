"""A small trained answerer of easy-VQA questions (:mod:`irobotics.datasets.easy_vqa`): one image and one question in,
one of easy-VQA's 13 answers out.

Why: an answerer that knows nothing of the question grammar, learned from easy-VQA's training images and questions
only, so that what it answers can be checked against the grammar's oracle
(:func:`irobotics.datasets.easy_vqa.true_answer`) instead of sharing its rules.

The network (:class:`VQANet`):

* **image**: three conv blocks (3x3 convolution, ReLU, 2x2 max pooling; ``agent.channels`` 16/32/64) on the RGB
  image scaled to [-0.5, 0.5], flattened (64 x 8 x 8) and projected to ``agent.dim`` features (ReLU);
* **question**: a bag of words (the count of each word of the answerer's own vocabulary, built from the training
  questions; any other word counts as ``<unk>``) through two layers of ``agent.dim`` (tanh);
* **fusion**: ``[image, question, image * question]`` through a hidden layer (``agent.hidden``, ReLU) to the logits
  of the 13 answers (``answers`` in the checkpoint's config, easy-VQA's ``answers.txt`` order).

``irobotics.load_checkpoint("checkpoints/vqa_answerer_easyvqa")`` returns a :class:`VQAAnswerer` with
``answer(images, questions) -> list[str]`` and ``proba(images, questions)`` (N, 13), batched: row ``i`` of ``images``
((N, 64, 64, 3) uint8 RGB) is the image question ``i`` asks about. The vocabulary and the answers are in the
checkpoint's ``config.yaml``, the weights in ``model.safetensors`` (:mod:`irobotics.checkpoint`, kind ``vqa_answerer``);
:mod:`irobotics.agents.vqa_answerer.train` trains it.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import torch
from torch import nn

from irobotics.checkpoint import Checkpoint
from irobotics.errors import CheckpointError

KIND = "vqa_answerer"
EXPERIMENT = "vqa_answerer_easyvqa"
UNK = "<unk>"
IMAGE_SIZE = 64
DEFAULT_AGENT: dict[str, Any] = {"channels": [16, 32, 64], "dim": 128, "hidden": 128}
WORD = re.compile(r"[a-z0-9]+")
MAX_VOCAB = 100_000  # the most words a checkpoint's vocabulary may hold (the published one: 27, with <unk>)
BATCH = 512  # questions per forward pass in answer()


def words(question: str) -> list[str]:
    """The lower-case words of a question (punctuation dropped)."""
    return WORD.findall(question.lower())


def build_vocab(questions: Sequence[str]) -> list[str]:
    """``<unk>`` and then every word of ``questions`` in the order of first appearance."""
    seen: dict[str, None] = {}
    for q in questions:
        seen.update(dict.fromkeys(words(q)))
    seen.pop(UNK, None)
    return [UNK, *seen]


class VQANet(nn.Module):
    """The CNN x bag-of-words network of the module docstring: ``forward(images, bags) -> logits``."""

    def __init__(self, vocab_size: int, n_answers: int, channels: Sequence[int] = (16, 32, 64), dim: int = 128, hidden: int = 128):
        super().__init__()
        layers: list[nn.Module] = []
        c_in = 3
        for c in channels:
            layers += [nn.Conv2d(c_in, c, 3, padding=1), nn.ReLU(), nn.MaxPool2d(2)]
            c_in = c
        self.cnn = nn.Sequential(*layers)
        side = IMAGE_SIZE // 2 ** len(channels)
        self.image_fc = nn.Linear(c_in * side * side, dim)
        self.question = nn.Sequential(nn.Linear(vocab_size, dim), nn.Tanh(), nn.Linear(dim, dim), nn.Tanh())
        self.head = nn.Sequential(nn.Linear(3 * dim, hidden), nn.ReLU(), nn.Linear(hidden, n_answers))

    def image_features(self, images: torch.Tensor) -> torch.Tensor:
        """(B, 3, 64, 64) float images in [-0.5, 0.5] -> (B, dim)."""
        return torch.relu(self.image_fc(self.cnn(images).flatten(1)))

    def fuse(self, image_features: torch.Tensor, bags: torch.Tensor) -> torch.Tensor:
        """(N, dim) image features and (N, V) word counts -> (N, n_answers) logits."""
        q = self.question(bags)
        return self.head(torch.cat([image_features, q, image_features * q], dim=1))

    def forward(self, images: torch.Tensor, bags: torch.Tensor) -> torch.Tensor:
        return self.fuse(self.image_features(images), bags)


def image_tensor(images: np.ndarray) -> torch.Tensor:
    """(N, 64, 64, 3) uint8 RGB -> (N, 3, 64, 64) float32 in [-0.5, 0.5]."""
    return torch.from_numpy(np.ascontiguousarray(images)).permute(0, 3, 1, 2).float().div_(255.0).sub_(0.5)


def check_images(images: Any, n: int | None = None) -> np.ndarray:
    """``images`` as an (N, 64, 64, 3) uint8 array; a one-line ``ValueError`` naming ``images`` otherwise."""
    arr = np.asarray(images)
    if arr.dtype != np.uint8 or arr.ndim != 4 or arr.shape[1:] != (IMAGE_SIZE, IMAGE_SIZE, 3):
        raise ValueError(f"images: expected a (N, {IMAGE_SIZE}, {IMAGE_SIZE}, 3) uint8 RGB array, got {arr.dtype} {arr.shape}")
    if n is not None and len(arr) != n:
        raise ValueError(f"images: {len(arr)} images for {n} questions (one image per question, row i for question i)")
    return arr


class VQAAnswerer:
    """A trained :class:`VQANet` with its vocabulary and answers: ``answer(images, questions) -> list[str]``."""

    kind = KIND

    def __init__(self, vocab: Sequence[str], answers: Sequence[str], agent: dict | None = None, config: dict | None = None,
                 net: VQANet | None = None):
        self.vocab = list(vocab)
        self.answers = list(answers)
        if not self.vocab or self.vocab[0] != UNK or len(set(self.vocab)) != len(self.vocab):
            raise ValueError(f"vocab: must start with {UNK!r} and hold each word once, got {self.vocab[:5]!r}...")
        if len(self.answers) < 2 or len(set(self.answers)) != len(self.answers):
            raise ValueError(f"answers: need at least 2 distinct answers, got {self.answers!r}")
        self.agent = {**DEFAULT_AGENT, **(agent or {})}
        self.config = dict(config or {})
        self.meta: dict[str, Any] = {}
        self.index = {w: i for i, w in enumerate(self.vocab)}
        self.net = (net or VQANet(len(self.vocab), len(self.answers), **self.agent)).eval()

    # -- inputs -----------------------------------------------------------------------------------
    def bags(self, questions: Sequence[str]) -> torch.Tensor:
        """(N, V) float32 word counts of ``questions`` (words outside the vocabulary count as ``<unk>``)."""
        if isinstance(questions, str):
            raise TypeError("questions: pass a list of questions, not a single string")
        out = torch.zeros(len(questions), len(self.vocab))
        for i, q in enumerate(questions):
            if not isinstance(q, str):
                raise TypeError(f"questions[{i}]: expected str, got {type(q).__name__}")
            for w in words(q):
                out[i, self.index.get(w, 0)] += 1.0
        return out

    # -- answering --------------------------------------------------------------------------------
    @torch.no_grad()
    def logits(self, images: np.ndarray, questions: Sequence[str]) -> torch.Tensor:
        """(N, n_answers) logits; each distinct image goes through the CNN once."""
        bags = self.bags(questions)
        arr = check_images(images, len(bags))
        self.net.eval()
        out = torch.empty(len(bags), len(self.answers))
        for lo in range(0, len(bags), BATCH):
            chunk = arr[lo:lo + BATCH]
            first: dict[bytes, int] = {}
            rows = np.array([first.setdefault(im.tobytes(), len(first)) for im in chunk], np.int64)
            unique = chunk[np.unique(rows, return_index=True)[1]]
            feats = self.net.image_features(image_tensor(unique))
            out[lo:lo + BATCH] = self.net.fuse(feats[torch.from_numpy(rows)], bags[lo:lo + BATCH])
        return out

    def proba(self, images: np.ndarray, questions: Sequence[str]) -> np.ndarray:
        """(N, n_answers) probabilities, columns in the order of :attr:`answers`."""
        return torch.softmax(self.logits(images, questions), dim=1).numpy()

    def answer(self, images: np.ndarray, questions: Sequence[str]) -> list[str]:
        """The most probable answer to each question about its image (row ``i`` of ``images`` for ``questions[i]``)."""
        if isinstance(questions, str):
            raise TypeError("questions: pass a list of questions, not a single string")
        if not len(questions):
            check_images(images, 0)
            return []
        return [self.answers[int(i)] for i in self.logits(images, questions).argmax(1)]

    # -- checkpoint -------------------------------------------------------------------------------
    def save(self, directory: str | Path, *, experiment: str = EXPERIMENT, step: int = 0, metrics: dict | None = None,
             extra_meta: dict | None = None) -> Path:
        from irobotics.checkpoint import save_checkpoint

        config = {**self.config, "agent": dict(self.agent), "vocab": list(self.vocab), "answers": list(self.answers), "image_size": IMAGE_SIZE}
        return save_checkpoint(directory, self.net.state_dict(), config, kind=KIND, experiment=experiment, step=step, metrics=metrics,
                               extra_meta=extra_meta)

    @classmethod
    def load(cls, path: str | Path) -> "VQAAnswerer":
        """Read and verify the checkpoint at ``path`` (:func:`irobotics.checkpoint.read_checkpoint`) and build it."""
        from irobotics.checkpoint import read_checkpoint

        return cls.from_checkpoint(read_checkpoint(path))

    @classmethod
    def from_checkpoint(cls, ckpt: Checkpoint) -> "VQAAnswerer":
        from irobotics.agents.loading import check_shapes, config_widths

        if ckpt.meta.get("kind") != KIND:
            raise CheckpointError(f"{ckpt.path}: a {ckpt.meta.get('kind')!r} checkpoint, not a {KIND!r} one (a VQA answerer)")
        cfg = ckpt.config
        for key, limit in (("vocab", MAX_VOCAB), ("answers", 1000)):
            value = cfg.get(key)
            if not isinstance(value, list) or not value or len(value) > limit or not all(isinstance(w, str) for w in value):
                raise CheckpointError(f"{ckpt.path}/config.yaml: {key} must be a list of 1 to {limit} strings, got {value!r:.60}")
        if cfg.get("image_size", IMAGE_SIZE) != IMAGE_SIZE:
            raise CheckpointError(f"{ckpt.path}/config.yaml: image_size {cfg.get('image_size')!r} is not {IMAGE_SIZE}, the images this network reads")
        channels = config_widths(ckpt, "channels", many=True)
        if not 1 <= len(channels) <= 6:
            raise CheckpointError(f"{ckpt.path}/config.yaml: agent.channels must hold 1 to 6 widths (64 px halved per block), got {channels}")
        agent = {"channels": channels, "dim": config_widths(ckpt, "dim", many=False), "hidden": config_widths(ckpt, "hidden", many=False)}
        vocab, answers = cfg["vocab"], cfg["answers"]
        check_shapes(ckpt, lambda: VQANet(len(vocab), len(answers), **agent), f"config.yaml (agent={agent}, {len(vocab)} words, {len(answers)} answers)")
        try:
            obj = cls(vocab, answers, agent, {k: v for k, v in cfg.items() if k not in ("agent", "vocab", "answers", "image_size")})
        except ValueError as exc:
            raise CheckpointError(f"{ckpt.path}/config.yaml: {exc}") from None
        obj.net.load_state_dict(ckpt.tensors, strict=True)
        obj.meta = dict(ckpt.meta)
        return obj.eval()

    def eval(self) -> "VQAAnswerer":
        self.net.eval()
        return self
