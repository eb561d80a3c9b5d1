"""Occupancy-grid mapping speed: tracking + mapping frames per second at 640x480 (target: >= 30 on 2 cores,
rendering excluded), against Open3D's RGB-D odometry on the same frames.

    python benchmarks/ogm_speed.py [--frames 150] [--seed 5] [--threads 2] [--out benchmarks/results/ogm_speed.json]

The first ``--frames`` frames of house ``--seed``'s tour are rendered once (cached like the evaluation's), read
into memory, then timed in one process: (a) the SLAM front end alone (ORB, tracking, keyframes, local BA, loop
detection, the final pose-graph optimization and global BA); (b) the pipeline -- the front end plus, per frame, the
map creator's Table VI gate and, for the scans it passes, the height-band projection and the log-odds update at
the estimated pose -- as configured (the ORB thread beside the tracking, the local BA inline with the compiled
Schur-complement solver), then with one change each: no ORB thread, the local BA in its worker process, GTSAM's
LM as the BA's solver (the peer of the solver; the ORB thread and the BA worker must give the configured run's
trajectory exactly, GTSAM's the same to millimetres); (c) Open3D's compute_rgbd_odometry between consecutive
frames (the odometry peer). OpenCV and Open3D get ``--threads`` threads, numpy's BLAS one. Wall time, CPU time per
frame (this process and the BA worker) and the load average at the start are recorded: on a shared machine other
jobs slow the wall time.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "osmesa")
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    # numpy's BLAS on one thread: its threads would spin on the BA's and the PnP's small products and take the core
    # that the ORB thread needs (set before numpy loads)
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import logging  # noqa: E402
import platform  # noqa: E402
import resource  # noqa: E402
import time  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402
from _common import write_result  # noqa: E402  (benchmarks/ is on sys.path when a script runs)

from irobotics.envs.house.config import HouseConfig  # noqa: E402
from irobotics.envs.house.ground_truth import ground_truth_grid  # noqa: E402
from irobotics.envs.house.record import record_tour  # noqa: E402
from irobotics.mapping.frontend import RGBDSlam  # noqa: E402
from irobotics.mapping.grid import MapCreator, OccupancyGrid  # noqa: E402
from irobotics.mapping.odometry_peer import Open3DOdometry  # noqa: E402
from irobotics.mapping.scan import band_scan  # noqa: E402
from irobotics.mapping.tf import camera_to_base, planar  # noqa: E402
from irobotics.robots.diff_drive.camera import intrinsics_for  # noqa: E402

log = logging.getLogger("ogm_speed")


def _cpu() -> float:
    """CPU seconds of this process and of its finished children (the local-BA worker, joined at finish)."""
    self_, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return self_.ru_utime + self_.ru_stime + kids.ru_utime + kids.ru_stime


def pipeline(frames, stamps, cam, slam_cfg, cfg, gt, T0, T_base_cam) -> tuple[RGBDSlam, MapCreator]:
    slam = RGBDSlam(cam, slam_cfg, T0, T_base_cam)
    grid = OccupancyGrid(gt.occupied.shape, gt.origin, cfg.grid)
    mc = MapCreator(grid)
    sc = cfg.scan
    for k, r in enumerate(slam.track_stream(frames)):
        if r.T_world_cam is None:
            continue
        base = planar(camera_to_base(r.T_world_cam, T_base_cam))
        if mc.due(float(stamps[k]), base):
            s = band_scan(frames[k][1], cam, r.T_world_cam, sc.band_z_min, sc.band_z_max, sc.range_min, sc.band_range_max, sc.band_stride,
                          cam.width // 2)
            mc.add(float(stamps[k]), base, s.sensor_xy, s.ends_xy, s.hit)
    slam.finish()
    return slam, mc


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=150)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--cache-dir", default="runs/.cache/house")
    ap.add_argument("--out", default="benchmarks/results/ogm_speed.json")
    a = ap.parse_args()
    cv2.setNumThreads(a.threads)
    cfg = HouseConfig(image_width=640, image_height=480, max_frames=a.frames, cache_dir=a.cache_dir)
    rec = record_tour(cfg, a.seed, progress=True)
    cam = intrinsics_for(640, 480)
    frames = [rec.sequence.frame(k) for k in range(len(rec.sequence))]
    stamps = rec.sequence.stamps
    gt = ground_truth_grid(rec.house)
    T0 = rec.sequence.groundtruth[0]
    n = len(frames)
    load = os.getloadavg()

    base_cfg = dataclasses.replace(cfg.slam, ba_worker=False)
    t0 = time.perf_counter()
    slam = RGBDSlam(cam, base_cfg, T0, rec.T_base_cam)
    for _ in slam.track_stream(frames):
        pass
    slam.finish()
    front = time.perf_counter() - t0

    variants = {  # the configured pipeline first, then one change each
        "default": base_cfg,
        "no_feature_thread": dataclasses.replace(base_cfg, feature_thread=False),
        "ba_worker": dataclasses.replace(base_cfg, ba_worker=True),
        "gtsam_ba": dataclasses.replace(base_cfg, ba_solver="gtsam"),
    }
    timed = {}
    for name, scfg in variants.items():
        c0, t0 = _cpu(), time.perf_counter()
        slam, mc = pipeline(frames, stamps, cam, scfg, cfg, gt, T0, rec.T_base_cam)
        timed[name] = (time.perf_counter() - t0, _cpu() - c0, slam.trajectory()[1])
        log.info("%s: %.1f frames/s", name, n / timed[name][0])
    traj = {k: v[2] for k, v in timed.items()}
    same_thread = bool(np.array_equal(traj["default"], traj["no_feature_thread"]))
    same_worker = bool(np.array_equal(traj["default"], traj["ba_worker"]))
    gtsam_gap = (float(np.abs(traj["default"][:, :3, 3] - traj["gtsam_ba"][:, :3, 3]).max())
                 if traj["default"].shape == traj["gtsam_ba"].shape else float("inf"))

    t0 = time.perf_counter()
    odo = Open3DOdometry(cam, T0)
    for rgb, depth in frames:
        odo.track(rgb, depth)
    peer = time.perf_counter() - t0
    wall, cpu, _ = timed["default"]
    result = {
        "frames": n, "resolution": "640x480", "house_seed": a.seed, "threads": a.threads, "cpu_count": os.cpu_count(),
        "platform": platform.platform(), "load_average_1_5_15": [round(x, 2) for x in load],
        "keyframes": len(slam.keyframes), "scans_integrated": mc.integrated,
        "fps_frontend": n / front, "fps_pipeline": n / wall, "cpu_ms_per_frame_pipeline": 1000 * cpu / n,
        "ms_per_frame_pipeline": 1000 * wall / n,
        **{f"fps_pipeline_{k}": n / v[0] for k, v in timed.items() if k != "default"},
        **{f"cpu_ms_per_frame_pipeline_{k}": 1000 * v[1] / n for k, v in timed.items() if k != "default"},
        "feature_thread_equals_sequential": same_thread, "worker_equals_inline": same_worker,
        "schur_vs_gtsam_ba_max_position_gap_m": gtsam_gap,
        "pipeline_vs_gtsam_ba": timed["gtsam_ba"][0] / wall,
        "fps_open3d_odometry": n / peer, "pipeline_vs_open3d": (n / wall) / (n / peer), "target_fps_pipeline": 30.0,
        "met": n / wall >= 30.0,
    }
    log.info("%s", {k: (round(v, 4) if isinstance(v, float) else v) for k, v in result.items()})
    write_result(a.out, result)


if __name__ == "__main__":
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    np.set_printoptions(precision=3)
    main()
