"""Descriptor-based place recognition for loop detection: a bag of binary words (Galvez-Lopez and Tardos,
DBoW2, the vocabulary ORB-SLAM2 uses, here flat and learnt on line).

The vocabulary is k-means (OpenCV) on the bits of up to ``sample`` ORB descriptors of the first keyframes of the
run (no ground truth, no other data); a keyframe is the tf-idf weighted histogram of its descriptors' nearest words,
L2-normalized; two keyframes score the cosine of their vectors. Candidates for a loop are the best-scoring
keyframes at least ``min_gap`` keyframes older; the geometric check (PnP RANSAC) is done by the caller
(:class:`irobotics.mapping.frontend.RGBDSlam`).
"""

from __future__ import annotations

import cv2
import numpy as np


def unpack(desc: np.ndarray) -> np.ndarray:
    return np.unpackbits(desc, axis=1).astype(np.float32)


class BinaryVocabulary:
    def __init__(self, descriptors: np.ndarray, words: int, seed: int = 0, sample: int = 6000):
        rng = np.random.default_rng(seed)
        if len(descriptors) > sample:
            descriptors = descriptors[rng.choice(len(descriptors), sample, replace=False)]
        x = unpack(descriptors)
        k = min(words, len(x))
        cv2.setRNGSeed(seed)
        crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 10, 0.5)
        _, _, centers = cv2.kmeans(x, k, None, crit, 1, cv2.KMEANS_PP_CENTERS)
        self.centers = centers.astype(np.float32)
        self.c2 = (self.centers ** 2).sum(1)
        self.df = np.zeros(k)  # keyframes holding each word
        self.n_docs = 0

    @property
    def size(self) -> int:
        return len(self.centers)

    def words(self, desc: np.ndarray) -> np.ndarray:
        x = unpack(desc)
        return np.argmin(self.c2[None] - 2 * x @ self.centers.T, axis=1)

    def histogram(self, desc: np.ndarray, add: bool = True) -> np.ndarray:
        h = np.bincount(self.words(desc), minlength=self.size).astype(np.float64)
        if add:
            self.df += h > 0
            self.n_docs += 1
        return h


class PlaceDatabase:
    """Keyframe histograms and their tf-idf similarity."""

    def __init__(self, vocabulary: BinaryVocabulary):
        self.voc = vocabulary
        self.keys: list[int] = []
        self.hists: list[np.ndarray] = []

    def add(self, key: int, desc: np.ndarray) -> None:
        self.keys.append(key)
        self.hists.append(self.voc.histogram(desc))

    def _vectors(self, hists: np.ndarray) -> np.ndarray:
        idf = np.log((self.voc.n_docs + 1) / (self.voc.df + 1))
        v = hists / np.maximum(hists.sum(1, keepdims=True), 1) * idf
        return v / np.maximum(np.linalg.norm(v, axis=1, keepdims=True), 1e-12)

    def query(self, key: int, max_key: int, top: int = 3, min_score: float = 0.0) -> list[tuple[int, float]]:
        """The ``top`` best keyframes with key <= ``max_key`` scoring at least ``min_score`` against ``key``."""
        if key not in self.keys:
            return []
        idx = [n for n, k in enumerate(self.keys) if k <= max_key]
        if not idx:
            return []
        q = self.keys.index(key)
        v = self._vectors(np.array([self.hists[q]] + [self.hists[n] for n in idx]))
        s = v[1:] @ v[0]
        order = np.argsort(-s)[:top]
        return [(self.keys[idx[n]], float(s[n])) for n in order if s[n] >= min_score]
