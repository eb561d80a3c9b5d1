"""Config schemas of the outdoor localization experiments (Cai, Kao, Lin, iRobotics 2(3), 2019):
``configs/env/ekf_kitti.yaml`` (the KITTI drive with degraded sensors) and ``configs/env/ekf_route.yaml`` (the
paper's route A-H with a simulated Pioneer-3DX). Every field is checked in ``__post_init__``; errors name it
(``env.FIELD``). The sensor degradation is drawn from ``eval.seed`` (or ``eval.seed_base``) + run index."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

from irobotics.errors import check


def _nonneg(obj, *names: str) -> None:
    for n in names:
        v = getattr(obj, n)
        check(v is not None and v >= 0, f"env.{n}", f"must be >= 0, got {v}")


def _pos(obj, *names: str) -> None:
    for n in names:
        v = getattr(obj, n)
        check(v is not None and v > 0, f"env.{n}", f"must be > 0, got {v}")


def _gate(obj, *names: str) -> None:
    for n in names:
        v = getattr(obj, n)
        check(v is None or 0 < v < 1, f"env.{n}", f"a gate is a chi-square probability in (0, 1) or null, got {v}")


@dataclass
class EkfKittiConfig:
    name: str = "ekf_kitti"
    # -- degradation of the OXTS truth into consumer GPS (degradation.GpsModel) ------------------------------------
    gps_sigma_h: float = 3.0  # m, white noise per horizontal axis
    gps_sigma_v: float = 5.0
    gps_bias_rw: float = 0.05  # m/sqrt(s)
    gps_outlier_rate: float = 0.03
    gps_outlier_min: float = 20.0
    gps_outlier_max: float = 60.0
    gps_outages: int = 2
    gps_outage_s: float = 60.0
    gps_clean_start_s: float = 10.0
    gps_outage_after_s: float = 60.0
    # -- visual odometry and compass made from the truth -------------------------------------------------------------
    vo_rate_hz: float = 10.0
    vo_sigma: float = 0.05  # m/s
    vo_scale_rw: float = 0.001  # 1/sqrt(s)
    vo_sigma_lateral: float = 0.05
    compass_sigma_deg: float = 3.0
    compass_offset_deg: float = 1.0
    map_margin_m: float = 500.0  # fixes farther than this outside the drive's bounding box are rejected
    drive_slice_s: Optional[float] = None  # evaluate only the first N seconds of the drive (null: all 471 s)
    # -- ESKF (kitti_fusion.EskfParams, eskf.ImuNoise) ---------------------------------------------------------------
    eskf_acc_noise: float = 0.5
    eskf_gyro_noise: float = 0.005
    eskf_acc_bias_rw: float = 0.001
    eskf_gyro_bias_rw: float = 1e-5
    eskf_gyro_scale: float = 0.1  # 1/sqrt(Hz): attitude noise proportional to the turn rate (scale-factor error, turns)
    eskf_gps_sigma_h: float = 3.0
    eskf_gps_sigma_v: float = 6.0
    eskf_gps_gate: Optional[float] = 0.999
    eskf_gps_reacquire: int = 5
    eskf_vo_sigma: float = 0.08
    eskf_nhc_sigma: float = 0.1
    eskf_lever_sigma: float = 1.5
    eskf_heading_sigma_deg: Optional[float] = 3.0
    eskf_vo_scale_rw: Optional[float] = 0.001
    eskf_gps_bias_rw: Optional[float] = 0.05
    eskf_sigma_gps_bias0: float = 0.1  # m: prior standard deviation of the GPS bias states (the walk starts at the first fix)
    # -- the paper's EKF (kitti_fusion.PaperEkfParams) ----------------------------------------------------------------
    paper_R_t: list[float] = field(default_factory=lambda: [1.0, 1.0, 0.01, 0.5, 0.5, 0.3])
    paper_gps_sigma: float = 3.5
    paper_heading_sigma_deg: float = 3.0
    paper_yaw_rate_sigma: float = 0.01
    paper_vo_sigma: float = 0.08
    paper_gate: Optional[float] = None
    # -- iSAM2 anchor (isam2.Isam2Params) ------------------------------------------------------------------------------
    isam2: bool = True
    isam2_runs: int = 3  # the first N evaluation seeds get the smoother (it runs one seed at a time)
    isam2_gyro_noise: float = 0.01  # rad/s/sqrt(Hz): white only (preintegration has no turn-rate term)
    isam2_gps_bias_rw: Optional[float] = 0.05  # m/sqrt(s): GPS-bias variables as the ESKF's states (null: white GPS only)
    isam2_compass_all_frames: bool = True  # every compass reading, carried to its keyframe by the gyroscope (false: one per keyframe)

    def __post_init__(self) -> None:
        _nonneg(self, "gps_sigma_h", "gps_sigma_v", "gps_bias_rw", "gps_outlier_min", "gps_outage_s", "gps_clean_start_s",
                "gps_outage_after_s", "vo_sigma", "vo_scale_rw", "vo_sigma_lateral", "compass_sigma_deg",
                "compass_offset_deg", "map_margin_m")
        check(0 <= self.gps_outlier_rate < 1, "env.gps_outlier_rate", f"must be in [0, 1), got {self.gps_outlier_rate}")
        check(self.gps_outlier_max >= self.gps_outlier_min, "env.gps_outlier_max", "must be >= env.gps_outlier_min")
        check(self.gps_outages >= 0, "env.gps_outages", f"must be >= 0, got {self.gps_outages}")
        _pos(self, "vo_rate_hz", "eskf_acc_noise", "eskf_gyro_noise", "eskf_acc_bias_rw", "eskf_gyro_bias_rw", "eskf_gps_sigma_h",
             "eskf_gps_sigma_v", "eskf_vo_sigma", "eskf_nhc_sigma", "paper_gps_sigma", "paper_heading_sigma_deg",
             "paper_yaw_rate_sigma", "paper_vo_sigma")
        _nonneg(self, "eskf_lever_sigma", "eskf_gyro_scale", "eskf_sigma_gps_bias0")
        _gate(self, "eskf_gps_gate", "paper_gate")
        check(self.eskf_gps_reacquire >= 1, "env.eskf_gps_reacquire", f"must be >= 1, got {self.eskf_gps_reacquire}")
        for n in ("eskf_heading_sigma_deg", "eskf_vo_scale_rw", "eskf_gps_bias_rw"):
            v = getattr(self, n)
            check(v is None or v > 0, f"env.{n}", f"must be > 0 or null, got {v}")
        check(len(self.paper_R_t) == 6 and all(v >= 0 for v in self.paper_R_t), "env.paper_R_t",
              f"needs the 6 process variances of R_t (Table I), got {list(self.paper_R_t)}")
        check(self.drive_slice_s is None or self.drive_slice_s >= 20, "env.drive_slice_s",
              f"must be >= 20 s or null, got {self.drive_slice_s}")
        check(self.isam2_runs >= 0, "env.isam2_runs", f"must be >= 0, got {self.isam2_runs}")
        _pos(self, "isam2_gyro_noise")
        check(self.isam2_gps_bias_rw is None or self.isam2_gps_bias_rw > 0, "env.isam2_gps_bias_rw",
              f"must be > 0 or null, got {self.isam2_gps_bias_rw}")


@dataclass
class EkfRouteConfig:
    name: str = "ekf_route"
    speed: float = 0.5  # m/s, the Pioneer-3DX's cruise speed
    laps: int = 1
    imu_rate_hz: float = 50.0
    # GPS of the two scenes: white noise per axis, random-walk bias, multipath outliers, outages
    scene1_gps_sigma: float = 3.0
    scene1_gps_bias_rw: float = 0.05
    scene1_outlier_rate: float = 0.0
    scene1_outages: int = 0
    scene2_gps_sigma: float = 4.5
    scene2_gps_bias_rw: float = 0.15
    scene2_outlier_rate: float = 0.08
    scene2_outages: int = 2
    scene2_outage_s: float = 30.0
    outlier_min: float = 10.0
    outlier_max: float = 30.0
    # IMU (3DM-GX5-25 class): heading from the magnetometer, gyro, accelerometer
    heading_sigma_deg: float = 2.0
    heading_offset_deg: float = 1.0
    gyro_sigma: float = 0.003  # rad/s per sample
    gyro_bias_sigma: float = 0.002  # rad/s, constant per run
    acc_sigma: float = 0.05  # m/s^2 per sample
    acc_bias_sigma: float = 0.05  # m/s^2, constant per run
    # Kinect VO: speed noise and scale drift; it loses track in turns faster than vo_lost_turn_rate
    vo_rate_hz: float = 10.0
    vo_sigma: float = 0.03
    vo_scale_rw: float = 0.003
    vo_lost_turn_rate: float = 0.2  # rad/s
    # filters
    paper_R_t: list[float] = field(default_factory=lambda: [1.0, 1.0, 0.01, 0.5, 0.5, 0.3])
    gps_sigma_filter: float = 4.0

    def __post_init__(self) -> None:
        _pos(self, "speed", "imu_rate_hz", "vo_rate_hz", "gps_sigma_filter", "scene1_gps_sigma", "scene2_gps_sigma")
        _nonneg(self, "scene1_gps_bias_rw", "scene2_gps_bias_rw", "scene1_outlier_rate", "scene2_outlier_rate", "scene1_outages",
                "scene2_outages", "scene2_outage_s", "outlier_min", "heading_sigma_deg", "heading_offset_deg", "gyro_sigma",
                "gyro_bias_sigma", "acc_sigma", "acc_bias_sigma", "vo_sigma", "vo_scale_rw", "vo_lost_turn_rate")
        check(self.laps >= 1, "env.laps", f"must be >= 1, got {self.laps}")
        check(self.outlier_max >= self.outlier_min, "env.outlier_max", "must be >= env.outlier_min")
        check(len(self.paper_R_t) == 6 and all(v >= 0 for v in self.paper_R_t), "env.paper_R_t",
              f"needs the 6 process variances of R_t (Table I), got {list(self.paper_R_t)}")
