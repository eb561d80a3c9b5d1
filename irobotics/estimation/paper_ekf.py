"""The EKF of Cai, Kao, Lin (iRobotics 2(3), 2019), Table I and eqs. (2)-(14), batched over Monte Carlo runs.

State (the paper's "6-D" state of robot_localization, its ref. [12]): ``s = (x, y, theta, v_x, v_y, omega)``.

Motion model g (eqs. (2)-(7), with the readings of the reading guide: (3) is ``y + v/w cos(theta) - v/w
cos(theta + w dt)``, (4) is ``theta + w dt``, (6) is ``v sin(theta)``). The speed ``v`` is the velocity's
component along the heading, ``v = v_x cos(theta) + v_y sin(theta)``, and the velocity after the step is
``v`` along the new heading (eqs. (5)-(6) read at ``theta_t``). Written with ``a = w dt``,
``f1 = sin(a)/a``, ``f2 = (1 - cos a)/a``::

    x' = x + v dt (cos(theta) f1 - sin(theta) f2)        (2)   [= x - v/w sin(theta) + v/w sin(theta + w dt)]
    y' = y + v dt (sin(theta) f1 + cos(theta) f2)        (3)
    theta' = theta + w dt                                 (4)
    v_x' = v cos(theta'),  v_y' = v sin(theta'),  w' = w  (5)-(7)

which is exact at ``w -> 0`` too (series for ``|a| < 1e-4``). :func:`motion_jacobian` is G_t (tested against
finite differences). Prediction (9)-(10): ``s' = g(s)``, ``P' = G P G^T + R_t dt``: the process noise
``R_t = diag(1.0, 1.0, 0.01, 0.5, 0.5, 0.3)`` (the printed seven-row matrix read as six rows) is a covariance
per second, scaled by the step (as robot_localization scales its ``process_noise_covariance``).

Correction (11)-(13) (in (11) ``A_t`` is ``H_t``): ``K = P H^T (H P H^T + Q)^-1``, ``s += K (z - h(s))``,
``P = (I - K H) P`` (kept symmetric against round-off). Measurements (Fig. 2): GPS position ``(x, y)``; the
IMU's heading ``theta`` and yaw rate ``omega``; visual odometry's speed ``v`` (its travelled distance over its
frame interval); ``Q`` diagonal (eq. (14)); a heading innovation is wrapped to (-pi, pi]. One run is updated
with the rows together (:meth:`PaperEKF.update_vo_imu`, :meth:`PaperEKF.update_gps`) in scalar-friendly
arithmetic; a batch of runs one row at a time (equal for the linear rows). FilterPy's ``ExtendedKalmanFilter``
with the same model and rows gives the same estimates to 1e-9 (``tests/test_estimation_paper_ekf.py``) and is the
speed peer (``benchmarks/ekf_speed.py``).

Bad measurements: a non-finite value is not applied (counted in ``rejected``); with ``gate`` set, a
measurement whose normalized innovation squared exceeds it is rejected too (robot_localization's optional
``mahalanobis_threshold``; the paper's configuration has none).
"""

from __future__ import annotations

import math

import numpy as np

from irobotics.errors import check

PAPER_R_T = (1.0, 1.0, 0.01, 0.5, 0.5, 0.3)  # Table I, R_t (per second here)
X, Y, TH, VX, VY, W = range(6)


def _f12(a: np.ndarray):
    """f1 = sin(a)/a, f2 = (1 - cos a)/a and their derivatives, with series near a = 0."""
    small = np.abs(a) < 1e-4
    sa = np.where(small, 1.0, a)
    f1 = np.where(small, 1 - a * a / 6, np.sin(sa) / sa)
    f2 = np.where(small, a / 2 - a ** 3 / 24, (1 - np.cos(sa)) / sa)
    d1 = np.where(small, -a / 3 + a ** 3 / 30, (sa * np.cos(sa) - np.sin(sa)) / (sa * sa))
    d2 = np.where(small, 0.5 - a * a / 8, (sa * np.sin(sa) - (1 - np.cos(sa))) / (sa * sa))
    return f1, f2, d1, d2


def motion_model(s: np.ndarray, dt: float) -> np.ndarray:
    """g of eqs. (2)-(7): states (..., 6) one step of ``dt`` seconds ahead."""
    s = np.asarray(s, dtype=float)
    th, vx, vy, w = s[..., TH], s[..., VX], s[..., VY], s[..., W]
    c, sn = np.cos(th), np.sin(th)
    v = vx * c + vy * sn
    f1, f2, _, _ = _f12(w * dt)
    th1 = th + w * dt
    out = np.empty_like(s)
    out[..., X] = s[..., X] + v * dt * (c * f1 - sn * f2)
    out[..., Y] = s[..., Y] + v * dt * (sn * f1 + c * f2)
    out[..., TH] = th1
    out[..., VX] = v * np.cos(th1)
    out[..., VY] = v * np.sin(th1)
    out[..., W] = w
    return out


def motion_jacobian(s: np.ndarray, dt: float) -> np.ndarray:
    """G_t = dg/ds at ``s`` (..., 6) -> (..., 6, 6)."""
    s = np.asarray(s, dtype=float)
    th, vx, vy, w = s[..., TH], s[..., VX], s[..., VY], s[..., W]
    c, sn = np.cos(th), np.sin(th)
    v = vx * c + vy * sn
    vp = -vx * sn + vy * c  # dv/dtheta
    f1, f2, d1, d2 = _f12(w * dt)
    px, py = c * f1 - sn * f2, sn * f1 + c * f2
    th1 = th + w * dt
    c1, s1 = np.cos(th1), np.sin(th1)
    G = np.zeros(s.shape[:-1] + (6, 6))
    G[..., X, X] = 1.0
    G[..., X, TH] = dt * (vp * px - v * py)
    G[..., X, VX] = dt * c * px
    G[..., X, VY] = dt * sn * px
    G[..., X, W] = v * dt * dt * (c * d1 - sn * d2)
    G[..., Y, Y] = 1.0
    G[..., Y, TH] = dt * (vp * py + v * px)
    G[..., Y, VX] = dt * c * py
    G[..., Y, VY] = dt * sn * py
    G[..., Y, W] = v * dt * dt * (sn * d1 + c * d2)
    G[..., TH, TH] = 1.0
    G[..., TH, W] = dt
    G[..., VX, TH] = vp * c1 - v * s1
    G[..., VX, VX] = c * c1
    G[..., VX, VY] = sn * c1
    G[..., VX, W] = -v * s1 * dt
    G[..., VY, TH] = vp * s1 + v * c1
    G[..., VY, VX] = c * s1
    G[..., VY, VY] = sn * s1
    G[..., VY, W] = v * c1 * dt
    G[..., W, W] = 1.0
    return G


def speed(s: np.ndarray) -> np.ndarray:
    """h of the VO measurement: the speed along the heading."""
    return s[..., VX] * np.cos(s[..., TH]) + s[..., VY] * np.sin(s[..., TH])


def speed_jacobian(s: np.ndarray) -> np.ndarray:
    """dh/ds of :func:`speed`, (..., 6)."""
    H = np.zeros(s.shape)
    c, sn = np.cos(s[..., TH]), np.sin(s[..., TH])
    H[..., TH] = -s[..., VX] * sn + s[..., VY] * c
    H[..., VX] = c
    H[..., VY] = sn
    return H


def _inv3(S: np.ndarray) -> np.ndarray:
    """Inverse of a symmetric 3x3 matrix by its adjugate (cheaper than numpy's general inverse for one matrix)."""
    (a, b, c), (_, d, e), (_, _, f) = S.tolist()
    A, B, C = d * f - e * e, c * e - b * f, b * e - c * d
    det = a * A + b * B + c * C
    D, E, F = a * f - c * c, b * c - a * e, a * d - b * b
    return np.array([[A, B, C], [B, D, E], [C, E, F]]) * (1.0 / det)


def _first(a) -> float:
    if isinstance(a, float):
        return a
    if isinstance(a, np.ndarray) and a.size == 1:
        return a.item()
    return float(np.asarray(a).reshape(-1)[0])


def wrap(a):
    """Angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - a, 2 * np.pi)


class PaperEKF:
    """The paper's EKF on ``n`` independent runs at once (``x`` (n, 6), ``P`` (n, 6, 6)).

    >>> f = PaperEKF(x0=np.zeros((1, 6)), P0=np.eye(6)); f.predict(0.1); f.update_gps(np.array([[0.5, 0.0]]), 3.0)
    """

    def __init__(self, x0, P0, R_t=PAPER_R_T, gate: float | None = None):
        x0 = np.atleast_2d(np.asarray(x0, dtype=float))
        check(x0.shape[-1] == 6, "x0", f"the paper's state has 6 components, got shape {x0.shape}")
        P0 = np.asarray(P0, dtype=float)
        if P0.ndim == 2:
            P0 = np.broadcast_to(P0, (len(x0), 6, 6))
        check(P0.shape == (len(x0), 6, 6), "P0", f"needs shape ({len(x0)}, 6, 6) or (6, 6), got {P0.shape}")
        R_t = np.asarray(R_t, dtype=float)
        check(R_t.shape in ((6,), (6, 6)) and np.all(np.isfinite(R_t)), "R_t", "must be 6 variances or a 6x6 matrix")
        check(gate is None or gate > 0, "gate", f"must be > 0 or None, got {gate}")
        self.x = x0.copy()
        self.P = np.array(P0, dtype=float)
        self.R_t = np.diag(R_t) if R_t.ndim == 1 else R_t
        self.gate = gate
        self.rejected = {"nonfinite": 0, "gate": 0}
        self.accepted = 0

    @property
    def n(self) -> int:
        return len(self.x)

    def predict(self, dt: float) -> None:
        """Eqs. (9)-(10) over ``dt`` seconds."""
        if dt <= 0:
            return
        if self.n == 1:  # one run: the compiled kernel of filter_log (numpy's per-call cost dominates 6-vectors)
            from irobotics.estimation import paper_ekf_compiled as C

            x, P = self.x[0].copy(), self.P[0].copy()
            C.predict(x, P, np.ascontiguousarray(self.R_t, dtype=float), float(dt))  # kept symmetric by the updates
            self.x, self.P = x[None], P[None]
            return
        G = motion_jacobian(self.x, dt)
        self.x = motion_model(self.x, dt)
        M = G @ self.P @ np.swapaxes(G, -1, -2)
        self.P = 0.5 * (M + np.swapaxes(M, -1, -2)) + self.R_t * dt  # symmetric against round-off

    def _scalar(self, z: np.ndarray, hx: np.ndarray, H: np.ndarray | int, r: float, angle: bool = False) -> np.ndarray:
        """One scalar measurement per run: eqs. (11)-(13). ``H`` is a row (n, 6) or the index of the measured
        component. Returns the normalized innovation squared (NaN where not applied)."""
        if self.n == 1 and self.gate is None:
            return self._scalar1(_first(z), _first(hx), H, r, angle)
        z = np.broadcast_to(np.asarray(z, dtype=float), (self.n,))
        ok = np.isfinite(z)
        self.rejected["nonfinite"] += int((~ok).sum())
        nis = np.full(self.n, np.nan)
        if not ok.any():
            return nis
        if isinstance(H, (int, np.integer)):
            PH = self.P[:, :, H]
            S = PH[:, H] + r
        else:
            PH = np.einsum("nij,nj->ni", self.P, H)
            S = np.einsum("ni,ni->n", H, PH) + r
        y = np.where(ok, z - hx, 0.0)
        if angle:
            y = wrap(y)
        nis = np.where(ok, y * y / S, np.nan)
        if self.gate is not None:
            bad = ok & (nis > self.gate)
            self.rejected["gate"] += int(bad.sum())
            ok = ok & ~bad
        self.accepted += int(ok.sum())
        K = np.where(ok[:, None], PH / S[:, None], 0.0)
        self.x = self.x + K * y[:, None]
        self.P = self.P - K[:, :, None] * PH[:, None, :]
        return nis

    def _scalar1(self, z: float, hx: float, H, r: float, angle: bool) -> np.ndarray:
        """:meth:`_scalar` for one run without a gate (the same arithmetic on the 6x6 matrix)."""
        if not math.isfinite(z):
            self.rejected["nonfinite"] += 1
            return np.array([np.nan])
        P = self.P[0]
        if isinstance(H, (int, np.integer)):
            PH = P[:, H].copy()
            S = float(PH[H]) + r
        else:
            h = H.reshape(6)
            PH = P @ h
            S = float(h @ PH) + r
        y = z - hx
        if angle:
            y = math.pi - (math.pi - y) % (2 * math.pi)
        K = PH * (1.0 / S)
        self.x[0] += K * y
        P -= K[:, None] * PH
        P += P.T
        P *= 0.5
        self.accepted += 1
        return np.array([y * y / S])

    def _linear1(self, i: int, j: int, yi: float, yj: float, ri: float, rj: float) -> None:
        """Joint update of the components ``i``, ``j`` of one run (equal to the two scalar updates: a linear ``h``)."""
        P = self.P[0]
        Pc = P[:, (i, j)]
        a, b, d = Pc[i, 0] + ri, Pc[i, 1], Pc[j, 1] + rj
        det = a * d - b * b
        K = Pc @ np.array([[d, -b], [-b, a]]) * (1.0 / det)
        self.x[0] += K @ np.array([yi, yj])
        P -= K @ Pc.T
        P += P.T
        P *= 0.5
        self.accepted += 2

    def update_heading_rate(self, z_theta, z_omega, sigma_theta: float, sigma_omega: float) -> None:
        """:meth:`update_heading` and :meth:`update_yaw_rate` together."""
        if self.n == 1 and self.gate is None:
            zt, zw = _first(z_theta), _first(z_omega)
            if math.isfinite(zt) and math.isfinite(zw):
                x = self.x[0]
                yt = zt - float(x[TH])
                yt = math.pi - (math.pi - yt) % (2 * math.pi)
                self._linear1(TH, W, yt, zw - float(x[W]), sigma_theta ** 2, sigma_omega ** 2)
                return
        self.update_heading(z_theta, sigma_theta)
        self.update_yaw_rate(z_omega, sigma_omega)

    def update_vo_imu(self, z_v, z_theta, z_omega, sigma_v: float, sigma_theta: float, sigma_omega: float) -> None:
        """VO speed, IMU heading and yaw rate as one 3-row update (eqs. (11)-(13) with h and H of all three at the
        prior; FilterPy's update with the same rows gives the same result). A missing reading falls back to the
        readings one at a time."""
        if self.n == 1 and self.gate is None:
            zv, zt, zw = _first(z_v), _first(z_theta), _first(z_omega)
            if math.isfinite(zv) and math.isfinite(zt) and math.isfinite(zw):
                _, _, th, vx, vy, w = self.x[0].tolist()
                c, sn = math.cos(th), math.sin(th)
                H = np.array([[0.0, 0.0, -vx * sn + vy * c, c, sn, 0.0], [0.0, 0.0, 1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]])
                P = self.P[0]
                PHt = P @ H.T
                S = H @ PHt
                S[0, 0] += sigma_v * sigma_v
                S[1, 1] += sigma_theta * sigma_theta
                S[2, 2] += sigma_omega * sigma_omega
                K = PHt @ _inv3(S)
                yt = zt - th
                yt = math.pi - (math.pi - yt) % (2 * math.pi)
                self.x[0] += K @ np.array([zv - (vx * c + vy * sn), yt, zw - w])
                P -= K @ PHt.T
                P += P.T  # round-off asymmetry grows through the tight heading row: keep P symmetric
                P *= 0.5
                self.accepted += 3
                return
        self.update_speed(z_v, sigma_v)
        self.update_heading(z_theta, sigma_theta)
        self.update_yaw_rate(z_omega, sigma_omega)

    def filter_log(self, t0: float, ev_t, ev_kind, ev_idx, vo_speed, heading, yaw_rate, fixes, sigma_v: float,
                   sigma_theta: float, sigma_omega: float, sigma_gps: float, use_gps: bool = True, use_vo: bool = True,
                   use_imu: bool = True):
        """A whole log through the compiled filter (:func:`irobotics.estimation.paper_ekf_compiled.filter_log`, the
        same arithmetic as :meth:`predict` and the updates, microseconds per event): events ``ev_t``, ``ev_kind``
        (0: VO frame with the IMU heading and yaw rate, 1: GPS epoch), ``ev_idx``, in time order from ``t0`` (an
        event at or before the last time is applied without a prediction, as :meth:`predict` does); readings
        ``vo_speed``, ``heading`` (n, K), ``yaw_rate`` (K,) or (n, K), ``fixes`` (n, M, 2). Per GPS epoch: estimates
        ``xy`` (n, M, 2), heading ``yaw`` (n, M), covariance ``cov`` (n, M, 2, 2) (NaN at epochs without an event).
        The state, ``rejected`` and ``accepted`` are updated as by the step-by-step methods."""
        from irobotics.estimation import paper_ekf_compiled as C

        n = self.n
        ev_t = np.ascontiguousarray(ev_t, dtype=float)
        check(bool(np.all(np.diff(ev_t) >= 0)), "ev_t", "events must be in time order")  # one before t0: no prediction
        fixes = np.ascontiguousarray(np.broadcast_to(np.asarray(fixes, dtype=float)[..., :2], (n,) + np.shape(fixes)[-2:-1] + (2,)))
        K = np.shape(vo_speed)[-1]

        def runs(a):
            return np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=float), (n, K)))

        M = fixes.shape[1]
        xy, yaw, cov = np.full((n, M, 2), np.nan), np.full((n, M), np.nan), np.full((n, M, 2, 2), np.nan)
        counts = np.zeros(3, dtype=np.int64)
        x, P = np.ascontiguousarray(self.x), np.ascontiguousarray(self.P)
        C.filter_log(x, P, np.ascontiguousarray(self.R_t, dtype=float), float(t0), ev_t,
                     np.ascontiguousarray(ev_kind, dtype=np.int64), np.ascontiguousarray(ev_idx, dtype=np.int64),
                     runs(vo_speed), runs(heading), runs(yaw_rate), fixes, bool(use_gps), bool(use_vo), bool(use_imu),
                     float(sigma_v), float(sigma_theta), float(sigma_omega), float(sigma_gps),
                     math.inf if self.gate is None else float(self.gate), xy, yaw, cov, counts)
        self.x, self.P = x, P
        self.rejected["nonfinite"] += int(counts[C.NONFINITE])
        self.rejected["gate"] += int(counts[C.GATED])
        self.accepted += int(counts[C.ACCEPTED])
        return xy, yaw, cov

    def update_gps(self, z_xy: np.ndarray, sigma) -> None:
        """GPS position (n, 2) with standard deviation ``sigma`` (metres; scalar or (2,))."""
        z_xy = np.atleast_2d(np.asarray(z_xy, dtype=float))
        sx, sy = np.broadcast_to(np.asarray(sigma, dtype=float), (2,))
        if self.n == 1 and self.gate is None and np.isfinite(z_xy).all():
            self._linear1(X, Y, float(z_xy[0, 0] - self.x[0, X]), float(z_xy[0, 1] - self.x[0, Y]), sx * sx, sy * sy)
            return
        bad = ~np.isfinite(z_xy).all(axis=1)  # a fix with a missing coordinate is dropped whole
        z_xy = np.where(bad[:, None], np.nan, z_xy)
        self._scalar(z_xy[:, 0], self.x[:, X], X, sx * sx)
        self.rejected["nonfinite"] -= int(bad.sum())  # counted once per fix
        self._scalar(z_xy[:, 1], self.x[:, Y], Y, sy * sy)

    def update_heading(self, z_theta, sigma: float) -> None:
        """IMU (magnetometer) heading in radians."""
        self._scalar(z_theta, self.x[:, TH], TH, sigma * sigma, angle=True)

    def update_yaw_rate(self, z_omega, sigma: float) -> None:
        """IMU yaw rate in rad/s."""
        self._scalar(z_omega, self.x[:, W], W, sigma * sigma)

    def update_speed(self, z_v, sigma: float) -> None:
        """Visual odometry (or any odometry) speed in m/s."""
        if self.n == 1 and self.gate is None:
            _, _, th, vx, vy, _ = self.x[0].tolist()
            c, sn = math.cos(th), math.sin(th)
            self._scalar1(_first(z_v), vx * c + vy * sn, np.array([0.0, 0.0, -vx * sn + vy * c, c, sn, 0.0]), sigma * sigma, False)
            return
        self._scalar(z_v, speed(self.x), speed_jacobian(self.x), sigma * sigma)
