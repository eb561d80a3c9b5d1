"""Render the scripted tour of a house once and keep it as a TUM RGB-D sequence (:mod:`irobotics.datasets.tum_rgbd`)
in a cache folder keyed by the house seed and every setting that changes the frames. Beside the TUM files the
folder holds ``base_poses.npy`` (the base's ground truth, x y yaw per frame) and ``key.json`` (what made it).
The LIDAR's scans are cast by :func:`lidar_scans` at the recorded poses (no rendering needed)."""

from __future__ import annotations

import hashlib
import json
import logging
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from irobotics.datasets.tum_rgbd import SequenceWriter, TUMSequence, read_sequence
from irobotics.envs.house.config import HouseConfig
from irobotics.envs.house.layout import House, generate_house
from irobotics.envs.house.tour import TourConfig, run_tour
from irobotics.robots.diff_drive.camera import camera_mount, intrinsics_for
from irobotics.robots.diff_drive.depth_noise import DepthNoise
from irobotics.robots.diff_drive.kinematics import base_matrix

log = logging.getLogger(__name__)
RENDER_VERSION = 3  # bump when the renderer or the scene changes what a frame looks like


def tour_config(cfg: HouseConfig) -> TourConfig:
    return TourConfig(v=cfg.tour_v, omega_max=cfg.tour_omega, dt=cfg.tour_dt, rooms=cfg.tour_rooms)


def depth_noise(cfg: HouseConfig) -> DepthNoise:
    return DepthNoise(subpixel=cfg.depth_subpixel, range_max=cfg.depth_range_max, dropout=cfg.depth_dropout, enabled=cfg.depth_noise)


def house_of(cfg: HouseConfig, seed: int) -> House:
    return generate_house(seed, cfg.house_length, cfg.house_width, furniture=cfg.furniture)


@dataclass
class Recording:
    house: House
    sequence: TUMSequence
    base_poses: np.ndarray  # (N, 3)
    T_base_cam: np.ndarray
    path: Path


def _key(cfg: HouseConfig, seed: int) -> dict:
    fields = {k: v for k, v in asdict(cfg).items() if k not in ("slam", "scan", "grid", "cache_dir", "open3d_peer", "octomap")
              and not k.startswith("explore")}
    return {"seed": int(seed), "version": RENDER_VERSION, **fields}


def record_tour(cfg: HouseConfig, seed: int, progress: bool = False) -> Recording:
    """The tour of house ``seed``, rendered (or read from the cache)."""
    key = _key(cfg, seed)
    digest = hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:16]
    root = Path(cfg.cache_dir) / f"seed{seed}_{cfg.image_width}x{cfg.image_height}_{digest}"
    house = house_of(cfg, seed)
    cam = intrinsics_for(cfg.image_width, cfg.image_height)
    T_bc = camera_mount(cfg.camera_x, cfg.camera_z, cfg.camera_pitch)
    if not (root / "key.json").is_file():
        from irobotics.envs.house.sim import HouseSim

        poses, _ = run_tour(house, tour_config(cfg))
        if cfg.max_frames:
            poses = poses[: cfg.max_frames]
        root.parent.mkdir(parents=True, exist_ok=True)
        writer = SequenceWriter(root)
        try:
            with HouseSim(house, cam, T_bc, depth_noise(cfg), cfg.lidar_beams, cfg.lidar_range, cfg.lidar_sigma, seed=seed,
                          rgb_sigma=cfg.rgb_sigma) as sim:
                it = range(len(poses))
                if progress:
                    from tqdm import tqdm

                    it = tqdm(it, desc=f"render house {seed}", unit="frame")
                for k in it:
                    rgb, depth = sim.render(poses[k])
                    writer.add(k * cfg.tour_dt, rgb, depth, base_matrix(poses[k]) @ T_bc)
            writer.close({"base_poses": poses})
        except BaseException:
            writer.abort()
            raise
        (root / "key.json").write_text(json.dumps(key, indent=1, sort_keys=True))
        log.info("rendered %d frames of house %d into %s", len(poses), seed, root)
    seq = read_sequence(root)
    base = np.load(root / "base_poses.npy", allow_pickle=False)
    return Recording(house, seq, base, T_bc, root)


def lidar_scans(cfg: HouseConfig, house: House, poses: np.ndarray, seed: int) -> np.ndarray:
    """The 2-D LIDAR's ranges (N, beams) at base poses (N, 3): MuJoCo rangefinders in the house (inf: no return)."""
    from irobotics.envs.house.sim import HouseSim

    cam = intrinsics_for(80, 60)
    with HouseSim(house, cam, camera_mount(cfg.camera_x, cfg.camera_z, cfg.camera_pitch), None, cfg.lidar_beams, cfg.lidar_range,
                  cfg.lidar_sigma, seed=seed, px_per_m=10.0) as sim:
        return np.array([sim.lidar(p) for p in poses])
