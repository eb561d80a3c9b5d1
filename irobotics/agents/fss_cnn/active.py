"""Active presentation: the robot chooses which of the patterns it sees to have labelled (not in the paper).

The paper's online loop trains only on presented patterns that recall does not recognize; which
patterns a teacher presents is left open. Here the robot watches a stream of unlabelled patterns (a
pool) and, after one labelled example of each class, asks for the label of the pattern its C3 cells
are least sure of: the smallest margin between the two best class responses (margin sampling,
Scheffer et al. 2001). Each asked-for pattern is then presented to :meth:`FSSCNNClassifier.learn`
as usual, so a budget of N counts exactly the N labelled presentations.
"""

from __future__ import annotations

from typing import Any, Iterator

import numpy as np

from irobotics.agents.fss_cnn.online import FSSCNNClassifier, check_patterns


def least_certain(clf: FSSCNNClassifier, pool: np.ndarray, used: np.ndarray | None = None) -> int:
    """Index of the pool pattern with the smallest margin between its two best C3 responses, among
    those not ``used``; ties go to the lowest index."""
    x, _ = check_patterns(pool)
    used = np.zeros(len(x), bool) if used is None else np.asarray(used, bool)
    if used.shape != (len(x),):
        raise ValueError(f"used must be a boolean mask of the pool's {len(x)} patterns, got shape {used.shape}")
    if used.all():
        raise ValueError("every pattern of the pool has been presented already")
    top2 = np.sort(clf.scores(x), 1)[:, -2:]
    margin = (top2[:, 1] - top2[:, 0]).astype(np.float64)
    margin[used] = np.inf
    return int(np.argmin(margin))


def present_actively(clf: FSSCNNClassifier, pool: Any, labels: Any, n: int) -> Iterator[tuple[int, int, dict]]:
    """Present ``n`` pool patterns to ``clf``: first the pool's first pattern of each class (the teacher's
    one example per class, in class order), then, one by one, the least certain pattern not yet
    presented. Yields (presented so far, pool index, ``learn``'s result) after each presentation;
    ``labels`` (class indices) are read only for the presented patterns."""
    x, _ = check_patterns(pool)
    y = np.asarray(labels)
    if y.shape != (len(x),):
        raise ValueError(f"the pool has {len(x)} patterns but labels has shape {y.shape}")
    if not 0 <= n <= len(x):
        raise ValueError(f"n must be in 0..{len(x)} (the pool size), got {n}")
    used = np.zeros(len(x), bool)
    firsts = [int(np.flatnonzero(y == k)[0]) for k in range(len(clf.classes)) if (y == k).any()]
    for count in range(1, n + 1):
        i = firsts[count - 1] if count <= len(firsts) else least_certain(clf, x, used)
        used[i] = True
        yield count, i, clf.learn(x[i], int(y[i]))
