"""The transformation broadcaster's step (Alban et al., Section IV-C, Fig. 3): the camera's pose, as visual SLAM
estimates it in the optical frame (x right, y down, z forward), becomes the pose of the robot's base in the
``map`` frame with ROS's axes (x forward, y left, z up): T_map_base = T_map_cam T_cam_base, with T_cam_base
the inverse of the camera's mounting (:func:`irobotics.robots.diff_drive.camera.camera_mount`)."""

from __future__ import annotations

import numpy as np


def inverse(T: np.ndarray) -> np.ndarray:
    R, t = T[..., :3, :3], T[..., :3, 3:]
    out = np.zeros_like(T)
    out[..., :3, :3] = np.swapaxes(R, -1, -2)
    out[..., :3, 3:] = -np.swapaxes(R, -1, -2) @ t
    out[..., 3, 3] = 1.0
    return out


def camera_to_base(T_map_cam: np.ndarray, T_base_cam: np.ndarray) -> np.ndarray:
    """Base poses (..., 4, 4) from camera poses (..., 4, 4)."""
    return T_map_cam @ inverse(T_base_cam)


def planar(T: np.ndarray) -> np.ndarray:
    """(x, y, yaw) of a pose whose x axis is the robot's forward direction (yaw of x projected on the floor)."""
    return np.array([T[0, 3], T[1, 3], np.arctan2(T[1, 0], T[0, 0])])
