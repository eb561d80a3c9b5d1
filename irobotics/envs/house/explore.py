"""``irobotics/HouseExplore-v0``: explore the house with the RGB-D robot and build its 2-D map.

Observation (``Dict``): ``rgb`` (H, W, 3) uint8 and ``depth`` (H, W) float32 metres (0 = no depth) of the camera
at ``env.explore_width x env.explore_height`` (default 80x60, Table X intrinsics scaled), ``map`` (rows, cols)
uint8 -- the current 2-D map at ``env.grid.resolution`` over the house, 0 unknown, 1 free, 2 occupied, built by
the height-band projection and the log-odds grid from the robot's ground-truth pose -- and ``pose`` (3,) float32,
the base's (x, y, yaw) in the map frame. Action (2,) float32: the base's (v, omega) in
[-explore_v_max, explore_v_max] x [-explore_omega_max, explore_omega_max], held for ``explore_dt`` s
(differential-drive kinematics with wheel-speed limits). A step that would bring the footprint
(``DiffDrive.radius``) into an obstacle of the ground-truth grid is refused (the robot stays, ``info["collision"]``).

Reward: the area (m^2) of cells that became known (free or occupied) in the step, minus 0.05 per collision.
Terminated when the known share of the interior free space reaches ``done_coverage``; truncated after
``episode_steps`` steps (the registration's ``max_episode_steps``, 1000). The house is ``house_seed`` (one house
per env; its MuJoCo model is built once); ``reset`` puts the robot at a random free spot of the first room with a random heading. The env follows
:mod:`irobotics.envs.conventions` (render modes, seed range, ``EpisodeOver``).
"""

from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium import spaces
from scipy import ndimage

from irobotics.envs.conventions import check_render_mode, check_seed, check_step
from irobotics.envs.house.config import HouseConfig
from irobotics.envs.house.ground_truth import ground_truth_grid
from irobotics.envs.house.layout import generate_house
from irobotics.mapping.grid import OccupancyGrid
from irobotics.mapping.scan import band_scan
from irobotics.robots.diff_drive.camera import camera_mount, intrinsics_for
from irobotics.robots.diff_drive.depth_noise import DepthNoise
from irobotics.robots.diff_drive.kinematics import DiffDrive, base_matrix


def map_codes(occupancy: np.ndarray) -> np.ndarray:
    """OccupancyGrid values (-1 / 0 / 100) as the observation's codes (0 unknown, 1 free, 2 occupied)."""
    out = np.zeros(occupancy.shape, np.uint8)
    out[occupancy == 0] = 1
    out[occupancy == 100] = 2
    return out


class HouseExploreEnv(gymnasium.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, config: HouseConfig | None = None, house_seed: int = 0, done_coverage: float = 0.9,
                 render_mode: str | None = None, episode_steps: int = 1000, **kwargs):
        from dataclasses import replace

        cfg = config or HouseConfig()
        self.config = replace(cfg, **kwargs) if kwargs else cfg
        self.render_mode = check_render_mode(render_mode, "HouseExplore-v0")
        c = self.config
        self.house = generate_house(house_seed, c.house_length, c.house_width, furniture=c.furniture)
        self.gt = ground_truth_grid(self.house, c.grid.resolution, c.scan.band_z_min, c.scan.band_z_max)
        self.robot = DiffDrive()
        r_cells = int(np.ceil(self.robot.radius / c.grid.resolution))
        yy, xx = np.mgrid[-r_cells:r_cells + 1, -r_cells:r_cells + 1]
        self.blocked = ndimage.binary_dilation(self.gt.occupied, structure=(xx ** 2 + yy ** 2) <= r_cells ** 2)
        self.cam = intrinsics_for(c.explore_width, c.explore_height)
        self.T_bc = camera_mount(c.camera_x, c.camera_z, c.camera_pitch)
        self.done_coverage = float(done_coverage)
        if isinstance(episode_steps, bool) or not isinstance(episode_steps, (int, np.integer)) or episode_steps < 1:
            raise ValueError(f"HouseExplore-v0: episode_steps must be an int >= 1, got {episode_steps!r}")
        self.episode_steps = int(episode_steps)
        self._t = 0
        self.sim = None
        h, w = self.gt.occupied.shape
        self.observation_space = spaces.Dict({
            "rgb": spaces.Box(0, 255, (c.explore_height, c.explore_width, 3), np.uint8),
            "depth": spaces.Box(0.0, 20.0, (c.explore_height, c.explore_width), np.float32),
            "map": spaces.Box(0, 2, (h, w), np.uint8),
            "pose": spaces.Box(-np.inf, np.inf, (3,), np.float32),
        })
        self.action_space = spaces.Box(np.array([-c.explore_v_max, -c.explore_omega_max], np.float32),
                                       np.array([c.explore_v_max, c.explore_omega_max], np.float32), dtype=np.float32)
        self.pose = np.zeros(3)
        self.grid = None
        self._last = None
        self._over = None  # None before reset(), True after the end: step() then raises EpisodeOver

    def _sim(self):
        if self.sim is None:
            from irobotics.envs.house.sim import HouseSim

            c = self.config
            self.sim = HouseSim(self.house, self.cam, self.T_bc, DepthNoise(subpixel=c.depth_subpixel, enabled=c.depth_noise),
                                lidar_beams=8, seed=0, rgb_sigma=c.rgb_sigma)
        return self.sim

    def _cell_blocked(self, xy) -> bool:
        i, j = self.grid.cell(np.asarray(xy)[None])
        h, w = self.blocked.shape
        return not (0 <= i[0] < h and 0 <= j[0] < w) or bool(self.blocked[i[0], j[0]])

    def _observe(self):
        rgb, depth = self._sim().render(self.pose)
        self.sim.rng = self.np_random  # sensor noise from the env's generator
        T = base_matrix(self.pose) @ self.T_bc
        s = band_scan(depth, self.cam, T, self.config.scan.band_z_min, self.config.scan.band_z_max, self.config.scan.range_min,
                      self.config.scan.range_max, 1, self.cam.width)
        self.grid.update(s.sensor_xy, s.ends_xy, s.hit)
        self._last = rgb
        obs = {"rgb": rgb, "depth": depth.astype(np.float32), "map": map_codes(self.grid.occupancy()),
               "pose": self.pose.astype(np.float32)}
        return obs

    def _known(self) -> int:
        return int((self.grid.occupancy() != -1).sum())

    def coverage(self) -> float:
        """Known share of the interior free space."""
        return float(((self.grid.occupancy() != -1) & self.gt.interior).sum() / max(self.gt.interior.sum(), 1))

    def reset(self, *, seed=None, options=None):
        super().reset(seed=None if seed is None else check_seed(seed, "HouseExplore-v0"))
        room = self.house.room((0, 0))
        for _ in range(1000):
            xy = np.array([self.np_random.uniform(room.x0 + 0.4, room.x1 - 0.4), self.np_random.uniform(room.y0 + 0.4, room.y1 - 0.4)])
            self.grid = OccupancyGrid(self.gt.occupied.shape, self.gt.origin, self.config.grid)
            if not self._cell_blocked(xy):
                break
        self.pose = np.array([xy[0], xy[1], self.np_random.uniform(-np.pi, np.pi)])
        self._sim().rng = self.np_random
        obs = self._observe()
        self._over, self._t = False, 0
        return obs, {"coverage": self.coverage()}

    def step(self, action):
        check_step(self._over, "HouseExplore-v0")
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (2,) or not np.isfinite(a).all():
            raise ValueError(f"action: expected 2 finite values (v, omega), got {a!r}")
        a = np.clip(a, self.action_space.low, self.action_space.high)
        before = self._known()
        new = self.robot.step(self.pose, a[0], a[1], self.config.explore_dt)
        collision = self._cell_blocked(new[:2])
        if not collision:
            self.pose = new
        obs = self._observe()
        gained = (self._known() - before) * self.config.grid.resolution ** 2
        cov = self.coverage()
        reward = float(gained - 0.05 * collision)
        self._t += 1
        terminated = bool(cov >= self.done_coverage)
        truncated = not terminated and self._t >= self.episode_steps
        self._over = terminated or truncated
        return obs, reward, terminated, truncated, {"collision": bool(collision), "coverage": cov}

    def render(self):
        """The camera's last RGB frame (``render_mode="rgb_array"``), else None."""
        if self.render_mode is None or self._last is None:
            return None
        return self._last.copy()

    def close(self):
        if self.sim is not None:
            self.sim.close()
            self.sim = None
