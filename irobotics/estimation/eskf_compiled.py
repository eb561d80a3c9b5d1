"""The error-state EKF's hot loops (:mod:`irobotics.estimation.eskf`) compiled with numba.

The same arithmetic as the numpy methods of :class:`irobotics.estimation.eskf.ESKF` (the readable reference,
``compiled=False``; ``tests/test_estimation_eskf.py`` checks that the two agree), one run at a time in scalar
loops instead of numpy calls on 3-vectors and 20x20 matrices:

* :func:`propagate` -- the IMU mechanization of a block of samples at the IMU rate (``R <- R Exp((w - b_g) dt)``,
  ``a = R (f - b_a) + g``, ``p <- p + v dt + a dt^2 / 2``, ``v <- v + a dt``) and the covariance over the block
  (``Phi = I + F T + (F T)^2 / 2 + (F T)^3 / 6``, ``P <- Phi P Phi^T + Q_d``, using that only 9 rows of F are
  not zero), the error dynamics of the module docstring.
* :func:`update` -- the Kalman update of ``m`` rows with a chi-square gate (``P <- P - K S K^T``, ``S`` solved by
  Cholesky) and the
  injection of the error into the nominal state; :func:`velocity_heading_rows` builds the VO body-velocity and
  compass rows of :meth:`ESKF.update_velocity_heading`.
* :func:`run_log` -- the whole event loop of ``kitti_fusion.run_eskf`` (propagation, VO + compass and GPS updates
  with gating and reacquisition, the recorded state) in one call, so no Python runs per IMU block or
  measurement. :func:`run_log_parallel` spreads the runs of a Monte Carlo batch over numba's threads
  (``prange``, one run per iteration: the results do not depend on the batch or on the number of threads); a
  single run takes the serial :func:`run_log` (an idle OpenMP worker would spin and cost CPU time).

``cache=True``: compiled once per machine (a few seconds), loaded from ``__pycache__`` afterwards.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

_FAST = {"reassoc", "contract", "arcp"}  # reordered sums (vectorized); NaN and inf keep their meaning


@njit(cache=True)
def _exp(px, py, pz, out):
    """Rodrigues ``Exp(phi)`` into ``out`` (3, 3), series for tiny angles (as eskf.so3_exp)."""
    th2 = px * px + py * py + pz * pz
    if th2 < 1e-16:
        a, b = 1.0 - th2 / 6, 0.5 - th2 / 24
    else:
        th = math.sqrt(th2)
        a, b = math.sin(th) / th, (1 - math.cos(th)) / th2
    out[0, 0] = 1 + b * (px * px - th2)
    out[0, 1] = -a * pz + b * px * py
    out[0, 2] = a * py + b * px * pz
    out[1, 0] = a * pz + b * py * px
    out[1, 1] = 1 + b * (py * py - th2)
    out[1, 2] = -a * px + b * py * pz
    out[2, 0] = -a * py + b * pz * px
    out[2, 1] = a * px + b * pz * py
    out[2, 2] = 1 + b * (pz * pz - th2)


@njit(cache=True, fastmath=_FAST)
def _propagate_cov(P, FT, E, EP, N):
    """``P <- Phi P Phi^T`` with ``Phi = I + E``, ``E = F T + (F T)^2 / 2 + (F T)^3 / 6``. ``F T`` (9, N) holds the
    only rows of F that are not zero (position, velocity, attitude; the bias and extra states are random walks), so
    ``E`` has 9 rows too and ``Phi P Phi^T = P + E P + (E P)^T + E P E^T`` costs a fraction of the dense product."""
    # F T is zero outside rows 0..8 and columns 3..14 (the extra states after 15 do not enter the dynamics), so
    # (F T)^2 = FT[:, 3:9] @ FT[3:9, :] and (F T)^3 = FT[:, 3:9] @ (F T)^2[3:9, :]; E has the same support.
    for i in range(9):
        for j in range(N):
            a2 = 0.0
            if 3 <= j < 15:
                for k in range(3, 9):
                    a2 += FT[i, k] * FT[k, j]
            EP[i, j] = a2  # scratch: (F T)^2
    for i in range(9):
        for j in range(N):
            a3 = 0.0
            if 3 <= j < 15:
                for k in range(3, 9):
                    a3 += FT[i, k] * EP[k, j]
            E[i, j] = FT[i, j] + 0.5 * EP[i, j] + a3 / 6.0
    for i in range(9):
        for j in range(N):
            acc = 0.0
            for k in range(3, 15):
                acc += E[i, k] * P[k, j]
            EP[i, j] = acc
    # P + E P + (E P)^T + E P E^T, then symmetrized
    for i in range(9):
        for j in range(9):
            acc = 0.0
            for k in range(3, 15):
                acc += EP[i, k] * E[j, k]
            P[i, j] += acc
    for i in range(9):
        for j in range(N):
            P[i, j] += EP[i, j]
            P[j, i] += EP[i, j]
    for i in range(N):
        for j in range(i + 1, N):
            m = 0.5 * (P[i, j] + P[j, i])
            P[i, j] = m
            P[j, i] = m


@njit(cache=True, fastmath=_FAST)
def _propagate_run(p, v, R, ba, bg, P, r, acc, gyro, s, dt, k0, k1, g, Q1, Q2, Q3, gyro_scale, dR, Rn, Rm, Rr, fm, wm, FT, E, EP):
    """Run ``r`` over the samples ``k0 .. k1 - 1`` of ``acc``, ``gyro`` (row ``s``) and ``dt``, in place; the last
    arguments are scratch arrays."""
    N = P.shape[1]
    K = k1 - k0
    T = 0.0
    for k in range(k0, k1):
        T += dt[k]
    Rr[:, :] = R[r]
    fm[:] = 0.0
    wm[:] = 0.0
    for k in range(k0, k1):
        h = dt[k]
        wx, wy, wz = gyro[s, k, 0] - bg[r, 0], gyro[s, k, 1] - bg[r, 1], gyro[s, k, 2] - bg[r, 2]
        fx, fy, fz = acc[s, k, 0] - ba[r, 0], acc[s, k, 1] - ba[r, 1], acc[s, k, 2] - ba[r, 2]
        if k - k0 == K // 2:
            Rm[:, :] = Rr
        for i in range(3):
            a = Rr[i, 0] * fx + Rr[i, 1] * fy + Rr[i, 2] * fz + g[i]
            p[r, i] += (v[r, i] + 0.5 * a * h) * h
            v[r, i] += a * h
        fm[0] += fx * h
        fm[1] += fy * h
        fm[2] += fz * h
        wm[0] += wx * h
        wm[1] += wy * h
        wm[2] += wz * h
        _exp(wx * h, wy * h, wz * h, dR)
        for i in range(3):
            for j in range(3):
                Rn[i, j] = Rr[i, 0] * dR[0, j] + Rr[i, 1] * dR[1, j] + Rr[i, 2] * dR[2, j]
        Rr[:, :] = Rn
    R[r] = Rr
    for i in range(3):
        fm[i] /= T
        wm[i] /= T
    # F T: p <- v; v <- -R [f]x dtheta - R dba; dtheta <- -[w]x dtheta - dbg (rows 0..8; the rest are zero)
    FT[:, :] = 0.0
    for i in range(3):
        FT[i, 3 + i] = T
        FT[6 + i, 12 + i] = -T
        for j in range(3):
            FT[3 + i, 9 + j] = -Rm[i, j] * T
        FT[3 + i, 6 + 0] = -(Rm[i, 1] * fm[2] - Rm[i, 2] * fm[1]) * T
        FT[3 + i, 6 + 1] = -(-Rm[i, 0] * fm[2] + Rm[i, 2] * fm[0]) * T
        FT[3 + i, 6 + 2] = -(Rm[i, 0] * fm[1] - Rm[i, 1] * fm[0]) * T
    FT[6, 7], FT[6, 8] = wm[2] * T, -wm[1] * T
    FT[7, 6], FT[7, 8] = -wm[2] * T, wm[0] * T
    FT[8, 6], FT[8, 7] = wm[1] * T, -wm[0] * T
    Pr = P[r]
    _propagate_cov(Pr, FT, E, EP, N)
    T2, T3 = T * T, T * T * T
    for i in range(N):
        for j in range(N):
            Pr[i, j] += Q1[i, j] * T + Q2[i, j] * T2 + Q3[i, j] * T3
    if gyro_scale > 0:
        for i in range(3):
            Pr[6 + i, 6 + i] += (gyro_scale * wm[i]) ** 2 * T


@njit(cache=True, fastmath=_FAST)
def propagate(p, v, R, ba, bg, P, acc, gyro, dt, g, Q1, Q2, Q3, gyro_scale):
    """Mechanize the samples ``acc``, ``gyro`` (n or 1, K, 3), ``dt`` (K,) and propagate ``P`` (n, N, N), in place."""
    n, N, K = p.shape[0], P.shape[1], dt.shape[0]
    dR, Rn, Rm, Rr = np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3))
    fm, wm = np.empty(3), np.empty(3)
    FT, E, EP = np.zeros((9, N)), np.empty((9, N)), np.empty((9, N))
    for r in range(n):
        _propagate_run(p, v, R, ba, bg, P, r, acc, gyro, r if acc.shape[0] > 1 else 0, dt, 0, K, g, Q1, Q2, Q3, gyro_scale,
                       dR, Rn, Rm, Rr, fm, wm, FT, E, EP)


@njit(cache=True, fastmath=_FAST)
def _solve_spd(S, B, m, out):
    """``out = B S^-1`` for a symmetric positive definite ``S`` (m, m) and rows ``B`` (c, m), by Cholesky."""
    L = np.zeros((m, m))
    for i in range(m):
        for j in range(i + 1):
            acc = S[i, j]
            for k in range(j):
                acc -= L[i, k] * L[j, k]
            if i == j:
                L[i, i] = math.sqrt(acc)
            else:
                L[i, j] = acc / L[j, j]
    c = B.shape[0]
    for r in range(c):  # solve x S = b  <=>  S x^T = b^T: L y = b, L^T x = y
        for i in range(m):
            acc = B[r, i]
            for k in range(i):
                acc -= L[i, k] * out[r, k]
            out[r, i] = acc / L[i, i]
        for i in range(m - 1, -1, -1):
            acc = out[r, i]
            for k in range(i + 1, m):
                acc -= L[k, i] * out[r, k]
            out[r, i] = acc / L[i, i]


@njit(cache=True, fastmath=_FAST)
def _update_run(p, v, R, ba, bg, scale, gb, cb, P, r, yr, Hr, Rm, gate, force, cols, sc, gb0, cbi, PHt, S, K, Sy, dx, dR, Rn):
    """One run's update: rows ``Hr`` (m, N) nonzero only in ``cols``, innovations ``yr`` (1, m); the remaining
    arguments as :func:`update` and scratch. Returns the normalized innovation squared, NaN where gated."""
    m, N = yr.shape[1], P.shape[1]
    Pr = P[r]
    for i in range(N):
        for a in range(m):
            acc = 0.0
            for k in cols:
                acc += Pr[i, k] * Hr[a, k]
            PHt[i, a] = acc
    for a in range(m):
        for b in range(m):
            acc = Rm[a, b]
            for k in cols:
                acc += Hr[a, k] * PHt[k, b]
            S[a, b] = acc
    _solve_spd(S, yr, m, Sy)
    nis = 0.0
    for a in range(m):
        nis += yr[0, a] * Sy[0, a]
    if nis > gate and not force:
        return np.nan
    _solve_spd(S, PHt, m, K)  # K = P H^T S^-1
    for i in range(N):
        acc = 0.0
        for a in range(m):
            acc += K[i, a] * yr[0, a]
        dx[i] = acc
        for j in range(i, N):  # K S K^T = K (P H^T)^T is symmetric: one triangle, mirrored
            acc = 0.0
            for a in range(m):
                acc += K[i, a] * PHt[j, a]
            Pr[i, j] -= acc
            if j != i:
                Pr[j, i] = Pr[i, j]
    for i in range(3):
        p[r, i] += dx[i]
        v[r, i] += dx[3 + i]
        ba[r, i] += dx[9 + i]
        bg[r, i] += dx[12 + i]
    _exp(dx[6], dx[7], dx[8], dR)
    for i in range(3):
        for j in range(3):
            Rn[i, j] = R[r, i, 0] * dR[0, j] + R[r, i, 1] * dR[1, j] + R[r, i, 2] * dR[2, j]
    R[r] = Rn
    if sc >= 0:
        scale[r] += dx[sc]
    if gb0 >= 0:
        for i in range(3):
            gb[r, i] += dx[gb0 + i]
    if cbi >= 0:
        cb[r] += dx[cbi]
    return nis


@njit(cache=True, fastmath=_FAST)
def update(p, v, R, ba, bg, scale, gb, cb, P, y, H, Rm, gate, ok, force, sc, gb0, cbi, counts, nis_out):
    """Rows ``H`` (n, m, N) with innovations ``y`` (n, m), noise ``Rm`` (m, m) on the runs where ``ok``; a row set
    whose normalized innovation squared exceeds ``gate`` is rejected unless ``force``. The error is injected into
    the nominal state (``sc``, ``gb0``, ``cbi``: indices of the VO scale, first GPS bias and compass offset states,
    -1 when absent). ``counts`` += [gated, accepted]; ``nis_out`` (n,) NaN where not applied."""
    n, m, N = y.shape[0], y.shape[1], P.shape[1]
    dR, Rn = np.empty((3, 3)), np.empty((3, 3))
    PHt, S, K = np.empty((N, m)), np.empty((m, m)), np.empty((N, m))
    yr, Sy, dx = np.empty((1, m)), np.empty((1, m)), np.empty(N)
    for r in range(n):
        nis_out[r] = np.nan
        if not ok[r]:
            continue
        cols = _cols(H[r])
        for a in range(m):
            yr[0, a] = y[r, a]
        nis = _update_run(p, v, R, ba, bg, scale, gb, cb, P, r, yr, H[r], Rm, gate, force[r], cols, sc, gb0, cbi,
                          PHt, S, K, Sy, dx, dR, Rn)
        if np.isnan(nis):
            counts[0] += 1
        else:
            counts[1] += 1
            nis_out[r] = nis


@njit(cache=True)
def _cols(Hr):
    """The columns of the rows ``Hr`` (m, N) that are not zero."""
    m, N = Hr.shape
    nz = np.zeros(N, dtype=np.bool_)
    for a in range(m):
        for k in range(N):
            if Hr[a, k] != 0.0:
                nz[k] = True
    return np.flatnonzero(nz)


@njit(cache=True)
def _vh_rows_run(v, R, scale, cb, r, zv0, zv1, zv2, zy, sc, cbi, y, H):
    """Run ``r``'s VO body-velocity rows (0..2) and compass row (3) into ``y`` (1, 4) and ``H`` (4, N)."""
    N = H.shape[1]
    Rr = R[r]
    H[:, :] = 0.0
    vb0 = Rr[0, 0] * v[r, 0] + Rr[1, 0] * v[r, 1] + Rr[2, 0] * v[r, 2]
    vb1 = Rr[0, 1] * v[r, 0] + Rr[1, 1] * v[r, 1] + Rr[2, 1] * v[r, 2]
    vb2 = Rr[0, 2] * v[r, 0] + Rr[1, 2] * v[r, 1] + Rr[2, 2] * v[r, 2]
    for i in range(3):
        for j in range(3):
            H[i, 3 + j] = Rr[j, i]  # R^T
    # [vb]x on the attitude error
    H[0, 7], H[0, 8] = -vb2, vb1
    H[1, 6], H[1, 8] = vb2, -vb0
    H[2, 6], H[2, 7] = -vb1, vb0
    k = 1.0
    if sc >= 0:
        k = 1.0 + scale[r]
        for j in range(N):
            H[0, j] *= k
        H[0, sc] = vb0
    y[0, 0] = zv0 - k * vb0
    y[0, 1] = zv1 - vb1
    y[0, 2] = zv2 - vb2
    s20 = min(max(Rr[2, 0], -1.0), 1.0)
    pitch = -math.asin(s20)
    roll = math.atan2(Rr[2, 1], Rr[2, 2])
    H[3, 7], H[3, 8] = math.sin(roll) / math.cos(pitch), math.cos(roll) / math.cos(pitch)
    c = 0.0
    if cbi >= 0:
        H[3, cbi] = 1.0
        c = cb[r]
    d = zy - math.atan2(Rr[1, 0], Rr[0, 0]) - c
    y[0, 3] = math.atan2(math.sin(d), math.cos(d))


@njit(cache=True)
def velocity_heading_rows(v, R, scale, cb, zv, zy, N, sc, cbi):
    """The 4 rows of the VO body velocity ``zv`` (n, 3) (forward ``(1 + s)`` times the body velocity with the VO
    scale state) and the compass ``zy`` (n,): innovations (n, 4) and Jacobians (n, 4, N)."""
    n = v.shape[0]
    y = np.empty((n, 4))
    H = np.zeros((n, 4, N))
    for r in range(n):
        _vh_rows_run(v, R, scale, cb, r, zv[r, 0], zv[r, 1], zv[r, 2], zy[r], sc, cbi, y[r:r + 1], H[r])
    return y, H


@njit(cache=True, fastmath=_FAST)
def _run_one(r, p, v, R, ba, bg, P, scale, gb, cb, acc, gyro, dt, j0, ev_j1, ev_kind, ev_idx, g, Q1, Q2, Q3, gyro_scale,
            body_v, heading, lat_var, cov_vo, heading_var, use_heading, thr_vh, thr_v, thr_h,
            fixes, cov_gps, thr_gps, reacquire_after, sc, gb0, cbi, xyz, Rs, cov, bias, nis_gps, counts):
    """Run ``r`` of :func:`run_log` (its whole event loop)."""
    N, E = P.shape[1], ev_j1.shape[0]
    s = r if acc.shape[0] > 1 else 0  # the IMU row of this run (shared: 0)
    dR, Rn, Rmid, Rr = np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3)), np.empty((3, 3))
    fm, wm = np.empty(3), np.empty(3)
    FT, Ex, EP = np.zeros((9, N)), np.empty((9, N)), np.empty((9, N))
    PHt, Sm, Km, Sy = np.empty((N, 4)), np.empty((4, 4)), np.empty((N, 4)), np.empty((1, 4))
    PHt3, Sm3, Km3, Sy3 = np.empty((N, 3)), np.empty((3, 3)), np.empty((N, 3)), np.empty((1, 3))
    PHt1, Sm1, Km1, Sy1 = np.empty((N, 1)), np.empty((1, 1)), np.empty((N, 1)), np.empty((1, 1))
    dx = np.empty(N)
    y4, H4, y3, y1 = np.empty((1, 4)), np.empty((4, N)), np.empty((1, 3)), np.empty((1, 1))
    Rm4 = np.zeros((4, 4))
    Rm4[:3, :3] = cov_vo
    Rm4[3, 3] = heading_var
    Rm3 = np.empty((3, 3))
    Rm3[:, :] = cov_vo
    Rm1 = np.full((1, 1), heading_var)
    Hg = np.zeros((3, N))
    for i in range(3):
        Hg[i, i] = 1.0
        if gb0 >= 0:
            Hg[i, gb0 + i] = 1.0
    cols_g, cols_vh = _cols(Hg), np.empty(0, dtype=np.int64)
    yg = np.empty((1, 3))
    streak = 0
    j = j0
    for e in range(E):
        j1 = ev_j1[e]
        if j1 > j:
            _propagate_run(p, v, R, ba, bg, P, r, acc, gyro, s, dt, j, j1, g, Q1, Q2, Q3, gyro_scale,
                           dR, Rn, Rmid, Rr, fm, wm, FT, Ex, EP)
            j = j1
        k = ev_idx[e]
        if ev_kind[e] == 0:
            zv0, zv1, zv2, zy = body_v[r, k, 0], body_v[r, k, 1], body_v[r, k, 2], heading[r, k]
            fv = np.isfinite(zv0) and np.isfinite(zv1) and np.isfinite(zv2)
            fy = np.isfinite(zy)
            Rm4[1, 1] = lat_var[k]
            Rm3[1, 1] = lat_var[k]
            if use_heading and fv and fy:
                _vh_rows_run(v, R, scale, cb, r, zv0, zv1, zv2, zy, sc, cbi, y4, H4)
                cols_vh = _cols(H4)
                nis = _update_run(p, v, R, ba, bg, scale, gb, cb, P, r, y4, H4, Rm4, thr_vh, False, cols_vh, sc,
                                  gb0, cbi, PHt, Sm, Km, Sy, dx, dR, Rn)
                if np.isnan(nis):
                    counts[r, 0] += 1
            else:  # the rows one after the other, each only where its reading is finite
                if not fv:
                    counts[r, 1] += 1
                else:
                    _vh_rows_run(v, R, scale, cb, r, zv0, zv1, zv2, 0.0, sc, cbi, y4, H4)
                    cols = _cols(H4[:3])
                    y3[0, 0], y3[0, 1], y3[0, 2] = y4[0, 0], y4[0, 1], y4[0, 2]
                    nis = _update_run(p, v, R, ba, bg, scale, gb, cb, P, r, y3, H4[:3], Rm3, thr_v, False, cols,
                                      sc, gb0, cbi, PHt3, Sm3, Km3, Sy3, dx, dR, Rn)
                    if np.isnan(nis):
                        counts[r, 0] += 1
                if use_heading:
                    if not fy:
                        counts[r, 1] += 1
                    else:
                        _vh_rows_run(v, R, scale, cb, r, 0.0, 0.0, 0.0, zy, sc, cbi, y4, H4)
                        cols = _cols(H4[3:])
                        y1[0, 0] = y4[0, 3]
                        nis = _update_run(p, v, R, ba, bg, scale, gb, cb, P, r, y1, H4[3:], Rm1, thr_h, False,
                                          cols, sc, gb0, cbi, PHt1, Sm1, Km1, Sy1, dx, dR, Rn)
                        if np.isnan(nis):
                            counts[r, 0] += 1
        else:
            z0, z1, z2 = fixes[r, k, 0], fixes[r, k, 1], fixes[r, k, 2]
            if np.isfinite(z0) and np.isfinite(z1) and np.isfinite(z2):
                yg[0, 0], yg[0, 1], yg[0, 2] = z0 - p[r, 0], z1 - p[r, 1], z2 - p[r, 2]
                if gb0 >= 0:
                    for i in range(3):
                        yg[0, i] -= gb[r, i]
                force = streak >= reacquire_after
                if force:
                    counts[r, 2] += 1
                    for i in range(3):
                        P[r, i, i] += yg[0, i] * yg[0, i]
                nis = _update_run(p, v, R, ba, bg, scale, gb, cb, P, r, yg, Hg, cov_gps, thr_gps, force, cols_g, sc,
                                  gb0, cbi, PHt3, Sm3, Km3, Sy3, dx, dR, Rn)
                nis_gps[r, k] = nis
                if np.isnan(nis):
                    counts[r, 0] += 1
                    streak += 1
                else:
                    streak = 0
            for i in range(3):
                xyz[r, k, i] = p[r, i]
                bias[r, k, i] = ba[r, i]
                bias[r, k, 3 + i] = bg[r, i]
                for jj in range(3):
                    Rs[r, k, i, jj] = R[r, i, jj]
            for i in range(2):
                for jj in range(2):
                    cov[r, k, i, jj] = P[r, i, jj]


@njit(cache=True, fastmath=_FAST)
def run_log(p, v, R, ba, bg, P, scale, gb, cb, acc, gyro, dt, j0, ev_j1, ev_kind, ev_idx, g, Q1, Q2, Q3, gyro_scale,
            body_v, heading, lat_var, cov_vo, heading_var, use_heading, thr_vh, thr_v, thr_h,
            fixes, cov_gps, thr_gps, reacquire_after, sc, gb0, cbi, xyz, Rs, cov, bias, nis_gps, counts):
    """The whole event loop of :func:`irobotics.estimation.kitti_fusion.run_eskf` for every run, one run after the
    other (runs are independent: a run's numbers do not depend on the others; :func:`run_log_parallel` spreads them
    over threads).

    Events ``e``: propagate over the IMU samples up to ``ev_j1[e]``, then a VO frame (``ev_kind`` 0, frame
    ``ev_idx``: the joint body-velocity + compass update, or the rows one after the other where a reading is not
    finite) or a GPS epoch (kind 1: the fix if finite, forced after ``reacquire_after`` rejections in a row with the
    position covariance widened by the squared innovation; the state recorded into ``xyz``, ``Rs``, ``cov``,
    ``bias``, ``nis_gps``). ``counts`` (n, 3): gated, non-finite, reacquired."""
    for r in range(p.shape[0]):
        _run_one(r, p, v, R, ba, bg, P, scale, gb, cb, acc, gyro, dt, j0, ev_j1, ev_kind, ev_idx, g, Q1, Q2, Q3, gyro_scale,
                 body_v, heading, lat_var, cov_vo, heading_var, use_heading, thr_vh, thr_v, thr_h,
                 fixes, cov_gps, thr_gps, reacquire_after, sc, gb0, cbi, xyz, Rs, cov, bias, nis_gps, counts)


@njit(cache=True, fastmath=_FAST, parallel=True)
def run_log_parallel(p, v, R, ba, bg, P, scale, gb, cb, acc, gyro, dt, j0, ev_j1, ev_kind, ev_idx, g, Q1, Q2, Q3, gyro_scale,
            body_v, heading, lat_var, cov_vo, heading_var, use_heading, thr_vh, thr_v, thr_h,
            fixes, cov_gps, thr_gps, reacquire_after, sc, gb0, cbi, xyz, Rs, cov, bias, nis_gps, counts):
    """:func:`run_log` with the runs spread over numba's threads (``prange``; each run is one iteration, so its
    numbers are those of the serial call)."""
    for r in prange(p.shape[0]):
        _run_one(np.int64(r), p, v, R, ba, bg, P, scale, gb, cb, acc, gyro, dt, j0, ev_j1, ev_kind, ev_idx, g, Q1, Q2, Q3, gyro_scale,
                 body_v, heading, lat_var, cov_vo, heading_var, use_heading, thr_vh, thr_v, thr_h,
                 fixes, cov_gps, thr_gps, reacquire_after, sc, gb0, cbi, xyz, Rs, cov, bias, nis_gps, counts)
