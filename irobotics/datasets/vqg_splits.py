"""The fixed splits of the generated VQG scenes (Wu et al., iRobotics 2(3), 2019, Section IV-C): images, scene
graphs and their template questions, made deterministically from a seed.

Image ``i`` of a split depends only on ``(seed, i)``; :func:`split_seed` gives the seeds of the fixed
splits (train / val / test) and lets ``data.test_seed`` replace the test split's seed.
"""

from __future__ import annotations

import numpy as np

from irobotics.datasets.questions import sample_questions
from irobotics.datasets.scenes import generate_graph, render
from irobotics.errors import DataError

_SPLIT_OFFSET = {"train": 0, "val": 1, "test": 2}

def split_seed(split: str, seed: int = 0, test_seed: int | None = None) -> int:
    """Seed of a fixed split; ``test_seed`` (``data.test_seed``) replaces the test split's seed."""
    if split not in _SPLIT_OFFSET:
        raise DataError(f"unknown split {split!r}; known: {sorted(_SPLIT_OFFSET)}")
    if split == "test" and test_seed is not None:
        return 7_000_000 + int(test_seed)
    return 1_000 * int(seed) + _SPLIT_OFFSET[split] * 100_003 + 17


def make_split(n: int, seed: int, size: int = 64, questions: bool = True, q_min: int = 3, q_max: int = 5):
    """``n`` scenes from ``seed``: ``{"images": (n, size, size, 3) uint8, "graphs": [...], "questions": [[str]], "frames": [[Frame]]}``.

    Image ``i`` depends only on ``(seed, i)``, so a split's prefix is the smaller split.
    """
    images = np.zeros((n, size, size, 3), np.uint8)
    graphs, qs, fs = [], [], []
    for i in range(n):
        rng = np.random.default_rng([int(seed), i])
        g = generate_graph(rng, size)
        images[i] = render(g, size)
        graphs.append(g)
        if questions:
            pairs = sample_questions(g, rng, int(rng.integers(q_min, q_max + 1)))
            qs.append([p[0] for p in pairs])
            fs.append([p[1] for p in pairs])
    return {"images": images, "graphs": graphs, "questions": qs, "frames": fs}


