"""A 15-state error-state EKF (ESKF) for GPS / IMU / visual-odometry fusion, batched over Monte Carlo runs.

Beyond Cai, Kao, Lin (iRobotics 2(3), 2019), whose EKF (robot_localization's 6-D planar state) carries neither
3-D attitude nor IMU biases. Nominal state per run: position ``p``, velocity ``v`` (navigation frame: local
east-north-up, gravity ``(0, 0, -g)``), attitude ``R`` (body to navigation), accelerometer bias ``b_a`` and
gyroscope bias ``b_g``. Error state (15): ``dp, dv, dtheta, db_a, db_g`` with the attitude error in the body
frame, ``R_true = R Exp(dtheta)`` (Sola, "Quaternion kinematics for the error-state Kalman filter", 2017, the
local-error convention of sec. 7).

* Mechanization at the IMU rate (:meth:`ESKF.propagate`): per sample ``R <- R Exp((w - b_g) dt)``,
  ``a = R (f - b_a) + g``, ``p <- p + v dt + a dt^2 / 2``, ``v <- v + a dt``; the rotation increments of a block
  of samples are computed at once, only the 3x3 products are sequential.
* Covariance: once per block (the interval between two measurements, 0.1 s for 10 Hz VO) with the block's
  mean specific force and rate, ``Phi = I + F T + (F T)^2 / 2 + (F T)^3 / 6`` (
  ``tests/test_estimation_eskf.py`` checks it against ``scipy.linalg.expm``), ``Q_d = G Q_c G^T T``::

      d(dp)/dt = dv,   d(dv)/dt = -R [f - b_a]x dtheta - R db_a - R n_a,
      d(dtheta)/dt = -[w - b_g]x dtheta - db_g - n_g,   d(db_a)/dt = n_ba,   d(db_g)/dt = n_bg.

* Updates (``P <- P - K S K^T``; P is symmetrized at every propagation): GPS position (:meth:`ESKF.update_position`), VO body-frame velocity
  (:meth:`ESKF.update_body_velocity`: ``h = R^T v``, ``H = [0, R^T, [R^T v]x, 0, 0]``; the lateral and vertical
  components are the vehicle's non-holonomic constraint), compass heading (:meth:`ESKF.update_heading`, the
  paper's IMU heading). A measurement whose normalized innovation squared
  exceeds the chi-square quantile ``gate`` (e.g. 0.999 for 3 degrees of freedom) is rejected and counted, so a
  multipath outlier or a fix far outside the map does not move the state; a non-finite measurement is skipped
  and counted. During a GPS outage the filter dead-reckons on IMU + VO and its covariance grows.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.stats import chi2

from irobotics.errors import check

P_, V_, TH_, BA_, BG_ = (slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12), slice(12, 15))
_I3 = np.eye(3)


def chi2_gate(prob: float, dof: int) -> float:
    """The chi-square quantile of a gate probability (cached: scipy's ppf costs more than an update)."""
    return _chi2_cached(float(prob), int(dof))


@lru_cache(maxsize=64)
def _chi2_cached(prob: float, dof: int) -> float:
    return float(chi2.ppf(prob, dof))


def skew(v: np.ndarray) -> np.ndarray:
    """[v]x for vectors (..., 3) -> (..., 3, 3)."""
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    o = np.zeros(v.shape[:-1] + (9,))
    o[..., 1], o[..., 2], o[..., 3], o[..., 5], o[..., 6], o[..., 7] = -z, y, z, -x, -y, x
    return o.reshape(v.shape[:-1] + (3, 3))


def so3_exp(phi: np.ndarray) -> np.ndarray:
    """Rodrigues: rotation vectors (..., 3) -> rotation matrices (..., 3, 3), ``I + a K + b K^2`` with
    ``K^2 = phi phi^T - |phi|^2 I``; series for tiny angles."""
    th2 = (phi * phi).sum(-1)[..., None, None]
    if np.all(th2 > 1e-16):
        th = np.sqrt(th2)
        a, b = np.sin(th) / th, (1 - np.cos(th)) / th2
    else:
        small = th2 < 1e-16
        th = np.sqrt(np.where(small, 1.0, th2))
        a = np.where(small, 1.0 - th2 / 6, np.sin(th) / th)
        b = np.where(small, 0.5 - th2 / 24, (1 - np.cos(th)) / (th * th))
    K2 = phi[..., :, None] * phi[..., None, :] - th2 * _I3
    return _I3 + a * skew(phi) + b * K2


def yaw_of(R: np.ndarray) -> np.ndarray:
    return np.arctan2(R[..., 1, 0], R[..., 0, 0])


def rot_zyx(yaw, pitch, roll) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll) for arrays of angles (n,) -> (n, 3, 3)."""
    yaw, pitch, roll = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (yaw, pitch, roll))
    cy, sy, cp, sp, cr, sr = np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch), np.cos(roll), np.sin(roll)
    R = np.empty(yaw.shape + (3, 3))
    R[..., 0, 0], R[..., 0, 1], R[..., 0, 2] = cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr
    R[..., 1, 0], R[..., 1, 1], R[..., 1, 2] = sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr
    R[..., 2, 0], R[..., 2, 1], R[..., 2, 2] = -sp, cp * sr, cp * cr
    return R


@dataclass(frozen=True)
class ImuNoise:
    """Continuous-time densities: accelerometer (m/s^2/sqrt(Hz)), gyroscope (rad/s/sqrt(Hz)) white noise and the
    bias random walks (m/s^3/sqrt(Hz), rad/s^2/sqrt(Hz))."""

    acc: float = 0.5
    gyro: float = 0.01
    acc_bias: float = 0.001
    gyro_bias: float = 1e-5
    gyro_scale: float = 0.0  # 1/sqrt(Hz): rate-proportional attitude noise (scale-factor error, mis-modelled turns)

    def __post_init__(self) -> None:
        for k in ("acc", "gyro", "acc_bias", "gyro_bias"):
            check(getattr(self, k) > 0, f"imu_noise.{k}", f"must be > 0, got {getattr(self, k)}")
        check(self.gyro_scale >= 0, "imu_noise.gyro_scale", f"must be >= 0, got {self.gyro_scale}")


class ESKF:
    """The error-state filter on ``n`` runs: nominal ``p, v`` (n, 3), ``R`` (n, 3, 3), ``ba, bg`` (n, 3); ``P`` (n, N, N)
    with N = 15, plus 1 with ``vo_scale_rw`` (the VO scale error ``s``: VO reports ``(1 + s)`` times the forward speed,
    ``s`` a random walk of that density per sqrt(s)) and plus 3 with ``gps_bias_rw`` (a random-walk bias ``b`` of the
    GPS fixes, ``z = p + b``: the slowly varying error of a consumer receiver, which white noise does not describe
    and which keeps the position covariance honest) and plus 1 with ``compass_bias_rw`` (the compass offset ``c``:
    it reads ``yaw + c``)."""

    def __init__(self, p0, v0, R0, P0, noise: ImuNoise = ImuNoise(), gravity: float = 9.8, ba0=None, bg0=None,
                 vo_scale_rw: float | None = None, gps_bias_rw: float | None = None, compass_bias_rw: float | None = None,
                 compiled: bool = True):
        self.p = np.array(np.atleast_2d(p0), dtype=float)
        n = len(self.p)
        self.v = np.array(np.broadcast_to(np.atleast_2d(v0), (n, 3)), dtype=float)
        R0 = np.asarray(R0, dtype=float)
        self.R = np.array(np.broadcast_to(R0, (n, 3, 3)), dtype=float)
        self.ba = np.zeros((n, 3)) if ba0 is None else np.array(np.broadcast_to(ba0, (n, 3)), dtype=float)
        self.bg = np.zeros((n, 3)) if bg0 is None else np.array(np.broadcast_to(bg0, (n, 3)), dtype=float)
        self.vo_scale_rw, self.gps_bias_rw = vo_scale_rw, gps_bias_rw
        N = 15
        self.SC = None
        if vo_scale_rw is not None:
            check(vo_scale_rw > 0, "vo_scale_rw", f"must be > 0 or None, got {vo_scale_rw}")
            self.SC, N = N, N + 1
        self.GB = None
        if gps_bias_rw is not None:
            check(gps_bias_rw > 0, "gps_bias_rw", f"must be > 0 or None, got {gps_bias_rw}")
            self.GB, N = np.arange(N, N + 3), N + 3
        self.CB = None
        self.compass_bias_rw = compass_bias_rw
        if compass_bias_rw is not None:
            check(compass_bias_rw > 0, "compass_bias_rw", f"must be > 0 or None, got {compass_bias_rw}")
            self.CB, N = N, N + 1
        self.dim = N
        self.cb = np.zeros(n)
        self.scale = np.zeros(n)
        self.gb = np.zeros((n, 3))
        P0 = np.asarray(P0, dtype=float)
        if P0.ndim == 1:
            P0 = np.diag(P0)
        check(P0.shape[-1] == N, "P0", f"needs {N} variances, a {N}x{N} matrix or (n, {N}, {N}), got {P0.shape}")
        self.P = np.array(np.broadcast_to(P0, (n, N, N)), dtype=float)
        check(np.all(np.isfinite(self.p)) and np.all(np.isfinite(self.v)) and np.all(np.isfinite(self.R)), "x0",
              "the initial state must be finite")
        self.noise = noise
        self.compiled = compiled  # numba kernels (eskf_compiled); False: the numpy reference below
        self._owned = ()  # the state arrays last checked C-contiguous, writable float64
        self.g = np.array([0.0, 0.0, -gravity])
        self.rejected = {"nonfinite": 0, "gate": 0}
        self.accepted = 0
        self._q123 = None
        self._I = np.eye(N)
        self._pos_cols = np.r_[0:3] if self.GB is None else np.r_[0:3, self.GB]
        self._vel_cols = np.r_[3:9] if self.SC is None else np.r_[3:9, self.SC]
        self._vh_cols = np.r_[3:9, [] if self.SC is None else [self.SC], [] if self.CB is None else [self.CB]].astype(int)

    @property
    def n(self) -> int:
        return len(self.p)

    # -- prediction -------------------------------------------------------------------------------------------
    def propagate(self, acc: np.ndarray, gyro: np.ndarray, dt: np.ndarray) -> None:
        """Mechanize a block of IMU samples: ``acc``, ``gyro`` (K, 3) shared by all runs or (n, K, 3); ``dt`` (K,)."""
        dt = np.asarray(dt, dtype=float)
        K = len(dt)
        if K == 0:
            return
        acc = acc[None] if acc.ndim == 2 else acc
        gyro = gyro[None] if gyro.ndim == 2 else gyro
        if self.compiled:
            from irobotics.estimation import eskf_compiled as C

            if self._q123 is None:
                self._Qd(0.0)
            self._own()
            C.propagate(self.p, self.v, self.R, self.ba, self.bg, self.P, np.ascontiguousarray(acc, dtype=float),
                        np.ascontiguousarray(gyro, dtype=float), np.ascontiguousarray(dt), self.g, *self._q123,
                        float(self.noise.gyro_scale))
            return
        dt3 = dt[None, :, None]
        w = gyro - self.bg[:, None, :]
        f = acc - self.ba[:, None, :]
        dR = so3_exp(w * dt3)
        Rs = np.empty((self.n, K + 1, 3, 3))
        Rs[:, 0] = self.R
        for k in range(K):
            np.matmul(Rs[:, k], dR[:, k], out=Rs[:, k + 1])
        a = np.matmul(Rs[:, :-1], f[..., None])[..., 0] + self.g
        adt = a * dt3
        v_before = self.v[:, None, :] + np.cumsum(adt, axis=1) - adt
        self.p = self.p + ((v_before + 0.5 * adt) * dt3).sum(axis=1)
        self.v = self.v + adt.sum(axis=1)
        T = float(dt.sum())
        Rm = Rs[:, K // 2]
        fm = (f * dt3).sum(axis=1) / T
        wm = (w * dt3).sum(axis=1) / T
        self.R = Rs[:, -1]
        FT = np.zeros((self.n, self.dim, self.dim))  # F T, F of the error dynamics above (the extra states are random walks)
        FT[:, P_, V_] = _I3 * T
        FT[:, V_, TH_] = -(Rm @ skew(fm)) * T
        FT[:, V_, BA_] = -Rm * T
        FT[:, TH_, TH_] = -skew(wm) * T
        FT[:, TH_, BG_] = -_I3 * T
        FT2 = FT @ FT
        Phi = self._I + FT + FT2 / 2 + FT2 @ FT / 6
        P = Phi @ self.P @ np.swapaxes(Phi, 1, 2)
        self.P = 0.5 * (P + np.swapaxes(P, 1, 2)) + self._Qd(T)
        if self.noise.gyro_scale > 0:
            qs = (self.noise.gyro_scale * wm) ** 2 * T
            self.P[:, 6, 6] += qs[:, 0]
            self.P[:, 7, 7] += qs[:, 1]
            self.P[:, 8, 8] += qs[:, 2]

    def _Qd(self, T: float) -> np.ndarray:
        """Discrete process noise of a block of ``T`` seconds: ``Q1 T + Q2 T^2 + Q3 T^3`` (the integrated
        accelerometer noise adds the T^2 and T^3 position terms)."""
        if self._q123 is None:
            nz = self.noise
            extra = (([self.vo_scale_rw ** 2] if self.SC is not None else []) + ([self.gps_bias_rw ** 2] * 3 if self.GB is not None else [])
                     + ([self.compass_bias_rw ** 2] if self.CB is not None else []))
            q1 = np.concatenate([np.zeros(3), np.full(3, nz.acc ** 2), np.full(3, nz.gyro ** 2), np.full(3, nz.acc_bias ** 2),
                                 np.full(3, nz.gyro_bias ** 2), np.asarray(extra, dtype=float)])
            Q1, Q2, Q3 = np.diag(q1), np.zeros((self.dim, self.dim)), np.zeros((self.dim, self.dim))
            Q2[P_, V_] = Q2[V_, P_] = _I3 * nz.acc ** 2 / 2
            Q3[P_, P_] = _I3 * nz.acc ** 2 / 3
            self._q123 = (Q1, Q2, Q3)
        Q1, Q2, Q3 = self._q123
        return Q1 * T + Q2 * (T * T) + Q3 * (T * T * T)

    def _own(self) -> None:
        """Make the state arrays contiguous and writable (the compiled kernels update them in place)."""
        arrays = (self.p, self.v, self.R, self.ba, self.bg, self.P, self.scale, self.gb, self.cb)
        if len(self._owned) == len(arrays) and all(a is b for a, b in zip(arrays, self._owned)):  # checked before
            return
        for k, a in zip(("p", "v", "R", "ba", "bg", "P", "scale", "gb", "cb"), arrays):
            if not (a.flags.c_contiguous and a.flags.writeable and a.dtype == np.float64):
                setattr(self, k, np.array(a, dtype=float, order="C"))
        self._owned = (self.p, self.v, self.R, self.ba, self.bg, self.P, self.scale, self.gb, self.cb)

    # -- updates ----------------------------------------------------------------------------------------------
    def _update_compiled(self, y: np.ndarray, H: np.ndarray, Rm: np.ndarray, gate: float | None, ok: np.ndarray,
                         force: np.ndarray | None = None) -> np.ndarray:
        """:meth:`_update` with full-width rows ``H`` (n, m, N), compiled (eskf_compiled.update)."""
        from irobotics.estimation import eskf_compiled as C

        self._own()
        n, m = y.shape
        thr = np.inf if gate is None else chi2_gate(gate, m)
        counts = np.zeros(2, dtype=np.int64)
        nis = np.empty(n)
        force = np.zeros(n, dtype=bool) if force is None else np.ascontiguousarray(force, dtype=bool)
        C.update(self.p, self.v, self.R, self.ba, self.bg, self.scale, self.gb, self.cb, self.P,
                 np.ascontiguousarray(np.where(ok[:, None], y, 0.0)), np.ascontiguousarray(H, dtype=float),
                 np.ascontiguousarray(Rm, dtype=float), thr, np.ascontiguousarray(ok, dtype=bool), force,
                 -1 if self.SC is None else int(self.SC), -1 if self.GB is None else int(self.GB[0]),
                 -1 if self.CB is None else int(self.CB), counts, nis)
        self.rejected["gate"] += int(counts[0])
        self.accepted += int(counts[1])
        return nis

    def _update(self, y: np.ndarray, H: np.ndarray, Rm: np.ndarray, gate: float | None, ok: np.ndarray,
                cols, force: np.ndarray | None = None) -> np.ndarray:
        """Kalman update of the runs where ``ok``; ``y`` (n, m) innovations, ``H`` (n, m, c) the nonzero columns
        ``cols`` of the Jacobian, ``Rm`` (m, m). ``P = P - K S K^T`` (symmetrized). Returns the normalized
        innovation squared (NaN where not applied)."""
        m = y.shape[1]
        if not ok.all():
            y = np.where(ok[:, None], y, 0.0)
        PHt = self.P[:, :, cols] @ np.swapaxes(H, 1, 2)  # (n, N, m)
        S = H @ PHt[:, cols, :] + Rm
        Sinv = np.linalg.inv(S)
        Sinv_y = (Sinv @ y[..., None])[..., 0]
        nis = (y * Sinv_y).sum(axis=1)
        if gate is not None:
            bad = ok & (nis > chi2_gate(gate, m))
            if force is not None:
                bad &= ~force
            self.rejected["gate"] += int(bad.sum())
            ok = ok & ~bad
        self.accepted += int(ok.sum())
        K = PHt @ Sinv
        if not ok.all():
            K = np.where(ok[:, None, None], K, 0.0)
        self.P = self.P - K @ np.swapaxes(PHt, 1, 2)  # symmetrized once per propagation
        self._inject((K @ y[..., None])[..., 0])
        return np.where(ok, nis, np.nan)

    def _inject(self, dx: np.ndarray) -> None:
        self.p += dx[:, P_]
        self.v += dx[:, V_]
        self.R = self.R @ so3_exp(dx[:, TH_])
        self.ba += dx[:, BA_]
        self.bg += dx[:, BG_]
        if self.SC is not None:
            self.scale += dx[:, self.SC]
        if self.GB is not None:
            self.gb += dx[:, self.GB]
        if self.CB is not None:
            self.cb += dx[:, self.CB]

    def _finite(self, z: np.ndarray) -> np.ndarray:
        ok = np.isfinite(z).all(axis=1)
        self.rejected["nonfinite"] += int((~ok).sum())
        return ok

    def update_position(self, z: np.ndarray, cov: np.ndarray, gate: float | None = 0.999,
                        reacquire: np.ndarray | None = None) -> np.ndarray:
        """GPS position fixes ``z`` (n, 3) with covariance ``cov`` (3, 3). Runs flagged in ``reacquire`` (n,) (their
        fixes were rejected several times in a row: the filter, not the receiver, has drifted) take the fix
        whatever its innovation, after their position covariance is widened by the squared innovation."""
        z = np.broadcast_to(np.asarray(z, dtype=float), (self.n, 3))
        ok = self._finite(z)
        y = np.where(ok[:, None], z - self.p - self.gb, 0.0)
        if reacquire is not None and reacquire.any():
            r = reacquire & ok
            idx = np.flatnonzero(r)
            self.P[idx, 0:3, 0:3] += np.einsum("ni,ij->nij", y[idx] ** 2, _I3)
        H = np.broadcast_to(_I3 if self.GB is None else np.hstack([_I3, _I3]), (self.n, 3, len(self._pos_cols)))
        if self.compiled:
            Hf = np.zeros((self.n, 3, self.dim))
            Hf[:, :, self._pos_cols] = H
            return self._update_compiled(y, Hf, cov, gate, ok, force=reacquire)
        return self._update(y, H, cov, gate, ok, self._pos_cols, force=reacquire)

    def update_body_velocity(self, z: np.ndarray, cov: np.ndarray, gate: float | None = None) -> np.ndarray:
        """Body-frame velocity ``z`` (n, 3) (VO forward speed; lateral / vertical: the non-holonomic constraint)."""
        z = np.broadcast_to(np.asarray(z, dtype=float), (self.n, 3))
        ok = self._finite(z)
        Rt = np.swapaxes(self.R, 1, 2)
        vb = np.einsum("nij,nj->ni", Rt, self.v)
        H = np.concatenate([Rt, skew(vb)], axis=2)  # columns dv, dtheta
        h = vb.copy()
        if self.SC is not None:  # forward component (1 + s) vb_x
            k = 1.0 + self.scale
            h[:, 0] *= k
            H[:, 0, :] *= k[:, None]
            H = np.concatenate([H, np.zeros((self.n, 3, 1))], axis=2)
            H[:, 0, 6] = vb[:, 0]
        return self._update(np.where(ok[:, None], z - h, 0.0), H, cov, gate, ok, self._vel_cols)

    def update_heading(self, z_yaw: np.ndarray, sigma: float, gate: float | None = None) -> np.ndarray:
        """Compass heading (yaw of ``R``, radians) ``z_yaw`` (n,): ``H = [0, sin(roll), cos(roll)] / cos(pitch)`` on
        the attitude error (the body rates to yaw rate row of the Euler kinematics)."""
        z = np.broadcast_to(np.asarray(z_yaw, dtype=float), (self.n,))[:, None]
        ok = self._finite(z)
        R = self.R
        pitch = -np.arcsin(np.clip(R[:, 2, 0], -1, 1))
        roll = np.arctan2(R[:, 2, 1], R[:, 2, 2])
        H = np.zeros((self.n, 1, 3 if self.CB is None else 4))
        H[:, 0, 1], H[:, 0, 2] = np.sin(roll) / np.cos(pitch), np.cos(roll) / np.cos(pitch)
        cols = np.r_[6:9]
        if self.CB is not None:  # the compass reads yaw + its offset
            H[:, 0, 3] = 1.0
            cols = np.r_[6:9, self.CB]
        y = np.angle(np.exp(1j * (z[:, 0] - yaw_of(R) - self.cb)))[:, None]
        return self._update(np.where(ok[:, None], y, 0.0), H, np.array([[sigma * sigma]]), gate, ok, cols)

    def update_velocity_heading(self, z_v: np.ndarray, cov_v: np.ndarray, z_yaw: np.ndarray, sigma_yaw: float,
                                gate: float | None = None) -> np.ndarray:
        """:meth:`update_body_velocity` and :meth:`update_heading` as one 4-row update (the same result: the two
        noises are independent; one factorization instead of two)."""
        zv = np.asarray(z_v, dtype=float).reshape(self.n, 3)
        zy = np.asarray(z_yaw, dtype=float).reshape(self.n)
        ok_v, ok_y = np.isfinite(zv).all(1), np.isfinite(zy)
        if not (ok_v.all() and ok_y.all()):  # a missing reading: the two updates one after the other
            self.update_body_velocity(zv, cov_v, gate)
            return self.update_heading(zy, sigma_yaw, gate)
        Rm = np.zeros((4, 4))
        Rm[:3, :3] = cov_v
        Rm[3, 3] = sigma_yaw ** 2
        if self.compiled:
            from irobotics.estimation import eskf_compiled as C

            self._own()
            y, H = C.velocity_heading_rows(self.v, self.R, self.scale, self.cb, np.ascontiguousarray(zv), np.ascontiguousarray(zy),
                                           self.dim, -1 if self.SC is None else int(self.SC), -1 if self.CB is None else int(self.CB))
            return self._update_compiled(y, H, Rm, gate, ok_v)
        R = self.R
        Rt = np.swapaxes(R, 1, 2)
        vb = np.einsum("nij,nj->ni", Rt, self.v)
        cols = self._vh_cols
        H = np.zeros((self.n, 4, len(cols)))
        H[:, :3, 0:3] = Rt
        H[:, :3, 3:6] = skew(vb)
        h = vb.copy()
        if self.SC is not None:
            k = 1.0 + self.scale
            h[:, 0] *= k
            H[:, 0, :6] *= k[:, None]
            H[:, 0, 6] = vb[:, 0]
        pitch = -np.arcsin(np.clip(R[:, 2, 0], -1, 1))
        roll = np.arctan2(R[:, 2, 1], R[:, 2, 2])
        H[:, 3, 4], H[:, 3, 5] = np.sin(roll) / np.cos(pitch), np.cos(roll) / np.cos(pitch)
        if self.CB is not None:
            H[:, 3, -1] = 1.0
        y = np.empty((self.n, 4))
        y[:, :3] = zv - h
        y[:, 3] = np.angle(np.exp(1j * (zy - yaw_of(R) - self.cb)))
        out = self._update(y, H, Rm, gate, ok_v, cols)
        return out
