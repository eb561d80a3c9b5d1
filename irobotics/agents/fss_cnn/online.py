"""The FSS-CNN classifier and its online loop (Hwang and Hwang 2019, Section III, last paragraph, and
Section IV-B): a recall phase, and a training phase entered when a presented pattern is not recognized.

``learn(pattern, label)`` is one step of that loop:

1. **Recall.** The pattern (centred by the geometric-mean method) goes through the CNN
   (:mod:`irobotics.agents.fss_cnn.cnn`); the C3 cell of each class is the best match of its S3
   cells (top-stage clusters), MAXNET picks the winning class. The pattern counts as *recognized*
   when the winner has the given label and its match passes the top-stage vigilance V3 (the pattern
   lies inside that cluster's sensitivity region).
2. **Training phase** (only when not recognized). While the SOS is plastic (the first
   ``plastic_patterns`` training-phase patterns), the pattern is decomposed into seed-cell-sized
   features, each centred by the geometric-mean method, and clustered by SOS stage 1 (vigilance V1);
   the S1 planes follow the clusters; the C1 response is decomposed and clustered by stage 2 (V2); the
   S2 planes follow. Then the network's response (:meth:`FSSNet.features`) is clustered by the
   labelled top stage (V3, same-label neurons only): it joins a cluster or activates a new neuron (Steps 5-7 of
   :class:`irobotics.agents.fss_cnn.sos.Stage`, pruning included). When the lower stages changed,
   every top-stage cluster is rebuilt from its stored member patterns, training the CNN "step by
   step from the lower to the higher stage". Existing clusters are never dropped by a new class.
   With ``augment_shift`` / ``augment_scales`` the top stage then also learns the pattern's deformed
   variants (:func:`irobotics.agents.fss_cnn.cnn.deformed_variants`), each only if recall does not
   already recognize it; they are part of the same presentation (not in the paper, whose CNN gets its
   shift tolerance from training too; here they are the sensor's own deformation model).

``predict`` takes the top stage's product in bfloat16 where the CPU does that faster (AMX, AVX512-BF16)
and recomputes in float32 every row whose two best classes are closer than the rounding bound
(:func:`bf16_dot_error`): the winners are the float32 path's, 1.10-1.31x faster on the dev machine's digits (benchmark, same runs).
``scores`` and ``learn`` stay in float32.

Patterns must be (19, 19) or (N, 19, 19) arrays of booleans or of 0/1 values; labels must be one of
``classes`` (by index or name); anything else raises ``ValueError`` naming the problem.
``save``/``from_checkpoint`` go through :mod:`irobotics.checkpoint` (kind ``fss_cnn``): the clustered
features of stages 1 and 2 (the S1/S2 kernels), the counters, labels and deactivation parameters of
all three stages, and the stored training patterns with their top-cluster assignment are the
checkpoint's tensors; the top clusters' weights (the mean C2 response of their members) are rebuilt
from those on loading, which keeps the checkpoint small.
"""

from __future__ import annotations

import functools
import time
from dataclasses import asdict, fields
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import torch

from irobotics.agents.fss_cnn.cnn import SIZE, FSSNet, center_patterns, decompose_c1, decompose_input, deformed_variants
from irobotics.agents.fss_cnn.config import FSSCNNConfig
from irobotics.agents.fss_cnn.sos import Stage, match_score, maxnet

KIND = "fss_cnn"
_U16, _U32 = 2.0 ** -8, 2.0 ** -24  # unit roundoffs (round to nearest) of bfloat16 and float32
BF16_MIN_TOP = 1 << 20  # top-stage weights (clusters x active columns) from which predict uses bfloat16


def bf16_dot_error(n: int) -> float:
    """Bound on |bf16 product - float32 product| / sum_i |x_i y_i| for dot products of length ``n``: both
    inputs rounded to bfloat16 (2u + u^2), float32 accumulation in either product (gamma_n each, Higham's
    bound) and the bfloat16 product's result rounded to bfloat16 (u)."""
    g = n * _U32 / (1 - n * _U32)
    return (2 * _U16 + _U16 ** 2) + g * (1 + _U16) ** 2 + _U16 * (1 + _U16) ** 2 * (1 + g) + g


@functools.lru_cache(maxsize=None)
def bf16_matmul_is_faster() -> bool:
    """Whether a bfloat16 matrix product beats float32 by 1.5x on this CPU (AMX or AVX512-BF16: ~6x on the
    2-core dev machine; without them bfloat16 is emulated and slower). Timed once per process, ~50 ms."""
    g = torch.Generator().manual_seed(0)
    a, b = torch.rand(256, 2048, generator=g), torch.rand(2048, 512, generator=g)
    a16, b16 = a.bfloat16(), b.bfloat16()

    def best(fn) -> float:
        fn()
        times = []
        for _ in range(3):
            t = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t)
        return min(times)

    return best(lambda: a16 @ b16) * 1.5 < best(lambda: a @ b)


def check_patterns(patterns: Any) -> tuple[np.ndarray, bool]:
    """(N, 19, 19) bool from a (19, 19) or (N, 19, 19) binary array; second value: it was a single pattern."""
    a = np.asarray(patterns)
    single = a.ndim == 2
    if single:
        a = a[None]
    if a.ndim != 3 or a.shape[1:] != (SIZE, SIZE):
        raise ValueError(f"patterns must have shape (19, 19) or (N, 19, 19), got {np.shape(patterns)}")
    if a.dtype != bool:
        if not (np.issubdtype(a.dtype, np.integer) or np.issubdtype(a.dtype, np.floating)):
            raise ValueError(f"patterns must be boolean or 0/1 numbers, got dtype {a.dtype}")
        bad = (a != 0) & (a != 1)
        if bad.any():
            raise ValueError(f"patterns must be binary (0/1): found value {a[bad].flat[0]!r}")
        a = a.astype(bool)
    return a, single


def _make_config(config: FSSCNNConfig | dict | None) -> FSSCNNConfig:
    if config is None:
        return FSSCNNConfig()
    if isinstance(config, FSSCNNConfig):
        return config
    known = {f.name for f in fields(FSSCNNConfig)}
    unknown = sorted(set(config) - known)
    if unknown:
        raise ValueError(f"unknown fss_cnn option(s) {unknown}; known: {sorted(known)}")
    return FSSCNNConfig(**dict(config))


class FSSCNNClassifier:
    """Online FSS-CNN: ``predict(patterns) -> labels`` and ``learn(pattern, label)``."""

    #: top-stage product of ``predict`` in bfloat16 with a certified float32 fallback (see :meth:`_c3`):
    #: None = for a top stage of at least BF16_MIN_TOP weights where the CPU multiplies bfloat16 faster
    #: (:func:`bf16_matmul_is_faster`), True/False = always/never
    bf16_top: bool | None = None

    def __init__(self, classes: Sequence[str | int], config: FSSCNNConfig | dict | None = None, seed: int = 0):
        self.classes = [str(c) for c in classes]
        if len(self.classes) < 2 or len(set(self.classes)) != len(self.classes):
            raise ValueError(f"classes must be at least two distinct names, got {list(classes)}")
        self.config = _make_config(config)
        self.seed = int(seed)
        c = self.config
        self.rng = np.random.default_rng(self.seed)
        kw = dict(epsilon=c.epsilon, maxnet_eta_scale=c.maxnet_eta_scale, prune_eta=c.prune_eta, prune_min=c.prune_min, rng=self.rng)
        self.stage1 = Stage(c.seed_cell ** 2, c.vigilance[0], max_neurons=c.max_planes1, **kw)
        self.stage2 = Stage(0, c.vigilance[1], max_neurons=c.max_planes2, **kw)
        self.stage3 = Stage(0, c.vigilance[2], labelled=True, **kw)
        self.net = FSSNet(c.seed_cell, c.window2, c.theta1, c.theta2, c.c2_weight, c.global_weight, c.c1_weight)
        self.bank = np.zeros((0, SIZE, SIZE), bool)  # centred training-phase patterns (the top clusters' members)
        self.assign = np.zeros(0, np.int64)  # top-stage neuron of each stored pattern
        self.presented = 0  # patterns given to learn()
        self.trained = 0  # of which entered the training phase
        self._proto = None  # set once the normalized top-stage prototypes (self._pn) are cached
        self._pn = np.zeros((0, 0), np.float32)
        self._pn_sum = np.zeros(0, np.float32)  # row sums of the cache (0 up to rounding), for the Pearson of _c3
        self._pn_on = np.zeros((0, 0), np.float32)  # the cache on the active planes' columns only (self._pn_cols)
        self._pn_cols = np.zeros(0, np.int64)

    # -- labels ----------------------------------------------------------------------------------
    def label_index(self, label: Any) -> int:
        if isinstance(label, (int, np.integer)) and not isinstance(label, bool):
            if 0 <= int(label) < len(self.classes):
                return int(label)
        elif str(label) in self.classes:
            return self.classes.index(str(label))
        raise ValueError(f"label {label!r} is not one of the known classes {self.classes} (or their indices)")

    @property
    def device(self) -> torch.device:
        return self.net.device

    def to(self, device) -> "FSSCNNClassifier":
        """Compute the S/C cells and the batched recall (``predict``, ``scores``, the top-stage rebuild) on
        ``device`` (a ``torch.device`` or its name). The SOS clusters stay NumPy arrays on the host: online
        learning presents one pattern at a time."""
        self.net.to(device)
        return self

    @property
    def n_clusters(self) -> tuple[int, int, int]:
        return self.stage1.size, self.stage2.size, self.stage3.size

    # -- recall ----------------------------------------------------------------------------------
    def _prepare(self, x: np.ndarray) -> np.ndarray:
        return center_patterns(x) if self.config.center else x

    @staticmethod
    def _normalize(w: np.ndarray) -> np.ndarray:
        wc = w - w.mean(1, keepdims=True)
        return (wc / np.maximum(np.linalg.norm(wc, axis=1, keepdims=True), 1e-12)).astype(np.float32)

    def _prototypes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Centred, unit-norm top-stage weights (S3 cells) of all clusters (a view of the cache), their
        labels and the active mask; rows a training step touched are refreshed by :meth:`_refresh_rows`."""
        n = len(self.stage3.weights)
        if self._proto is None:
            self._pn = self._normalize(self.stage3.weights)
            self._pn_sum = self._pn.sum(1, dtype=np.float64).astype(np.float32)
            self._proto = True
        if self._pn_cols is not self.net.feature_columns():  # new planes: the active columns moved
            self._pn_cols = self.net.feature_columns()
            self._pn_on = np.ascontiguousarray(self._pn[:, self._pn_cols])
        return self._pn[:n], self.stage3.labels, self.stage3.active

    def _prototypes_on(self) -> np.ndarray:
        """:meth:`_prototypes`'s rows on the active planes' columns (``net.feature_columns()``), cached."""
        n = len(self._prototypes()[0])
        return self._pn_on[:n]

    def _cached_match(self, p: np.ndarray, idx: np.ndarray) -> np.ndarray:
        """``match_score(p, stage3.weights[idx])`` from the cached centred, unit-norm rows, on the active
        columns when ``p`` is zero elsewhere (a feature vector): (p - m) . w = p . w - m sum(w)."""
        m = float(p.mean())
        nrm = float(np.sqrt(max(float(p @ p) - len(p) * m * m, 0.0)))
        if nrm <= 1e-12:
            return match_score(p, self.stage3.weights[idx])
        self._prototypes()
        on = p[self._pn_cols]
        if np.count_nonzero(on) != np.count_nonzero(p):  # not a feature vector of the current planes
            return np.maximum(self._pn[idx] @ ((p - m) / nrm).astype(np.float32), 0.0).astype(np.float64)
        dot = self._pn_on[idx] @ on.astype(np.float32) - np.float32(m) * self._pn_sum[idx]
        return np.maximum(dot / np.float32(nrm), 0.0).astype(np.float64)

    def _refresh_rows(self, rows: list[int]) -> None:
        if self._proto is None:
            return
        self._prototypes()  # the active-column cache follows the current planes
        n = len(self.stage3.weights)
        if len(self._pn) < n:  # grow geometrically: amortized O(1) copies per new cluster
            size = max(n, 2 * len(self._pn))
            grown = np.zeros((size, self._pn.shape[1]), np.float32)
            grown[: len(self._pn)] = self._pn
            self._pn = grown
            self._pn_sum = np.concatenate([self._pn_sum, np.zeros(size - len(self._pn_sum), np.float32)])
            grown_on = np.zeros((size, self._pn_on.shape[1]), np.float32)
            grown_on[: len(self._pn_on)] = self._pn_on
            self._pn_on = grown_on
        self._pn[rows] = self._normalize(self.stage3.weights[rows])
        self._pn_sum[rows] = self._pn[rows].sum(1, dtype=np.float64)
        self._pn_on[rows] = self._pn[rows][:, self._pn_cols]

    def _class_scores(self, feats: np.ndarray) -> np.ndarray:
        """C3 responses (N, C) of full feature vectors: per class, the best match (Pearson, clipped at 0) of its S3 cells
        (on the CPU: learn() asks for one row at a time, next to its NumPy caches)."""
        proto, _, _ = self._prototypes()
        f = torch.from_numpy(np.ascontiguousarray(feats[:, self._pn_cols], np.float32))
        return self._c3(f, torch.from_numpy(self._prototypes_on()), torch.from_numpy(self._pn_sum[: len(proto)]), proto.shape[1])

    def _c3(self, f: torch.Tensor, proto: torch.Tensor, total: torch.Tensor, dim: int,
            proto_bf16: torch.Tensor | None = None) -> np.ndarray:
        """C3 responses of feature rows ``f`` that hold ``f.shape[1]`` of the ``dim`` feature columns, the
        others being 0 (the pruned planes' columns); ``proto`` (K3, f.shape[1]) are the centred unit-norm
        S3 weights on the same columns and ``total`` (K3,) their sums over all ``dim`` columns (0 up to
        rounding). Exactly the Pearson correlation over all ``dim`` columns, the implied zeros included:
        (f - m) . p = f . p - m sum(p) and |f - m|^2 = |f|^2 - dim m^2, with m the mean of f over ``dim``.

        With ``proto_bf16`` (``proto`` in bfloat16) the product f . p is taken in bfloat16 first. Each C3
        response is then within ``err = bf16_dot_error * |f| * inv`` of the float32 one (|p| <= 1); a row
        whose two best classes are more than ``2 err`` apart has the float32 winner, and every other row is
        recomputed in float32. So the winners (not the responses) equal the float32 path's, row for row."""
        _, labels, _ = self._prototypes()
        s3, sq, inv = self._s3(f, total, dim)
        lab = torch.from_numpy(np.asarray(labels, np.int64)).to(f.device)

        def responses(prod: torch.Tensor, rows=slice(None)) -> np.ndarray:
            s = s3(prod, rows)
            out = torch.zeros((len(s), len(self.classes)), device=s.device)
            out.scatter_reduce_(1, lab[None].expand(len(s), -1), s, reduce="amax", include_self=True)
            return out.cpu().numpy()

        if proto_bf16 is None:
            return responses(f @ proto.T)
        out = responses((f.bfloat16() @ proto_bf16.T).float())
        err = (bf16_dot_error(f.shape[1]) * sq.sqrt().float() * inv).squeeze(1).cpu().numpy() + 1e-6
        top2 = np.partition(out, -2, axis=1)
        redo = np.flatnonzero(top2[:, -1] - top2[:, -2] <= 2 * err)
        if len(redo):
            rows = torch.from_numpy(redo).to(f.device)
            out[redo] = responses(f[rows] @ proto.T, rows)
        return out

    def _s3(self, f: torch.Tensor, total: torch.Tensor, dim: int):
        """The S3 cells of :meth:`_c3`: a function of the product ``f @ proto.T`` (and of the rows it holds)
        giving each cluster's match (Pearson over all ``dim`` columns, clipped at 0; pruned clusters 0), and
        the rows' squared norms and inverse centred norms."""
        active = self.stage3.active
        fsum = f.sum(1, keepdim=True, dtype=torch.float64)
        sq = (f * f).sum(1, keepdim=True, dtype=torch.float64)
        mean = fsum / dim
        inv = (sq - fsum * mean).clamp_(min=0).sqrt_().clamp_(min=1e-12).reciprocal_().float()
        mean_total = mean.float() * total[None]
        inactive = None if active.all() else torch.from_numpy(~active).to(f.device)

        def s3(prod: torch.Tensor, rows=slice(None)) -> torch.Tensor:
            s = prod.sub_(mean_total[rows]).mul_(inv[rows]).clamp_(min=0)
            if inactive is not None:  # deactivated (pruned) clusters do not respond
                s[:, inactive] = 0
            return s

        return s3, sq, inv

    def uses_bf16_top(self) -> bool:
        """Whether ``predict`` takes the top stage's product in bfloat16 (:attr:`bf16_top`). Automatically
        only for a large top stage (digits: 1,110 clusters x 3,200 columns): on terrain's 93 x 1,000 the
        float32 recomputations of near-tied rows cost what the bfloat16 product saves."""
        if self.bf16_top is not None:
            return bool(self.bf16_top)
        if self.net.device.type != "cpu":  # the error bound and the timing are the CPU's: float32 elsewhere
            return False
        size = len(self.stage3.weights) * len(self.net.feature_columns())
        return size >= BF16_MIN_TOP and bf16_matmul_is_faster()

    def _recall(self, x: np.ndarray, batch: int = 256, winners_only: bool = False) -> np.ndarray:
        """C3 responses (N, C) of centred patterns, batch by batch over the active planes' columns only.
        ``winners_only``: only the winning class of each row must be exact (the bfloat16 top stage of
        :meth:`_c3`, if :attr:`bf16_top` allows). The batches run one after the other on torch's intra-op
        threads, as many as the caller set (``torch.set_num_threads``); nothing here changes that setting. The
        batches run on the device of the S/C cells (:meth:`to`)."""
        proto, _, _ = self._prototypes()
        dev = self.net.device
        on = torch.from_numpy(self._prototypes_on()).to(dev)
        use_bf16 = winners_only and self.uses_bf16_top()
        on_bf16 = on.bfloat16() if use_bf16 else None
        total = torch.from_numpy(self._pn_sum[: len(proto)]).to(dev)
        out = np.zeros((len(x), len(self.classes)), np.float32)

        def recall_batch(lo: int) -> None:
            for i, f in self.net.iter_features(x[lo: lo + batch], batch):
                out[lo + i: lo + i + len(f)] = self._c3(f, on, total, proto.shape[1], on_bf16)

        for lo in range(0, len(x), batch):
            recall_batch(lo)
        return out

    def scores(self, patterns: Any) -> np.ndarray:
        """C3 cell responses (N, C) in [0, 1]."""
        x, _ = check_patterns(patterns)
        if self.stage3.size == 0 or len(x) == 0:  # nothing learned yet, or an empty batch
            return np.zeros((len(x), len(self.classes)), np.float32)
        return self._recall(self._prepare(x))

    def predict_proba(self, patterns: Any) -> np.ndarray:
        """C3 responses normalized to sum 1 (uniform where no cell responds)."""
        s = self.scores(patterns).astype(np.float64)
        tot = s.sum(1, keepdims=True)
        return np.where(tot > 0, s / np.where(tot > 0, tot, 1), 1.0 / s.shape[1])

    def predict(self, patterns: Any) -> np.ndarray | int:
        """Class indices (N,) (an int for one (19, 19) pattern); -1 before anything was learned."""
        x, single = check_patterns(patterns)
        if self.stage3.size == 0 or len(x) == 0:  # nothing learned yet (-1), or an empty batch (an empty result)
            out = np.full(len(x), -1, np.int64)
        else:
            out = self._winners(self._recall(self._prepare(x), winners_only=True))
        return int(out[0]) if single else out

    def _winners(self, c3: np.ndarray) -> np.ndarray:
        """MAXNET's surviving class per row of C3 responses. W_m preserves the order of the entries (in
        float64 each update keeps a gap of more than 1e-6 of the best value open), so a row whose best
        entry leads the second by more than that ends with the best entry's node and takes it directly;
        rows nearer a tie run the recurrence (exact ties go to the lowest index). Rows where no C3 cell
        responds get class 0."""
        out = np.argmax(c3, 1).astype(np.int64)
        ok = c3.max(1) > 0
        if c3.shape[1] > 1:
            top2 = np.partition(c3, -2, axis=1)[:, -2:].astype(np.float64)
            ok &= top2[:, 1] - top2[:, 0] <= 1e-6 * top2[:, 1]
        if ok.any():
            out[ok] = maxnet(c3[ok], self.config.maxnet_eta_scale / c3.shape[1], max_iter=1000)
        return out

    # -- online learning -------------------------------------------------------------------------
    def learn(self, pattern: Any, label: Any) -> dict[str, Any]:
        """One step of the online loop. Returns what happened (recognized, trained, created, ...)."""
        x, single = check_patterns(pattern)
        if not single and len(x) != 1:
            raise ValueError(f"learn() takes one pattern of shape (19, 19), got {np.shape(pattern)}")
        y = self.label_index(label)
        xc = self._prepare(x)
        self.presented += 1
        predicted, match, feat = -1, 0.0, None
        if self.stage3.size:
            feat = self.net.features(xc)[0]
            predicted, match = self._recall_one(feat)
            if predicted == y and match >= self.stage3.vigilance:
                return {"recognized": True, "trained": False, "predicted": predicted, "match": match, "created": False}
        self.trained += 1
        plastic = self.config.plastic_patterns < 0 or self.trained <= self.config.plastic_patterns
        rebuilt = self._train_lower(xc[0]) if plastic else False
        if rebuilt or feat is None:
            feat = self.net.features(xc)[0]
        if rebuilt or self.stage3.n != len(feat):
            self._rebuild_top()
        res = self._teach_top(xc[0], feat, y)
        variants = self._teach_variants(xc[0], y) if self.config.augment_shift or self.config.augment_scales else 0
        return {"recognized": False, "trained": True, "predicted": predicted, "match": match, "created": res.created,
                "pruned": res.pruned, "variants": variants, "clusters": self.n_clusters}

    def _recall_one(self, feat: np.ndarray) -> tuple[int, float]:
        """Recall of one feature vector: the MAXNET winner and its C3 response."""
        c3 = self._class_scores(feat[None])
        return int(self._winners(c3)[0]), float(c3[0].max())

    def _teach_variants(self, x: np.ndarray, y: int) -> int:
        """The top stage learns the deformed variants of the centred pattern ``x``, in order, each only if
        the recall test of the pattern itself fails for it (given the variants taught before it). The S3
        matches and the MAXNET winners of all variants come from one batched pass (as in ``predict``);
        only the clusters this loop creates or changes, all of label ``y``, are matched afresh, and a
        variant's winner is recomputed when its class-``y`` response changes. Returns how many were
        taught (variants without on-pixels are skipped)."""
        v = deformed_variants(x, self.config.augment_shift, self.config.augment_scales)
        v = v[v.reshape(len(v), -1).any(1)]
        if not len(v):
            return 0
        cols = self.net.feature_columns()
        compact = self.net.features(v, dtype=np.float32, compact=True)
        feats = np.zeros((len(v), self.net.feature_dim))
        feats[:, cols] = compact
        proto, labels, _ = self._prototypes()
        f = torch.from_numpy(compact)
        s3, _, _ = self._s3(f, torch.from_numpy(self._pn_sum[: len(proto)]), proto.shape[1])
        before = s3(f @ torch.from_numpy(self._prototypes_on()).T).numpy().astype(np.float64)  # (V, clusters before the loop)
        c3 = np.zeros((len(v), len(self.classes)), np.float32)  # the C3 cells: per class, the best S3 match
        for k in np.unique(labels):
            c3[:, k] = before[:, labels == k].max(1)
        winners = self._winners(c3)
        fresh: list[int] = []  # clusters created or changed by the loop (label y; a pruned one is inactive)
        taught: list[int] = []
        for i in range(len(v)):
            match = np.zeros(len(self.stage3.weights))
            match[: before.shape[1]] = before[i]
            if fresh:
                idx = np.asarray(fresh)
                match[idx] = np.where(self.stage3.active[idx], self._cached_match(feats[i], idx), 0.0)
                own = self.stage3.active & (self.stage3.labels == y)
                new_y = np.float32(match[own].max() if own.any() else 0.0)
                if new_y != c3[i, y]:
                    c3[i, y] = new_y
                    winners[i] = self._winners(c3[i: i + 1])[0]
            if winners[i] == y and float(c3[i].max()) >= self.stage3.vigilance:
                continue
            res = self._teach_top(v[i], feats[i], y, match_fn=lambda p, idx, m=match: m[idx], store=False)
            fresh += [res.index] if res.pruned is None else [res.index, res.pruned]
            taught.append(i)
        self.bank = np.concatenate([self.bank, v[taught]])
        return len(taught)

    def _teach_top(self, xc: np.ndarray, feat: np.ndarray, y: int, match_fn=None, store: bool = True):
        """The labelled top stage learns one centred pattern (Steps 5-7); the pattern joins the bank
        (``store=False``: the caller appends it, in order). ``match_fn`` as for :meth:`Stage.present`
        (default: the cached prototypes, once built)."""
        if store:
            self.bank = np.concatenate([self.bank, xc[None]])
        if match_fn is None and self._proto is not None:
            match_fn = self._cached_match
        res = self.stage3.present(feat, label=y, match_fn=match_fn)
        self.assign = np.append(self.assign, res.index)
        if res.pruned is not None:
            self.assign[self.assign == res.pruned] = res.index
        self._refresh_rows([res.index])
        return res

    def _train_lower(self, x: np.ndarray) -> bool:
        """SOS stages 1 and 2 learn from one centred pattern; the S1/S2 planes follow. True if anything changed."""
        feats1 = decompose_input(x, self.config.seed_cell)
        if len(feats1) == 0:
            return False
        for f in feats1:
            self.stage1.present(f)
        self._grow_stage2_inputs()
        self._set_kernels()
        c1 = self.net.c1(x[None])[0].cpu().numpy()
        for f in decompose_c1(c1, self.config.window2):
            self.stage2.present(f)
        self._set_kernels()
        return True

    def _grow_stage2_inputs(self) -> None:
        k2 = self.config.window2 ** 2
        p1 = len(self.stage1.weights)
        old = self.stage2.n // k2 if k2 else 0
        if p1 > old:
            w = self.stage2.weights.reshape(len(self.stage2.weights), old, k2)
            self.stage2.weights = np.concatenate([w, np.zeros((len(w), p1 - old, k2))], 1).reshape(len(w), p1 * k2)
            self.stage2.n = p1 * k2

    def _set_kernels(self) -> None:
        self.net.set_kernels(self.stage1.weights, self.stage1.active, self.stage2.weights, self.stage2.active)

    def _rebuild_top(self) -> None:
        """Recompute every top-stage cluster (the mean C2 response of its members) after the lower stages changed."""
        feats = self.net.features(self.bank[: len(self.assign)])
        n = len(self.stage3.weights)
        w = np.zeros((n, feats.shape[1]))
        if len(self.assign):
            np.add.at(w, self.assign, feats)
            cnt = np.bincount(self.assign, minlength=n)
            w[cnt > 0] /= cnt[cnt > 0, None]
        self.stage3.weights = w
        self.stage3.n = feats.shape[1]
        self._proto = None

    def fit_online(self, patterns: Any, labels: Sequence[Any]) -> list[dict[str, Any]]:
        """Present patterns one by one, in the given order (Section IV-B's random online presentation)."""
        x, _ = check_patterns(patterns)
        if len(labels) != len(x):
            raise ValueError(f"{len(x)} patterns but {len(labels)} labels")
        return [self.learn(x[i], labels[i]) for i in range(len(x))]

    # -- persistence -----------------------------------------------------------------------------
    def tensors(self) -> dict[str, torch.Tensor]:
        out = {}
        for name, st in (("stage1", self.stage1), ("stage2", self.stage2), ("stage3", self.stage3)):
            for k, v in st.state().items():
                if name == "stage3" and k == "weights":
                    continue  # the top clusters are the mean C2 responses of their stored members: rebuilt on load
                v = np.asarray(v)
                out[f"{name}.{k}"] = torch.from_numpy(np.ascontiguousarray(v.astype(np.uint8) if v.dtype == bool else v))
        out["bank.patterns"] = torch.from_numpy(self.bank.astype(np.uint8))
        out["bank.assign"] = torch.from_numpy(self.assign.astype(np.int64))
        return out

    def checkpoint_config(self) -> dict[str, Any]:
        return {"classes": self.classes, "agent": asdict(self.config), "seed": self.seed,
                "presented": self.presented, "trained": self.trained,
                "stage_inputs": [self.stage1.n, self.stage2.n, self.stage3.n]}

    def save(self, directory: str | Path, *, experiment: str = "fss_cnn", metrics: dict | None = None,
             extra_meta: dict | None = None) -> Path:
        from irobotics.checkpoint import save_checkpoint

        return save_checkpoint(directory, self.tensors(), self.checkpoint_config(), kind=KIND, experiment=experiment,
                               step=self.presented, metrics=metrics, extra_meta=extra_meta)

    @classmethod
    def from_checkpoint(cls, ckpt) -> "FSSCNNClassifier":
        cfg = ckpt.config
        obj = cls(cfg["classes"], cfg["agent"], seed=int(cfg.get("seed", 0)) + int(cfg.get("presented", 0)))
        t = {k: v.numpy() for k, v in ckpt.tensors.items()}
        t["stage3.weights"] = np.zeros((len(t["stage3.counts"]), int(cfg["stage_inputs"][2])))
        for i, (name, st) in enumerate((("stage1", obj.stage1), ("stage2", obj.stage2), ("stage3", obj.stage3))):
            st.n = int(cfg["stage_inputs"][i])
            st.load_state({k: t[f"{name}.{k}"] for k in ("weights", "counts", "pr", "active", "labels")})
        obj.bank = t["bank.patterns"].astype(bool).reshape(-1, SIZE, SIZE)
        obj.assign = t["bank.assign"].astype(np.int64)
        if len(obj.assign) != len(obj.bank) or (len(obj.assign) and obj.assign.max() >= len(obj.stage3.weights)):
            raise ValueError("bank.assign does not fit the stored patterns and top-stage clusters")
        obj.presented, obj.trained = int(cfg.get("presented", 0)), int(cfg.get("trained", 0))
        obj._set_kernels()
        obj._rebuild_top()
        return obj

    @classmethod
    def load(cls, path: str | Path) -> "FSSCNNClassifier":
        from irobotics.agents.loading import load_checkpoint

        obj = load_checkpoint(path)
        if not isinstance(obj, cls):
            raise ValueError(f"{path} holds a {type(obj).__name__}, not an FSS-CNN classifier")
        return obj
