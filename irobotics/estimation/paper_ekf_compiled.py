"""The EKF of Cai, Kao, Lin (iRobotics 2(3), 2019), eqs. (2)-(14), compiled with numba: a whole sensor log per call.

The same arithmetic as :class:`irobotics.estimation.paper_ekf.PaperEKF` (the readable numpy reference; the tests
check that the two agree and that both equal FilterPy's ``ExtendedKalmanFilter``), written as scalar loops so one
run costs microseconds per event instead of the tens that numpy's per-call overhead costs on 6-vectors:

* :func:`predict` -- eqs. (2)-(7) and their Jacobian G_t, then (9)-(10) ``P = G P G^T + R_t dt``.
* :func:`update_scalar`, :func:`update_linear2`, :func:`update_vo_imu` -- the correction (11)-(13) with Q_t of
  (14) for one row, for two components measured directly (GPS x-y; IMU heading and yaw rate) and for the VO speed
  with the IMU heading and yaw rate as one 3-row update; ``P`` is kept symmetric against round-off.
* :func:`filter_log` -- the event loop of a log (VO frames and GPS epochs in time order) for ``n`` runs, recording
  the state at the GPS epochs. A non-finite reading is not applied (counted); with a finite ``gate`` every row is
  applied one at a time and one whose normalized innovation squared exceeds the gate is rejected (counted), as
  the reference does.

``cache=True``: numba compiles once per machine (about 2-4 s, written next to this file in ``__pycache__``);
later imports load the machine code.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

X, Y, TH, VX, VY, W = range(6)
NONFINITE, GATED, ACCEPTED = range(3)


@njit(cache=True)
def _wrap(a):
    return math.pi - (math.pi - a) % (2 * math.pi)


@njit(cache=True)
def _symmetrize(P):
    for i in range(6):
        for j in range(i + 1, 6):
            m = 0.5 * (P[i, j] + P[j, i])
            P[i, j] = m
            P[j, i] = m


@njit(cache=True)
def predict(x, P, Rt, dt):
    """Eqs. (2)-(7), (9)-(10) in place on one state ``x`` (6,) and covariance ``P`` (6, 6)."""
    th, vx, vy, w = x[TH], x[VX], x[VY], x[W]
    c, sn = math.cos(th), math.sin(th)
    v = vx * c + vy * sn
    vp = -vx * sn + vy * c
    a = w * dt
    if abs(a) < 1e-4:
        f1, f2, d1, d2 = 1 - a * a / 6, a / 2 - a ** 3 / 24, -a / 3 + a ** 3 / 30, 0.5 - a * a / 8
    else:
        ca, sa = math.cos(a), math.sin(a)
        f1, f2 = sa / a, (1 - ca) / a
        d1, d2 = (a * ca - sa) / (a * a), (a * sa - (1 - ca)) / (a * a)
    px, py = c * f1 - sn * f2, sn * f1 + c * f2
    th1 = th + a
    c1, s1 = math.cos(th1), math.sin(th1)
    vdt = v * dt
    G = np.zeros((6, 6))
    G[0, 0] = 1.0
    G[0, 2], G[0, 3], G[0, 4], G[0, 5] = dt * (vp * px - v * py), dt * c * px, dt * sn * px, vdt * dt * (c * d1 - sn * d2)
    G[1, 1] = 1.0
    G[1, 2], G[1, 3], G[1, 4], G[1, 5] = dt * (vp * py + v * px), dt * c * py, dt * sn * py, vdt * dt * (sn * d1 + c * d2)
    G[2, 2], G[2, 5] = 1.0, dt
    G[3, 2], G[3, 3], G[3, 4], G[3, 5] = vp * c1 - v * s1, c * c1, sn * c1, -v * s1 * dt
    G[4, 2], G[4, 3], G[4, 4], G[4, 5] = vp * s1 + v * c1, c * s1, sn * s1, v * c1 * dt
    G[5, 5] = 1.0
    x[X] += vdt * px
    x[Y] += vdt * py
    x[TH] = th1
    x[VX] = v * c1
    x[VY] = v * s1
    GP = G @ P
    P[:, :] = GP @ G.T + Rt * dt


@njit(cache=True)
def update_scalar(x, P, y, h, r, gate):
    """One row with Jacobian ``h`` (6,) and innovation ``y`` (already wrapped for an angle). Returns the normalized
    innovation squared; the row is not applied when it exceeds ``gate``."""
    PH = P @ h
    S = h @ PH + r
    nis = y * y / S
    if nis > gate:
        return nis
    K = PH / S
    for i in range(6):
        x[i] += K[i] * y
        for j in range(6):
            P[i, j] -= K[i] * PH[j]
    _symmetrize(P)
    return nis


@njit(cache=True)
def update_linear2(x, P, i, j, yi, yj, ri, rj):
    """Components ``i`` and ``j`` measured directly, together (equal to the two rows one after the other)."""
    a, b, d = P[i, i] + ri, P[i, j], P[j, j] + rj
    inv = 1.0 / (a * d - b * b)
    K = np.empty((6, 2))
    for k in range(6):
        K[k, 0] = (P[k, i] * d - P[k, j] * b) * inv
        K[k, 1] = (-P[k, i] * b + P[k, j] * a) * inv
    Pi, Pj = P[:, i].copy(), P[:, j].copy()
    for k in range(6):
        x[k] += K[k, 0] * yi + K[k, 1] * yj
        for m in range(6):
            P[k, m] -= K[k, 0] * Pi[m] + K[k, 1] * Pj[m]
    _symmetrize(P)


@njit(cache=True)
def update_vo_imu(x, P, zv, zt, zw, rv, rt, rw):
    """VO speed, IMU heading and yaw rate as one 3-row update (h and H of the three rows at the prior)."""
    th, vx, vy, w = x[TH], x[VX], x[VY], x[W]
    c, sn = math.cos(th), math.sin(th)
    H = np.zeros((3, 6))
    H[0, 2], H[0, 3], H[0, 4] = -vx * sn + vy * c, c, sn
    H[1, 2] = 1.0
    H[2, 5] = 1.0
    PHt = P @ H.T
    S = H @ PHt
    S[0, 0] += rv
    S[1, 1] += rt
    S[2, 2] += rw
    a, b, cc, d, e, f = S[0, 0], S[0, 1], S[0, 2], S[1, 1], S[1, 2], S[2, 2]
    A, B, C = d * f - e * e, cc * e - b * f, b * e - cc * d
    det = a * A + b * B + cc * C
    D, E, F = a * f - cc * cc, b * cc - a * e, a * d - b * b
    Si = np.empty((3, 3))
    Si[0, 0], Si[0, 1], Si[0, 2] = A / det, B / det, C / det
    Si[1, 0], Si[1, 1], Si[1, 2] = B / det, D / det, E / det
    Si[2, 0], Si[2, 1], Si[2, 2] = C / det, E / det, F / det
    K = PHt @ Si
    y = np.empty(3)
    y[0] = zv - (vx * c + vy * sn)
    y[1] = _wrap(zt - th)
    y[2] = zw - w
    x += K @ y
    P -= K @ PHt.T
    _symmetrize(P)


@njit(cache=True)
def _speed_row(x):
    th, vx, vy = x[TH], x[VX], x[VY]
    c, sn = math.cos(th), math.sin(th)
    h = np.zeros(6)
    h[2], h[3], h[4] = -vx * sn + vy * c, c, sn
    return vx * c + vy * sn, h


@njit(cache=True)
def _unit(i):
    h = np.zeros(6)
    h[i] = 1.0
    return h


@njit(cache=True)
def _row(x, P, z, i, r, angle, gate, counts):
    """A reading of component ``i`` (i < 0: the VO speed) with the reference's bookkeeping."""
    if not math.isfinite(z):
        counts[NONFINITE] += 1
        return
    if i < 0:
        hx, h = _speed_row(x)
        y = z - hx
    else:
        h = _unit(i)
        y = z - x[i]
        if angle:
            y = _wrap(y)
    nis = update_scalar(x, P, y, h, r, gate)
    if nis > gate:
        counts[GATED] += 1
    else:
        counts[ACCEPTED] += 1


@njit(cache=True)
def filter_log(x, P, Rt, t0, ev_t, ev_kind, ev_idx, vo_speed, heading, yaw_rate, fixes, use_gps, use_vo, use_imu,
               sigma_v, sigma_th, sigma_w, sigma_gps, gate, xy_out, yaw_out, cov_out, counts):
    """Run the event loop of one log for the runs ``x`` (n, 6), ``P`` (n, 6, 6) in place.

    Events ``ev_t``, ``ev_kind`` (0: VO frame ``ev_idx`` with the IMU heading and yaw rate of the same index;
    1: GPS epoch ``ev_idx``), time ordered, after ``t0``. Readings: ``vo_speed``, ``heading``, ``yaw_rate`` (n, K),
    ``fixes`` (n, M, 2) (NaN: none). At each GPS epoch the state is written to ``xy_out`` (n, M, 2), ``yaw_out``
    (n, M) and ``cov_out`` (n, M, 2, 2). ``gate`` = inf applies every finite reading (the paper's filter).
    ``counts`` (3,) += rejected non-finite, rejected by the gate, accepted rows."""
    n = x.shape[0]
    rv, rt, rw, rg = sigma_v * sigma_v, sigma_th * sigma_th, sigma_w * sigma_w, sigma_gps * sigma_gps
    ungated = not math.isfinite(gate)
    for r in range(n):
        xr, Pr = x[r], P[r]
        t_prev = t0
        for e in range(len(ev_t)):
            dt = ev_t[e] - t_prev
            t_prev = ev_t[e]
            if dt > 0:
                predict(xr, Pr, Rt, dt)
            k = ev_idx[e]
            if ev_kind[e] == 0:
                zv, zt, zw = vo_speed[r, k], heading[r, k], yaw_rate[r, k]
                if use_vo and use_imu:
                    if ungated and math.isfinite(zv) and math.isfinite(zt) and math.isfinite(zw):
                        update_vo_imu(xr, Pr, zv, zt, zw, rv, rt, rw)
                        counts[ACCEPTED] += 3
                    else:
                        _row(xr, Pr, zv, -1, rv, False, gate, counts)
                        _row(xr, Pr, zt, TH, rt, True, gate, counts)
                        _row(xr, Pr, zw, W, rw, False, gate, counts)
                elif use_vo:
                    _row(xr, Pr, zv, -1, rv, False, gate, counts)
                elif use_imu:
                    if ungated and math.isfinite(zt) and math.isfinite(zw):
                        update_linear2(xr, Pr, TH, W, _wrap(zt - xr[TH]), zw - xr[W], rt, rw)
                        counts[ACCEPTED] += 2
                    else:
                        _row(xr, Pr, zt, TH, rt, True, gate, counts)
                        _row(xr, Pr, zw, W, rw, False, gate, counts)
            else:
                if use_gps:
                    zx, zy = fixes[r, k, 0], fixes[r, k, 1]
                    if not (math.isfinite(zx) and math.isfinite(zy)):
                        counts[NONFINITE] += 1  # a fix with a missing coordinate is dropped whole, counted once
                    elif ungated:
                        update_linear2(xr, Pr, X, Y, zx - xr[X], zy - xr[Y], rg, rg)
                        counts[ACCEPTED] += 2
                    else:
                        _row(xr, Pr, zx, X, rg, False, gate, counts)
                        _row(xr, Pr, zy, Y, rg, False, gate, counts)
                xy_out[r, k, 0], xy_out[r, k, 1] = xr[X], xr[Y]
                yaw_out[r, k] = xr[TH]
                cov_out[r, k, 0, 0], cov_out[r, k, 0, 1] = Pr[0, 0], Pr[0, 1]
                cov_out[r, k, 1, 0], cov_out[r, k, 1, 1] = Pr[1, 0], Pr[1, 1]
