"""Procedural textures for walls, floor and furniture: ORB finds almost nothing on flat colours, so every
surface carries multi-octave value noise and a scatter of small rectangles, discs and strokes (like
wallpaper patterns, posters, wood grain). Every face of every part gets its own texture (no pattern repeats anywhere, so descriptors are not
ambiguous and no two places look alike). Deterministic in the house seed."""

from __future__ import annotations

import cv2
import numpy as np


def _value_noise(rng: np.random.Generator, size, octaves: int = 4) -> np.ndarray:
    h, w = (size, size) if np.isscalar(size) else size
    out = np.zeros((h, w), np.float32)
    amp, total = 1.0, 0.0
    for k in range(octaves):
        n = 4 * 2 ** k
        base = rng.random((max(2, n * h // max(h, w)), max(2, n * w // max(h, w)))).astype(np.float32)
        out += amp * cv2.resize(base, (w, h), interpolation=cv2.INTER_CUBIC)
        total += amp
        amp *= 0.5
    return out / total


def texture(rng: np.random.Generator, size=256, shapes: int = 90, base=None, max_shape: int | None = None) -> np.ndarray:
    """An RGB texture (h, w, 3) uint8 (``size`` = h = w, or (h, w)) around the colour ``base``, with ``shapes``
    shapes of up to ``max_shape`` px."""
    h, w = (size, size) if np.isscalar(size) else size
    base = rng.uniform(70, 200, 3) if base is None else np.asarray(base, dtype=float)
    tint = rng.uniform(-50, 50, 3)
    n = _value_noise(rng, (h, w))[..., None]
    img = np.clip(base + tint * (n - 0.5) * 2 + 40 * (n - 0.5), 0, 255).astype(np.uint8).copy()
    scale = max_shape * 8 if max_shape else min(h, w)
    for _ in range(shapes):
        col = tuple(int(c) for c in rng.integers(0, 256, 3))
        x, y = int(rng.integers(0, w)), int(rng.integers(0, h))
        r = int(rng.integers(4, max(5, scale // 8)))
        kind = rng.integers(3)
        if kind == 0:
            cv2.rectangle(img, (x, y), (x + r, y + int(rng.integers(3, max(4, scale // 10)))), col, -1)
        elif kind == 1:
            cv2.circle(img, (x, y), r // 2 + 1, col, -1)
        else:
            cv2.line(img, (x, y), (x + int(rng.integers(-r, r)), y + int(rng.integers(-r, r))), col, int(rng.integers(1, 4)))
    return img


def floor_texture(rng: np.random.Generator, size: int = 256) -> np.ndarray:
    """Wood-like planks with grain and knots."""
    img = texture(rng, size, shapes=600, max_shape=size // 40).astype(np.float32)
    planks = 8
    for k in range(planks):
        img[k * size // planks: k * size // planks + 2] *= 0.5
        shade = rng.uniform(0.8, 1.2)
        img[k * size // planks:(k + 1) * size // planks] *= shade
    return np.clip(img, 0, 255).astype(np.uint8)
