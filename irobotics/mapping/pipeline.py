"""The pipeline of Alban et al.'s Fig. 2 over an RGB-D sequence, as library calls: visual SLAM
(:class:`irobotics.mapping.frontend.RGBDSlam`), the TF step (:mod:`irobotics.mapping.tf`), the depth-to-scan
converter or the height-band projection (:mod:`irobotics.mapping.scan`) and the 2-D OGM creator
(:class:`irobotics.mapping.grid.MapCreator`). Runs on any TUM-format sequence
(:func:`irobotics.datasets.tum_rgbd.read_sequence`) with its camera's intrinsics.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from irobotics.mapping.config import GridConfig, ScanConfig, SlamConfig
from irobotics.mapping.frontend import RGBDSlam
from irobotics.mapping.grid import MapCreator, OccupancyGrid
from irobotics.mapping.scan import band_scan, row_scan_world
from irobotics.mapping.tf import camera_to_base, planar
from irobotics.robots.diff_drive.camera import CameraIntrinsics


def _bar(it, progress: bool, desc: str):
    if not progress:
        return it
    from tqdm import tqdm

    return tqdm(it, desc=desc, unit="frame")


@dataclass
class SlamRun:
    slam: RGBDSlam
    track_s: float  # seconds spent tracking (features, matching, PnP, keyframes, loops)
    frames: int


def run_slam(seq, cam: CameraIntrinsics, cfg: SlamConfig, T_world_cam0: np.ndarray, progress: bool = False,
             T_base_cam: np.ndarray | None = None) -> SlamRun:
    """:class:`RGBDSlam` over ``seq`` (``T_base_cam``: the camera's mounting, which the planar prior needs)."""
    slam = RGBDSlam(cam, cfg, T_world_cam0, T_base_cam)
    reading = [0.0]

    def frames():  # reading the frames from disk is not part of the tracking time
        for k in _bar(range(len(seq)), progress, "slam"):
            t0 = time.perf_counter()
            f = seq.frame(k)
            reading[0] += time.perf_counter() - t0
            yield f

    t0 = time.perf_counter()
    for _ in slam.track_stream(frames()):
        pass
    slam.finish()
    return SlamRun(slam, time.perf_counter() - t0 - reading[0], len(seq))


@dataclass
class MapRun:
    grid: OccupancyGrid
    map_s: float  # seconds spent converting depth to scans and updating the grid
    integrated: int


def build_map(seq, cam: CameraIntrinsics, frame_idx: np.ndarray, T_world_cams: np.ndarray, T_base_cam: np.ndarray,
              shape, origin, scan: ScanConfig, grid_cfg: GridConfig, projection: str | None = None,
              progress: bool = False, desc: str = "map") -> MapRun:
    """The 2-D map of the frames ``frame_idx`` at camera poses ``T_world_cams`` (the OGM creator's Table VI gating on
    the base's pose)."""
    grid = OccupancyGrid(shape, origin, grid_cfg)
    mc = MapCreator(grid)
    mode = projection or scan.projection
    spent = 0.0
    for k, T in _bar(list(zip(frame_idx, T_world_cams)), progress, desc):
        base = planar(camera_to_base(T, T_base_cam))
        stamp = float(seq.stamps[k])
        if not mc.due(stamp, base):
            continue
        _, depth = seq.frame(int(k))
        t0 = time.perf_counter()
        if mode == "band":
            s = band_scan(depth, cam, T, scan.band_z_min, scan.band_z_max, scan.range_min, scan.band_range_max, scan.band_stride,
                          cam.width // 2)
        else:
            s = row_scan_world(depth, cam, T, scan.scan_height, scan.range_min, scan.range_max, cam.width // 2)
        mc.add(stamp, base, s.sensor_xy, s.ends_xy, s.hit)
        spent += time.perf_counter() - t0
    return MapRun(grid, spent, mc.integrated)
