"""What every irobotics environment does the same way (Gymnasium's conventions, made one behaviour here).

* ``render_mode``: every env takes it (``None`` or ``"rgb_array"``; ``metadata["render_modes"]`` lists the modes);
  ``render()`` returns an ``(H, W, 3)`` uint8 picture of the state (drive bars, the robot's path, the terrain
  ahead, the arm's scene) and ``None`` without a render mode.
* Seeds: ``reset(seed=s)`` takes ``0 <= s < 2**63`` (:data:`SEED_LIMIT`, the same range as the run's seeds); a
  vector env seeded with one int gives robot i the seed ``s + i``, all of which must be in range.
* ``step()`` before the first ``reset()`` or after the episode ended (``terminated`` or ``truncated``) raises
  :class:`EpisodeOver`, a ``RuntimeError``, in every single-robot env. Vector envs reset finished robots
  themselves (Gymnasium's autoreset) and never raise it.
* Vector envs return ``info`` as ``SyncVectorEnv`` does: one array per key with its boolean mask ``info["_key"]``
  (:func:`with_masks`).
* Registrations carry ``max_episode_steps`` (Gymnasium's ``TimeLimit``) and keep Gymnasium's env checker on.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

SEED_LIMIT = 2**63
RENDER_MODES = (None, "rgb_array")


class EpisodeOver(RuntimeError):
    """``step()`` was called before ``reset()`` or after the episode ended."""


def check_render_mode(render_mode: str | None, env: str) -> str | None:
    if render_mode not in RENDER_MODES:
        raise ValueError(f"{env}: render_mode must be None or 'rgb_array', got {render_mode!r}")
    return render_mode


def check_seed(seed: Any, env: str, n: int = 1) -> Any:
    """``seed`` (an int, or for ``n`` robots an int or ``n`` ints) must lie in ``[0, 2**63)``; ``n`` robots seeded
    with one int use ``seed .. seed + n - 1``. Returns the seed as Python int(s) (numpy integers are accepted)."""
    seeds = np.atleast_1d(np.asarray(seed, dtype=object))
    for s in seeds:
        if isinstance(s, (bool, np.bool_)) or not isinstance(s, (int, np.integer)):
            raise ValueError(f"{env}: seed must be an int in [0, 2**63), got {seed!r}")
    top = int(seeds.max()) + (n - 1 if seeds.size == 1 else 0)
    if int(seeds.min()) < 0 or top >= SEED_LIMIT:
        raise ValueError(f"{env}: seed must be in [0, 2**63), got {seed!r}" + (f" (its {n} robots use up to {top})" if top != int(seeds.max()) else ""))
    return int(seed) if np.ndim(seed) == 0 else [int(s) for s in seeds]


def check_step(episode_over: bool | None, env: str) -> None:
    """Raise :class:`EpisodeOver` when the env has not been reset (``None``) or its episode has ended (``True``)."""
    if episode_over is None:
        raise EpisodeOver(f"{env}: step() called before reset()")
    if episode_over:
        raise EpisodeOver(f"{env}: step() called after the episode ended (terminated or truncated); call reset() first")


def with_masks(info: Mapping[str, Any], n: int) -> dict[str, Any]:
    """``info`` of a vector env with ``SyncVectorEnv``'s masks: every key ``k`` that has no ``_k`` gets an all-True
    boolean ``_k`` of shape ``(n,)`` (every robot reports it)."""
    out = dict(info)
    for k in list(info):
        if not k.startswith("_") and f"_{k}" not in out:
            out[f"_{k}"] = np.ones(n, dtype=bool)
    return out


def bar_chart(values: np.ndarray, *, lo: float = 0.0, hi: float = 1.0, threshold: float | None = None,
              height: int = 240, bar: int = 40, gap: int = 12, colours: np.ndarray | None = None) -> np.ndarray:
    """An ``(height, W, 3)`` uint8 picture of vertical bars (values in ``[lo, hi]``) with an optional red line at
    ``threshold``; bars above it are drawn red."""
    values = np.clip((np.asarray(values, dtype=float) - lo) / (hi - lo), 0.0, 1.0)
    n = len(values)
    img = np.full((height, gap + n * (bar + gap), 3), 255, np.uint8)
    inner = height - 2 * gap
    line = None if threshold is None else gap + int(round((1 - (threshold - lo) / (hi - lo)) * inner))
    for i, v in enumerate(values):
        x0 = gap + i * (bar + gap)
        top = gap + int(round((1 - v) * inner))
        colour = colours[i] if colours is not None else (np.array([200, 40, 40]) if line is not None and top < line else np.array([60, 110, 200]))
        img[top:gap + inner, x0:x0 + bar] = colour
        img[gap:gap + inner, x0] = img[gap:gap + inner, x0 + bar - 1] = 0  # the bar's frame
    img[gap + inner, :] = 0
    if line is not None:
        img[max(0, line - 1):line + 1, :] = (220, 0, 0)
    return img


def path_picture(paths: list[np.ndarray], colours: list[tuple[int, int, int]], size: int = 400, margin: int = 20) -> np.ndarray:
    """An ``(size, size, 3)`` uint8 picture of x-y paths (each ``(T, 2)``), one scale for all (equal axes); the last
    point of each path is a dot."""
    import cv2

    img = np.full((size, size, 3), 255, np.uint8)
    pts = [np.asarray(p, dtype=float).reshape(-1, 2) for p in paths if len(p)]
    if not pts:
        return img
    allp = np.concatenate(pts)
    lo, hi = allp.min(0), allp.max(0)
    span = max(float((hi - lo).max()), 1e-6)
    centre = (lo + hi) / 2
    scale = (size - 2 * margin) / span

    def px(p):
        q = (p - centre) * scale
        return np.stack([size / 2 + q[:, 0], size / 2 - q[:, 1]], 1).round().astype(np.int32)

    for p, c in zip(pts, colours):
        q = px(p)
        if len(q) > 1:
            cv2.polylines(img, [q.reshape(-1, 1, 2)], False, c, 2, lineType=cv2.LINE_AA)
        cv2.circle(img, tuple(int(v) for v in q[-1]), 5, c, -1, lineType=cv2.LINE_AA)
    return img


def config_of(cls: type, config: Any, overrides: dict, what: str) -> Any:
    """A validated ``cls`` config from an instance, a mapping (e.g. a Hydra node) or None (the defaults), with
    keyword ``overrides`` applied; an unknown key raises a ``TypeError`` naming it and ``what`` the config is of."""
    from dataclasses import fields, replace

    if config is None:
        config = cls()
    elif not isinstance(config, cls):
        config = dict(config)
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(config) - known)
        if unknown:
            raise TypeError(f"unknown {what} option(s) {unknown}; known: {sorted(known)}")
        config = cls(**config)
    return replace(config, **overrides) if overrides else config
