"""2-D indoor occupancy-grid mapping from RGB-D (Alban, Chen, Lin, iRobotics 2(3), 2019), evaluated in the MuJoCo
house with ground truth. Analytic: ``train`` has nothing to learn and runs ``evaluate``.

``evaluate``: the house of ``eval.seed`` (``eval.seed_base`` when unset), its scripted tour rendered once (cached
under ``env.cache_dir`` as a TUM RGB-D sequence), then on the same frames:

- ``slam``: ours (ORB + PnP RANSAC tracking, keyframes, loop closure, GTSAM pose graph), map by the height band;
- ``slam_no_loop``: the same keyframe graph optimized without its loop edges (what the run with loop closure
  off gives: tracking never depends on the loops, frames are kept relative to their keyframes);
- ``slam_row``: our trajectory, map by depthimage_to_laserscan's single row band (the paper's converter);
- ``open3d``: Open3D's RGB-D odometry chained (``env.open3d_peer``), map by the height band;
- ``groundtruth_pose`` / ``groundtruth_pose_row``: the mapper fed with ground-truth poses (upper bound);
- ``lidar``: the 2-D LIDAR with ground-truth poses (the paper's LIDAR-map comparison).

Writes ``metrics.json`` (``ate_rmse_m.SOURCE``, ``rpe_drift_pct.SOURCE``, ``map_f1.SOURCE``,
``obstacle_recall.SOURCE``, ``free_false_occupied.SOURCE``, ``fps.pipeline`` and more), the base trajectories
``trajectory_SOURCE.txt`` and ``groundtruth.txt`` (TUM format, world frame, z up), the maps
``map_SOURCE.pgm/.yaml/.png`` and ``map_groundtruth.*`` (map_server format) and ``report.md`` with figures.
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "osmesa")

from irobotics.config import RunConfig  # noqa: E402
from irobotics.datasets.tum_rgbd import write_trajectory  # noqa: E402
from irobotics.envs.house.config import HouseConfig  # noqa: E402
from irobotics.envs.house.ground_truth import ground_truth_grid, visible_surface  # noqa: E402
from irobotics.envs.house.record import lidar_scans, record_tour  # noqa: E402
from irobotics.envs.house.tour import path_length  # noqa: E402
from irobotics.errors import ConfigError  # noqa: E402
from irobotics.evaluation import score_targets, targets_met  # noqa: E402
from irobotics.mapping import metrics as M  # noqa: E402
from irobotics.mapping.map_io import save_map, to_pgm_pixels  # noqa: E402
from irobotics.mapping.pipeline import build_map, run_slam  # noqa: E402
from irobotics.mapping.tf import camera_to_base  # noqa: E402
from irobotics.report import figure, markdown_table, save_figure, targets_table  # noqa: E402
from irobotics.robots.diff_drive.camera import intrinsics_for  # noqa: E402
from irobotics.robots.diff_drive.kinematics import base_matrix  # noqa: E402
from irobotics.run import Run  # noqa: E402

log = logging.getLogger(__name__)
SOURCES = ("slam", "slam_no_loop", "slam_row", "open3d", "groundtruth_pose", "groundtruth_pose_row", "lidar")


def train(cfg: RunConfig, run: Run) -> dict:
    log.info("ogm: analytic pipeline, nothing to train; evaluating")
    return evaluate(cfg, run)


def _check(cfg: RunConfig) -> HouseConfig:
    if not isinstance(cfg.env, HouseConfig):
        raise ConfigError("env: the ogm task needs env=house")
    return cfg.env


def evaluate(cfg: RunConfig, run: Run, checkpoint=None) -> dict:
    env = _check(cfg)
    seed = cfg.eval.base_seed()
    rec = record_tour(env, seed, progress=cfg.progress)
    seq, cam, T_bc = rec.sequence, intrinsics_for(env.image_width, env.image_height), rec.T_base_cam
    gt = ground_truth_grid(rec.house, env.grid.resolution, env.scan.band_z_min, env.scan.band_z_max)
    hfov = 2 * np.arctan(cam.width / 2 / cam.fx)
    visible = visible_surface(gt, rec.base_poses, hfov, env.scan.range_max)
    shape, origin = gt.occupied.shape, gt.origin
    n = len(seq)
    all_idx = np.arange(n)
    gt_cam = seq.groundtruth
    gt_base = np.array([base_matrix(p) for p in rec.base_poses])
    write_trajectory(run.dir / "groundtruth.txt", seq.stamps, gt_base)

    # -- ours -------------------------------------------------------------------------------------
    sr = run_slam(seq, cam, env.slam, gt_cam[0], progress=cfg.progress, T_base_cam=T_bc)
    slam = sr.slam
    idx, cams = slam.trajectory()
    trajectories = {"slam": (idx, cams)}
    if slam.loops:
        trajectories["slam_no_loop"] = slam.trajectory(slam.poses_without_loops())
    else:
        trajectories["slam_no_loop"] = (idx, cams)
    if env.open3d_peer:
        from irobotics.mapping.odometry_peer import Open3DOdometry

        odo = Open3DOdometry(cam, gt_cam[0])
        it = range(n)
        if cfg.progress:
            from tqdm import tqdm

            it = tqdm(it, desc="open3d odometry", unit="frame")
        o3 = [odo.track(*seq.frame(k)) for k in it]
        trajectories["open3d"] = (all_idx, np.array(o3))
    metrics: dict = {"experiment": cfg.experiment, "house_seed": seed, "frames": n, "path_length_m": path_length(rec.base_poses),
                     "image": f"{cam.width}x{cam.height}", "keyframes": len(slam.keyframes), "loops": len(slam.loops),
                     "lost_frames.slam": slam.lost, "relocalized.slam": slam.relocalized, "sequence": str(rec.path)}
    if env.open3d_peer:
        metrics["odometry_failures.open3d"] = odo.failures
    for name, (fi, T) in trajectories.items():
        base = camera_to_base(T, T_bc)
        write_trajectory(run.dir / f"trajectory_{name}.txt", seq.stamps[fi], base)
        metrics[f"ate_rmse_m.{name}"] = M.ate_rmse(gt_base[fi], base)
        metrics[f"ate_rmse_unaligned_m.{name}"] = M.ate_rmse(gt_base[fi], base, align=False)
        metrics[f"rpe_drift_pct.{name}"] = M.drift_pct(gt_base[fi], base)
        metrics[f"tracked_share.{name}"] = len(fi) / n
    if "open3d" in trajectories:
        metrics["ate_ratio.slam_vs_open3d"] = metrics["ate_rmse_m.slam"] / max(metrics["ate_rmse_m.open3d"], 1e-12)

    # -- maps ---------------------------------------------------------------------------------------
    grids, map_s = {}, 0.0
    plan = [("slam", trajectories["slam"], "band"), ("slam_row", trajectories["slam"], "row"),
            ("slam_no_loop", trajectories["slam_no_loop"], "band"), ("groundtruth_pose", (all_idx, gt_cam), "band"),
            ("groundtruth_pose_row", (all_idx, gt_cam), "row")]
    if "open3d" in trajectories:
        plan.append(("open3d", trajectories["open3d"], "band"))
    for name, (fi, T), mode in plan:
        mr = build_map(seq, cam, fi, T, T_bc, shape, origin, env.scan, env.grid, projection=mode, progress=cfg.progress, desc=f"map {name}")
        grids[name] = mr.grid.occupancy()
        if name == "slam":
            map_s, metrics["scans_integrated.slam"] = mr.map_s, mr.integrated
    grids["lidar"] = _lidar_map(rec, lidar_scans(env, rec.house, rec.base_poses, seed), env, shape, origin)
    for name, occ in grids.items():
        save_map(run.dir / f"map_{name}", occ, env.grid.resolution, (*origin, 0.0))
        s = M.map_scores(occ, gt.occupied, gt.surface, gt.obstacle, gt.interior, visible)
        metrics[f"map_f1.{name}"] = s["f1"]
        metrics[f"obstacle_recall.{name}"] = s["obstacle_recall"]
        metrics[f"free_false_occupied.{name}"] = s["free_false_occupied"]
        for k in ("precision", "recall", "f1_all", "recall_all", "obstacle_recall_all", "free_coverage"):
            metrics[f"map_{k}.{name}"] = s[k]
    if env.octomap:
        from irobotics.mapping.octomap3d import build_octomap, save_octomap

        fi, T = trajectories["slam"]
        tree = build_octomap(seq, cam, fi, T, env.grid.resolution)
        save_octomap(tree, run.dir / "map_slam.bt")
        metrics["octomap_leaves.slam"] = int(tree.getNumLeafNodes())
    gt_map = np.where(gt.occupied, 100, np.where(gt.interior, 0, -1)).astype(np.int8)
    save_map(run.dir / "map_groundtruth", gt_map, env.grid.resolution, (*origin, 0.0))
    metrics["fps.pipeline"] = sr.frames / max(sr.track_s + map_s, 1e-9)
    metrics["fps.tracking"] = sr.frames / max(sr.track_s, 1e-9)
    rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(rows)
    run.write_metrics(metrics)
    figs = _figures(run.dir, seq, slam, cam, grids, gt_map, trajectories, gt_base, T_bc)
    run.write_report(_report(cfg, metrics, rows, figs))
    return metrics


def _lidar_map(rec, scans: np.ndarray, env: HouseConfig, shape, origin) -> np.ndarray:
    from irobotics.mapping.grid import MapCreator, OccupancyGrid
    from irobotics.mapping.scan import lidar_world

    grid = OccupancyGrid(shape, origin, env.grid)
    mc = MapCreator(grid)
    for k, pose in enumerate(rec.base_poses):
        if mc.due(float(rec.sequence.stamps[k]), pose):
            s = lidar_world(scans[k], pose, env.lidar_range)
            mc.add(float(rec.sequence.stamps[k]), pose, s.sensor_xy, s.ends_xy, s.hit)
    return grid.occupancy()


def _figures(d: Path, seq, slam, cam, grids, gt_map, trajectories, gt_base, T_bc) -> list[tuple[str, str]]:
    import cv2

    figs = []
    panels = [("slam", "ours (visual SLAM, height band)"), ("groundtruth", "ground truth"), ("lidar", "LIDAR, ground-truth poses"),
              ("groundtruth_pose", "height band, ground-truth poses"), ("slam_row", "ours, single-row converter"),
              ("open3d", "Open3D odometry, height band")]
    fig, axs = figure(2, 3, figsize=(13, 6.2), dpi=100)
    for ax, (name, title) in zip(axs.ravel(), panels):
        occ = gt_map if name == "groundtruth" else grids.get(name)
        if occ is None:
            ax.axis("off")
            continue
        ax.imshow(to_pgm_pixels(occ), cmap="gray", vmin=0, vmax=255)
        ax.set_title(title, fontsize=9)
        ax.axis("off")
    save_figure(fig, d / "maps.png")
    figs.append(("maps.png", "Maps in map_server's colours (cf. Fig. 9): white free, black occupied, grey unknown"))
    fig, ax = figure(figsize=(8, 5.6), dpi=110)
    ax.plot(gt_base[:, 0, 3], gt_base[:, 1, 3], "k-", lw=1.6, label="ground truth")
    for name, (fi, T) in trajectories.items():
        b = camera_to_base(T, T_bc)
        ax.plot(b[:, 0, 3], b[:, 1, 3], lw=1.0, label=name)
    for a, b_, _ in slam.loops:
        pa, pb = slam.keyframes[a].T_world[:2, 3], slam.keyframes[b_].T_world[:2, 3]
        ax.plot([pa[0], pb[0]], [pa[1], pb[1]], "r:", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax.set_title("Base trajectories (red dotted: loop closures)")
    save_figure(fig, d / "trajectories.png")
    figs.append(("trajectories.png", "Estimated base trajectories against the ground truth"))
    k = min(len(seq) - 1, len(seq) // 3)
    rgb, depth = seq.frame(k)
    feats = slam.features(rgb, depth)
    gray = cv2.cvtColor(cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY), cv2.COLOR_GRAY2BGR)
    for (u, v), has in zip(feats.kps, feats.has_depth):
        cv2.circle(gray, (int(u), int(v)), 3, (0, 255, 0) if has else (0, 0, 255), 1)
    cv2.imwrite(str(d / "debug_image.png"), gray)
    figs.append(("debug_image.png", f"Table VII's debug_image: ORB features of frame {k} on the grey image (green: with depth)"))
    return figs


def _report(cfg: RunConfig, m: dict, rows, figs) -> str:
    srcs = [s for s in SOURCES if f"map_f1.{s}" in m or f"ate_rmse_m.{s}" in m]

    def g(key):
        return m.get(key, float("nan"))

    lines = [f"# {cfg.experiment}: 2-D occupancy-grid mapping from RGB-D (Alban, Chen, Lin 2019)", "",
             f"House seed {m['house_seed']}, {m['frames']} frames at {m['image']}, tour {m['path_length_m']:.1f} m, "
             f"{m['keyframes']} keyframes, {m['loops']} loop closures, {m['lost_frames.slam']} frames lost. "
             f"Pipeline (tracking + mapping, rendering excluded): {m['fps.pipeline']:.1f} frames/s.", "",
             "## Trajectories and maps", "",
             markdown_table(["source", "ATE RMSE (m)", "drift (%)", "map F1", "map F1, all surfaces", "obstacle recall", "free false occupied"],
                            [[s, g(f"ate_rmse_m.{s}"), g(f"rpe_drift_pct.{s}"), g(f"map_f1.{s}"), g(f"map_f1_all.{s}"),
                              g(f"obstacle_recall.{s}"), g(f"free_false_occupied.{s}")] for s in srcs]), "",
             "Map F1 scores recall on the surface cells the tour faced; 'all surfaces' on every surface cell of the house.",
             "The paper reports its map comparison qualitatively (Fig. 9); ORB-SLAM2 reports 1.6 cm ATE on TUM fr1/desk.", "",
             "## Targets", "", targets_table(rows), ""]
    for name, caption in figs:
        lines += [f"![{caption}]({name})", "", f"*{caption}*", ""]
    return "\n".join(lines)
