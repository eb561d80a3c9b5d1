"""The ogm evaluation end to end on a tiny tour (320x240 frames, the first 30 frames of the tour), and its configs."""

import json
import os

import pytest
from hydra import compose, initialize_config_dir

from irobotics.config import validate
from irobotics.errors import ConfigError
from irobotics.schemas import register_all

from .conftest import ROOT

os.environ.setdefault("MUJOCO_GL", "osmesa")
register_all()


def _cfg(*overrides):
    with initialize_config_dir(str(ROOT / "configs"), version_base="1.3"):
        return validate(compose(config_name="eval", overrides=list(overrides)))


def test_experiments_compose_and_bad_values_are_refused():
    cfg = _cfg("experiment=ogm_house")
    assert cfg.task == "ogm" and cfg.env.image_width == 320 and cfg.eval.checkpoint_kind is None
    assert cfg.env.slam.planar_sigma_z == 0.01  # the house's robot drives on a flat floor: the planar prior is on
    assert _cfg("experiment=ogm_house", "env.slam.planar_sigma_z=0").env.slam.planar_sigma_z == 0.0
    assert _cfg("experiment=ogm_house_vga").env.image_width == 640
    assert {t.metric for t in cfg.eval.targets} >= {"ate_rmse_m.slam", "map_f1.slam", "obstacle_recall.slam"}
    assert _cfg("experiment=ogm_house_quick").env.image_width == 320
    with pytest.raises(ConfigError, match="env.image_width"):
        _cfg("experiment=ogm_house", "env.image_width=500")
    with pytest.raises(ConfigError, match="env.scan.band_z_min"):
        _cfg("experiment=ogm_house", "env.scan.band_z_min=1.0")


@pytest.mark.slow
def test_evaluation_end_to_end(tmp_path):
    from irobotics.run import Run
    from irobotics.tasks import ogm

    cfg = _cfg("experiment=ogm_house", "env.image_width=320", "env.image_height=240", "env.max_frames=30",
               f"env.cache_dir={tmp_path / 'cache'}", "progress=false", "eval.seed=3", "env.octomap=true")
    run = Run(tmp_path / "run", {"experiment": "ogm_house"}, tensorboard=False)
    m = ogm.evaluate(cfg, run)
    for src in ("slam", "slam_no_loop", "open3d"):
        assert f"ate_rmse_m.{src}" in m and f"rpe_drift_pct.{src}" in m
    for src in ("slam", "slam_no_loop", "open3d", "groundtruth_pose", "lidar", "slam_row"):
        for key in ("map_f1", "obstacle_recall", "free_false_occupied"):
            assert f"{key}.{src}" in m
        assert (run.dir / f"map_{src}.pgm").is_file() and (run.dir / f"map_{src}.yaml").is_file()
    assert m["fps.pipeline"] > 0 and m["tracked_share.slam"] > 0.9
    assert m["ate_rmse_m.slam"] < 0.05  # 30 frames of the first turn on the spot
    assert m["octomap_leaves.slam"] > 100 and (run.dir / "map_slam.bt").stat().st_size > 100
    for f in ("groundtruth.txt", "trajectory_slam.txt", "map_groundtruth.pgm", "report.md", "maps.png", "debug_image.png"):
        assert (run.dir / f).is_file(), f
    assert json.loads((run.dir / "metrics.json").read_text())["frames"] == 30
    assert m["keyframes"] >= 3  # the local BA ran
    # the cached rendering is reused: a second evaluation renders nothing and gives the same trajectory, with the
    # local BA in its worker process as inline (its result is applied at the next keyframe either way), and the
    # ORB features extracted in the tracking thread as in their own
    cfg.env.octomap = False
    cfg.env.slam.ba_worker = not cfg.env.slam.ba_worker
    cfg.env.slam.feature_thread = not cfg.env.slam.feature_thread
    run2 = Run(tmp_path / "run2", {"experiment": "ogm_house"}, tensorboard=False)
    m2 = ogm.evaluate(cfg, run2)
    assert m2["ate_rmse_m.slam"] == m["ate_rmse_m.slam"]
    assert (run2.dir / "trajectory_slam.txt").read_text() == (run.dir / "trajectory_slam.txt").read_text()
