"""The filters of Cai, Kao, Lin (iRobotics 2(3), 2019) and beyond, run on the KITTI drive with degraded sensors.

:func:`make_sensors` builds one sensor set per seed from the drive (the real 100 Hz IMU, shared; GPS, VO and a
compass made from the OXTS truth by :mod:`irobotics.estimation.degradation`). :func:`run_eskf`,
:func:`run_paper_ekf` and :func:`run_gps_only` run all seeds at once (batched) and return a :class:`Track` at the
GPS epochs (the times of the ground truth). All filters start at the second epoch (the first IMU sample after
the log's 1.9 s gap) from the same causal initialization (:func:`initial_state`): the first fix as position,
the heading of the first two fixes (its standard deviation from the fixes' noise over the distance between
them) or the first compass reading where that is more certain (a slow robot), the first VO speed along it,
level attitude from the first accelerometer samples.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline

from irobotics.datasets.kitti import GRAVITY, KittiDrive
from irobotics.errors import check
from irobotics.estimation.degradation import DegradedGps, GpsModel, VisualOdometry, VoModel, compass, degrade_gps, visual_odometry
from irobotics.estimation.eskf import ESKF, ImuNoise, chi2_gate, rot_zyx
from irobotics.estimation.paper_ekf import PAPER_R_T, PaperEKF

START = 1  # index of the first filtered epoch


@dataclass
class Sensors:
    seeds: list
    gps: DegradedGps
    vo: VisualOdometry
    heading: np.ndarray  # (n, K) compass at the VO frame times
    yaw_rate: np.ndarray  # (K,) or (n, K): mean gyroscope z over each VO frame interval
    map_box: np.ndarray  # (2, 2) [[xmin, ymin], [xmax, ymax]]: fixes outside are rejected
    gps_model: GpsModel
    vo_model: VoModel

    @property
    def n(self) -> int:
        return len(self.seeds)


@dataclass
class Track:
    """Estimates at the GPS epochs ``t`` (M,): ``xyz`` (n, M, 3), ``R`` (n, M, 3, 3) or None, ``cov_xy`` (n, M, 2, 2)
    or None; ``rejected`` counts of measurements not applied; ``extra`` (biases...)."""

    t: np.ndarray
    xyz: np.ndarray
    R: np.ndarray | None
    cov_xy: np.ndarray | None
    rejected: dict
    extra: dict = field(default_factory=dict)


def truth_spline(drive: KittiDrive) -> CubicSpline:
    """The OXTS positions as a C2 function of time (for VO increments and headings between epochs)."""
    return CubicSpline(drive.gps_t, drive.gps_xyz, axis=0)


def true_heading(spline: CubicSpline, t: np.ndarray, min_speed: float = 0.5) -> np.ndarray:
    """Heading of the true velocity at ``t``; held where the vehicle is slower than ``min_speed``."""
    v = spline(t, 1)
    h = np.arctan2(v[:, 1], v[:, 0])
    slow = np.hypot(v[:, 0], v[:, 1]) < min_speed
    for i in np.flatnonzero(slow):
        h[i] = h[i - 1] if i else h[i]
    return np.unwrap(h)


def make_sensors(drive: KittiDrive, seeds, gps_model: GpsModel = GpsModel(), vo_model: VoModel = VoModel(),
                 compass_sigma: float = np.radians(3.0), compass_offset: float = np.radians(1.0),
                 map_margin_m: float = 500.0) -> Sensors:
    seeds = [int(s) for s in np.atleast_1d(seeds)]
    check(len(seeds) >= 1, "seeds", "need at least one seed")
    spline = truth_spline(drive)
    gps = degrade_gps(drive.gps_t, drive.gps_xyz, seeds, gps_model)
    vo = visual_odometry(spline, drive.gps_t[START], drive.gps_t[-1], seeds, vo_model)
    heading = compass(true_heading(spline, vo.t), seeds, compass_sigma, compass_offset)
    edges = np.concatenate([[vo.t[0] - 1.0 / vo_model.rate_hz], vo.t])
    idx = np.searchsorted(drive.imu_t, edges, side="right")
    cs = np.concatenate([[0.0], np.cumsum(drive.gyro[:, 2] * drive.imu_dt)])
    ct = np.concatenate([[0.0], np.cumsum(drive.imu_dt)])
    span = np.maximum(ct[idx[1:]] - ct[idx[:-1]], 1e-9)
    yaw_rate = (cs[idx[1:]] - cs[idx[:-1]]) / span
    lo, hi = drive.gps_xyz[:, :2].min(0) - map_margin_m, drive.gps_xyz[:, :2].max(0) + map_margin_m
    return Sensors(seeds, gps, vo, heading, yaw_rate, np.stack([lo, hi]), gps_model, vo_model)


def _screened_fixes(sensors: Sensors) -> tuple[np.ndarray, np.ndarray]:
    """Fixes with those outside the map set to NaN, and the mask of those."""
    xyz = sensors.gps.xyz.copy()
    xy = xyz[..., :2]
    with np.errstate(invalid="ignore"):
        out = np.isfinite(xy).all(-1) & ((xy < sensors.map_box[0]).any(-1) | (xy > sensors.map_box[1]).any(-1))
    xyz[out] = np.nan
    return xyz, out


def initial_state(sensors: Sensors, compass_sigma: float | None = None) -> dict:
    """The causal initialization shared by every filter (see the module docstring). With ``compass_sigma``, the
    heading is the first compass reading when that is more certain than the heading of the first two fixes."""
    z = sensors.gps.xyz
    d = z[:, START, :2] - z[:, START - 1, :2]
    dist = np.linalg.norm(d, axis=1)
    yaw = np.arctan2(d[:, 1], d[:, 0])
    sig_yaw = np.clip(np.sqrt(2) * sensors.gps_model.sigma_h / np.maximum(dist, 1e-3), np.radians(2), np.pi)
    if compass_sigma is not None:
        use = sig_yaw > compass_sigma
        yaw = np.where(use, sensors.heading[:, 0], yaw)
        sig_yaw = np.where(use, compass_sigma, sig_yaw)
    speed = np.nan_to_num(sensors.vo.speed[:, 0])
    return {"p": z[:, START].copy(), "yaw": yaw, "sigma_yaw": sig_yaw, "speed": speed}


def _events(drive: KittiDrive, sensors: Sensors):
    """Merged, time-ordered VO frames and GPS epochs after the start: (time, kind, index)."""
    ev = [(t, 0, k) for k, t in enumerate(sensors.vo.t)] + [(t, 1, m) for m, t in enumerate(drive.gps_t) if m > START]
    ev.sort()
    return ev


@dataclass(frozen=True)
class EskfParams:
    noise: ImuNoise = ImuNoise()
    gps_sigma_h: float = 3.0  # m, per horizontal axis: the white part (the bias has its own states)
    gps_sigma_v: float = 6.0
    gps_gate: float | None = 0.999
    vo_sigma: float = 0.08  # m/s forward
    nhc_sigma: float = 0.1  # m/s lateral / vertical
    lever_sigma: float = 1.5  # m: the unknown offset of the IMU from the rear axle; lateral sigma grows by |w| times it
    vo_gate: float | None = None
    heading_sigma: float | None = np.radians(3.0)  # compass (the paper's IMU heading); None: not used
    gps_reacquire: int = 5  # after this many fixes rejected in a row, the next one is taken (covariance widened)
    sigma_p0: float = 3.0
    sigma_v0: float = 1.0
    sigma_tilt0: float = np.radians(3.0)
    sigma_ba0: float = 0.1
    sigma_bg0: float = 0.002
    vo_scale_rw: float | None = 0.001  # per sqrt(s); None: no VO scale state
    sigma_scale0: float = 0.02
    gps_bias_rw: float | None = 0.05  # m/sqrt(s); None: no GPS bias states
    sigma_gb0: float = 0.3
    compass_bias_rw: float | None = 1e-5  # rad/sqrt(s); None: no compass offset state
    sigma_cb0: float = np.radians(3.0)
    compiled: bool = True  # the numba kernels of eskf_compiled; False: ESKF's numpy reference (the same numbers)


def run_eskf(drive: KittiDrive, sensors: Sensors, params: EskfParams = EskfParams(), progress=None) -> Track:
    """The ESKF on every run of ``sensors``. Compiled (the default), the whole log is one numba call
    (:func:`irobotics.estimation.eskf_compiled.run_log`, a batch over threads); ``progress`` (a wrapper of the
    event iterable, e.g. tqdm) is used by the numpy reference loop only."""
    init = initial_state(sensors, params.heading_sigma)
    n = sensors.n
    i0 = np.searchsorted(drive.imu_t, drive.gps_t[START], side="right")
    f0 = drive.acc[..., i0:i0 + 50, :].mean(-2)  # (3,), or (n, 3) for an IMU per run
    roll, pitch = np.arctan2(f0[..., 1], f0[..., 2]), np.arctan2(-f0[..., 0], np.hypot(f0[..., 1], f0[..., 2]))
    R0 = rot_zyx(init["yaw"], np.broadcast_to(pitch, (n,)), np.broadcast_to(roll, (n,)))
    v0 = np.stack([np.cos(init["yaw"]), np.sin(init["yaw"]), np.zeros(n)], 1) * init["speed"][:, None]
    pp = params
    d = np.concatenate([np.full(3, pp.sigma_p0 ** 2), np.full(3, pp.sigma_v0 ** 2), np.full(2, pp.sigma_tilt0 ** 2), [0.0],
                        np.full(3, pp.sigma_ba0 ** 2), np.full(3, pp.sigma_bg0 ** 2)]
                       + ([[pp.sigma_scale0 ** 2]] if pp.vo_scale_rw is not None else [])
                       + ([np.full(3, pp.sigma_gb0 ** 2)] if pp.gps_bias_rw is not None else [])
                       + ([[pp.sigma_cb0 ** 2]] if pp.compass_bias_rw is not None and pp.heading_sigma is not None else []))
    P0 = np.zeros((n, len(d), len(d)))
    P0[:] = np.diag(d)
    P0[:, 8, 8] = init["sigma_yaw"] ** 2
    P0[:, 2, 2] = pp.gps_sigma_v ** 2
    f = ESKF(init["p"], v0, R0, P0, pp.noise, gravity=GRAVITY, vo_scale_rw=pp.vo_scale_rw, gps_bias_rw=pp.gps_bias_rw,
             compass_bias_rw=pp.compass_bias_rw if pp.heading_sigma is not None else None, compiled=pp.compiled)
    fixes, outside = _screened_fixes(sensors)
    M = len(drive.gps_t)
    xyz = np.full((n, M, 3), np.nan)
    Rs = np.full((n, M, 3, 3), np.nan)
    cov = np.full((n, M, 2, 2), np.nan)
    bias = np.full((n, M, 6), np.nan)
    nis_gps = np.full((n, M), np.nan)

    def record(m):
        xyz[:, m], Rs[:, m], cov[:, m] = f.p, f.R, f.P[:, :2, :2]
        bias[:, m] = np.concatenate([f.ba, f.bg], axis=1)

    record(START)
    cov_gps = np.diag([pp.gps_sigma_h ** 2, pp.gps_sigma_h ** 2, pp.gps_sigma_v ** 2])
    cov_vo = np.diag([pp.vo_sigma ** 2, pp.nhc_sigma ** 2, pp.nhc_sigma ** 2])
    events = _events(drive, sensors)
    if pp.compiled:
        reacquired = _run_eskf_compiled(f, drive, sensors, pp, events, i0, fixes, cov_gps, cov_vo, xyz, Rs, cov, bias, nis_gps)
    else:
        reacquired = _run_eskf_loop(f, drive, sensors, pp, events, i0, fixes, cov_gps, cov_vo, record, nis_gps, progress)
    rej = dict(f.rejected)
    rej["outside_map"] = int(outside.sum())
    rej["reacquired"] = reacquired
    return Track(drive.gps_t, xyz, Rs, cov, rej, {"bias": bias, "nis_gps": nis_gps})


def _run_eskf_loop(f, drive, sensors, pp, events, i0, fixes, cov_gps, cov_vo, record, nis_gps, progress) -> int:
    """run_eskf's event loop with ESKF's numpy methods (the readable reference of eskf_compiled.run_log)."""
    j = i0
    streak = np.zeros(f.n, dtype=int)  # GPS fixes rejected in a row, per run
    reacquired = 0
    for t, kind, k in (progress(events) if progress else events):
        j1 = np.searchsorted(drive.imu_t, t, side="right")
        if j1 > j:
            f.propagate(drive.acc[..., j:j1, :], drive.gyro[..., j:j1, :], drive.imu_dt[j:j1])
            j = j1
        if kind == 0:
            lat = pp.nhc_sigma ** 2 + (np.max(np.abs(sensors.yaw_rate[..., k])) * pp.lever_sigma) ** 2
            cov_vo[1, 1] = lat
            if pp.heading_sigma is not None:
                f.update_velocity_heading(sensors.vo.body_v[:, k], cov_vo, sensors.heading[:, k], pp.heading_sigma, pp.vo_gate)
            else:
                f.update_body_velocity(sensors.vo.body_v[:, k], cov_vo, pp.vo_gate)
        else:
            z = fixes[:, k]
            have = np.isfinite(z).all(1)
            if have.any():
                f.rejected["nonfinite"] -= int((~have).sum())  # an outage is not a rejection
                reacq = (streak >= pp.gps_reacquire) & have
                nis = f.update_position(z, cov_gps, pp.gps_gate, reacquire=reacq)
                nis_gps[:, k] = nis
                reacquired += int(reacq.sum())
                streak = np.where(have, np.where(np.isnan(nis), streak + 1, 0), streak)
            record(k)
    return reacquired


def _run_eskf_compiled(f, drive, sensors, pp, events, i0, fixes, cov_gps, cov_vo, xyz, Rs, cov, bias, nis_gps) -> int:
    """run_eskf's event loop in one compiled call, every run in it: eskf_compiled.run_log_parallel (the runs over
    numba's threads, ``NUMBA_NUM_THREADS`` / ``numba.set_num_threads``) for a batch, run_log for one run."""
    import numba

    from irobotics.estimation import eskf_compiled as C

    ev_t = np.array([e[0] for e in events])
    ev_kind = np.array([e[1] for e in events], dtype=np.int64)
    ev_idx = np.array([e[2] for e in events], dtype=np.int64)
    ev_j1 = np.searchsorted(drive.imu_t, ev_t, side="right").astype(np.int64)
    # the lateral VO variance of each frame (the largest yaw rate over the runs, as the reference loop)
    lat_var = pp.nhc_sigma ** 2 + (np.abs(np.atleast_2d(sensors.yaw_rate)).max(0) * pp.lever_sigma) ** 2
    use_heading = pp.heading_sigma is not None
    heading_var = pp.heading_sigma ** 2 if use_heading else 1.0

    def thr(gate, m):
        return np.inf if gate is None else chi2_gate(gate, m)

    if f._q123 is None:
        f._Qd(0.0)
    f._own()
    acc = drive.acc if drive.acc.ndim == 3 else drive.acc[None]
    gyro = drive.gyro if drive.gyro.ndim == 3 else drive.gyro[None]
    counts = np.zeros((f.n, 3), dtype=np.int64)
    kernel = C.run_log_parallel if f.n > 1 and numba.get_num_threads() > 1 else C.run_log
    kernel(f.p, f.v, f.R, f.ba, f.bg, f.P, f.scale, f.gb, f.cb, np.ascontiguousarray(acc, dtype=float),
              np.ascontiguousarray(gyro, dtype=float), np.ascontiguousarray(drive.imu_dt, dtype=float), int(i0), ev_j1,
              ev_kind, ev_idx, f.g, *f._q123, float(pp.noise.gyro_scale), np.ascontiguousarray(sensors.vo.body_v, dtype=float),
              np.ascontiguousarray(np.broadcast_to(sensors.heading, sensors.vo.body_v.shape[:2]), dtype=float), lat_var,
              np.ascontiguousarray(cov_vo), float(heading_var), use_heading, thr(pp.vo_gate, 4), thr(pp.vo_gate, 3),
              thr(pp.vo_gate, 1), np.ascontiguousarray(fixes, dtype=float), np.ascontiguousarray(cov_gps), thr(pp.gps_gate, 3),
              int(pp.gps_reacquire), -1 if f.SC is None else int(f.SC), -1 if f.GB is None else int(f.GB[0]),
              -1 if f.CB is None else int(f.CB), xyz, Rs, cov, bias, nis_gps, counts)
    f.rejected["gate"] += int(counts[:, 0].sum())
    f.rejected["nonfinite"] += int(counts[:, 1].sum())
    return int(counts[:, 2].sum())


@dataclass(frozen=True)
class PaperEkfParams:
    R_t: tuple = PAPER_R_T
    gps_sigma: float = 3.5
    heading_sigma: float = np.radians(3.0)
    yaw_rate_sigma: float = 0.01
    vo_sigma: float = 0.08
    gate: float | None = None  # the paper's filter gates nothing
    use_gps: bool = True
    use_vo: bool = True
    use_imu: bool = True


def run_paper_ekf(drive: KittiDrive, sensors: Sensors, params: PaperEkfParams = PaperEkfParams(), progress=None) -> Track:
    init = initial_state(sensors, params.heading_sigma if params.use_imu else None)
    n = sensors.n
    x0 = np.zeros((n, 6))
    x0[:, :2] = init["p"][:, :2]
    x0[:, 2] = init["yaw"]
    x0[:, 3], x0[:, 4] = init["speed"] * np.cos(init["yaw"]), init["speed"] * np.sin(init["yaw"])
    P0 = np.zeros((n, 6, 6))
    P0[:] = np.diag([9.0, 9.0, 0.0, 1.0, 1.0, 0.01])
    P0[:, 2, 2] = init["sigma_yaw"] ** 2
    gate = None if params.gate is None else chi2_gate(params.gate, 1)  # a chi-square probability, one row at a time
    f = PaperEKF(x0, P0, params.R_t, gate=gate)
    fixes, outside = _screened_fixes(sensors)
    M = len(drive.gps_t)
    xyz = np.full((n, M, 3), np.nan)
    ev = _events(drive, sensors)
    ev_t = np.array([e[0] for e in ev])
    ev_kind = np.array([e[1] for e in ev], dtype=np.int64)
    ev_idx = np.array([e[2] for e in ev], dtype=np.int64)
    nan = np.full(sensors.vo.speed.shape, np.nan)
    xy, yaw, cov = f.filter_log(drive.gps_t[START], ev_t, ev_kind, ev_idx, sensors.vo.speed if params.use_vo else nan,
                                sensors.heading if params.use_imu else nan, sensors.yaw_rate if params.use_imu else nan,
                                fixes[..., :2], params.vo_sigma, params.heading_sigma, params.yaw_rate_sigma,
                                params.gps_sigma, params.use_gps, params.use_vo, params.use_imu)
    f.rejected["nonfinite"] -= int((~np.isfinite(fixes[:, START + 1:, :2]).all(-1)).sum()) if params.use_gps else 0  # outages
    xy[:, START], yaw[:, START], cov[:, START] = x0[:, :2], x0[:, 2], P0[:, :2, :2]
    xyz[..., :2] = xy
    xyz[..., 2] = fixes[:, START, 2][:, None]
    R = rot_zyx(yaw.ravel(), np.zeros(yaw.size), np.zeros(yaw.size)).reshape(n, M, 3, 3)
    rej = dict(f.rejected)
    rej["outside_map"] = int(outside.sum())
    return Track(drive.gps_t, xyz, R, cov, rej)


def run_gps_only(drive: KittiDrive, sensors: Sensors) -> Track:
    """The receiver alone: each fix (outside-map fixes dropped), the last one held while there is none;
    heading from consecutive fixes; covariance the receiver's nominal ``sigma_h^2 I``."""
    fixes, outside = _screened_fixes(sensors)
    xyz = fixes.copy()
    n, M, _ = xyz.shape
    for m in range(1, M):
        miss = ~np.isfinite(xyz[:, m]).all(1)
        xyz[miss, m] = xyz[miss, m - 1]
    xyz[:, :START] = np.nan
    d = np.diff(xyz[..., :2], axis=1, prepend=np.nan)
    yaw = np.arctan2(d[..., 1], d[..., 0])
    yaw = np.where(np.isfinite(yaw), yaw, 0.0)
    R = rot_zyx(yaw.ravel(), np.zeros(yaw.size), np.zeros(yaw.size)).reshape(n, M, 3, 3)
    cov = np.broadcast_to(np.eye(2) * sensors.gps_model.sigma_h ** 2, (n, M, 2, 2)).copy()
    return Track(drive.gps_t, xyz, R, cov, {"outside_map": int(outside.sum())})
