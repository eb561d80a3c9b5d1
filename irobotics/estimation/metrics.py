"""Trajectory metrics of the localization filters (Cai, Kao, Lin, iRobotics 2(3), 2019, Tables III-IV, and beyond).

* :func:`horizontal_errors` / :func:`rms`: horizontal position errors against the ground truth and their RMS
  (the paper's "RMS error", per axis and together).
* :func:`ape_rmse` and :func:`rpe_per_100m`: evo's absolute and relative pose errors on the translation part
  (``evo.main_ape.ape``, ``evo.main_rpe.rpe``, no alignment: every trajectory is in the ground truth's frame), the
  RPE over 100 m segments (metres of error per 100 m driven).
* :func:`nees` and :func:`nees_bounds`: the normalized estimation error squared of the horizontal position and
  its two-sided 95 % chi-square bounds for ``n`` Monte Carlo runs (Bar-Shalom, Li, Kirubarajan, *Estimation with
  Applications to Tracking and Navigation*, 2001, sec. 5.4): the average over runs of a consistent filter lies
  inside ``chi2(2n).ppf([0.025, 0.975]) / n`` at 95 % of the epochs.
* :func:`write_tum`: ``t x y z qx qy qz qw`` text, the TUM RGB-D format evo reads.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from irobotics.errors import check


def horizontal_errors(xyz: np.ndarray, truth_xyz: np.ndarray) -> np.ndarray:
    """(..., M) horizontal distance between estimates (..., M, 3) and the truth (M, 3)."""
    return np.linalg.norm(xyz[..., :2] - truth_xyz[..., :2], axis=-1)


def rms(e: np.ndarray, axis=None) -> np.ndarray:
    return np.sqrt(np.nanmean(np.square(e), axis=axis))


def nees(xyz: np.ndarray, cov_xy: np.ndarray, truth_xyz: np.ndarray) -> np.ndarray:
    """(n, M) horizontal NEES ``e^T P^-1 e`` of estimates (n, M, 3) with covariances (n, M, 2, 2)."""
    e = xyz[..., :2] - truth_xyz[..., :2]
    return np.einsum("...i,...ij,...j->...", e, np.linalg.inv(cov_xy), e)


def nees_bounds(runs: int, dof: int = 2, level: float = 0.95) -> tuple[float, float]:
    """Two-sided ``level`` bounds of the average NEES over ``runs`` Monte Carlo runs."""
    from scipy.stats import chi2

    a = (1 - level) / 2
    lo, hi = chi2.ppf([a, 1 - a], dof * runs) / runs
    return float(lo), float(hi)


def nees_in_bounds(values: np.ndarray) -> float:
    """Share of epochs where the run-averaged NEES of ``values`` (n, M) lies inside its 95 % bounds."""
    avg = np.nanmean(values, axis=0)
    avg = avg[np.isfinite(avg)]
    if avg.size == 0:
        return float("nan")
    lo, hi = nees_bounds(values.shape[0])
    return float(((avg >= lo) & (avg <= hi)).mean())


def _quiet_evo() -> None:
    import logging

    logging.getLogger("evo").setLevel(logging.WARNING)


def _trajectory(t: np.ndarray, xyz: np.ndarray, R: np.ndarray):
    from evo.core.trajectory import PoseTrajectory3D

    q = Rotation.from_matrix(R).as_quat()  # x, y, z, w
    return PoseTrajectory3D(positions_xyz=xyz, orientations_quat_wxyz=q[:, [3, 0, 1, 2]], timestamps=t)


def _valid(t, xyz, R, truth_xyz, truth_R):
    ok = np.isfinite(xyz).all(1) & np.isfinite(R).all((1, 2))
    return t[ok], xyz[ok], R[ok], truth_xyz[ok], truth_R[ok]


def ape_rmse(t, xyz, R, truth_xyz, truth_R) -> float:
    """evo APE (translation part, metres, RMSE) of one trajectory against the truth at the same time stamps."""
    from evo.core.metrics import PoseRelation
    from evo.main_ape import ape

    _quiet_evo()
    t, xyz, R, tx, tR = _valid(t, xyz, R, truth_xyz, truth_R)
    res = ape(_trajectory(t, tx, tR), _trajectory(t, xyz, R), PoseRelation.translation_part)
    return float(res.stats["rmse"])


def rpe_per_100m(t, xyz, R, truth_xyz, truth_R, delta_m: float = 100.0) -> float:
    """evo RPE (translation part, RMSE over all segments of ``delta_m`` metres), in metres per 100 m."""
    from evo.core.metrics import PoseRelation, Unit
    from evo.main_rpe import rpe

    _quiet_evo()
    t, xyz, R, tx, tR = _valid(t, xyz, R, truth_xyz, truth_R)
    res = rpe(_trajectory(t, tx, tR), _trajectory(t, xyz, R), PoseRelation.translation_part, delta=delta_m,
              delta_unit=Unit.meters, all_pairs=False)
    return float(res.stats["rmse"]) * 100.0 / delta_m


def write_tum(path: str | Path, t: np.ndarray, xyz: np.ndarray, R: np.ndarray) -> Path:
    """Write ``t x y z qx qy qz qw`` lines (rows with a NaN are left out)."""
    t, xyz, R = np.asarray(t), np.asarray(xyz), np.asarray(R)
    check(len(t) == len(xyz) == len(R), "trajectory", f"t, xyz, R lengths differ: {len(t)}, {len(xyz)}, {len(R)}")
    ok = np.isfinite(xyz).all(1) & np.isfinite(R).all((1, 2))
    q = Rotation.from_matrix(R[ok]).as_quat()
    rows = np.column_stack([t[ok], xyz[ok], q])
    np.savetxt(path, rows, fmt="%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f")
    return Path(path)
