"""The smoother anchor: GTSAM iSAM2 with preintegrated IMU factors and GPS factors on the KITTI drive.

Beyond Cai, Kao, Lin (iRobotics 2(3), 2019): a fixed-lag-free incremental smoother over the whole drive, one
keyframe per GPS epoch (1 Hz): ``CombinedImuFactor`` (Forster et al. preintegration with bias random walks)
between keyframes, a GPS factor per fix with a Huber loss (multipath outliers are down-weighted, not gated), and
small Python ``CustomFactor`` s on the same VO and compass readings the filters use: the body velocity ``R^T v``
(VO forward speed, zero lateral / vertical; the VO frame at the keyframe) and the yaw of ``R`` plus a constant
compass offset (one variable for the drive, as the ESKF's compass-offset state). With ``gps_bias_rw`` the fixes
measure position plus a GPS-bias variable per keyframe, a random walk (``BetweenFactorVector``), the ESKF's
model; with ``compass_all_frames`` every compass reading of the interval enters, carried to the keyframe by the
integrated gyroscope and averaged (one factor with ``sigma / sqrt(n)``). The estimate reported is the smoothed one
after the last update (non-causal: it has seen the future of every epoch).

Why GTSAM's shipped ``IMUKittiExampleGPS.py`` stops with ``IndeterminantLinearSystemException`` near ``x21``:
its priors and GPS "pose" factors carry zero precision on rotation (``Precisions([0, 0, 0, 1, 1, 1])``), every
new pose is initialized at the first pose and every velocity at zero although the car drives at 9 m/s, and the
first update comes after 22 keyframes. At that linearization point the IMU factor's position residual
``R_i^T (p_j - p_i - v_i dt - g dt^2 / 2)`` depends on the yaw of ``R_i`` only through ``g``, which is vertical, so
the yaw of every pose has a zero column in the linear system: no factor constrains it and Cholesky meets a zero
pivot. :func:`run_isam2` fixes both causes: a prior on the initial attitude (yaw from the first two fixes with
its standard deviation, as the filters start), and each new keyframe initialized by the IMU prediction from the
previous estimate (``NavState`` predict) with an update at every keyframe.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from irobotics.datasets.kitti import GRAVITY, KittiDrive
from irobotics.estimation.eskf import rot_zyx, skew, yaw_of
from irobotics.estimation.kitti_fusion import START, Sensors, Track, _screened_fixes, initial_state


@dataclass(frozen=True)
class Isam2Params:
    acc_noise: float = 0.5
    gyro_noise: float = 0.01
    acc_bias_rw: float = 0.001
    gyro_bias_rw: float = 1e-5
    gps_sigma_h: float = 3.5
    gps_sigma_v: float = 6.0
    huber_k: float = 1.345
    vo_sigma: float = 0.08
    nhc_sigma: float = 0.3
    heading_sigma: float = np.radians(3.0)
    sigma_tilt0: float = np.radians(3.0)
    sigma_v0: float = 1.0
    sigma_ba0: float = 0.1
    sigma_bg0: float = 0.002
    sigma_compass0: float = np.radians(3.0)  # prior on the compass offset (one constant per drive)
    relinearize_skip: int = 1
    gps_bias_rw: float | None = None  # m/sqrt(s): a random-walk GPS bias variable per keyframe (None: white GPS only)
    sigma_gb0: float = 0.1  # m: prior of the first GPS bias
    compass_all_frames: bool = False  # every compass reading of the interval (carried to the keyframe by the gyroscope)


def _velocity_factor(gtsam, xk, vk, z, sigmas):
    noise = gtsam.noiseModel.Diagonal.Sigmas(np.asarray(sigmas, dtype=float))

    def err(this, values, H):
        pose = values.atPose3(this.keys()[0])
        v = values.atVector(this.keys()[1])
        R = pose.rotation().matrix()
        vb = R.T @ v
        if H is not None:
            H[0] = np.hstack([skew(vb), np.zeros((3, 3))])
            H[1] = R.T
        return vb - z

    return gtsam.CustomFactor(noise, [xk, vk], err)


def _yaw_factor(gtsam, xk, ck, z, sigma):
    """Compass reading ``z`` = yaw of the pose + the compass offset (the 1-vector at ``ck``)."""
    noise = gtsam.noiseModel.Isotropic.Sigma(1, sigma)

    def err(this, values, H):
        R = values.atPose3(this.keys()[0]).rotation().matrix()
        c = values.atVector(this.keys()[1])[0]
        pitch = -np.arcsin(np.clip(R[2, 0], -1, 1))
        roll = np.arctan2(R[2, 1], R[2, 2])
        if H is not None:
            H[0] = np.array([[0.0, np.sin(roll) / np.cos(pitch), np.cos(roll) / np.cos(pitch), 0.0, 0.0, 0.0]])
            H[1] = np.array([[1.0]])
        return np.array([np.angle(np.exp(1j * (yaw_of(R) + c - z)))])

    return gtsam.CustomFactor(noise, [xk, ck], err)


def _gps_bias_factor(gtsam, xk, gk, z, noise):
    """GPS fix ``z`` = position of the pose + the GPS bias (the 3-vector at ``gk``), the ESKF's model."""

    def err(this, values, H):
        pose = values.atPose3(this.keys()[0])
        b = values.atVector(this.keys()[1])
        R = pose.rotation().matrix()
        if H is not None:
            H[0] = np.hstack([np.zeros((3, 3)), R])
            H[1] = np.eye(3)
        return pose.translation() + b - z

    return gtsam.CustomFactor(noise, [xk, gk], err)


def _compass_at(sensors: Sensors, drive: KittiDrive, run: int, t0: float, t1: float, sigma: float):
    """The compass readings of (t0, t1] carried to t1 by the integrated gyroscope z (heading change over less than a
    second) and averaged: one reading with ``sigma / sqrt(n)`` (the readings' noise is white). None without any."""
    vo_t = sensors.vo.t
    ks = np.flatnonzero((vo_t > t0) & (vo_t <= t1 + 1e-9))
    z = sensors.heading[run, ks]
    ok = np.isfinite(z)
    if not ok.any():
        return None
    ks, z = ks[ok], z[ok]
    cs = np.concatenate([[0.0], np.cumsum(drive.gyro[:, 2] * drive.imu_dt)])
    i1 = np.searchsorted(drive.imu_t, t1, side="right")
    ik = np.searchsorted(drive.imu_t, vo_t[ks], side="right")
    dpsi = cs[i1] - cs[ik]
    zc = z + dpsi
    ref = zc[-1]
    mean = ref + np.mean(np.angle(np.exp(1j * (zc - ref))))
    return float(mean), sigma / np.sqrt(len(zc))


def run_isam2(drive: KittiDrive, sensors: Sensors, run: int = 0, params: Isam2Params = Isam2Params(),
              progress=None) -> Track:
    """The smoothed trajectory of seed ``sensors.seeds[run]`` at the GPS epochs (a Track of one run)."""
    import gtsam
    from gtsam.symbol_shorthand import B, V, X

    pp = params
    init = initial_state(sensors, pp.heading_sigma)
    fixes, outside = _screened_fixes(sensors)
    fixes = fixes[run]
    M = len(drive.gps_t)
    i0 = np.searchsorted(drive.imu_t, drive.gps_t[START], side="right")
    f0 = drive.acc[i0:i0 + 50].mean(0)
    roll, pitch = np.arctan2(f0[1], f0[2]), np.arctan2(-f0[0], np.hypot(f0[1], f0[2]))
    yaw = init["yaw"][run]
    R0 = rot_zyx(yaw, pitch, roll)[0]
    pose0 = gtsam.Pose3(gtsam.Rot3(R0), init["p"][run])
    vel0 = np.array([np.cos(yaw), np.sin(yaw), 0.0]) * init["speed"][run]
    bias = gtsam.imuBias.ConstantBias()

    ip = gtsam.PreintegrationCombinedParams.MakeSharedU(GRAVITY)
    ip.setAccelerometerCovariance(np.eye(3) * pp.acc_noise ** 2)
    ip.setGyroscopeCovariance(np.eye(3) * pp.gyro_noise ** 2)
    ip.setIntegrationCovariance(np.eye(3) * 1e-8)
    ip.setBiasAccCovariance(np.eye(3) * pp.acc_bias_rw ** 2)
    ip.setBiasOmegaCovariance(np.eye(3) * pp.gyro_bias_rw ** 2)

    isam_params = gtsam.ISAM2Params()
    isam_params.relinearizeSkip = pp.relinearize_skip
    isam = gtsam.ISAM2(isam_params)
    graph, values = gtsam.NonlinearFactorGraph(), gtsam.Values()
    # pose tangent: rotation first (body frame), then translation (body frame)
    rot_sig = [pp.sigma_tilt0, pp.sigma_tilt0, float(init["sigma_yaw"][run])]
    graph.addPriorPose3(X(START), pose0, gtsam.noiseModel.Diagonal.Sigmas(np.array(rot_sig + [pp.gps_sigma_h] * 2 + [pp.gps_sigma_v])))
    graph.addPriorVector(V(START), vel0, gtsam.noiseModel.Isotropic.Sigma(3, pp.sigma_v0))
    graph.addPriorConstantBias(B(START), bias, gtsam.noiseModel.Diagonal.Sigmas(np.array([pp.sigma_ba0] * 3 + [pp.sigma_bg0] * 3)))
    values.insert(X(START), pose0)
    values.insert(V(START), vel0)
    values.insert(B(START), bias)
    ck = gtsam.symbol("c", 0)
    graph.addPriorVector(ck, np.zeros(1), gtsam.noiseModel.Isotropic.Sigma(1, pp.sigma_compass0))
    values.insert(ck, np.zeros(1))
    gps_noise = gtsam.noiseModel.Robust.Create(gtsam.noiseModel.mEstimator.Huber.Create(pp.huber_k),
                                               gtsam.noiseModel.Diagonal.Sigmas(np.array([pp.gps_sigma_h] * 2 + [pp.gps_sigma_v])))
    vo_t = sensors.vo.t
    G = gtsam.symbol_shorthand.G if hasattr(gtsam.symbol_shorthand, "G") else (lambda k: gtsam.symbol("g", k))
    if pp.gps_bias_rw is not None:
        graph.addPriorVector(G(START), np.zeros(3), gtsam.noiseModel.Isotropic.Sigma(3, pp.sigma_gb0))
        values.insert(G(START), np.zeros(3))
        gb = np.zeros(3)
    state = gtsam.NavState(pose0, vel0)
    j = i0
    steps = range(START + 1, M)
    for m in (progress(steps) if progress else steps):
        pim = gtsam.PreintegratedCombinedMeasurements(ip, bias)
        j1 = np.searchsorted(drive.imu_t, drive.gps_t[m], side="right")
        for k in range(j, j1):
            pim.integrateMeasurement(drive.acc[k], drive.gyro[k], float(drive.imu_dt[k]))
        j = j1
        graph.add(gtsam.CombinedImuFactor(X(m - 1), V(m - 1), X(m), V(m), B(m - 1), B(m), pim))
        pred = pim.predict(state, bias)
        values.insert(X(m), pred.pose())
        values.insert(V(m), pred.velocity())
        values.insert(B(m), bias)
        if pp.gps_bias_rw is not None:
            dtm = float(drive.gps_t[m] - drive.gps_t[m - 1])
            graph.add(gtsam.BetweenFactorVector(G(m - 1), G(m), np.zeros(3),
                                                gtsam.noiseModel.Isotropic.Sigma(3, pp.gps_bias_rw * np.sqrt(dtm))))
            values.insert(G(m), gb)
            if np.isfinite(fixes[m]).all():
                graph.add(_gps_bias_factor(gtsam, X(m), G(m), fixes[m], gps_noise))
        elif np.isfinite(fixes[m]).all():
            graph.add(gtsam.GPSFactor(X(m), fixes[m], gps_noise))
        kv = int(np.clip(np.searchsorted(vo_t, drive.gps_t[m]), 0, len(vo_t) - 1))
        graph.add(_velocity_factor(gtsam, X(m), V(m), sensors.vo.body_v[run, kv], [pp.vo_sigma, pp.nhc_sigma, pp.nhc_sigma]))
        zc = (_compass_at(sensors, drive, run, drive.gps_t[m - 1], drive.gps_t[m], pp.heading_sigma) if pp.compass_all_frames
              else (float(sensors.heading[run, kv]), pp.heading_sigma))
        if zc is not None:
            graph.add(_yaw_factor(gtsam, X(m), ck, zc[0], zc[1]))
        isam.update(graph, values)
        graph.resize(0)
        values.clear()
        est = isam.calculateEstimate()
        state = gtsam.NavState(est.atPose3(X(m)), est.atVector(V(m)))
        bias = est.atConstantBias(B(m))
        if pp.gps_bias_rw is not None:
            gb = est.atVector(G(m))
    est = isam.calculateEstimate()
    xyz = np.full((1, M, 3), np.nan)
    Rs = np.full((1, M, 3, 3), np.nan)
    cov = np.full((1, M, 2, 2), np.nan)
    for m in range(START, M):
        pose = est.atPose3(X(m))
        R = pose.rotation().matrix()
        xyz[0, m], Rs[0, m] = pose.translation(), R
        Pt = isam.marginalCovariance(X(m))[3:, 3:]  # translation block, body frame
        cov[0, m] = (R @ Pt @ R.T)[:2, :2]
    return Track(drive.gps_t, xyz, Rs, cov, {"outside_map": int(outside[run].sum())})
