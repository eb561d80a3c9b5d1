"""The trained question generator (Wu et al. 2019, Section III-D): ``irobotics.load_checkpoint(path)``
returns a :class:`QuestionGenerator`; ``generate(image, n=100)`` draws ``n`` noise samples ``z`` from
the uniform categorical prior, decodes one question per sample with G from ``[z, E_I(image)]``, drops
the questions whose mean token log-probability under G is below ``agent.min_logprob`` (when set; a
filter by the model's own confidence, chosen on validation scenes) and returns the distinct questions
in order of first appearance (the paper: 100 noises, 15.7 distinct
questions per image). With ``agent.verify`` (and an attribute head in the checkpoint) the questions then pass
the perception check of :mod:`irobotics.agents.vqg.verify` (not in the paper).

Input checks (errors name the argument): ``image`` must be a numpy ``uint8`` array of shape
(H, W, 3), RGB; other sizes are resized to the training size with OpenCV ``INTER_AREA``; ``n`` must
be an integer >= 1. A uniform image (every pixel the same, e.g. all black: nothing to ask about) gets
the scene-agnostic questions :data:`EMPTY_IMAGE_QUESTIONS` instead of running the model. The same
``seed`` (argument, else the config's ``gen_seed``) gives the same questions.

The checkpoint (kind ``vqg``) holds E_I (conv blocks, fc1, FC 512), E_z, G and, for the perception check,
E_I's attribute head; the discriminators are only needed for training and are not stored. The vocabulary is in the checkpoint config.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import torch

from irobotics.agents.common.device import module_device
from irobotics.agents.vqg.attributes import attribute_head
from irobotics.agents.vqg.config import VQGConfig
from irobotics.agents.vqg.model import Generator, ImageEncoder, LatentEncoder, Vocab, prior_sample
from irobotics.agents.vqg.verify import perceived_graphs, verify_questions

KIND = "vqg"
# training-only fields that a published checkpoint's agent config may hold and VQGConfig may no longer know
RETIRED_FIELDS = ("state_every_s",)
EMPTY_IMAGE_QUESTIONS = ("what kind of place is this?", "where was this picture taken?")


def agent_config(values: dict) -> VQGConfig:
    """The :class:`VQGConfig` of a checkpoint's ``agent`` entry; :data:`RETIRED_FIELDS` that VQGConfig no longer
    has are left out (any other unknown field is an error)."""
    known = {f.name for f in dataclasses.fields(VQGConfig)}
    return VQGConfig(**{k: v for k, v in values.items() if k in known or k not in RETIRED_FIELDS})


def check_image(image: Any, size: int) -> np.ndarray:
    """Validate one RGB uint8 image (H, W, 3) and resize it to ``size`` x ``size``."""
    import cv2

    if not isinstance(image, np.ndarray):
        raise TypeError(f"image: expected a numpy uint8 array of shape (H, W, 3), got {type(image).__name__}")
    if image.dtype != np.uint8:
        raise ValueError(f"image: dtype must be uint8 (0..255 RGB), got {image.dtype}")
    if image.ndim != 3:
        raise ValueError(f"image: expected shape (H, W, 3), got ndim {image.ndim} (shape {image.shape})")
    if image.shape[2] != 3:
        raise ValueError(f"image: expected 3 channels (RGB), got {image.shape[2]} (shape {image.shape})")
    if image.shape[0] < 1 or image.shape[1] < 1:
        raise ValueError(f"image: empty image of shape {image.shape}")
    if image.shape[:2] != (size, size):
        image = cv2.resize(np.ascontiguousarray(image), (size, size), interpolation=cv2.INTER_AREA)
    return np.ascontiguousarray(image)


def check_images(images: Any, size: int) -> np.ndarray:
    """A batch of RGB uint8 images, ``(B, H, W, 3)`` or a sequence of ``(H, W, 3)`` arrays, each checked as by
    :func:`check_image` and resized to ``size`` x ``size``; errors name the argument and the image index."""
    if isinstance(images, np.ndarray):
        if images.dtype != np.uint8:
            raise ValueError(f"images: dtype must be uint8 (0..255 RGB), got {images.dtype}")
        if images.ndim != 4:
            raise ValueError(f"images: expected shape (B, H, W, 3), got ndim {images.ndim} (shape {images.shape})")
        if images.shape[1:] == (size, size, 3):
            return np.ascontiguousarray(images)
        items = list(images)
    elif isinstance(images, (list, tuple)):
        items = list(images)
    else:
        raise TypeError(f"images: expected a uint8 array (B, H, W, 3) or a list of (H, W, 3) arrays, got {type(images).__name__}")
    if not items:
        return np.zeros((0, size, size, 3), np.uint8)
    out = []
    for i, img in enumerate(items):
        try:
            out.append(check_image(img, size))
        except (TypeError, ValueError) as exc:
            raise type(exc)(f"images[{i}]: {str(exc).removeprefix('image: ')}") from exc
    return np.stack(out)


def check_n(n: Any) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise TypeError(f"n: expected an integer >= 1, got {n!r}")
    if n <= 0:
        raise ValueError(f"n: must be >= 1 noise samples, got {n}")
    return int(n)


class QuestionGenerator:
    """E_I + (E_z) + G, ready to generate; built fresh for training or from a checkpoint."""

    def __init__(self, cfg: VQGConfig | dict, words: Sequence[str], image_size: int = 64):
        self.cfg = cfg if isinstance(cfg, VQGConfig) else agent_config(cfg)
        c = self.cfg
        self.vocab = Vocab(words)
        self.image_size = int(image_size)
        self.encoder = ImageEncoder(c.enc_blocks, c.fc1, c.feature, self.image_size)
        self.zdim = c.latent_vars * c.latent_classes if c.latent else 0
        self.ez = LatentEncoder(len(self.vocab), c.embed, c.hidden, c.feature, c.latent_vars, c.latent_classes) if c.latent else None
        self.gen = Generator(len(self.vocab), c.embed, c.hidden, c.feature, self.zdim)
        self.head = None  # E_I's attribute head, for the perception check (agent.verify; irobotics.agents.vqg.verify)
        self.eval()

    # -- modules -------------------------------------------------------------------------------
    def modules(self) -> dict[str, torch.nn.Module]:
        out = {"encoder": self.encoder, "gen": self.gen}
        if self.ez is not None:
            out["ez"] = self.ez
        if self.head is not None:
            out["head"] = self.head
        return out

    def eval(self) -> "QuestionGenerator":
        for m in self.modules().values():
            m.eval()
        return self

    @property
    def device(self) -> torch.device:
        return module_device(self.encoder)

    def to(self, device) -> "QuestionGenerator":
        """Generate on ``device`` (a ``torch.device`` or its name). The noise is drawn on the CPU from the seed, so
        a seed asks the same questions wherever the model runs (up to the device's floating-point rounding)."""
        for m in self.modules().values():
            m.to(device)
        return self

    def tensors(self) -> dict[str, torch.Tensor]:
        return {f"{name}.{k}": v for name, m in self.modules().items() for k, v in m.state_dict().items()}

    def load_tensors(self, tensors: dict[str, torch.Tensor]) -> None:
        for name, m in self.modules().items():
            sd = {k[len(name) + 1:]: v for k, v in tensors.items() if k.startswith(name + ".")}
            m.load_state_dict(sd, strict=True)

    def config_dict(self) -> dict:
        return {"agent": dataclasses.asdict(self.cfg), "words": self.vocab.word_list(), "image_size": self.image_size}

    def save(self, directory: str | Path, *, experiment: str, step: int, metrics: dict | None = None,
             extra_meta: dict | None = None) -> Path:
        from irobotics.checkpoint import save_checkpoint

        return save_checkpoint(directory, self.tensors(), self.config_dict(), kind=KIND, experiment=experiment, step=step,
                               metrics=metrics, extra_meta=extra_meta)

    @classmethod
    def from_checkpoint(cls, ckpt) -> "QuestionGenerator":
        cfg = ckpt.config
        obj = cls(cfg["agent"], cfg["words"], int(cfg.get("image_size", 64)))
        if any(k.startswith("head.") for k in ckpt.tensors):
            obj.head = attribute_head(obj.cfg)
        obj.load_tensors(ckpt.tensors)
        return obj.eval()

    # -- generation ----------------------------------------------------------------------------
    @torch.no_grad()
    def _features_and_checks(self, images: np.ndarray):
        """Image features and, with ``agent.verify``, the perceived scene graphs (else ``None`` per image)."""
        fc1 = self.encoder.fc1_features(torch.from_numpy(np.ascontiguousarray(images)))
        if not self.cfg.verify:
            return self.encoder.project(fc1), [None] * len(images)
        if self.head is None:
            raise RuntimeError("agent.verify is on but this generator has no attribute head: "
                               "python -m irobotics.tasks.vqg CHECKPOINT --out DIR fits one")
        return self.encoder.project(fc1), perceived_graphs(self.head, fc1, self.cfg.verify_threshold)

    def _finish(self, image: np.ndarray, raw: Sequence[str], graph, n: int) -> list[str]:
        if int(image.max()) == int(image.min()):
            return list(EMPTY_IMAGE_QUESTIONS[:n])
        qs = distinct(raw)
        if graph is not None:
            qs = verify_questions(qs, graph)
        return qs

    @torch.no_grad()
    def generate_from_features(self, feat: torch.Tensor, n: int, seed: int) -> list[list[str]]:
        """n questions per row of ``feat`` (before de-duplication), reproducible from ``seed``."""
        c = self.cfg
        g = torch.Generator().manual_seed(int(seed))
        B = feat.shape[0]
        f = feat.repeat_interleave(n, 0)
        z = prior_sample(B * n, c.latent_vars, c.latent_classes, g, tau=None if c.hard_z else c.tau_end) if c.latent else None
        if z is not None:
            z = z.to(f.device)
        ids, score = self.gen.decode(z, f, c.max_len, self.vocab.bos, self.vocab.eos, sample=c.decode == "sample",
                                     temperature=c.temperature, generator=g)
        texts = [self.vocab.decode(r) for r in ids.tolist()]
        score = score.cpu()
        out = []
        for i in range(B):
            t, sc = texts[i * n:(i + 1) * n], score[i * n:(i + 1) * n]
            if c.min_logprob is not None:  # drop the questions G itself finds unlikely; keep at least the best one
                keep = [q for q, v in zip(t, sc.tolist()) if v >= c.min_logprob]
                t = keep or [t[int(sc.argmax())]]
            out.append(t)
        return out

    def generate(self, image: np.ndarray, n: int = 100, seed: int | None = None) -> list[str]:
        """Distinct questions about ``image`` (uint8 H x W x 3 RGB) from ``n`` noise samples."""
        n = check_n(n)
        img = check_image(image, self.image_size)
        if int(img.max()) == int(img.min()):
            return list(EMPTY_IMAGE_QUESTIONS[:n])
        feat, graphs = self._features_and_checks(img[None])
        raw = self.generate_from_features(feat, n, self.cfg.gen_seed if seed is None else seed)[0]
        return self._finish(img, raw, graphs[0], n)

    def generate_batch(self, images: np.ndarray, n: int = 100, seed: int | None = None, chunk: int = 50) -> list[list[str]]:
        """:meth:`generate` for a batch of images (``(B, H, W, 3)`` uint8 or a list of ``(H, W, 3)``, resized to the
        training size as by :meth:`generate`); same seed for every image; an empty batch gives an empty list."""
        n = check_n(n)
        images = check_images(images, self.image_size)
        s = self.cfg.gen_seed if seed is None else seed
        out = []
        for i in range(0, len(images), chunk):
            part = images[i:i + chunk]
            feat, graphs = self._features_and_checks(part)
            for img, qs, graph in zip(part, self.generate_from_features_each(feat, n, s), graphs):
                out.append(self._finish(img, qs, graph, n))
        return out

    def generate_from_features_each(self, feat: torch.Tensor, n: int, seed: int) -> list[list[str]]:
        """Per image the same noise stream as :meth:`generate` would use for it alone."""
        return [self.generate_from_features(feat[i:i + 1], n, seed)[0] for i in range(len(feat))]


def distinct(questions: Sequence[str]) -> list[str]:
    """Non-empty questions, first occurrence kept, order preserved."""
    return [q for q in dict.fromkeys(questions) if q and q != "?"]
