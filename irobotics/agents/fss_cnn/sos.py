"""Self-organizing synthesizer (SOS) of the FSS-CNN (Hwang and Hwang 2019, Sections II-III).

What each function implements:

* :func:`hamming_distance_score`: eq. (1), ``net_m = n - HD(w_m, x)`` for binary vectors (the classic
  Hamming network).
* :func:`normalized_weights`: eq. (3), ``w_bar_mj = w_mj / (epsilon + sum_j w_mj)`` with epsilon = 0.5.
* :func:`hamming_scores`: eq. (2), ``net_m = x^T w_bar_m``; the small bias epsilon keeps a template with
  more "on" pixels from beating the correct, sparser one (the paper's stated purpose of eq. 3).
* :func:`maxnet`: the MAXNET, ``y^{k+1} = f(W_m y^k)`` with ``W_m = (1 + eta) I - eta 11^T`` (1 on the
  diagonal, -eta elsewhere) and ``f(x) = max(x, 0)``; needs ``0 < eta < 1/p`` (Lippmann 1987) and
  raises ``ValueError`` otherwise. It iterates until one node survives.
* :func:`match_score`: the match ``M(p, w)`` of Step 5 that the vigilance V is compared with.
  The paper does not define M. Here ``M = max(0, Pearson correlation of p and w)``: it lies in
  [0, 1], is 1 only for identical shapes, and makes the paper's vigilance values meaningful for thin
  line features (two 5-pixel segments through the same centre at 0 and 90 degrees correlate 0, at
  0 and 22 degrees about 0.5), whereas an overlap ratio would merge every pair of such segments
  (they always share their centre pixel).
* :func:`geometric_mean_center`: the centring of Step 4 ("geometry mean method"): the centroid (mean
  coordinate) of the on-pixels is moved to the window centre by an integer shift.
* :class:`Stage`: one clustering layer, Steps 5-7: present a refined feature p; if ``M(p, w_j) < V``
  for every active neuron j, a new neuron is created with ``w_j* = p`` and ``Pr_j* = 1``; otherwise the
  neurons passing V are activated, MAXNET picks the winner among them by the eq. (2)-(3) score, and
  the winner's weight vector becomes the running mean of its members. When several neurons are
  activated, every activated non-winner decays ``Pr_j(t+1) = Pr_j(t) - eta_p (Pr_j(t) - Pr_min)``
  and the one with the lowest ``Pr_j`` is deactivated (pruned) if ``rnd() > Pr_j`` (Step 7). Pruning
  merges the pruned neuron's members into the winner, so no presented feature is lost, and a
  labelled stage never prunes the last neuron of a label.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

EPSILON = 0.5


# -- eqs. (1)-(3) --------------------------------------------------------------------------------
def hamming_distance_score(w: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Eq. (1): ``n - HD(w_m, x)`` for binary weights ``w`` (p, n) and input ``x`` (n,) or (B, n)."""
    w, x = np.asarray(w, bool), np.asarray(x, bool)
    n = w.shape[-1]
    if x.ndim == 1:
        return n - np.count_nonzero(w != x[None, :], axis=1)
    return n - np.count_nonzero(w[None, :, :] != x[:, None, :], axis=2)


def normalized_weights(w: np.ndarray, epsilon: float = EPSILON) -> np.ndarray:
    """Eq. (3): each row divided by ``epsilon + its sum``."""
    if epsilon <= 0:
        raise ValueError(f"epsilon must be > 0 (the paper uses 0.5), got {epsilon}")
    w = np.asarray(w, np.float64)
    return w / (epsilon + w.sum(axis=-1, keepdims=True))


def hamming_scores(w: np.ndarray, x: np.ndarray, epsilon: float = EPSILON) -> np.ndarray:
    """Eq. (2): ``net_m = x^T w_bar_m`` for weights (p, n) and input (n,) or (B, n)."""
    return np.asarray(x, np.float64) @ normalized_weights(w, epsilon).T


# -- MAXNET --------------------------------------------------------------------------------------
def maxnet_matrix(p: int, eta: float) -> np.ndarray:
    """The p x p MAXNET weight matrix: 1 on the diagonal, -eta elsewhere."""
    return (1.0 + eta) * np.eye(p) - eta * np.ones((p, p))


def check_maxnet_eta(eta: float, p: int) -> None:
    if not (0.0 < eta < 1.0 / p):
        raise ValueError(f"MAXNET needs 0 < eta < 1/p = {1.0 / p:.6g} for p = {p} nodes, got eta = {eta}")


def maxnet_step(y: np.ndarray, eta: float) -> np.ndarray:
    """One recurrent update ``f(W_m y)`` (rows of a (B, p) array are independent networks)."""
    y = np.asarray(y, np.float64)
    return np.maximum((1.0 + eta) * y - eta * y.sum(axis=-1, keepdims=True), 0.0)


def maxnet(y0: np.ndarray, eta: float, max_iter: int = 10_000, return_iterations: bool = False):
    """Run MAXNET from the initial scores ``y0`` (p,) or (B, p) until one node per row survives.

    Returns the index of the surviving node (per row). ``W_m`` preserves the order of the entries, so
    the survivor is the largest initial entry; rows whose largest entries tie exactly never separate
    and are resolved to the lowest index among the survivors (also after ``max_iter`` updates).
    Initial scores must be >= 0 with a positive maximum (f would silence them all at once otherwise).
    """
    y = np.atleast_2d(np.asarray(y0, np.float64)).copy()
    p = y.shape[1]
    if p == 0:
        raise ValueError("MAXNET needs at least one node")
    if p > 1:
        check_maxnet_eta(eta, p)
    if (y < 0).any():
        raise ValueError("MAXNET initial scores must be >= 0 (matching scores are)")
    if not (y.max(axis=1) > 0).all():
        raise ValueError("MAXNET needs a positive initial score in every row")
    it = 0
    done = (y > 0).sum(axis=1) <= 1
    while not done.all() and it < max_iter:
        nxt = maxnet_step(y[~done], eta)
        died = (nxt > 0).sum(axis=1) == 0  # exact ties die together: those rows keep their last state
        rows = np.flatnonzero(~done)
        y[rows[~died]] = nxt[~died]
        done[rows[died]] = True
        alive = y > 0
        top = y.max(axis=1, keepdims=True)
        tied = (alive & (y < top)).sum(axis=1) == 0  # survivors all equal: they can never separate
        done |= (alive.sum(axis=1) <= 1) | tied
        it += 1
    winners = np.argmax(y > 0, axis=1)  # first surviving node per row
    out = winners if np.ndim(y0) == 2 else int(winners[0])
    return (out, it) if return_iterations else out


# -- match score and centring -----------------------------------------------------------------
def match_score(p: np.ndarray, w: np.ndarray) -> np.ndarray:
    """``M(p, w_j) = max(0, corr(p, w_j))`` for a feature (n,) against weights (k, n) -> (k,).

    Two constant vectors match 1 if equal and 0 otherwise (the correlation is undefined there).
    """
    p = np.asarray(p, np.float64)
    w = np.atleast_2d(np.asarray(w, np.float64))
    pc = p - p.mean()
    wc = w - w.mean(axis=1, keepdims=True)
    pn = np.sqrt((pc * pc).sum())
    wn = np.sqrt((wc * wc).sum(axis=1))
    out = np.zeros(len(w))
    ok = (wn > 1e-12) & (pn > 1e-12)
    out[ok] = np.maximum((wc[ok] @ pc) / (wn[ok] * pn), 0.0)
    flat = (wn <= 1e-12) & (pn <= 1e-12)
    out[flat] = np.all(np.isclose(w[flat], p[None, :]), axis=1).astype(float)
    return out


def geometric_mean_center(window: np.ndarray) -> np.ndarray:
    """Shift a 2-D binary window so that the mean coordinate of its on-pixels is at the centre."""
    window = np.asarray(window)
    ys, xs = np.nonzero(window)
    if len(ys) == 0:
        return window.copy()
    h, w = window.shape
    dy = int(round((h - 1) / 2 - ys.mean()))
    dx = int(round((w - 1) / 2 - xs.mean()))
    return shift_zero(window, dy, dx)


def shift_zero(a: np.ndarray, dy: int, dx: int) -> np.ndarray:
    """Shift the last two axes by (dy, dx), filling with zeros (no wrap-around)."""
    out = np.zeros_like(a)
    h, w = a.shape[-2:]
    if abs(dy) >= h or abs(dx) >= w:
        return out
    ys, yd = (slice(0, h - dy), slice(dy, h)) if dy >= 0 else (slice(-dy, h), slice(0, h + dy))
    xs, xd = (slice(0, w - dx), slice(dx, w)) if dx >= 0 else (slice(-dx, w), slice(0, w + dx))
    out[..., yd, xd] = a[..., ys, xs]
    return out


# -- one clustering stage (Steps 5-7) ---------------------------------------------------------
@dataclass
class PresentResult:
    index: int  # the neuron the feature went to
    created: bool  # a new neuron was activated (no match passed the vigilance)
    activated: int  # how many neurons passed the vigilance
    pruned: int | None  # index of the neuron deactivated by Step 7, if any


class Stage:
    """Clustered features of one SOS stage: weights (p, n), member counts, deactivation parameters.

    ``labelled=True`` makes a supervised top stage: a feature only matches neurons of its own label.
    Deactivated neurons stay in the arrays (``active`` is False) so indices remain stable; ``compact()``
    drops them.
    """

    def __init__(self, n: int, vigilance: float, *, epsilon: float = EPSILON, maxnet_eta_scale: float = 0.9,
                 prune_eta: float = 0.1, prune_min: float = 0.5, max_neurons: int | None = None,
                 labelled: bool = False, rng: np.random.Generator | None = None):
        if not (0.0 < vigilance <= 1.0):
            raise ValueError(f"vigilance must be in (0, 1], got {vigilance}")
        if not (0.0 < maxnet_eta_scale < 1.0):
            raise ValueError(f"maxnet_eta_scale must be in (0, 1) so that eta = scale/p < 1/p, got {maxnet_eta_scale}")
        if not (0.0 <= prune_eta <= 1.0) or not (0.0 <= prune_min <= 1.0):
            raise ValueError(f"pruning constants must lie in [0, 1], got eta={prune_eta}, Pr_min={prune_min}")
        self.n, self.vigilance, self.epsilon = int(n), float(vigilance), float(epsilon)
        self.maxnet_eta_scale, self.prune_eta, self.prune_min = float(maxnet_eta_scale), float(prune_eta), float(prune_min)
        self.max_neurons, self.labelled = max_neurons, labelled
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self._w = np.zeros((0, self.n))  # capacity buffer; ``weights`` is its used part
        self._used = 0
        self.counts = np.zeros(0, np.int64)
        self.pr = np.zeros(0)
        self.active = np.zeros(0, bool)
        self.labels = np.zeros(0, np.int64)
        self.version = 0  # bumped on every structural change (neuron created or pruned)

    @property
    def weights(self) -> np.ndarray:
        return self._w[: self._used]

    @weights.setter
    def weights(self, w: np.ndarray) -> None:
        w = np.array(w, np.float64)
        self._w = w.reshape(len(w), w.shape[1] if w.ndim == 2 else self.n)
        self._used = len(self._w)

    @property
    def size(self) -> int:
        return int(self.active.sum())

    def active_weights(self) -> np.ndarray:
        return self.weights[self.active]

    def _new(self, p: np.ndarray, label: int) -> int:
        if self._used == len(self._w):  # grow the buffer geometrically: O(1) amortized per new neuron
            grown = np.zeros((max(8, 2 * len(self._w)), self.n))
            grown[: self._used] = self._w[: self._used]
            self._w = grown
        self._w[self._used] = p
        self._used += 1
        self.counts = np.append(self.counts, 1)
        self.pr = np.append(self.pr, 1.0)
        self.active = np.append(self.active, True)
        self.labels = np.append(self.labels, label)
        self.version += 1
        return len(self.counts) - 1

    def candidates(self, label: int | None = None) -> np.ndarray:
        mask = self.active.copy()
        if self.labelled and label is not None:
            mask &= self.labels == label
        return np.flatnonzero(mask)

    def present(self, p: np.ndarray, label: int = -1, learn: bool = True, match_fn=None) -> PresentResult:
        """Steps 5-7 for one refined feature ``p`` (n,). ``match_fn(p, indices)`` may supply the match
        scores from a cache (it must equal :func:`match_score` against those neurons)."""
        p = np.asarray(p, np.float64).reshape(-1)
        if p.shape[0] != self.n:
            raise ValueError(f"feature has {p.shape[0]} elements, this stage expects {self.n}")
        cand = self.candidates(label if self.labelled else None)
        if not len(cand):
            m = np.zeros(0)
        else:
            m = match_fn(p, cand) if match_fn is not None else match_score(p, self.weights[cand])
        passing = cand[m >= self.vigilance]
        full = self.max_neurons is not None and self.size >= self.max_neurons
        if len(passing) == 0 and not (full and len(cand)):
            if not learn:
                return PresentResult(-1, False, 0, None)
            return PresentResult(self._new(p, label), True, 0, None)
        if len(passing) == 0:  # at capacity: the best match takes it
            passing = cand[[int(np.argmax(m))]]
        scores = hamming_scores(self.weights[passing], np.clip(p, 0, None), self.epsilon)
        if len(passing) == 1 or scores.max() <= 0:
            win = passing[int(np.argmax(scores))]
        else:
            win = passing[maxnet(scores, self.maxnet_eta_scale / len(passing))]
        pruned = None
        if learn:
            c = self.counts[win]
            self.weights[win] += (p - self.weights[win]) / (c + 1)
            self.counts[win] = c + 1
            others = passing[passing != win]
            if len(others):
                self.pr[others] -= self.prune_eta * (self.pr[others] - self.prune_min)
                j = others[int(np.argmin(self.pr[others]))]
                if self.rng.random() > self.pr[j] and self._may_prune(j):
                    pruned = int(j)
                    self._merge_into(j, win)
        return PresentResult(int(win), False, len(passing), pruned)

    def _may_prune(self, j: int) -> bool:
        if not self.labelled:
            return self.size > 1
        return int((self.active & (self.labels == self.labels[j])).sum()) > 1

    def _merge_into(self, j: int, win: int) -> None:
        cj, cw = self.counts[j], self.counts[win]
        self.weights[win] = (self.weights[win] * cw + self.weights[j] * cj) / (cw + cj)
        self.counts[win] = cw + cj
        self.counts[j] = 0
        self.active[j] = False
        self.version += 1

    # -- persistence -----------------------------------------------------------------------------
    def state(self) -> dict[str, np.ndarray]:
        return {"weights": self.weights, "counts": self.counts, "pr": self.pr, "active": self.active, "labels": self.labels}

    def load_state(self, s: dict[str, np.ndarray]) -> None:
        self.weights = np.asarray(s["weights"], np.float64).reshape(-1, self.n)
        self.counts = np.asarray(s["counts"], np.int64)
        self.pr = np.asarray(s["pr"], np.float64)
        self.active = np.asarray(s["active"], bool)
        self.labels = np.asarray(s["labels"], np.int64)
        self.version += 1
