"""The CNN of the FSS-CNN: S-cell / C-cell stages whose planes are the SOS's clustered features
(Hwang and Hwang 2019, Section II, last paragraphs, and Section III, "Another part of FSS-CNN").

* Stage 1: S1 has one plane per stage-1 cluster (seed-cell-sized ``k x k`` features of the input);
  C1 max-pools 3x3 with stride 2 (19x19 -> 10x10).
* Stage 2: S2 has one plane per stage-2 cluster (``3 x 3 x K1`` windows of the C1 planes); C2 max-pools
  3x3 with stride 2 (10x10 -> 5x5).
* Stage 3 (top): one S3 cell per stage-3 cluster (a labelled prototype of the network's response to
  the whole pattern: the C1 planes, optionally the C2 planes and each plane's maximum over the whole
  retina, see :meth:`FSSNet.features`) and one C3 cell per class, the maximum of its S3 cells;
  MAXNET (Section II) picks the answer. S3 responses are the match score of
  :func:`irobotics.agents.fss_cnn.sos.match_score` (centred cosine, clipped at 0).

S-cell response (Fukushima's neocognitron form): ``s = max(0, cos(w, patch) - theta) / (1 - theta)``,
where ``cos`` is the cosine between the plane's kernel and the input patch under it (the patch norm
plays the role of the inhibitory V-cell), and ``theta`` is the S-cell threshold of the stage.

"Trained with the SOS as teacher": each S-plane's kernel is its clustered feature, presented to the
plane's seed cell; with one-shot reinforcement the seed cell's input weights become the feature (the
limit of the neocognitron's supervised reinforcement rule), and the shared weights copy it to the
whole plane. The planes therefore grow exactly as the SOS adds clusters; a pruned cluster's plane
outputs zero (its kernel is zeroed), so plane indices stay stable; it is not computed at all (its
zeros are implied, see :meth:`FSSNet.feature_columns`).

The decomposition of Step 4 (seed-cell-sized windows around the pattern's pixels, each centred by the
geometric-mean method) lives here too (:func:`decompose_input`, :func:`decompose_c1`) because it reads
the same maps the S-cells do.
"""

from __future__ import annotations

import cv2
import numpy as np
import torch
import torch.nn.functional as F

from irobotics.agents.fss_cnn.sos import geometric_mean_center, shift_zero

SIZE = 19


def center_patterns(x: np.ndarray) -> np.ndarray:
    """Geometric-mean centring of whole (N, 19, 19) patterns (integer shift of the on-pixel centroid to (9, 9))."""
    x = np.asarray(x, bool)
    n = x.reshape(len(x), -1).sum(1)
    yy, xx = np.mgrid[0:SIZE, 0:SIZE]
    with np.errstate(invalid="ignore", divide="ignore"):
        cy = (x * yy).reshape(len(x), -1).sum(1) / n
        cx = (x * xx).reshape(len(x), -1).sum(1) / n
    # the shift of every pattern at once (np.round rounds halves to even, like round()); an empty pattern stays empty
    dy = np.where(n > 0, np.round((SIZE - 1) / 2 - np.nan_to_num(cy)), 0).astype(np.int64)
    dx = np.where(n > 0, np.round((SIZE - 1) / 2 - np.nan_to_num(cx)), 0).astype(np.int64)
    padded = np.pad(x, ((0, 0), (SIZE, SIZE), (SIZE, SIZE)))  # zeros come in where a pattern shifts away
    rows = (SIZE - dy)[:, None] + np.arange(SIZE)
    cols = (SIZE - dx)[:, None] + np.arange(SIZE)
    return padded[np.arange(len(x))[:, None, None], rows[:, :, None], cols[:, None, :]]


def deformed_variants(x: np.ndarray, max_shift: int = 1, scales=()) -> np.ndarray:
    """The sensor's own deformations of one (19, 19) pattern, for the training phase to teach the top stage:
    every shift by up to ``max_shift`` pixels in each axis (zeros come in) and every scaling in ``scales``
    about the retina's centre (nearest pixel). Not in the paper: its CNN gets such tolerance from training;
    here they are the deformation model of the generator (shift, focal-length scale). Returns (V, 19, 19)
    bool without the pattern itself (V = (2 max_shift + 1)^2 - 1 + len(scales))."""
    x = np.asarray(x, bool)
    out = [shift_zero(x, dy, dx) for dy in range(-max_shift, max_shift + 1) for dx in range(-max_shift, max_shift + 1) if dy or dx]
    c = (SIZE - 1) / 2
    for z in scales:
        m = np.array([[z, 0, c * (1 - z)], [0, z, c * (1 - z)]], np.float32)
        out.append(cv2.warpAffine(x.astype(np.uint8), m, (SIZE, SIZE), flags=cv2.INTER_NEAREST).astype(bool))
    return np.asarray(out, bool).reshape(-1, SIZE, SIZE)


def decompose_input(x: np.ndarray, k: int, min_pixels: int = 3) -> np.ndarray:
    """Step 4 for stage 1: ``k x k`` windows around every other on-pixel of one (19, 19) pattern, each
    recentred by its geometric mean; duplicates removed. Returns (F, k*k) float."""
    r = k // 2
    pad = np.pad(np.asarray(x, bool), r)
    ys, xs = np.nonzero(x)
    keep = ((ys + xs) % 2) == 0
    feats = []
    for y, xx in zip(ys[keep], xs[keep]):
        win = pad[y: y + k, xx: xx + k]
        if win.sum() < min_pixels:
            continue
        feats.append(geometric_mean_center(win).reshape(-1))
    if not feats:
        return np.zeros((0, k * k))
    return np.unique(np.asarray(feats, np.float64), axis=0)


def decompose_c1(c1: np.ndarray, k: int = 3, min_activity: float = 0.05) -> np.ndarray:
    """Step 4 for stage 2: ``k x k x K1`` windows of the C1 planes (K1, H, W) at the local maxima of the
    summed activity (the windows are thus centred on their feature). Returns (F, K1*k*k)."""
    c1 = torch.as_tensor(c1, dtype=torch.float64)
    tot = c1.sum(0, keepdim=True)[None]
    peaks = (tot == F.max_pool2d(tot, 3, 1, 1)) & (tot > min_activity * max(float(tot.max()), 1e-12))
    r = k // 2
    pad = F.pad(c1, (r, r, r, r))
    out = [pad[:, y: y + k, x: x + k].reshape(-1).numpy() for y, x in torch.nonzero(peaks[0, 0]).tolist()]
    if not out:
        return np.zeros((0, c1.shape[0] * k * k))
    return np.asarray(out)


def cosines(x: torch.Tensor, kernels: torch.Tensor) -> torch.Tensor:
    """Cosine between each kernel (P, C, k, k) and the input patch (B, C, H, W) under every position
    (zero padding). Written as one matrix product of the unfolded patches, whose (B, H, W, P) result is
    the channels-last layout that ``max_pool2d`` pools fastest: cosines and pooling together ~3x faster
    than ``conv2d`` and pooling in NCHW (measured on 256 patterns x 32 planes, 2 CPU threads)."""
    b, _, h, w = x.shape
    p, k = kernels.shape[0], kernels.shape[-1]
    u = F.unfold(x, k, padding=k // 2)  # (B, C*k*k, H*W)
    patch_norm = F.conv2d(x * x, torch.ones(1, x.shape[1], k, k, dtype=x.dtype, device=x.device), padding=k // 2).sqrt_().add_(1e-9)
    unit = kernels.reshape(p, -1) / kernels.reshape(p, -1).norm(dim=1, keepdim=True).clamp_min(1e-12)
    cos = torch.matmul(u.transpose(1, 2), unit.T).div_(patch_norm.view(b, h * w, 1))
    return cos.view(b, h, w, p).permute(0, 3, 1, 2)


def threshold(r: torch.Tensor, theta: float) -> torch.Tensor:
    """The S-cell response ``max(0, r - theta) / (1 - theta)`` of cosines ``r``, in place."""
    return r.sub_(theta).clamp_(min=0.0).mul_(1.0 / (1.0 - theta))


def s_and_c_cells(x: torch.Tensor, kernels: torch.Tensor, theta: float, whole_retina: bool = False):
    """C-cell planes of the S-cells ``threshold(cosines(x, kernels), theta)`` (and, if asked, each S-plane's
    maximum over the whole retina, else None). The threshold is monotone, so it is applied after the pooling:
    the same numbers, bit for bit, as pooling the S-planes, with the elementwise work on 4x fewer values."""
    r = cosines(x, kernels)
    g = threshold(r.amax((2, 3)), theta) if whole_retina else None
    return threshold(c_cells(r), theta), g


def c_cells(s: torch.Tensor) -> torch.Tensor:
    """C-cell planes: 3x3 max pooling with stride 2 and padding 1 (10x10 from 19x19, 5x5 from 10x10)."""
    return F.max_pool2d(s, 3, 2, 1)


class FSSNet:
    """The S/C-cell stages as plain tensors (no autograd: the SOS is the only teacher), on :attr:`device`
    (:meth:`to`; the CPU by default): the patterns are moved there, :meth:`features` hands back NumPy."""

    def __init__(self, seed_cell: int = 5, window2: int = 3, theta1: float = 0.7, theta2: float = 0.5, c2_weight: float = 0.5,
                 global_weight: float = 0.0, c1_weight: float = 1.0):
        self.seed_cell, self.window2, self.theta1, self.theta2 = seed_cell, window2, theta1, theta2
        self.c1_weight, self.c2_weight, self.global_weight = c1_weight, c2_weight, global_weight
        self.device = torch.device("cpu")
        self.k1 = torch.zeros(0, 1, seed_cell, seed_cell, dtype=torch.float32)
        self.k2 = torch.zeros(0, 0, window2, window2, dtype=torch.float32)
        self.on1 = self.on2 = np.zeros(0, np.int64)
        self._k1_on, self._k2_on = self.k1, self.k2
        self._cols = self._column_index()

    def set_kernels(self, w1: np.ndarray, active1: np.ndarray, w2: np.ndarray, active2: np.ndarray) -> None:
        """Planes from the stage-1 and stage-2 clusters (inactive, i.e. pruned, clusters give zero planes)."""
        k = self.seed_cell
        w1 = np.asarray(w1, np.float32).reshape(-1, 1, k, k) * np.asarray(active1, np.float32)[:, None, None, None]
        p1 = w1.shape[0]
        w2 = np.asarray(w2, np.float32).reshape(-1, p1, self.window2, self.window2) if len(w2) else np.zeros((0, p1, self.window2, self.window2), np.float32)
        w2 = w2 * np.asarray(active2, np.float32)[:, None, None, None]
        k1, k2 = torch.from_numpy(np.ascontiguousarray(w1)), torch.from_numpy(np.ascontiguousarray(w2))
        # the active planes only: a pruned plane's responses are exactly 0, so the feature vector is computed
        # over these and the zeros are implied (``features(..., compact=True)``, ``feature_columns``)
        self.on1 = np.flatnonzero(np.asarray(active1, bool)[:p1])
        self.on2 = np.flatnonzero(np.asarray(active2, bool)[: len(w2)])
        k1_on = k1[torch.from_numpy(self.on1)].contiguous()
        k2_on = k2[torch.from_numpy(self.on2)][:, torch.from_numpy(self.on1)].contiguous()
        self.k1, self.k2, self._k1_on, self._k2_on = (t.to(self.device) for t in (k1, k2, k1_on, k2_on))
        self._cols = self._column_index()

    def to(self, device) -> "FSSNet":
        """Compute the S/C cells on ``device`` (a ``torch.device`` or its name)."""
        self.device = torch.device(device)
        self.k1, self.k2, self._k1_on, self._k2_on = (t.to(self.device) for t in (self.k1, self.k2, self._k1_on, self._k2_on))
        return self

    @property
    def feature_dim(self) -> int:
        k1, k2 = int(self.k1.shape[0]), int(self.k2.shape[0])
        return (k1 * 100 if self.c1_weight > 0 else 0) + (k2 * 25 if self.c2_weight > 0 else 0) + ((k1 + k2) if self.global_weight > 0 else 0)

    def c1(self, x: np.ndarray | torch.Tensor) -> torch.Tensor:
        x = torch.as_tensor(np.asarray(x, np.float32))[:, None].to(self.device)
        if self.k1.shape[0] == 0:
            return torch.zeros(x.shape[0], 0, 10, 10, device=self.device)
        return s_and_c_cells(x, self.k1, self.theta1)[0]

    def c2(self, c1: torch.Tensor) -> torch.Tensor:
        if self.k2.shape[0] == 0 or c1.shape[1] == 0:
            return torch.zeros(c1.shape[0], self.k2.shape[0], 5, 5, device=c1.device)
        return s_and_c_cells(c1, self.k2, self.theta2)[0]

    def feature_columns(self) -> np.ndarray:
        """Where the columns of ``features(..., compact=True)`` sit in the full feature vector."""
        return self._cols

    def _column_index(self) -> np.ndarray:
        k1, k2 = int(self.k1.shape[0]), int(self.k2.shape[0])
        cols, offset = [], 0
        if self.c1_weight > 0:
            cols.append((self.on1[:, None] * 100 + np.arange(100)).reshape(-1))
            offset += k1 * 100
        if self.c2_weight > 0:
            cols.append(offset + (self.on2[:, None] * 25 + np.arange(25)).reshape(-1))
            offset += k2 * 25
        if self.global_weight > 0:
            cols.append(offset + np.concatenate([self.on1, k1 + self.on2]))
        return np.concatenate(cols).astype(np.int64) if cols else np.zeros(0, np.int64)

    def iter_features(self, x: np.ndarray, batch: int = 256):
        """(start, float32 tensor on :attr:`device`) per batch of :meth:`features` with ``compact=True``."""
        def unit(v, w):
            return w * v / v.norm(dim=1, keepdim=True).clamp_min(1e-9)

        n_cols = len(self.feature_columns())
        with torch.no_grad():
            for i in range(0, len(x), batch):
                xb = torch.as_tensor(np.asarray(x[i: i + batch], np.float32))[:, None].to(self.device)
                if len(self.on1) == 0:
                    yield i, torch.zeros(len(xb), n_cols, device=self.device)
                    continue
                whole = self.global_weight > 0
                c1, g1 = s_and_c_cells(xb, self._k1_on, self.theta1, whole)
                if len(self.on2) and (self.c2_weight > 0 or whole):
                    c2, g2 = s_and_c_cells(c1, self._k2_on, self.theta2, whole)
                    c2 = c2.flatten(1)
                else:
                    c2, g2 = torch.zeros(len(xb), 0, device=self.device), torch.zeros(len(xb), 0, device=self.device) if whole else None
                g = torch.cat([g1, g2], 1) if whole else None
                parts = [unit(v, w) for v, w in ((c1.flatten(1), self.c1_weight), (c2, self.c2_weight), (g, self.global_weight)) if w > 0]
                yield i, torch.cat(parts, 1)

    def features(self, x: np.ndarray, batch: int = 256, dtype=np.float64, compact: bool = False) -> np.ndarray:
        """What the top stage sees, each part of a pattern's vector scaled to its own norm: the C1
        responses (K1*100, norm ``c1_weight``), the C2 responses (K2*25, norm ``c2_weight``) and the
        C-cells of the whole retina, i.e. each S1 and S2 plane's maximum over all positions
        (K1 + K2, norm ``global_weight``: which features are present, wherever they are). Parts of weight
        0 are left out. Only the active planes are computed; ``compact=True`` returns just their columns
        (:meth:`feature_columns`), otherwise the pruned planes' zeros are filled in. Batches of 256 keep
        the S-planes in cache (2-2.7x faster than 4096 on the CPU)."""
        cols = self.feature_columns()
        out = np.zeros((len(x), len(cols) if compact else self.feature_dim), dtype)
        for i, f in self.iter_features(x, batch):
            f = f.cpu().numpy()
            if compact:
                out[i: i + len(f)] = f
            else:
                out[i: i + len(f), cols] = f
        return out
