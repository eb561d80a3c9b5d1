"""Pinhole camera of the robot (Alban et al., Table II / Table X) and its mounting on the base (the TF step).

Table X gives the real camera (Intel RealSense D435, 640x480): fx ~ 616.2, fy ~ 616.4, cx ~ 317.9,
cy ~ 246.3, no distortion, baseline 0.05 m. :func:`intrinsics_for` scales it to 320x240 (half: fx/2 and
(c + 0.5)/2 - 0.5, pixel centres at integer coordinates).

Frames (ROS REP 103/105): the base ``base_link`` has x forward, y left, z up; the camera's optical frame has
x right, y down, z forward (the frame the pinhole model and TUM RGB-D poses use). ``T_base_cam`` is the
camera's optical frame in the base frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from irobotics.errors import ConfigError

# optical axes expressed in the base frame: x_opt = -y_base, y_opt = -z_base, z_opt = x_base
R_BASE_OPTICAL = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels (pixel centres at integer coordinates, OpenCV convention)."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    baseline: float = 0.05  # stereo baseline of the depth sensor, m (Table X); sets the disparity quantization

    def matrix(self) -> np.ndarray:
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def backproject(self, depth: np.ndarray, stride: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """Points (N, 3) in the optical frame of the valid (finite, > 0) pixels of ``depth`` (H, W) metres,
        every ``stride``-th row and column, and their pixel coordinates (N, 2) as (u, v)."""
        d = depth[::stride, ::stride]
        v, u = np.nonzero(np.isfinite(d) & (d > 0))
        z = d[v, u].astype(np.float64)
        u, v = u * stride, v * stride
        pts = np.stack([(u - self.cx) * z / self.fx, (v - self.cy) * z / self.fy, z], axis=1)
        return pts, np.stack([u, v], axis=1)

    def project(self, pts: np.ndarray) -> np.ndarray:
        """Pixel coordinates (N, 2) of optical-frame points (N, 3) with z > 0."""
        return np.stack([self.fx * pts[:, 0] / pts[:, 2] + self.cx, self.fy * pts[:, 1] / pts[:, 2] + self.cy], axis=1)


def intrinsics_for(width: int, height: int) -> CameraIntrinsics:
    """Table X's real camera at 640x480, or scaled to 320x240."""
    base = CameraIntrinsics(640, 480, 616.2, 616.4, 317.9, 246.3, 0.05)
    if (width, height) == (640, 480):
        return base
    if (width, height) == (320, 240):
        return CameraIntrinsics(320, 240, base.fx / 2, base.fy / 2, (base.cx + 0.5) / 2 - 0.5, (base.cy + 0.5) / 2 - 0.5, 0.05)
    if (width, height) == (160, 120) or (width, height) == (80, 60):  # small modes for exploration policies and tests
        s = 640 // width
        return CameraIntrinsics(width, height, base.fx / s, base.fy / s, (base.cx + 0.5) / s - 0.5, (base.cy + 0.5) / s - 0.5, 0.05)
    raise ConfigError(f"camera: resolution {width}x{height} is not a mode of the camera (640x480, 320x240, 160x120, 80x60)")


def camera_mount(x: float, z: float, pitch: float = 0.0) -> np.ndarray:
    """``T_base_cam`` (4x4): the optical frame at (x, 0, z) in the base frame, looking forward, pitched down by
    ``pitch`` rad."""
    c, s = np.cos(pitch), np.sin(pitch)
    r_pitch = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])  # rotation about the base's y axis (down for > 0)
    T = np.eye(4)
    T[:3, :3] = r_pitch @ R_BASE_OPTICAL
    T[:3, 3] = (x, 0.0, z)
    return T
