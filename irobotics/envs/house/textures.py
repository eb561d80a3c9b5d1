"""Procedural textures for walls, floor and furniture: ORB finds almost nothing on flat colours, so every
surface carries multi-octave value noise and a scatter of small rectangles, discs and strokes (like
wallpaper patterns, posters, wood grain). Deterministic in the house seed."""

from __future__ import annotations

import cv2
import numpy as np


def _value_noise(rng: np.random.Generator, size: int, octaves: int = 4) -> np.ndarray:
    out = np.zeros((size, size), np.float32)
    amp, total = 1.0, 0.0
    for k in range(octaves):
        n = 4 * 2 ** k
        base = rng.random((n, n)).astype(np.float32)
        out += amp * cv2.resize(base, (size, size), interpolation=cv2.INTER_CUBIC)
        total += amp
        amp *= 0.5
    return out / total


def texture(rng: np.random.Generator, size: int = 256, shapes: int = 90) -> np.ndarray:
    """An RGB texture (size, size, 3) uint8."""
    base = rng.uniform(70, 200, 3)
    tint = rng.uniform(-50, 50, 3)
    n = _value_noise(rng, size)[..., None]
    img = np.clip(base + tint * (n - 0.5) * 2 + 40 * (n - 0.5), 0, 255).astype(np.uint8).copy()
    for _ in range(shapes):
        col = tuple(int(c) for c in rng.integers(0, 256, 3))
        x, y = (int(v) for v in rng.integers(0, size, 2))
        r = int(rng.integers(4, size // 8))
        kind = rng.integers(3)
        if kind == 0:
            cv2.rectangle(img, (x, y), (x + r, y + int(rng.integers(3, size // 10))), col, -1)
        elif kind == 1:
            cv2.circle(img, (x, y), r // 2 + 1, col, -1)
        else:
            cv2.line(img, (x, y), (x + int(rng.integers(-r, r)), y + int(rng.integers(-r, r))), col, int(rng.integers(1, 4)))
    return img


def floor_texture(rng: np.random.Generator, size: int = 256) -> np.ndarray:
    """Wood-like planks with grain and knots."""
    img = texture(rng, size, shapes=25).astype(np.float32)
    planks = 8
    for k in range(planks):
        img[k * size // planks: k * size // planks + 2] *= 0.5
        shade = rng.uniform(0.8, 1.2)
        img[k * size // planks:(k + 1) * size // planks] *= shade
    return np.clip(img, 0, 255).astype(np.uint8)
