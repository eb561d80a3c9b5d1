"""ORB-SLAM's search by projection (Mur-Artal and Tardos 2017, Section V-B: the reference's map points projected
with the predicted pose are matched to the frame's keypoints near their projection), compiled with numba: the
tracking runs it once or twice per frame. :meth:`irobotics.mapping.frontend.RGBDSlam.match_projection` calls it;
``tests/test_mapping_frontend.py`` checks it against the numpy/SciPy formulation it replaces.

For each projected point: the keypoints within ``radius`` px (Euclidean), the smallest Hamming distance
(ties: the lower keypoint index) and the second smallest; kept when under ``max_dist`` and under ``ratio`` times
the second. Each keypoint then keeps the closest point in descriptor space (ties: the lower point index).
"""

from __future__ import annotations

import numpy as np
from numba import njit

POPCOUNT = np.array([bin(i).count("1") for i in range(256)], dtype=np.int32)


@njit(cache=True)
def search_by_projection(uv: np.ndarray, ref_desc: np.ndarray, kps: np.ndarray, desc: np.ndarray, radius: float,
                         max_dist: int, ratio: float, width: int, height: int, popcount: np.ndarray):
    """``uv`` (M, 2) projections with descriptors ``ref_desc`` (M, 32); keypoints ``kps`` (N, 2) with ``desc``
    (N, 32). Returns (keypoint indices, point indices) of the matches, in increasing keypoint index."""
    M, N = uv.shape[0], kps.shape[0]
    cell = max(radius, 1.0)
    gw = int(width / cell) + 2
    gh = int(height / cell) + 2
    # keypoints bucketed by grid cell (counting sort; inside a cell in increasing index)
    cx = np.empty(N, np.int64)
    counts = np.zeros(gw * gh + 1, np.int64)
    for i in range(N):
        gx = min(max(int(kps[i, 0] / cell), 0), gw - 1)
        gy = min(max(int(kps[i, 1] / cell), 0), gh - 1)
        cx[i] = gy * gw + gx
        counts[cx[i] + 1] += 1
    for c in range(gw * gh):
        counts[c + 1] += counts[c]
    order = np.empty(N, np.int64)
    fill = counts.copy()
    for i in range(N):
        order[fill[cx[i]]] = i
        fill[cx[i]] += 1
    r2 = radius * radius
    best_d = np.full(M, 1 << 30, np.int64)
    best_i = np.full(M, -1, np.int64)
    nb = int(np.ceil(radius / cell))
    for p in range(M):
        u, v = uv[p, 0], uv[p, 1]
        gx0, gy0 = int(u / cell), int(v / cell)
        d1, d2, i1 = 1 << 30, 1 << 30, -1
        for gy in range(max(gy0 - nb, 0), min(gy0 + nb, gh - 1) + 1):
            for gx in range(max(gx0 - nb, 0), min(gx0 + nb, gw - 1) + 1):
                c = gy * gw + gx
                for q in range(counts[c], counts[c + 1]):
                    i = order[q]
                    du, dv = np.float64(kps[i, 0]) - u, np.float64(kps[i, 1]) - v
                    if du * du + dv * dv > r2:
                        continue
                    d = 0
                    for b in range(ref_desc.shape[1]):
                        d += popcount[ref_desc[p, b] ^ desc[i, b]]
                    if d < d1 or (d == d1 and i < i1):
                        d2 = d1
                        d1, i1 = d, i
                    elif d < d2:
                        d2 = d
        if i1 >= 0 and d1 < max_dist and d1 < ratio * d2:
            best_d[p], best_i[p] = d1, i1
    # one point per keypoint: the closest in descriptor space, ties to the lower point index
    kp_d = np.full(N, 1 << 30, np.int64)
    kp_p = np.full(N, -1, np.int64)
    for p in range(M):
        i = best_i[p]
        if i >= 0 and best_d[p] < kp_d[i]:
            kp_d[i], kp_p[i] = best_d[p], p
    n = 0
    for i in range(N):
        if kp_p[i] >= 0:
            n += 1
    ci = np.empty(n, np.int64)
    pi = np.empty(n, np.int64)
    n = 0
    for i in range(N):
        if kp_p[i] >= 0:
            ci[n], pi[n] = i, kp_p[i]
            n += 1
    return ci, pi
