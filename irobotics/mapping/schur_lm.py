"""Levenberg-Marquardt for the stereo bundle adjustment of :mod:`irobotics.mapping.bundle_adjustment` with the map
points eliminated by the Schur complement (Triggs et al., *Bundle Adjustment -- A Modern Synthesis*, 2000,
Section 6.1; the reduced camera system of ORB-SLAM2's g2o solver), its loops compiled with numba.

The cost is the one GTSAM minimizes with ``GenericStereoFactor3D`` under a Huber noise model: per observation o of
point P_j in keyframe k, the whitened error ``r_o = (pi(T_k^-1 P_j) - m_o) / sigma`` of the virtual stereo
projection ``pi(x, y, z) = (f_x x / z + c_x, f_x (x - b) / z + c_x, f_y y / z + c_y)`` (u_L, u_R, v), and
``sum_o rho(|r_o|)`` with Huber's rho on the norm of the 3-vector (GTSAM's block reweighting). Poses are T_world_cam
updated on the right, ``T <- T Exp(xi)``, xi = (omega, v) as GTSAM's Pose3; Gauss-Newton normal equations with the
iteratively reweighted Huber weights, damping ``lambda I`` (GTSAM's default, lambda from 1e-5), lambda / 10 after a
step that lowers the cost and x 10 (retrying) after one that does not; stop after ``iterations`` accepted steps or a
decrease under 1e-5 (relative or absolute), GTSAM's defaults.

Written by hand because the measured speed needs it: on the SLAM front end's local BA it is many times faster
than GTSAM's sparse LM through its Python wrapper (``benchmarks/ogm_speed.py``), and it reaches the same minimum
(tests/test_mapping_ba.py checks it against GTSAM on the same problems). :func:`union_tracks` is the map points'
union-find of :meth:`.bundle_adjustment.LocalBundleAdjuster.optimize`, compiled.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def union_tracks(u: np.ndarray, v: np.ndarray, node_kf: np.ndarray, n_kf: int) -> np.ndarray:
    """Join matched features (nodes) into tracks, match by match in order; a join that would put two features of
    one keyframe into a track is refused. ``u``, ``v``: node ids of the matched pairs; ``node_kf``: each node's
    keyframe slot (0..n_kf-1). Returns each node's root."""
    n = node_kf.shape[0]
    words = (n_kf + 63) // 64
    parent = np.arange(n)
    mask = np.zeros((n, words), np.uint64)
    for i in range(n):
        mask[i, node_kf[i] // 64] = np.uint64(1) << np.uint64(node_kf[i] % 64)
    for m in range(u.shape[0]):
        ra = u[m]
        while parent[ra] != ra:
            ra = parent[ra]
        x = u[m]
        while parent[x] != ra:
            nx = parent[x]
            parent[x] = ra
            x = nx
        rb = v[m]
        while parent[rb] != rb:
            rb = parent[rb]
        x = v[m]
        while parent[x] != rb:
            nx = parent[x]
            parent[x] = rb
            x = nx
        if ra == rb:
            continue
        clash = False
        for w in range(words):
            if mask[ra, w] & mask[rb, w]:
                clash = True
                break
        if clash:
            continue
        parent[ra] = rb
        for w in range(words):
            mask[rb, w] |= mask[ra, w]
    roots = np.empty(n, np.int64)
    for i in range(n):
        r = i
        while parent[r] != r:
            r = parent[r]
        roots[i] = r
    return roots


@njit(cache=True)
def _errors(R, t, P, cam, pt, meas, intr):
    """Whitened errors (N, 3), camera points (N, 3); ``ok`` False behind the camera."""
    fx, fy, cx, cy, b, sigma = intr[0], intr[1], intr[2], intr[3], intr[4], intr[5]
    N = cam.shape[0]
    e = np.empty((N, 3))
    pc = np.empty((N, 3))
    ok = True
    for o in range(N):
        k, j = cam[o], pt[o]
        d0, d1, d2 = P[j, 0] - t[k, 0], P[j, 1] - t[k, 1], P[j, 2] - t[k, 2]
        x = R[k, 0, 0] * d0 + R[k, 1, 0] * d1 + R[k, 2, 0] * d2
        y = R[k, 0, 1] * d0 + R[k, 1, 1] * d1 + R[k, 2, 1] * d2
        z = R[k, 0, 2] * d0 + R[k, 1, 2] * d1 + R[k, 2, 2] * d2
        pc[o, 0], pc[o, 1], pc[o, 2] = x, y, z
        if z <= 1e-9:
            ok = False
            z = 1.0
        u = fx * x / z + cx
        e[o, 0] = (u - meas[o, 0]) / sigma
        e[o, 1] = (u - fx * b / z - meas[o, 1]) / sigma
        e[o, 2] = (fy * y / z + cy - meas[o, 2]) / sigma
    return e, pc, ok


@njit(cache=True)
def _cost(R, t, P, cam, pt, meas, intr, huber):
    e, _, ok = _errors(R, t, P, cam, pt, meas, intr)
    if not ok:
        return np.inf
    c = 0.0
    for o in range(e.shape[0]):
        n = np.sqrt(e[o, 0] ** 2 + e[o, 1] ** 2 + e[o, 2] ** 2)
        c += 0.5 * n * n if n <= huber else huber * n - 0.5 * huber * huber
    return c


@njit(cache=True)
def _normal_equations(R, t, P, cam, pt, meas, intr, huber, n_free, n_pts):
    """Huber-weighted Gauss-Newton blocks: U (F, 6, 6), bc (F, 6) of the free keyframes, V (n, 3, 3), bp (n, 3) of
    the points, W (N, 6, 3) of each observation (zero for fixed keyframes)."""
    fx, fy, b, sigma = intr[0], intr[1], intr[4], intr[5]
    e, pc, _ = _errors(R, t, P, cam, pt, meas, intr)
    N = cam.shape[0]
    U = np.zeros((n_free, 6, 6))
    bc = np.zeros((n_free, 6))
    V = np.zeros((n_pts, 3, 3))
    bp = np.zeros((n_pts, 3))
    W = np.zeros((N, 6, 3))
    Jproj = np.zeros((3, 3))
    Jc = np.zeros((3, 6))
    Jp = np.zeros((3, 3))
    for o in range(N):
        k, j = cam[o], pt[o]
        nrm = np.sqrt(e[o, 0] ** 2 + e[o, 1] ** 2 + e[o, 2] ** 2)
        w = 1.0 if nrm <= huber else huber / nrm
        x, y, z = pc[o, 0], pc[o, 1], pc[o, 2]
        iz = 1.0 / z
        iz2 = iz * iz
        Jproj[0, 0], Jproj[0, 1], Jproj[0, 2] = fx * iz / sigma, 0.0, -fx * x * iz2 / sigma
        Jproj[1, 0], Jproj[1, 1], Jproj[1, 2] = fx * iz / sigma, 0.0, -fx * (x - b) * iz2 / sigma
        Jproj[2, 0], Jproj[2, 1], Jproj[2, 2] = 0.0, fy * iz / sigma, -fy * y * iz2 / sigma
        for r in range(3):
            a0, a1, a2 = Jproj[r, 0], Jproj[r, 1], Jproj[r, 2]
            for c in range(3):  # d pc / d P = R^T
                Jp[r, c] = a0 * R[k, c, 0] + a1 * R[k, c, 1] + a2 * R[k, c, 2]
            # d pc / d omega = [pc]x ; d pc / d v = -I
            Jc[r, 0] = a1 * z - a2 * y
            Jc[r, 1] = a2 * x - a0 * z
            Jc[r, 2] = a0 * y - a1 * x
            Jc[r, 3], Jc[r, 4], Jc[r, 5] = -a0, -a1, -a2
        for c in range(3):
            g = 0.0
            for r in range(3):
                g += Jp[r, c] * e[o, r]
            bp[j, c] += w * g
            for c2 in range(3):
                s = 0.0
                for r in range(3):
                    s += Jp[r, c] * Jp[r, c2]
                V[j, c, c2] += w * s
        if k < n_free:
            for c in range(6):
                g = 0.0
                for r in range(3):
                    g += Jc[r, c] * e[o, r]
                bc[k, c] += w * g
                for c2 in range(6):
                    s = 0.0
                    for r in range(3):
                        s += Jc[r, c] * Jc[r, c2]
                    U[k, c, c2] += w * s
                for c2 in range(3):
                    s = 0.0
                    for r in range(3):
                        s += Jc[r, c] * Jp[r, c2]
                    W[o, c, c2] = w * s
    return U, bc, V, bp, W


@njit(cache=True)
def _inv3(A, lam):
    a, b, c = A[0, 0] + lam, A[0, 1], A[0, 2]
    d, e, f = A[1, 0], A[1, 1] + lam, A[1, 2]
    g, h, i = A[2, 0], A[2, 1], A[2, 2] + lam
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    out = np.empty((3, 3))
    out[0, 0], out[0, 1], out[0, 2] = (e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det
    out[1, 0], out[1, 1], out[1, 2] = (f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det
    out[2, 0], out[2, 1], out[2, 2] = (d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det
    return out, det


@njit(cache=True)
def _reduced_system(U, bc, V, bp, W, cam, pt, pair_a, pair_b, lam, n_free):
    """The damped reduced camera system S dc = -g and the points' damped inverse blocks."""
    n_pts = V.shape[0]
    F = n_free
    Vinv = np.empty((n_pts, 3, 3))
    for j in range(n_pts):
        Vinv[j], det = _inv3(V[j], lam)
        if not np.isfinite(det) or abs(det) < 1e-300:
            return np.zeros((0, 0)), np.zeros(0), Vinv, False
    S = np.zeros((6 * F, 6 * F))
    g = np.zeros(6 * F)
    for k in range(F):
        for a in range(6):
            g[6 * k + a] = bc[k, a]
            for c in range(6):
                S[6 * k + a, 6 * k + c] = U[k, a, c]
            S[6 * k + a, 6 * k + a] += lam
    N = cam.shape[0]
    Y = np.zeros((N, 6, 3))
    for o in range(N):
        if cam[o] >= F:
            continue
        j = pt[o]
        for a in range(6):
            for c in range(3):
                Y[o, a, c] = W[o, a, 0] * Vinv[j, 0, c] + W[o, a, 1] * Vinv[j, 1, c] + W[o, a, 2] * Vinv[j, 2, c]
        k = cam[o]
        for a in range(6):
            g[6 * k + a] -= Y[o, a, 0] * bp[j, 0] + Y[o, a, 1] * bp[j, 1] + Y[o, a, 2] * bp[j, 2]
    for q in range(pair_a.shape[0]):
        oa, ob = pair_a[q], pair_b[q]
        ka, kb = cam[oa], cam[ob]
        for a in range(6):
            for c in range(6):
                S[6 * ka + a, 6 * kb + c] -= Y[oa, a, 0] * W[ob, c, 0] + Y[oa, a, 1] * W[ob, c, 1] + Y[oa, a, 2] * W[ob, c, 2]
    return S, g, Vinv, True


@njit(cache=True)
def _back_substitute(dc, W, Vinv, bp, cam, pt, n_free):
    n_pts = bp.shape[0]
    rhs = bp.copy()
    for o in range(cam.shape[0]):
        k = cam[o]
        if k >= n_free:
            continue
        j = pt[o]
        for c in range(3):
            s = 0.0
            for a in range(6):
                s += W[o, a, c] * dc[6 * k + a]
            rhs[j, c] += s
    dp = np.empty((n_pts, 3))
    for j in range(n_pts):
        for c in range(3):
            dp[j, c] = -(Vinv[j, c, 0] * rhs[j, 0] + Vinv[j, c, 1] * rhs[j, 1] + Vinv[j, c, 2] * rhs[j, 2])
    return dp


def _so3_exp(w: np.ndarray) -> np.ndarray:
    """(C, 3) rotation vectors -> (C, 3, 3) rotation matrices (Rodrigues)."""
    th = np.linalg.norm(w, axis=1)
    K = np.zeros((len(w), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = w[:, 2], -w[:, 1], w[:, 0]
    small = th < 1e-12
    a = np.where(small, 1.0, np.sin(th) / np.where(small, 1.0, th))
    b = np.where(small, 0.5, (1 - np.cos(th)) / np.where(small, 1.0, th) ** 2)
    return np.eye(3) + a[:, None, None] * K + b[:, None, None] * (K @ K)


class StereoBAProblem:
    """Observations ``(cam[o], pt[o], meas[o] = (u_L, u_R, v))`` of ``n_pts`` points by keyframes 0..C-1, the
    first ``n_free`` of them free (the rest held fixed)."""

    def __init__(self, fx: float, fy: float, cx: float, cy: float, baseline: float, sigma_px: float, huber: float,
                 cam: np.ndarray, pt: np.ndarray, meas: np.ndarray, n_free: int, n_pts: int):
        self.intr = np.array([fx, fy, cx, cy, baseline, sigma_px], float)
        self.k = float(huber)
        self.cam = np.ascontiguousarray(cam, np.int64)
        self.pt = np.ascontiguousarray(pt, np.int64)
        self.meas = np.ascontiguousarray(meas, float)
        self.n_free, self.n_pts = int(n_free), int(n_pts)
        # pairs of observations of the same point by two free keyframes (both orders, and each with itself)
        o = np.nonzero(self.cam < self.n_free)[0]
        o = o[np.argsort(self.pt[o], kind="stable")]
        p = self.pt[o]
        start = np.r_[0, np.nonzero(p[1:] != p[:-1])[0] + 1] if len(p) else np.zeros(0, np.int64)
        counts = np.diff(np.r_[start, len(p)]).astype(np.int64)
        rep = np.repeat(counts, counts)  # per sorted observation: the size of its point's group
        first = np.repeat(start, counts)
        ii = np.repeat(np.arange(len(o)), rep)
        jj = first[ii] + (np.arange(len(ii)) - np.repeat(np.r_[0, np.cumsum(rep)[:-1]], rep))
        self.pair_a, self.pair_b = o[ii].astype(np.int64), o[jj].astype(np.int64)

    def cost(self, R, t, P) -> float:
        return float(_cost(R, t, P, self.cam, self.pt, self.meas, self.intr, self.k))

    def squared_errors(self, R, t, P) -> np.ndarray:
        """Squared whitened errors per observation (inf behind the camera)."""
        e, pc, _ = _errors(R, t, P, self.cam, self.pt, self.meas, self.intr)
        return np.where(pc[:, 2] > 1e-9, np.sum(e**2, axis=1), np.inf)

    def solve(self, R: np.ndarray, t: np.ndarray, P: np.ndarray, iterations: int, lam: float = 1e-5,
              max_lambda: float = 1e10):
        """LM from (R (C, 3, 3), t (C, 3), P (n_pts, 3)); returns the refined (R, t, P). Raises
        ``FloatingPointError`` when a point starts behind a keyframe that sees it."""
        F = self.n_free
        R, t, P = np.ascontiguousarray(R, float), np.ascontiguousarray(t, float), np.ascontiguousarray(P, float)
        cost = self.cost(R, t, P)
        if not np.isfinite(cost):
            raise FloatingPointError("a point lies behind a keyframe that sees it")
        args = (self.cam, self.pt, self.meas, self.intr, self.k)
        for _ in range(iterations):
            U, bc, V, bp, W = _normal_equations(R, t, P, *args, F, self.n_pts)
            while True:
                S, g, Vinv, ok = _reduced_system(U, bc, V, bp, W, self.cam, self.pt, self.pair_a, self.pair_b, lam, F)
                step = None
                if ok:
                    try:
                        dc = -np.linalg.solve(S, g)
                    except np.linalg.LinAlgError:
                        dc = None
                    if dc is not None and np.isfinite(dc).all():
                        dp = _back_substitute(dc, W, Vinv, bp, self.cam, self.pt, F)
                        d = dc.reshape(F, 6)
                        R_new, t_new = R.copy(), t.copy()
                        R_new[:F] = R[:F] @ _so3_exp(d[:, :3])
                        t_new[:F] = t[:F] + np.einsum("nij,nj->ni", R[:F], d[:, 3:])
                        P_new = P + dp
                        new_cost = self.cost(R_new, t_new, P_new)
                        if new_cost <= cost:
                            step = (R_new, t_new, P_new)
                if step is not None:
                    break
                lam *= 10.0
                if lam > max_lambda:
                    return R, t, P
            R, t, P = step
            lam = max(lam / 10.0, 1e-12)
            done = cost - new_cost <= 1e-5 * cost or cost - new_cost <= 1e-5
            cost = new_cost
            if done:
                break
        return R, t, P
