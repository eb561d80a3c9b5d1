"""irobotics/HouseExplore-v0: Gymnasium's and SB3's env checkers, bad actions, and the frontier baseline against
random actions."""

import os

import numpy as np
import pytest

os.environ.setdefault("MUJOCO_GL", "osmesa")


@pytest.fixture(scope="module")
def env():
    import gymnasium

    import irobotics.envs  # noqa: F401  (registers the ids)

    e = gymnasium.make("irobotics/HouseExplore-v0", house_seed=3)
    yield e
    e.close()


@pytest.mark.slow
def test_env_checkers(env):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(env.unwrapped, warn=False)
    assert env.spec.max_episode_steps == 1000


@pytest.mark.slow
def test_bad_actions_and_seeding(env):
    with pytest.raises(ValueError, match="action"):
        env.reset(seed=0)
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="action"):
        env.step(np.zeros(3))
    from irobotics.envs.conventions import EpisodeOver

    fresh = env.unwrapped.__class__(house_seed=3)
    with pytest.raises(EpisodeOver):
        fresh.step(np.zeros(2))
    assert fresh.render() is None
    fresh.close()
    a, _ = env.reset(seed=5)
    b, _ = env.reset(seed=5)
    np.testing.assert_array_equal(a["pose"], b["pose"])
    np.testing.assert_array_equal(a["rgb"], b["rgb"])


@pytest.mark.slow
def test_frontier_explores_more_than_random(env):
    from irobotics.envs.house.frontier import FrontierExplorer

    base = env.unwrapped

    def explore(policy, steps=150):
        obs, _ = env.reset(seed=1)
        for _ in range(steps):
            obs, _, term, _, info = env.step(policy(obs))
            if term:
                break
        return base.coverage()

    fe = FrontierExplorer(base.gt.resolution, base.gt.origin)
    rng = np.random.default_rng(0)
    frontier = explore(fe.act)
    random = explore(lambda obs: rng.uniform(base.action_space.low, base.action_space.high))
    assert frontier > 1.5 * random and frontier > 0.1
