"""Seeded sensor degradation: consumer-grade GPS, visual odometry and a compass made from a ground truth.

The KITTI drive's OXTS positions are an RTK-grade ground truth; a consumer receiver and a camera odometry are
made from them, one independent draw per seed (``numpy.random.default_rng(seed)``), so every Monte Carlo run and
every held-out evaluation seed is reproducible:

* :func:`degrade_gps`: white noise (``sigma_h`` per horizontal axis, ``sigma_v`` vertical), a random-walk bias
  (``bias_rw`` m/sqrt(s) per axis), multipath outliers (a share ``outlier_rate`` of the fixes moved by
  ``outlier_min``..``outlier_max`` metres in a random horizontal direction) and outages (``outages`` windows of
  ``outage_s`` seconds with no fix, placed at random after ``outage_after_s`` and not overlapping). The first
  ``clean_start_s`` seconds carry noise and bias but no outlier (the alignment window the filters initialize
  their heading in); no outage starts in the first ``outage_after_s`` seconds (a receiver loses the sky after the
  filter has seen a minute of the drive, not during its initialization).
* :func:`visual_odometry`: the speed over each VO frame interval from the true increments, times a scale
  ``1 + s(t)`` whose error ``s`` is a random walk (``scale_rw`` per sqrt(s)), plus white noise ``sigma``; the
  lateral and vertical body velocity a forward camera sees (zero for a car, plus noise ``sigma_lateral``).
* :func:`compass`: heading with white noise and a constant offset (the IMU magnetometer of the paper's robot).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from irobotics.errors import check


@dataclass(frozen=True)
class GpsModel:
    sigma_h: float = 3.0
    sigma_v: float = 5.0
    bias_rw: float = 0.05
    outlier_rate: float = 0.03
    outlier_min: float = 20.0
    outlier_max: float = 60.0
    outages: int = 2
    outage_s: float = 60.0
    clean_start_s: float = 10.0
    outage_after_s: float = 60.0

    def __post_init__(self) -> None:
        for name in ("sigma_h", "sigma_v", "bias_rw", "outlier_min", "outage_s", "clean_start_s"):
            check(getattr(self, name) >= 0, f"gps.{name}", f"must be >= 0, got {getattr(self, name)}")
        check(0 <= self.outlier_rate < 1, "gps.outlier_rate", f"must be in [0, 1), got {self.outlier_rate}")
        check(self.outlier_max >= self.outlier_min, "gps.outlier_max", "must be >= gps.outlier_min")
        check(self.outages >= 0, "gps.outages", f"must be >= 0, got {self.outages}")
        check(self.outage_after_s >= 0, "gps.outage_after_s", f"must be >= 0, got {self.outage_after_s}")


@dataclass
class DegradedGps:
    """``xyz`` (n, M, 3) fixes (NaN during an outage); ``outlier`` (n, M) and ``outage`` (n, M) masks;
    ``bias`` (n, M, 3) the random-walk part; ``windows`` (n, outages, 2) outage start / end times."""

    t: np.ndarray
    xyz: np.ndarray
    outlier: np.ndarray
    outage: np.ndarray
    bias: np.ndarray
    windows: np.ndarray


def degrade_gps(t: np.ndarray, truth_xyz: np.ndarray, seeds, model: GpsModel = GpsModel()) -> DegradedGps:
    """Consumer GPS fixes at the epochs ``t`` (M,) from ``truth_xyz`` (M, 3), one draw per seed."""
    t = np.asarray(t, dtype=float)
    seeds = [int(s) for s in np.atleast_1d(seeds)]
    n, M = len(seeds), len(t)
    xyz = np.empty((n, M, 3))
    outl = np.zeros((n, M), dtype=bool)
    outage = np.zeros((n, M), dtype=bool)
    bias = np.empty((n, M, 3))
    windows = np.full((n, model.outages, 2), np.nan)
    dt = np.diff(t, prepend=t[0])
    span = (t[0] + model.clean_start_s, t[-1])
    for i, seed in enumerate(seeds):
        rng = np.random.default_rng(seed)
        white = rng.standard_normal((M, 3)) * np.array([model.sigma_h, model.sigma_h, model.sigma_v])
        b = np.cumsum(rng.standard_normal((M, 3)) * model.bias_rw * np.sqrt(dt)[:, None], axis=0)
        b[:, 2] *= model.sigma_v / max(model.sigma_h, 1e-9)
        late = t >= span[0]
        o = late & (rng.random(M) < model.outlier_rate)
        ang = rng.uniform(0, 2 * np.pi, M)
        mag = rng.uniform(model.outlier_min, model.outlier_max, M)
        jump = np.stack([np.cos(ang) * mag, np.sin(ang) * mag, np.zeros(M)], axis=1)
        xyz[i] = truth_xyz + white + b + np.where(o[:, None], jump, 0.0)
        # outages: non-overlapping windows drawn in the part after the clean start
        first = t[0] + max(model.outage_after_s, model.clean_start_s)
        free = span[1] - first - model.outages * model.outage_s
        if model.outages and free > 0:
            gaps = np.sort(rng.uniform(0, free, model.outages))
            starts = first + gaps + np.arange(model.outages) * model.outage_s
            for k, s0 in enumerate(starts):
                windows[i, k] = (s0, s0 + model.outage_s)
                outage[i] |= (t >= s0) & (t < s0 + model.outage_s)
        xyz[i][outage[i]] = np.nan
        outl[i] = o & ~outage[i]
        bias[i] = b
    return DegradedGps(t, xyz, outl, outage, bias, windows)


@dataclass(frozen=True)
class VoModel:
    rate_hz: float = 10.0
    sigma: float = 0.05  # m/s, white speed noise per frame interval
    scale_rw: float = 0.001  # per sqrt(s): random walk of the scale error
    sigma_lateral: float = 0.05  # m/s, lateral / vertical body velocity noise

    def __post_init__(self) -> None:
        check(self.rate_hz > 0, "vo.rate_hz", f"must be > 0, got {self.rate_hz}")
        for name in ("sigma", "scale_rw", "sigma_lateral"):
            check(getattr(self, name) >= 0, f"vo.{name}", f"must be >= 0, got {getattr(self, name)}")


@dataclass
class VisualOdometry:
    """``t`` (K,) frame times; ``speed`` (n, K) measured speed over the interval ending at ``t``;
    ``body_v`` (n, K, 3) the body-frame velocity (forward, left, up) the VO reports; ``true_speed`` (K,)."""

    t: np.ndarray
    speed: np.ndarray
    body_v: np.ndarray
    true_speed: np.ndarray
    scale: np.ndarray


def visual_odometry(truth_at, t0: float, t1: float, seeds, model: VoModel = VoModel()) -> VisualOdometry:
    """VO frames every ``1/rate_hz`` seconds in ``[t0, t1]``; ``truth_at(t)`` gives true positions (K, 3)."""
    seeds = [int(s) for s in np.atleast_1d(seeds)]
    step = 1.0 / model.rate_hz
    t = np.arange(t0 + step, t1 + 1e-9, step)
    p = truth_at(np.concatenate([[t0], t]))
    true_speed = np.linalg.norm(np.diff(p[:, :2], axis=0), axis=1) / step
    n, K = len(seeds), len(t)
    spd = np.empty((n, K))
    body = np.empty((n, K, 3))
    scale = np.empty((n, K))
    for i, seed in enumerate(seeds):
        rng = np.random.default_rng([seed, 1])
        s = np.cumsum(rng.standard_normal(K) * model.scale_rw * np.sqrt(step))
        scale[i] = 1 + s
        spd[i] = true_speed * (1 + s) + rng.standard_normal(K) * model.sigma
        body[i, :, 0] = spd[i]
        body[i, :, 1:] = rng.standard_normal((K, 2)) * model.sigma_lateral
    return VisualOdometry(t, spd, body, true_speed, scale)


def compass(true_heading: np.ndarray, seeds, sigma: float, offset_sigma: float = 0.0) -> np.ndarray:
    """Heading readings (n, K) = truth + constant offset ~ N(0, offset_sigma) + white noise ~ N(0, sigma)."""
    seeds = [int(s) for s in np.atleast_1d(seeds)]
    out = np.empty((len(seeds), len(true_heading)))
    for i, seed in enumerate(seeds):
        rng = np.random.default_rng([seed, 2])
        out[i] = true_heading + rng.standard_normal() * offset_sigma + rng.standard_normal(len(true_heading)) * sigma
    return out
