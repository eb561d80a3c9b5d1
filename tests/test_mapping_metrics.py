"""Trajectory and map metrics against hand-made cases."""

import numpy as np
import pytest

from irobotics.mapping.metrics import ate_rmse, drift_pct, map_scores


def _traj(n=50):
    T = np.tile(np.eye(4), (n, 1, 1))
    T[:, 0, 3] = np.linspace(0, 10, n)
    T[:, 1, 3] = np.sin(np.linspace(0, 3, n))
    return T


def test_ate_alignment_and_offset():
    gt = _traj()
    est = gt.copy()
    est[:, :3, 3] += [0.3, -0.2, 0.1]
    assert ate_rmse(gt, gt) == pytest.approx(0, abs=1e-9)
    assert ate_rmse(gt, est) == pytest.approx(0, abs=1e-6)
    assert ate_rmse(gt, est, align=False) == pytest.approx(np.sqrt(0.14), rel=1e-6)


def test_drift_of_a_scaled_trajectory():
    gt = _traj(200)
    est = gt.copy()
    est[:, :3, 3] *= 1.02  # 2 % too long everywhere
    assert drift_pct(gt, est, segment=2.0) == pytest.approx(2.0, rel=0.05)
    assert drift_pct(gt, gt) == pytest.approx(0.0, abs=1e-9)


def test_map_scores_tolerance_and_false_occupied():
    occ_gt = np.zeros((40, 40), bool)
    occ_gt[10, 5:35] = True
    interior = ~occ_gt
    surface = occ_gt.copy()
    obstacle = np.zeros_like(occ_gt)
    obstacle[10, 20:25] = True
    perfect = np.where(occ_gt, 100, 0).astype(np.int8)
    s = map_scores(perfect, occ_gt, surface, obstacle, interior)
    assert s["f1"] == pytest.approx(1.0) and s["free_false_occupied"] == 0.0 and s["obstacle_recall"] == 1.0
    shifted = np.roll(perfect, 1, axis=0)  # one cell off: within tolerance
    assert map_scores(shifted, occ_gt, surface, obstacle, interior)["f1"] == pytest.approx(1.0)
    far = np.roll(perfect, 4, axis=0)  # four cells off: wrong, and false occupied in free space
    s = map_scores(far, occ_gt, surface, obstacle, interior)
    assert s["f1"] == 0.0 and s["free_false_occupied"] > 0.01
    blank = np.full_like(perfect, -1)
    assert map_scores(blank, occ_gt, surface, obstacle, interior)["recall"] == 0.0


def test_ate_of_a_turn_on_the_spot():
    gt = np.tile(np.eye(4), (10, 1, 1))
    est = gt.copy()
    est[:, 0, 3] = 0.1
    assert ate_rmse(gt, est) == pytest.approx(0.0, abs=1e-9)  # no spread to align rotations: centroids only
