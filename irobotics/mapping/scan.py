"""Depth image to laser scan (Alban et al., Section IV-D, Table V) and the height-band projection.

:func:`depth_to_scan` is the algorithm of ROS's depthimage_to_laserscan: the ``scan_height`` rows centred on the
principal point's row are converted, every pixel (u, v) with depth z to x = (u - c_x) z / f_x, range
r = sqrt(x^2 + z^2) and bearing atan2(-x, z) (positive to the left); each column's bin keeps the smallest range
within [range_min, range_max]; bins with none are NaN. One row band sees only what is at the camera's height:
table tops, chair seats and low boxes are missed.

:func:`band_scan` projects the whole depth image (every ``stride``-th pixel) into the world with the camera's
pose: points whose height lies in the robot's band [z_min, z_max] are obstacles, points below it are floor.
Per bearing bin (the same bins as the row scan) the beam ends at the nearest obstacle point (a hit) or, with
none, at the farthest floor point (free up to there). Both return :class:`WorldScan` beams for
:meth:`irobotics.mapping.grid.OccupancyGrid.update`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from irobotics.errors import DataError
from irobotics.robots.diff_drive.camera import CameraIntrinsics


@dataclass
class LaserScan:
    """sensor_msgs/LaserScan's geometry: bearing of bin k = angle_min + k angle_increment (rad, CCW), NaN = no return."""

    angle_min: float
    angle_increment: float
    ranges: np.ndarray

    @property
    def angles(self) -> np.ndarray:
        return self.angle_min + self.angle_increment * np.arange(len(self.ranges))


@dataclass
class WorldScan:
    sensor_xy: np.ndarray  # (2,)
    ends_xy: np.ndarray  # (N, 2)
    hit: np.ndarray  # (N,) bool


def check_depth(depth: np.ndarray, cam: CameraIntrinsics) -> np.ndarray:
    d = np.asarray(depth)
    if d.shape != (cam.height, cam.width):
        raise DataError(f"depth: shape {d.shape} does not match the camera's {cam.height}x{cam.width}")
    return d


def scan_bins(cam: CameraIntrinsics, n_bins: int | None = None) -> tuple[float, float, int]:
    """(angle_min, angle_increment, n) of the bearing bins spanning the image columns."""
    n = n_bins or cam.width
    a_left = np.arctan2(-(0 - cam.cx), cam.fx)
    a_right = np.arctan2(-(cam.width - 1 - cam.cx), cam.fx)
    return float(a_right), float((a_left - a_right) / (n - 1)), n


def depth_to_scan(depth: np.ndarray, cam: CameraIntrinsics, scan_height: int = 1, range_min: float = 0.3,
                  range_max: float = 3.5, n_bins: int | None = None) -> LaserScan:
    d = check_depth(depth, cam)
    a0, inc, n = scan_bins(cam, n_bins)
    top = int(round(cam.cy - scan_height / 2))
    top = min(max(top, 0), cam.height - 1)
    rows = d[top: top + scan_height].astype(np.float64)
    u = np.broadcast_to(np.arange(cam.width, dtype=np.float64), rows.shape)
    x = (u - cam.cx) * rows / cam.fx
    r = np.hypot(x, rows)
    theta = np.arctan2(-x, rows)
    ok = np.isfinite(rows) & (rows > 0) & (r >= range_min) & (r <= range_max)
    idx = np.clip(np.round((theta[ok] - a0) / inc).astype(np.int64), 0, n - 1)
    ranges = np.full(n, np.inf)
    np.minimum.at(ranges, idx, r[ok])
    ranges[~np.isfinite(ranges)] = np.nan
    return LaserScan(a0, inc, ranges)


def camera_heading(T_w_cam: np.ndarray) -> float:
    """Yaw of the optical axis projected on the floor."""
    return float(np.arctan2(T_w_cam[1, 2], T_w_cam[0, 2]))


def scan_to_world(scan: LaserScan, sensor_xy, yaw: float, no_return: float | None = None) -> WorldScan:
    """Beams of a planar scan taken at ``sensor_xy`` heading ``yaw``. Bins without a return are dropped, or, with
    ``no_return`` (a LIDAR's range), become free beams of that length."""
    r = np.asarray(scan.ranges, dtype=np.float64)
    ang = scan.angles + yaw
    hit = np.isfinite(r)
    if no_return is not None:
        r = np.where(hit, r, no_return)
        keep = np.ones_like(hit)
    else:
        keep = hit
    s = np.asarray(sensor_xy, dtype=np.float64)
    ends = s + np.stack([np.cos(ang[keep]) * r[keep], np.sin(ang[keep]) * r[keep]], axis=1)
    return WorldScan(s, ends, hit[keep])


def band_scan(depth: np.ndarray, cam: CameraIntrinsics, T_w_cam: np.ndarray, z_min: float = 0.05, z_max: float = 0.8,
              range_min: float = 0.3, range_max: float = 3.5, stride: int = 4, n_bins: int | None = None) -> WorldScan:
    d = check_depth(depth, cam)
    pts, _ = cam.backproject(d, stride)
    sensor = T_w_cam[:2, 3].copy()
    a0, inc, n = scan_bins(cam, n_bins)
    if len(pts) == 0:
        return WorldScan(sensor, np.zeros((0, 2)), np.zeros(0, bool))
    w = pts @ T_w_cam[:3, :3].T + T_w_cam[:3, 3]
    dxy = w[:, :2] - sensor
    r = np.hypot(dxy[:, 0], dxy[:, 1])
    yaw = camera_heading(T_w_cam)
    theta = np.arctan2(dxy[:, 1], dxy[:, 0]) - yaw
    theta = np.arctan2(np.sin(theta), np.cos(theta))
    inr = (r >= range_min) & (r <= range_max)
    idx = np.clip(np.round((theta - a0) / inc).astype(np.int64), 0, n - 1)
    obst = inr & (w[:, 2] >= z_min) & (w[:, 2] <= z_max)
    floor = inr & (w[:, 2] < z_min)
    hit_r = np.full(n, np.inf)
    np.minimum.at(hit_r, idx[obst], r[obst])
    floor_r = np.full(n, -np.inf)
    np.maximum.at(floor_r, idx[floor], r[floor])
    hit = np.isfinite(hit_r)
    end_r = np.where(hit, hit_r, floor_r)
    keep = np.isfinite(end_r)
    ang = a0 + inc * np.arange(n) + yaw
    ends = sensor + np.stack([np.cos(ang[keep]) * end_r[keep], np.sin(ang[keep]) * end_r[keep]], axis=1)
    return WorldScan(sensor, ends, hit[keep])


def row_scan_world(depth: np.ndarray, cam: CameraIntrinsics, T_w_cam: np.ndarray, scan_height: int, range_min: float,
                   range_max: float, n_bins: int | None = None) -> WorldScan:
    """depthimage_to_laserscan's scan placed in the world at the camera's pose (bins without a return dropped)."""
    scan = depth_to_scan(depth, cam, scan_height, range_min, range_max, n_bins)
    return scan_to_world(scan, T_w_cam[:2, 3], camera_heading(T_w_cam))


def lidar_world(ranges: np.ndarray, base_pose_xyyaw, max_range: float) -> WorldScan:
    """A 360-degree LIDAR scan (bin k at 2 pi k / N in the base frame; inf = no return within ``max_range``)."""
    r = np.asarray(ranges, dtype=np.float64)
    scan = LaserScan(0.0, 2 * np.pi / len(r), np.where(np.isfinite(r), r, np.nan))
    return scan_to_world(scan, np.asarray(base_pose_xyyaw[:2]), float(base_pose_xyyaw[2]), no_return=max_range)
