"""Every registered env by Gymnasium's conventions (irobotics/envs/conventions.py): render modes and useful pictures,
registrations with max_episode_steps and the env checker on, one error for step() after the end, one seed range,
the vector env's info masks, Omni's info, TerrainPatrol's integer actions."""

import os

import gymnasium
import numpy as np
import pytest

import irobotics.envs  # noqa: F401  (registers the envs)
from irobotics.envs.conventions import EpisodeOver
from irobotics.envs.homeostatic.env import HomeostaticEnv, HomeostaticVectorEnv
from irobotics.envs.omni.envs import OmniResidualEnv
from irobotics.envs.terrain.env import TerrainPatrolEnv

os.environ.setdefault("MUJOCO_GL", "osmesa")

# (id, small kwargs, a valid action) of the envs checked here
ENVS = {
    "irobotics/Homeostatic-v0": ({"episode_steps": 6}, 6),
    "irobotics/TerrainPatrol-v0": ({"course_length": 6}, 2),  # 2 = stop: never a crash
    "irobotics/OmniResidual-v0": ({"duration": 0.3}, np.zeros(3, np.float32)),
    "irobotics/ArmForceRegulation-v0": ({"press_time": 0.05, "hold_after": 0.02, "steady_window": 0.01}, np.zeros(3, np.float32)),
    "irobotics/ArmSurfaceTracking-v0": ({"press_time": 0.05, "settle_time": 0.05}, np.zeros(3, np.float32)),
    "irobotics/ArmCompliantTeaching-v0": ({"hold_time": 0.05, "release_time": 0.05}, np.zeros(6, np.float32)),
    "irobotics/SocialRobot-v0": ({"episode_steps": 6}, 6),
    # the house robot turning on the spot; its camera at the smallest mode, 80x60 (every step renders a MuJoCo frame)
    "irobotics/HouseExplore-v0": ({"episode_steps": 6}, np.array([0.0, 1.0], np.float32)),
}

# the MuJoCo arms and the house run whole episodes in some tests: seconds each, so those cases are slow
WHOLE_EPISODE = [pytest.param(k, marks=pytest.mark.slow) if k.startswith(("irobotics/Arm", "irobotics/House")) else k for k in ENVS]
# the house builds its MuJoCo scene per env (seconds): all its cases are slow
EVERY_ENV = [pytest.param(k, marks=pytest.mark.slow) if k.startswith("irobotics/House") else k for k in ENVS]


def _raw(env_id, **kw):
    return gymnasium.spec(env_id).make(disable_env_checker=True, max_episode_steps=None, **kw).unwrapped


@pytest.mark.parametrize("env_id", EVERY_ENV)
def test_every_env_takes_a_render_mode_and_draws_a_useful_picture(env_id):
    from gymnasium.utils.env_checker import check_env

    kw, action = ENVS[env_id]
    env = gymnasium.make(env_id, render_mode="rgb_array", **kw)
    assert "rgb_array" in env.metadata["render_modes"]
    env.reset(seed=0)
    first = env.render()
    assert first.dtype == np.uint8 and first.ndim == 3 and first.shape[2] == 3 and first.std() > 0
    frames = [first]
    for _ in range(4):
        env.step(action)
        frames.append(env.render())
    assert any(not np.array_equal(frames[0], f) for f in frames[1:]), "the picture does not follow the state"
    check_env(_raw(env_id, render_mode="rgb_array", **kw))
    plain = gymnasium.make(env_id, **kw)
    plain.reset(seed=0)
    assert plain.render() is None
    with pytest.raises(ValueError, match="render_mode"):
        gymnasium.envs.registration.load_env_creator(gymnasium.spec(env_id).entry_point)(render_mode="human", **kw)


@pytest.mark.parametrize("env_id", WHOLE_EPISODE)
def test_registrations_carry_the_episode_length_and_keep_the_env_checker(env_id):
    from gymnasium.wrappers.common import PassiveEnvChecker, TimeLimit

    spec = gymnasium.spec(env_id)
    assert not spec.disable_env_checker
    env = gymnasium.make(env_id)
    chain, e = [], env
    while hasattr(e, "env"):
        chain.append(type(e))
        e = e.env
    assert PassiveEnvChecker in chain and TimeLimit in chain
    raw = _raw(env_id)  # its own default episode ends exactly at the registered length
    _, action = ENVS[env_id]
    raw.reset(seed=0)
    n, done = 0, False
    while not done:
        _, _, term, trunc, _ = raw.step(action)
        n, done = n + 1, term or trunc
    assert n == spec.max_episode_steps


@pytest.mark.parametrize("env_id", WHOLE_EPISODE)
def test_step_before_reset_and_after_the_end_is_one_clear_error(env_id):
    kw, action = ENVS[env_id]
    env = _raw(env_id, **kw)
    with pytest.raises(EpisodeOver, match=r"step\(\) called before reset\(\)"):
        env.step(action)
    env.reset(seed=1)
    done = False
    while not done:
        _, _, term, trunc, _ = env.step(action)
        done = term or trunc
    for _ in range(2):
        with pytest.raises(EpisodeOver, match=r"after the episode ended .* call reset\(\) first"):
            env.step(action)
    env.reset()
    env.step(action)  # a new episode steps again
    assert issubclass(EpisodeOver, RuntimeError)


def test_terrain_crash_ends_the_episode_too():
    env = TerrainPatrolEnv(course_length=50, clear_share=0.0)
    env.reset(seed=0)
    for _ in range(50):
        _, _, term, _, info = env.step(0)  # continue: crashes into the first obstacle or corner
        if term:
            break
    assert term and info["crash"]
    with pytest.raises(EpisodeOver):
        env.step(2)


@pytest.mark.parametrize("env_id", EVERY_ENV)
def test_one_seed_range_in_every_env(env_id):
    kw, _ = ENVS[env_id]
    env = _raw(env_id, **kw)
    for bad in (-1, 2**63, 1.5, True, "3"):
        with pytest.raises(ValueError, match=r"seed must be (an int )?in \[0, 2\*\*63\)"):
            env.reset(seed=bad)
    for good in (0, 2**63 - 1, np.int64(7), np.uint64(2**63 - 1)):
        env.reset(seed=good)


def test_one_seed_range_in_the_vector_envs():
    from irobotics.envs.omni.config import OmniConfig
    from irobotics.envs.omni.envs import make_vec_env

    vec = HomeostaticVectorEnv(3, episode_steps=5)
    for bad in (-1, 2**63 - 2, [0, 1, 2**63]):  # 2**63 - 2 + (0, 1, 2): robot 2 out of range
        with pytest.raises(ValueError, match=r"seed must be (an int )?in \[0, 2\*\*63\)"):
            vec.reset(seed=bad)
    vec.reset(seed=2**63 - 3)
    vec.reset(seed=[0, 5, 2**63 - 1])
    sb3 = make_vec_env(OmniConfig(duration=0.3), 2, 0)
    with pytest.raises(ValueError, match=r"\[0, 2\*\*63\)"):
        sb3.seed(-4)
    sb3.seed(2**63 - 1)


def test_vector_env_info_has_the_masks_of_sync_vector_env():
    from gymnasium.vector import AutoresetMode, SyncVectorEnv

    n = 3
    vec = HomeostaticVectorEnv(n, episode_steps=4)
    sync = SyncVectorEnv([lambda: HomeostaticEnv(episode_steps=4) for _ in range(n)], autoreset_mode=AutoresetMode.SAME_STEP)
    _, info = vec.reset(seed=0)
    _, ref = sync.reset(seed=0)
    assert set(info) == set(ref)
    for t in range(6):
        _, _, _, trunc, info = vec.step(np.full(n, t % 7))
        _, _, _, trunc_ref, ref = sync.step(np.full(n, t % 7))
        for k in info:
            if not k.startswith("_"):
                mask = info[f"_{k}"]
                assert mask.dtype == bool and mask.shape == (n,) and mask.all(), k
        if not trunc.any():  # SyncVectorEnv's info then has the same keys and masks
            assert set(info) == set(ref)
            for k in ref:
                np.testing.assert_array_equal(info[k], ref[k], err_msg=k)
        else:  # the finished step's values stay in info (final_obs holds its last observation); SyncVectorEnv moves them to final_info
            np.testing.assert_array_equal(info["drives"], ref["final_info"]["drives"])
            assert info["_final_obs"].dtype == bool and info["_final_obs"].all()


def test_make_vec_takes_the_registered_episode_length():
    envs = gymnasium.make_vec("irobotics/Homeostatic-v0", num_envs=2, vectorization_mode="vector_entry_point")
    assert envs.config.episode_steps == gymnasium.spec("irobotics/Homeostatic-v0").max_episode_steps
    short = gymnasium.make_vec("irobotics/Homeostatic-v0", num_envs=2, vectorization_mode="vector_entry_point", max_episode_steps=9)
    assert short.config.episode_steps == 9


def test_omni_info_carries_what_its_metrics_need():
    """An episode's ISE (31), energy and chattering are the sums of its steps' info; the info's state is the trace's."""
    from irobotics.envs.omni import metrics as M

    env = OmniResidualEnv(duration=1.0)
    _, info = env.reset(seed=4)
    for k in ("v", "r", "u", "pose", "pose_ref"):
        assert info[k].shape == (3,), k
    env.loop.start_recording()
    rng = np.random.default_rng(0)
    sums = {"ise": 0.0, "energy": 0.0, "chattering": 0.0}
    done = False
    while not done:
        _, _, term, trunc, info = env.step(rng.uniform(-1, 1, 3).astype(np.float32))
        for k in sums:
            sums[k] += info[k]
        done = term or trunc
    tr = env.loop.traces()
    ref = M.summarize(tr, env.config.dt)
    for k in sums:
        np.testing.assert_allclose(sums[k], ref[k][0], rtol=1e-10, err_msg=k)
    np.testing.assert_allclose(info["u"], tr["u"][-1, 0])
    assert sums["ise"] > 0 and sums["chattering"] > 0


@pytest.mark.parametrize("bad", [1.0, 1.7, np.float32(2.0), True, np.array(1.0), np.array([1]), "1", None, 4, -1])
def test_terrain_patrol_rejects_non_integer_actions(bad):
    env = TerrainPatrolEnv(course_length=5)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action must be an integer"):
        env.step(bad)


@pytest.mark.parametrize("good", [2, np.int64(2), np.int8(2), np.array(2), np.uint8(2)])
def test_terrain_patrol_takes_integer_actions(good):
    env = TerrainPatrolEnv(course_length=5)
    env.reset(seed=0)
    env.step(good)
