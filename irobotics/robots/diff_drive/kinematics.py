"""Differential-drive (unicycle) kinematics of a TurtleBot3-sized base.

Wheel speeds from body velocities: w_r = (v + omega b / 2) / r, w_l = (v - omega b / 2) / r; the commanded
(v, omega) is saturated so that neither wheel exceeds ``wheel_speed_max``, then integrated exactly over the
step (arc of a circle, or a straight line when omega = 0). TurtleBot3 Waffle Pi values: wheel radius 0.033 m,
track 0.287 m, footprint radius ~0.2 m; Table XII of Alban et al. gives the velocities recommended for
ORB-SLAM2 (0.2-0.8 m/s, 0.1-0.24 rad/s).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class DiffDrive:
    wheel_radius: float = 0.033
    track: float = 0.287
    wheel_speed_max: float = 30.0  # rad/s (about 1 m/s at the rim)
    radius: float = 0.2  # footprint radius, m (collision)

    def saturate(self, v: float, omega: float) -> tuple[float, float]:
        """(v, omega) scaled down together so that both wheel speeds stay within the limit."""
        wr = (v + omega * self.track / 2) / self.wheel_radius
        wl = (v - omega * self.track / 2) / self.wheel_radius
        k = max(abs(wr), abs(wl)) / self.wheel_speed_max
        return (v / k, omega / k) if k > 1.0 else (v, omega)

    def step(self, pose: np.ndarray, v: float, omega: float, dt: float) -> np.ndarray:
        """Pose (x, y, yaw) after ``dt`` s at constant saturated (v, omega)."""
        v, omega = self.saturate(float(v), float(omega))
        x, y, th = (float(p) for p in pose)
        if abs(omega) < 1e-9:
            x, y = x + v * dt * np.cos(th), y + v * dt * np.sin(th)
        else:
            r = v / omega
            x += r * (np.sin(th + omega * dt) - np.sin(th))
            y -= r * (np.cos(th + omega * dt) - np.cos(th))
        th = float(np.arctan2(np.sin(th + omega * dt), np.cos(th + omega * dt)))
        return np.array([x, y, th])


def base_matrix(pose: np.ndarray) -> np.ndarray:
    """``T_world_base`` (4x4) of a planar pose (x, y, yaw)."""
    c, s = np.cos(pose[2]), np.sin(pose[2])
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    T[0, 3], T[1, 3] = pose[0], pose[1]
    return T
