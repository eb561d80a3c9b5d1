"""RA605 gymnasium envs: checkers, bad actions, short episodes of each scenario, LeRobot round trip, CLI."""

import json

import gymnasium
import numpy as np
import pytest

import irobotics.envs  # noqa: F401  (registers the envs)
from irobotics.envs.arm.envs import ArmCompliantTeachingEnv, ArmForceRegulationEnv, ArmSurfaceTrackingEnv

from .conftest import run_dir_of

SHORT_FORCE = dict(press_time=0.2, hold_after=0.1, steady_window=0.1)
SHORT_SURF = dict(press_time=0.2, settle_time=0.0, period=0.2, laps=1)
SHORT_TEACH = dict(path=[[0, 0, 0], [0, 0.005, 0]], hold_time=0.05, release_time=0.05)


@pytest.mark.parametrize("env_id, kwargs", [("irobotics/ArmForceRegulation-v0", SHORT_FORCE),
                                            ("irobotics/ArmSurfaceTracking-v0", SHORT_SURF),
                                            ("irobotics/ArmCompliantTeaching-v0", SHORT_TEACH)])
def test_checkers_and_bad_actions(env_id, kwargs):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gymnasium.make(env_id, **kwargs).unwrapped
    check_env(env, skip_render_check=True)
    sb3_check_env(env, warn=True)
    env.reset(seed=0)
    dim = env.action_space.shape[0]
    for bad, match in [(np.full(dim, 1.5), "outside"), (np.zeros(dim + 1), "shape"), (np.full(dim, np.nan), "NaN")]:
        with pytest.raises(ValueError, match=match):
            env.step(bad)


@pytest.mark.slow
def test_force_regulation_reaches_target_in_a_short_episode():
    env = ArmForceRegulationEnv(press_time=4.0, hold_after=2.0, steady_window=1.0, record=True)
    env.reset(seed=0)
    while not env.step(np.zeros(3, np.float32))[3]:
        pass
    f, t = np.asarray(env.trace["load_cell"]), np.asarray(env.trace["t"])
    ft = np.asarray(env.trace["ft_z"])
    steady = f[t > t[-1] - 1.0].mean()
    assert abs(steady - 19.61) / 19.61 < 0.03, steady
    assert f.max() < 1.5 * 19.61
    # the F/T sensor (tool weight removed) agrees with the load cell (independent measurement) at rest
    assert abs(ft[t > t[-1] - 1.0].mean() - steady) < 0.2


@pytest.mark.slow
def test_surface_tracking_keeps_contact_and_follows_the_circle():
    env = ArmSurfaceTrackingEnv(press_time=4.0, settle_time=1.0, period=1.5, laps=1, record=True)
    env.reset(seed=0)
    while not env.step(np.zeros(3, np.float32))[3]:
        pass
    c = np.asarray(env.trace["circling"]) > 0.5
    x, xr = np.asarray(env.trace["x"]), np.asarray(env.trace["x_r"])
    f = np.asarray(env.trace["force"])
    assert (f[c] > 0).all()  # never lost contact
    assert np.linalg.norm((x - xr)[c, :2], axis=1).max() < 0.01
    xi = np.linalg.norm(np.asarray(env.trace["xi"])[c], axis=1)
    xt = np.linalg.norm((np.asarray(env.trace["x_d"]) - x)[c], axis=1)
    assert np.sqrt(np.mean(xi**2)) < np.sqrt(np.mean(xt**2))  # |xi| < |x~| (eq. 29)


@pytest.mark.slow
def test_teaching_follows_a_small_push_stays_put_and_round_trips_through_lerobot(tmp_path):
    from irobotics.datasets import lerobot_io
    from irobotics.envs.arm.replay import replay

    env = ArmCompliantTeachingEnv(path=[[0, 0, 0], [0, 0.05, 0]], hold_time=0.5, release_time=1.0, record=True)
    env.reset(seed=0)
    while not env.step(np.zeros(6, np.float32))[3]:
        pass
    tr = {k: np.asarray(v) for k, v in env.trace.items()}
    moving = tr["t"] < 0.05 / env.config.hand_speed
    assert np.linalg.norm(tr["hand"], axis=1)[moving].mean() < 2.0  # a small push
    assert np.linalg.norm(tr["p"][-1] - env.p0 - [0, 0.05, 0]) < 0.01  # followed the hand
    rel = int(np.argmax(tr["holding"] < 0.5))
    assert np.linalg.norm(tr["p"][-1] - tr["p"][rel]) < 1e-3  # stays put once released
    frames = lerobot_io.frames_from_trace(env.trace, env.config.dt, 50)
    lerobot_io.record_demonstrations([frames, frames], tmp_path / "ds", 50)
    eps = lerobot_io.load_demonstrations(tmp_path / "ds")
    assert len(eps) == 2
    for k in lerobot_io.FEATURES:
        np.testing.assert_allclose(eps[1][k], frames[k], atol=1e-6)
    rep = replay(eps[0]["action"], 50, q0=eps[0]["observation.state"][0])
    assert np.sqrt(np.mean(np.sum((rep["tcp"] - eps[0]["observation.tcp"]) ** 2, axis=1))) < 2e-3
    with pytest.raises(FileExistsError):
        lerobot_io.record_demonstrations([frames], tmp_path / "ds", 50)


def test_bad_config_values_name_the_field():
    from irobotics.errors import ConfigError

    with pytest.raises(ConfigError, match="env.cell_stiffness"):
        ArmForceRegulationEnv(cell_stiffness=-1.0)
    with pytest.raises(ConfigError, match="env.ki_ratio"):
        ArmForceRegulationEnv(ki_ratio=5.0)


@pytest.mark.slow
def test_eval_cli_runs_without_a_checkpoint(cli):
    short = ("experiment=arm_force_regulation", "env.press_time=0.3", "env.hold_after=0.2", "env.steady_window=0.1")
    refused = cli("eval.py", *short, "checkpoint=checkpoints/vqg", check=False)  # analytic: a checkpoint is an error
    assert refused.returncode == 2 and "takes no checkpoint" in refused.stderr and "checkpoints/vqg" in refused.stderr
    proc = cli("eval.py", *short)
    d = run_dir_of(proc)
    m = json.loads((d / "metrics.json").read_text())
    for key in ("steady_state_force_N", "force_error_pct", "max_force_N"):
        assert key in m
    assert (d / "report.md").exists() and (d / "force.png").exists()


@pytest.mark.parametrize("config", ["train", "eval"])
@pytest.mark.parametrize("experiment", ["arm_force_regulation", "arm_surface_tracking", "arm_compliant_teaching"])
def test_arm_experiments_compose(config, experiment):
    from hydra import compose, initialize_config_dir

    from irobotics.config import validate
    from irobotics.schemas import register_all

    from .conftest import ROOT

    register_all()
    with initialize_config_dir(str(ROOT / "configs"), version_base="1.3"):
        cfg = validate(compose(config_name=config, overrides=[f"experiment={experiment}"]))
    assert cfg.task == "arm" and cfg.agent is None and cfg.env.name.startswith("arm_")
