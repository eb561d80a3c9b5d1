"""The odometry peer: Open3D's RGB-D odometry (``compute_rgbd_odometry``, the hybrid photometric + geometric term
of Park, Zhou, Koltun, ICCV 2017) between consecutive frames, chained into a trajectory. No keyframes, no loop
closure: the drift it accumulates is what the SLAM front end is compared with. A failed pair keeps the last
relative motion (constant velocity) and is counted."""

from __future__ import annotations

import numpy as np
import open3d as o3d

from irobotics.robots.diff_drive.camera import CameraIntrinsics


class Open3DOdometry:
    def __init__(self, cam: CameraIntrinsics, T_world_cam0: np.ndarray, depth_max: float = 4.0):
        self.intr = o3d.camera.PinholeCameraIntrinsic(cam.width, cam.height, cam.fx, cam.fy, cam.cx, cam.cy)
        self.option = o3d.pipelines.odometry.OdometryOption()
        self.option.depth_max = depth_max
        self.jac = o3d.pipelines.odometry.RGBDOdometryJacobianFromHybridTerm()
        self.prev = None
        self.T = np.asarray(T_world_cam0, dtype=float).copy()
        self.last_rel = np.eye(4)
        self.failures = 0

    def _rgbd(self, rgb: np.ndarray, depth: np.ndarray):
        return o3d.geometry.RGBDImage.create_from_color_and_depth(
            o3d.geometry.Image(np.ascontiguousarray(rgb)), o3d.geometry.Image(np.ascontiguousarray(depth, dtype=np.float32)),
            depth_scale=1.0, depth_trunc=self.option.depth_max, convert_rgb_to_intensity=True)

    def track(self, rgb: np.ndarray, depth: np.ndarray) -> np.ndarray:
        """Camera pose (4x4) of the next frame."""
        cur = self._rgbd(rgb, depth)
        if self.prev is not None:
            ok, trans, _ = o3d.pipelines.odometry.compute_rgbd_odometry(cur, self.prev, self.intr, self.last_rel, self.jac, self.option)
            if ok and np.isfinite(trans).all():
                self.last_rel = np.asarray(trans)  # maps the current camera's points into the previous camera's frame
            else:
                self.failures += 1
            self.T = self.T @ self.last_rel
        self.prev = cur
        return self.T.copy()
