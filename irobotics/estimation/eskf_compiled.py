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

``cache=True``: compiled once per machine (a few seconds), loaded from ``__pycache__`` afterwards.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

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
def propagate(p, v, R, ba, bg, P, acc, gyro, dt, g, Q1, Q2, Q3, gyro_scale):
    """Mechanize the samples ``acc``, ``gyro`` (n or 1, K, 3), ``dt`` (K,) and propagate ``P`` (n, N, N), in place."""
    n, N, K = p.shape[0], P.shape[1], dt.shape[0]
    T = 0.0
    for k in range(K):
        T += dt[k]
    Qd = Q1 * T + Q2 * (T * T) + Q3 * (T * T * T)
    dR = np.empty((3, 3))
    Rn = np.empty((3, 3))
    Rm = np.empty((3, 3))
    Rr = np.empty((3, 3))
    fm = np.empty(3)
    wm = np.empty(3)
    FT = np.zeros((9, N))
    E = np.empty((9, N))
    EP = np.empty((9, N))
    for r in range(n):
        s = r if acc.shape[0] > 1 else 0
        Rr[:, :] = R[r]
        fm[:] = 0.0
        wm[:] = 0.0
        for k in range(K):
            h = dt[k]
            wx, wy, wz = gyro[s, k, 0] - bg[r, 0], gyro[s, k, 1] - bg[r, 1], gyro[s, k, 2] - bg[r, 2]
            fx, fy, fz = acc[s, k, 0] - ba[r, 0], acc[s, k, 1] - ba[r, 1], acc[s, k, 2] - ba[r, 2]
            if k == K // 2:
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
        for i in range(N):
            for j in range(N):
                Pr[i, j] += Qd[i, j]
        if gyro_scale > 0:
            for i in range(3):
                Pr[6 + i, 6 + i] += (gyro_scale * wm[i]) ** 2 * T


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
def update(p, v, R, ba, bg, scale, gb, cb, P, y, H, Rm, gate, ok, force, sc, gb0, cbi, counts, nis_out):
    """Rows ``H`` (n, m, N) with innovations ``y`` (n, m), noise ``Rm`` (m, m) on the runs where ``ok``; a row set
    whose normalized innovation squared exceeds ``gate`` is rejected unless ``force``. The error is injected into
    the nominal state (``sc``, ``gb0``, ``cbi``: indices of the VO scale, first GPS bias and compass offset states,
    -1 when absent). ``counts`` += [gated, accepted]; ``nis_out`` (n,) NaN where not applied."""
    n, m, N = y.shape[0], y.shape[1], P.shape[1]
    nz = np.zeros(N, dtype=np.bool_)  # the columns of H that are not zero in any run
    for r in range(n):
        for a in range(m):
            for k in range(N):
                if H[r, a, k] != 0.0:
                    nz[k] = True
    cols = np.flatnonzero(nz)
    dR = np.empty((3, 3))
    Rn = np.empty((3, 3))
    PHt = np.empty((N, m))
    S = np.empty((m, m))
    K = np.empty((N, m))
    yr = np.empty((1, m))
    Sy = np.empty((1, m))
    dx = np.empty(N)
    for r in range(n):
        nis_out[r] = np.nan
        if not ok[r]:
            continue
        Pr, Hr = P[r], H[r]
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
        for a in range(m):
            yr[0, a] = y[r, a]
        _solve_spd(S, yr, m, Sy)
        nis = 0.0
        for a in range(m):
            nis += y[r, a] * Sy[0, a]
        if nis > gate and not force[r]:
            counts[0] += 1
            continue
        counts[1] += 1
        nis_out[r] = nis
        _solve_spd(S, PHt, m, K)  # K = P H^T S^-1
        for i in range(N):
            acc = 0.0
            for a in range(m):
                acc += K[i, a] * y[r, a]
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


@njit(cache=True)
def velocity_heading_rows(v, R, scale, cb, zv, zy, N, sc, cbi):
    """The 4 rows of the VO body velocity ``zv`` (n, 3) (forward ``(1 + s)`` times the body velocity with the VO
    scale state) and the compass ``zy`` (n,): innovations (n, 4) and Jacobians (n, 4, N)."""
    n = v.shape[0]
    y = np.empty((n, 4))
    H = np.zeros((n, 4, N))
    for r in range(n):
        Rr = R[r]
        vb = np.empty(3)
        for i in range(3):
            vb[i] = Rr[0, i] * v[r, 0] + Rr[1, i] * v[r, 1] + Rr[2, i] * v[r, 2]
        for i in range(3):
            for j in range(3):
                H[r, i, 3 + j] = Rr[j, i]  # R^T
        # [vb]x on the attitude error
        H[r, 0, 7], H[r, 0, 8] = -vb[2], vb[1]
        H[r, 1, 6], H[r, 1, 8] = vb[2], -vb[0]
        H[r, 2, 6], H[r, 2, 7] = -vb[1], vb[0]
        k = 1.0
        if sc >= 0:
            k = 1.0 + scale[r]
            for j in range(N):
                H[r, 0, j] *= k
            H[r, 0, sc] = vb[0]
        y[r, 0] = zv[r, 0] - k * vb[0]
        y[r, 1] = zv[r, 1] - vb[1]
        y[r, 2] = zv[r, 2] - vb[2]
        s20 = min(max(Rr[2, 0], -1.0), 1.0)
        pitch = -math.asin(s20)
        roll = math.atan2(Rr[2, 1], Rr[2, 2])
        H[r, 3, 7], H[r, 3, 8] = math.sin(roll) / math.cos(pitch), math.cos(roll) / math.cos(pitch)
        c = 0.0
        if cbi >= 0:
            H[r, 3, cbi] = 1.0
            c = cb[r]
        d = zy[r] - math.atan2(Rr[1, 0], Rr[0, 0]) - c
        y[r, 3] = math.atan2(math.sin(d), math.cos(d))
    return y, H
