"""Trajectory and map metrics.

Trajectories (TUM RGB-D benchmark conventions, Sturm et al. 2012): the absolute trajectory error ATE is the RMSE
of the positions after the rigid (SE(3), no scale) alignment of the estimate to the ground truth (Horn / Umeyama,
computed by evo); the relative drift is the KITTI-style mean of ||translation error|| / distance over every
sub-trajectory of ``segment`` m of path length (in percent).

Maps (occupied cells at the grid's resolution, 1-cell tolerance): precision = the share of the map's occupied
cells within one cell (8-neighbourhood) of a ground-truth occupied cell; recall = the share of ground-truth
*surface* cells (:mod:`irobotics.envs.house.ground_truth`: occupied cells next to the interior free space, the
only ones a sensor can see) within one cell of a map occupied cell -- the surface cells the tour faced (2-D
ray cast from the ground-truth camera poses within the camera's field of view and range), and, reported
beside it, every surface cell of the house; F1 their harmonic mean. Obstacle recall is
that recall over the surface cells of tables, chairs and low obstacles. False occupied is the share of the
ground-truth free cells more than one cell away from any obstacle that the map marks occupied, among those it
has observed (free or occupied).
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

_K = np.ones((3, 3), dtype=bool)


def ate_rmse(gt: np.ndarray, est: np.ndarray, align: bool = True) -> float:
    """ATE RMSE (m) of est (N, 4, 4) against gt (N, 4, 4), matched by index."""
    from evo.core import metrics
    from evo.core.trajectory import PoseTrajectory3D

    if len(gt) != len(est) or len(gt) < 3:
        return float("nan")
    t = np.arange(len(gt), dtype=float)
    ref = PoseTrajectory3D(poses_se3=list(gt), timestamps=t)
    e = PoseTrajectory3D(poses_se3=list(est), timestamps=t)
    if align:
        from evo.core.geometry import GeometryException

        try:
            e.align(ref, correct_scale=False)
        except GeometryException:  # positions without spread (a turn on the spot): align the centroids only
            shift = np.eye(4)
            shift[:3, 3] = ref.positions_xyz.mean(0) - e.positions_xyz.mean(0)
            e.transform(shift)
    ape = metrics.APE(metrics.PoseRelation.translation_part)
    ape.process_data((ref, e))
    return float(ape.get_statistic(metrics.StatisticsType.rmse))


def segments(gt: np.ndarray, segment: float = 5.0, step: int = 5) -> list[tuple[int, int, float]]:
    """(i, j, path length) of the sub-trajectories that start every ``step``-th pose and end at the first pose
    ``segment`` m of path further on (KITTI's odometry protocol)."""
    if len(gt) < 2:
        return []
    d = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(gt[:, :3, 3], axis=0), axis=1))])
    out = []
    for i in range(0, len(gt), step):
        j = int(np.searchsorted(d, d[i] + segment))
        if j >= len(gt):
            break
        out.append((i, j, float(d[j] - d[i])))
    return out


def drift_pct(gt: np.ndarray, est: np.ndarray, segment: float = 5.0, step: int = 5) -> float:
    """Mean translational error per distance travelled (%) over sub-trajectories of ``segment`` m."""
    errs = []
    for i, j, length in segments(gt, segment, step):
        rel_gt = np.linalg.inv(gt[i]) @ gt[j]
        rel_est = np.linalg.inv(est[i]) @ est[j]
        err = np.linalg.inv(rel_gt) @ rel_est
        errs.append(np.linalg.norm(err[:3, 3]) / length)
    return float(100 * np.mean(errs)) if errs else float("nan")


def map_scores(occupancy: np.ndarray, gt_occupied: np.ndarray, gt_surface: np.ndarray, gt_obstacle: np.ndarray,
               gt_interior: np.ndarray, gt_visible: np.ndarray | None = None) -> dict[str, float]:
    """F1, precision, recall, obstacle recall and false-occupied share of an OccupancyGrid array (100 / 0 / -1)
    against the ground truth of the same shape and origin. With ``gt_visible`` (the surface cells the tour
    faced, :func:`irobotics.envs.house.ground_truth.visible_surface`) recall is scored on those and the
    figures over every surface cell come as ``f1_all`` / ``recall_all`` / ``obstacle_recall_all``."""
    if occupancy.shape != gt_occupied.shape:
        raise ValueError(f"map {occupancy.shape} and ground truth {gt_occupied.shape} differ in shape")
    occ = occupancy == 100
    known = occupancy != -1
    near_gt = ndimage.binary_dilation(gt_occupied, _K)
    near_map = ndimage.binary_dilation(occ, _K)
    precision = float((occ & near_gt).sum() / max(occ.sum(), 1))

    def recalls(surface):
        r = float((surface & near_map).sum() / max(surface.sum(), 1))
        o = surface & gt_obstacle
        return r, float((o & near_map).sum() / max(o.sum(), 1))

    def f1(p, r):
        return 2 * p * r / (p + r) if p + r > 0 else 0.0

    recall_all, obstacle_all = recalls(gt_surface)
    recall, obstacle_recall = recalls(gt_surface if gt_visible is None else gt_visible & gt_surface)
    clear = gt_interior & ~near_gt
    false_occ = float((clear & occ).sum() / max((clear & known).sum(), 1))
    coverage = float((gt_interior & known).sum() / max(gt_interior.sum(), 1))
    return {"f1": f1(precision, recall), "precision": precision, "recall": recall, "obstacle_recall": obstacle_recall,
            "free_false_occupied": false_occ, "free_coverage": coverage, "f1_all": f1(precision, recall_all),
            "recall_all": recall_all, "obstacle_recall_all": obstacle_all}
