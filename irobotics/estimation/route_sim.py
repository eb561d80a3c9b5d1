"""A simulated Pioneer-3DX on the route of Cai, Kao, Lin (iRobotics 2(3), 2019), with sensors modelled on theirs.

The robot drives the loop A-H of Table II (:mod:`irobotics.datasets.paper_route`) at a constant speed with the
corners rounded (2 m radius). Sensors, one independent draw per seed (:func:`simulate`):

* GPS (Holux M-241): 1 Hz fixes, :func:`irobotics.estimation.degradation.degrade_gps` with the scene's noise,
  random-walk bias, multipath outliers and outages. Scene 1 is open sky; scene 2 has many obstructions (larger
  noise and bias, outliers, outages), like the paper's Figs. 5-6.
* IMU (3DM-GX5-25): heading from its magnetometer (white noise and a constant offset), gyroscope (white noise and
  a constant bias per run), accelerometer (forward and lateral, white noise and a constant bias), at
  ``imu_rate_hz``; the 3-D specific force and rate of a level robot (``f = R^T (a + g e_z)``, ``w = (0, 0, w_z)``
  plus noise and biases) for the ESKF.
* VO (Kinect V2 RGB-D): the speed over each frame interval times a drifting scale ``1 + s`` plus noise; it loses
  track (no reading, NaN) while the robot turns faster than ``vo_lost_turn_rate`` ("loose track when the
  orientation is changed").

The result is a :class:`~irobotics.datasets.kitti.KittiDrive` (the truth at the 1 Hz GPS epochs, the IMU per run
as (n, N, 3) arrays) and a :class:`~irobotics.estimation.kitti_fusion.Sensors`, so the KITTI filter runners apply
unchanged.
"""

from __future__ import annotations

import numpy as np

from irobotics.datasets.kitti import GRAVITY, KittiDrive
from irobotics.datasets.paper_route import resample_route, route_polyline
from irobotics.estimation.config import EkfRouteConfig
from irobotics.estimation.degradation import GpsModel, VisualOdometry, VoModel, compass, degrade_gps
from irobotics.estimation.kitti_fusion import Sensors

SCENES = ("scene1", "scene2")


def gps_model(env: EkfRouteConfig, scene: str) -> GpsModel:
    if scene == "scene1":
        return GpsModel(env.scene1_gps_sigma, 1.5 * env.scene1_gps_sigma, env.scene1_gps_bias_rw, env.scene1_outlier_rate,
                        env.outlier_min, env.outlier_max, env.scene1_outages, 30.0, 10.0, 60.0)
    return GpsModel(env.scene2_gps_sigma, 1.5 * env.scene2_gps_sigma, env.scene2_gps_bias_rw, env.scene2_outlier_rate,
                    env.outlier_min, env.outlier_max, env.scene2_outages, env.scene2_outage_s, 10.0, 60.0)


def truth(env: EkfRouteConfig):
    """Time (N,), positions (N, 2), heading (N,), yaw rate (N,), forward acceleration (N,) at the IMU rate."""
    poly = route_polyline()
    loop = np.vstack([poly[:-1]] * env.laps + [poly[:1]])
    dt = 1.0 / env.imu_rate_hz
    # a gentle start: the speed ramps up over the first 2 s (the robot starts at rest)
    p = resample_route(loop, env.speed * dt)
    n = len(p)
    t = np.arange(n) * dt
    d = np.gradient(p, dt, axis=0)
    heading = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    w = np.gradient(heading, dt)
    return t, p, heading, w, np.zeros(n)


def simulate(env: EkfRouteConfig, scene: str, seeds) -> tuple[KittiDrive, Sensors, dict]:
    seeds = [int(s) for s in np.atleast_1d(seeds)]
    n = len(seeds)
    t, p, heading, w, a_fwd = truth(env)
    N = len(t)
    step = int(round(env.imu_rate_hz))  # 1 Hz epochs
    ep = np.arange(0, N, step)
    gps_t = t[ep]
    truth_xyz = np.column_stack([p[ep], np.zeros(len(ep))])
    gm = gps_model(env, scene)
    gps = degrade_gps(gps_t, truth_xyz, [s * 2 + (scene == "scene2") for s in seeds], gm)
    dt = np.full(N, 1.0 / env.imu_rate_hz)
    speed = env.speed
    acc = np.empty((n, N, 3))
    gyro = np.empty((n, N, 3))
    acc_fwd_meas = np.empty((n, N))
    for i, seed in enumerate(seeds):
        rng = np.random.default_rng([seed, 7, scene == "scene2"])
        ba = rng.standard_normal(3) * env.acc_bias_sigma
        bg = rng.standard_normal(3) * env.gyro_bias_sigma * np.array([0.1, 0.1, 1.0])
        f = np.column_stack([a_fwd, speed * w, np.full(N, GRAVITY)])
        acc[i] = f + ba + rng.standard_normal((N, 3)) * env.acc_sigma
        gyro[i] = np.column_stack([np.zeros(N), np.zeros(N), w]) + bg + rng.standard_normal((N, 3)) * env.gyro_sigma
        acc_fwd_meas[i] = acc[i, :, 0]
    drive = KittiDrive(t, dt, acc, gyro, gps_t, truth_xyz)
    # VO frames and the compass at vo_rate_hz
    vstep = int(round(env.imu_rate_hz / env.vo_rate_hz))
    vi = np.arange(vstep, N, vstep)
    vo_t = t[vi]
    true_speed = np.linalg.norm(p[vi] - p[vi - vstep], axis=1) / (vstep * dt[0])
    K = len(vi)
    spd = np.empty((n, K))
    scale = np.empty((n, K))
    cs = np.concatenate([np.zeros((n, 1)), np.cumsum(gyro[:, :, 2] * dt, axis=1)], axis=1)
    yaw_rate = (cs[:, vi + 1] - cs[:, vi + 1 - vstep]) / (vstep * dt[0])
    turning = np.abs(w[vi]) > env.vo_lost_turn_rate
    for i, seed in enumerate(seeds):
        rng = np.random.default_rng([seed, 8, scene == "scene2"])
        s = np.cumsum(rng.standard_normal(K) * env.vo_scale_rw * np.sqrt(vstep * dt[0]))
        scale[i] = 1 + s
        spd[i] = true_speed * (1 + s) + rng.standard_normal(K) * env.vo_sigma
        spd[i, turning] = np.nan
    body = np.zeros((n, K, 3))
    body[:, :, 0] = spd
    body[:, :, 1:] = np.where(np.isnan(spd)[..., None], np.nan, 0.0)
    vo = VisualOdometry(vo_t, spd, body, true_speed, scale)
    head = compass(heading[vi], [s * 3 + (scene == "scene2") for s in seeds], np.radians(env.heading_sigma_deg),
                   np.radians(env.heading_offset_deg))
    box = np.stack([p.min(0) - 500.0, p.max(0) + 500.0])
    sensors = Sensors(seeds, gps, vo, head, yaw_rate, box, gm, VoModel(env.vo_rate_hz, env.vo_sigma, env.vo_scale_rw, 0.0))
    # the accelerometer's speed (the only speed an IMU alone has): integrated forward specific force
    acc_speed = speed + np.cumsum(acc_fwd_meas * dt, axis=1)[:, vi]
    extra = {"acc_speed": acc_speed, "vo_lost": int(turning.sum()) * n, "heading": heading, "p": p, "t": t}
    return drive, sensors, extra
