"""Where the drift without loop closure comes from: the SLAM of ``python eval.py experiment=ogm_house`` (320x240)
on the tours of development houses, with and without the planar prior (``env.slam.planar_sigma_z``), and the
KITTI-style 5 m segment error of the ``slam_no_loop`` trajectory split into height, across-path and along-path
parts and the heading error.

    python benchmarks/ogm_drift_budget.py [--seeds 5 6 7] [--out benchmarks/results/ogm_drift_budget.json]

Per 5 m segment (i, j) of path length, as in :func:`irobotics.mapping.metrics.drift_pct`: the estimated relative
motion of the base against the true one, its translation error (in the frame of pose i) divided by the distance,
split into the component along the true displacement (scale), the horizontal rest (across the path) and the
height; and the yaw of the relative rotation error. Development houses only (seeds below 1,000,000); each tour is
rendered once and cached like the evaluation's.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "osmesa")
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import logging  # noqa: E402

import numpy as np  # noqa: E402
from _common import write_result  # noqa: E402  (benchmarks/ is on sys.path when a script runs)

from irobotics.envs.house.config import HouseConfig  # noqa: E402
from irobotics.envs.house.record import record_tour  # noqa: E402
from irobotics.mapping import metrics as M  # noqa: E402
from irobotics.mapping.pipeline import run_slam  # noqa: E402
from irobotics.mapping.tf import camera_to_base  # noqa: E402
from irobotics.robots.diff_drive.camera import intrinsics_for  # noqa: E402
from irobotics.robots.diff_drive.kinematics import base_matrix  # noqa: E402

log = logging.getLogger("ogm_drift_budget")


def budget(gt: np.ndarray, est: np.ndarray, segment: float = 5.0, step: int = 5) -> dict[str, float]:
    """Mean shares (%) of the segment error: total (the drift), along, across, height; mean |yaw error| (deg)."""
    rows = []
    for i, j, length in M.segments(gt, segment, step):
        rel_g = np.linalg.inv(gt[i]) @ gt[j]
        rel_e = np.linalg.inv(est[i]) @ est[j]
        dt = rel_e[:3, 3] - rel_g[:3, 3]
        u = rel_g[:3, 3] / np.linalg.norm(rel_g[:3, 3])
        along = dt @ u
        across = np.linalg.norm(dt[:2] - along * u[:2])
        err_R = rel_g[:3, :3].T @ rel_e[:3, :3]
        rows.append([np.linalg.norm(dt) / length, abs(along) / length, across / length, abs(dt[2]) / length,
                     abs(np.degrees(np.arctan2(err_R[1, 0], err_R[0, 0])))])
    r = np.array(rows)
    return {"drift_pct": 100 * r[:, 0].mean(), "along_pct": 100 * r[:, 1].mean(), "across_pct": 100 * r[:, 2].mean(),
            "height_pct": 100 * r[:, 3].mean(), "yaw_err_deg": r[:, 4].mean()}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, nargs="+", default=[5, 6, 7])
    ap.add_argument("--cache-dir", default="runs/.cache/house")
    ap.add_argument("--out", default="benchmarks/results/ogm_drift_budget.json")
    a = ap.parse_args()
    if any(s >= 1_000_000 for s in a.seeds):
        ap.error("--seeds: development houses only (below 1,000,000; the held-out houses are the evaluation's)")
    cfg = HouseConfig(image_width=320, image_height=240, cache_dir=a.cache_dir)
    cam = intrinsics_for(320, 240)
    out = {}
    for seed in a.seeds:
        rec = record_tour(cfg, seed, progress=True)
        gt_base = np.array([base_matrix(p) for p in rec.base_poses])
        for name, slam_cfg in (("planar_prior", dataclasses.replace(cfg.slam, ba_worker=False)),
                               ("no_planar_prior", dataclasses.replace(cfg.slam, ba_worker=False, planar_sigma_z=0.0))):
            slam = run_slam(rec.sequence, cam, slam_cfg, rec.sequence.groundtruth[0], T_base_cam=rec.T_base_cam).slam
            idx, cams = slam.trajectory()
            no_loop = slam.trajectory(slam.poses_without_loops())[1] if slam.loops else cams
            b = budget(gt_base[idx], camera_to_base(no_loop, rec.T_base_cam))
            b["ate_rmse_m_slam"] = M.ate_rmse(gt_base[idx], camera_to_base(cams, rec.T_base_cam))
            out[f"house{seed}.{name}"] = {k: round(float(v), 4) for k, v in b.items()}
            log.info("house %d, %s: %s", seed, name, out[f"house{seed}.{name}"])
    path = write_result(a.out, out)
    log.info("wrote %s", path)


if __name__ == "__main__":
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    main()
