"""Config schema of the house world, the robot's sensors, the tour, HouseExplore-v0 and the mapping pipeline
(``configs/env/house.yaml``). The house itself is drawn from the evaluation's seed (``eval.seed``)."""

from __future__ import annotations

from dataclasses import dataclass, field

from irobotics.errors import check
from irobotics.mapping.config import GridConfig, ScanConfig, SlamConfig

RESOLUTIONS = ((640, 480), (320, 240), (160, 120), (80, 60))


@dataclass
class HouseConfig:
    name: str = "house"
    house_length: float = 15.0  # m
    house_width: float = 10.0
    furniture: bool = True
    # RGB-D camera (Table X intrinsics at 640x480; 320x240 scaled)
    image_width: int = 640
    image_height: int = 480
    camera_x: float = 0.05  # optical centre in the base frame, m
    camera_z: float = 0.30
    camera_pitch: float = 0.0  # rad, down positive
    depth_noise: bool = True
    depth_subpixel: float = 0.125  # disparity quantization, px
    depth_range_max: float = 6.0
    depth_dropout: float = 0.005
    rgb_sigma: float = 2.0
    # 2-D LIDAR (LDS-01)
    lidar_beams: int = 360
    lidar_range: float = 3.5
    lidar_height: float = 0.18
    lidar_sigma: float = 0.01
    # tour
    tour_v: float = 0.35
    tour_omega: float = 0.6
    tour_dt: float = 0.1  # camera period, s (10 frames/s)
    tour_rooms: int = 6
    max_frames: int = 0  # 0: the whole tour; > 0 only its first frames (quick runs)
    cache_dir: str = "runs/.cache/house"  # rendered tours, keyed by seed and config
    # HouseExplore-v0
    explore_width: int = 80
    explore_height: int = 60
    explore_dt: float = 0.25
    explore_v_max: float = 0.4
    explore_omega_max: float = 1.0
    explore_map_cells: int = 0  # 0: the map at env.grid.resolution over the whole house
    # the pipeline
    # the robot drives on a flat floor: the pose graph holds its base to the floor plane (SlamConfig.planar_sigma_z)
    slam: SlamConfig = field(default_factory=lambda: SlamConfig(planar_sigma_z=0.01))
    scan: ScanConfig = field(default_factory=ScanConfig)
    grid: GridConfig = field(default_factory=GridConfig)
    open3d_peer: bool = True
    octomap: bool = False  # also build a 3-D OctoMap of the slam run (pyoctomap), written as map_slam.bt

    def __post_init__(self) -> None:
        check(self.house_length >= 11 and self.house_width >= 7.5, "env.house_length", "the 3 x 2 house needs >= 11 m x 7.5 m")
        check((self.image_width, self.image_height) in RESOLUTIONS, "env.image_width",
              f"{self.image_width}x{self.image_height} is not a camera mode {RESOLUTIONS}")
        check((self.explore_width, self.explore_height) in RESOLUTIONS, "env.explore_width",
              f"{self.explore_width}x{self.explore_height} is not a camera mode {RESOLUTIONS}")
        check(0.1 <= self.camera_z <= 1.5, "env.camera_z", f"must be in [0.1, 1.5] m, got {self.camera_z}")
        check(self.lidar_beams >= 8, "env.lidar_beams", f"must be >= 8, got {self.lidar_beams}")
        check(self.tour_v > 0 and self.tour_omega > 0 and self.tour_dt > 0, "env.tour_v", "tour speeds and period must be > 0")
        check(1 <= self.tour_rooms <= 6, "env.tour_rooms", f"must be in [1, 6], got {self.tour_rooms}")
        check(self.max_frames >= 0, "env.max_frames", f"must be >= 0, got {self.max_frames}")
        check(self.explore_dt > 0 and self.explore_v_max > 0 and self.explore_omega_max > 0, "env.explore_dt", "must be > 0")
