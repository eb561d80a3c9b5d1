"""Offscreen rendering of the house (OSMesa: set ``MUJOCO_GL=osmesa`` before MuJoCo is imported, as the task
and the tests do) and the robot's sensors at a base pose: RGB, depth (the renderer's exact z-depth, then the
sensor's noise model :class:`irobotics.robots.diff_drive.depth_noise.DepthNoise`) and the LIDAR's ranges
(MuJoCo rangefinders: no hit (-1) and readings clamped at the cutoff become inf)."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "osmesa")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from irobotics.envs.house.layout import House  # noqa: E402
from irobotics.envs.house.scene import CAMERA, build_model  # noqa: E402
from irobotics.robots.diff_drive.camera import CameraIntrinsics  # noqa: E402
from irobotics.robots.diff_drive.depth_noise import DepthNoise  # noqa: E402


class HouseSim:
    def __init__(self, house: House, cam: CameraIntrinsics, T_base_cam: np.ndarray, noise: DepthNoise | None = None,
                 lidar_beams: int = 360, lidar_range: float = 3.5, lidar_sigma: float = 0.01, seed: int = 0,
                 rgb_sigma: float = 2.0, px_per_m: float = 160.0):
        self.house, self.cam, self.T_base_cam = house, cam, T_base_cam
        self.noise = noise or DepthNoise()
        self.lidar_beams, self.lidar_range, self.lidar_sigma, self.rgb_sigma = lidar_beams, lidar_range, lidar_sigma, rgb_sigma
        self.model = build_model(house, cam, T_base_cam, lidar_beams=lidar_beams, lidar_range=lidar_range, px_per_m=px_per_m)
        self.data = mujoco.MjData(self.model)
        self.renderer = mujoco.Renderer(self.model, cam.height, cam.width)
        self.rng = np.random.default_rng([seed, 11])
        self.scene_option = mujoco.MjvOption()
        self.scene_option.flags[mujoco.mjtVisFlag.mjVIS_RANGEFINDER] = False

    def set_pose(self, pose) -> None:
        x, y, th = (float(v) for v in pose)
        self.data.mocap_pos[0] = (x, y, 0.0)
        self.data.mocap_quat[0] = (np.cos(th / 2), 0.0, 0.0, np.sin(th / 2))
        mujoco.mj_forward(self.model, self.data)

    def render(self, pose, noisy: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """(rgb (H, W, 3) uint8, depth (H, W) float32 metres, 0 = no depth) at base pose (x, y, yaw)."""
        self.set_pose(pose)
        self.renderer.update_scene(self.data, camera=CAMERA, scene_option=self.scene_option)
        rgb = self.renderer.render().copy()
        self.renderer.enable_depth_rendering()
        self.renderer.update_scene(self.data, camera=CAMERA, scene_option=self.scene_option)
        depth = self.renderer.render().copy()
        self.renderer.disable_depth_rendering()
        if noisy:
            depth = self.noise.apply(depth, self.rng)
            if self.rgb_sigma > 0:
                rgb = np.clip(rgb + self.rng.normal(0, self.rgb_sigma, rgb.shape), 0, 255).astype(np.uint8)
        else:
            depth = np.where((depth > 0) & np.isfinite(depth), depth, 0).astype(np.float32)
        return rgb, depth

    def lidar(self, pose=None, noisy: bool = True) -> np.ndarray:
        """Ranges (beams,) at angles 2 pi k / beams in the base frame; inf where nothing is within range."""
        if pose is not None:
            self.set_pose(pose)
        r = self.data.sensordata[: self.lidar_beams].astype(np.float64).copy()
        hit = (r >= 0) & (r < self.lidar_range - 1e-9)  # MuJoCo clamps readings beyond the cutoff to the cutoff
        if noisy and self.lidar_sigma > 0:
            r[hit] += self.rng.normal(0, self.lidar_sigma, int(hit.sum()))
        r[~hit] = np.inf
        return r

    def close(self) -> None:
        self.renderer.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
