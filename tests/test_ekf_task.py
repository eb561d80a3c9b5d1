"""The ekf task end to end: ekf_kitti on a slice of the drive (metrics keys, TUM files, rejections counted),
iSAM2 on a short slice, ekf_paper_route with few runs, and config errors naming the field."""

import json

import numpy as np
import pytest

from irobotics.errors import ConfigError
from irobotics.estimation.config import EkfKittiConfig, EkfRouteConfig
from tests.conftest import run_dir_of

KEYS = ("rms_m", "max_outage_error_m", "nees_in_bounds", "ape_rmse_m", "rpe_per_100m")


def test_isam2_on_a_short_slice_beats_gps():
    from irobotics.estimation import metrics as M
    from irobotics.estimation.isam2 import run_isam2
    from irobotics.tasks.ekf import kitti_setup

    drive, sensors, _, _, isam = kitti_setup(EkfKittiConfig(drive_slice_s=40, gps_outages=0, gps_outlier_rate=0.0), [7])
    tr = run_isam2(drive, sensors, 0, isam)
    e = M.horizontal_errors(tr.xyz[0, 1:], drive.gps_xyz[1:])
    g = M.horizontal_errors(sensors.gps.xyz[0, 1:], drive.gps_xyz[1:])
    assert np.all(np.isfinite(e)) and M.rms(e) < 0.8 * M.rms(g)
    assert np.all(np.linalg.eigvalsh(tr.cov_xy[0, 1:]) > 0)


@pytest.mark.slow
def test_ekf_kitti_end_to_end(cli, tmp_path):
    proc = cli("eval.py", "experiment=ekf_kitti", "eval.episodes=2", "env.isam2_runs=1", "env.drive_slice_s=200",
               "env.gps_outage_s=40", "env.gps_outages=1", "progress=false", f"paths.run_root={tmp_path}")
    d = run_dir_of(proc)
    m = json.loads((d / "metrics.json").read_text())
    for k in KEYS:
        for f in ("gps_only", "paper_ekf", "eskf", "isam2"):
            assert f"{k}.{f}" in m
    assert m["rms_m.eskf"] < m["rms_m.gps_only"] and np.isfinite(m["max_outage_error_m.eskf"])
    assert m["rejected.eskf"]["gate"] >= 1  # multipath outliers gated
    for name in ("trajectory_eskf.txt", "trajectory_paper_ekf.txt", "trajectory_isam2.txt", "trajectory_gps_only.txt", "groundtruth.txt"):
        rows = np.loadtxt(d / name)
        assert rows.shape[1] == 8 and np.all(np.diff(rows[:, 0]) > 0)
        np.testing.assert_allclose(np.linalg.norm(rows[:, 4:], axis=1), 1.0, atol=1e-6)
    assert (d / "kitti_trajectory.png").is_file() and "## Targets" in (d / "report.md").read_text()


@pytest.mark.slow
def test_ekf_paper_route_end_to_end(cli, tmp_path):
    proc = cli("eval.py", "experiment=ekf_paper_route", "eval.episodes=2", "progress=false", f"paths.run_root={tmp_path}")
    m = json.loads((run_dir_of(proc) / "metrics.json").read_text())
    for scene in ("scene1", "scene2"):
        for f in ("gps_only", "imu_only", "vo_imu", "paper_ekf", "eskf"):
            assert np.isfinite(m[f"rms_m.{scene}.{f}"])
        assert m[f"rms_m.{scene}.paper_ekf"] < m[f"rms_m.{scene}.gps_only"] < m[f"rms_m.{scene}.imu_only"]


def test_config_errors_name_the_field():
    with pytest.raises(ConfigError, match="env.gps_outlier_rate"):
        EkfKittiConfig(gps_outlier_rate=1.2)
    with pytest.raises(ConfigError, match="env.paper_R_t"):
        EkfKittiConfig(paper_R_t=[1.0, 1.0])
    with pytest.raises(ConfigError, match="env.eskf_gps_gate"):
        EkfKittiConfig(eskf_gps_gate=3.0)
    with pytest.raises(ConfigError, match="env.speed"):
        EkfRouteConfig(speed=-1.0)


def test_far_fix_and_nan_rows_are_rejected_not_nan_states():
    from irobotics.estimation import kitti_fusion as kf
    from irobotics.tasks.ekf import kitti_setup

    drive, sensors, eskf, paper, _ = kitti_setup(EkfKittiConfig(drive_slice_s=40, gps_outages=0), [3])
    sensors.gps.xyz[0, 10] = [5e5, 5e5, 0.0]  # far outside the map
    sensors.gps.xyz[0, 12] = np.nan  # a missing row
    sensors.vo.body_v[0, 50] = np.nan
    for tr in (kf.run_eskf(drive, sensors, eskf), kf.run_paper_ekf(drive, sensors, paper)):
        assert np.all(np.isfinite(tr.xyz[0, 1:])) and tr.rejected["outside_map"] == 1
        assert np.abs(tr.xyz[0, 10, :2] - drive.gps_xyz[10, :2]).max() < 20


def test_isam2_gps_bias_factor_jacobians_match_finite_differences():
    import gtsam

    from irobotics.estimation.isam2 import _gps_bias_factor

    xk, gk = gtsam.symbol("x", 1), gtsam.symbol("g", 1)
    pose = gtsam.Pose3(gtsam.Rot3.RzRyRx(0.1, -0.2, 0.7), np.array([3.0, -1.0, 0.5]))
    b = np.array([0.3, -0.2, 0.1])
    z = np.array([2.0, 0.0, 1.0])
    f = _gps_bias_factor(gtsam, xk, gk, z, gtsam.noiseModel.Isotropic.Sigma(3, 1.0))
    v = gtsam.Values()
    v.insert(xk, pose)
    v.insert(gk, b)
    np.testing.assert_allclose(f.unwhitenedError(v), pose.translation() + b - z, atol=1e-12)
    A = f.linearize(v).jacobian()[0]  # [d/d pose (6), d/d bias (3)], whitened with sigma 1
    num = np.zeros((3, 9))
    for j in range(9):
        d = np.zeros(9)
        d[j] = 1e-6
        out = []
        for s in (1, -1):
            w = gtsam.Values()
            w.insert(xk, pose.retract(s * d[:6]))
            w.insert(gk, b + s * d[6:])
            out.append(f.unwhitenedError(w))
        num[:, j] = (out[0] - out[1]) / 2e-6
    np.testing.assert_allclose(A, num, atol=1e-6)
