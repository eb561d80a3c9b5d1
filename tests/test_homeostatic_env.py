"""The homeostatic env: checkers, batched == single, determinism, bad actions, dynamics invariants."""

import gymnasium
import numpy as np
import pytest

import irobotics.envs  # noqa: F401  (registers the envs)
from irobotics.envs.homeostatic.config import ACTION_TARGET, HomeostaticConfig
from irobotics.envs.homeostatic.drives import Params, RobotState, reset_robots, step_robots
from irobotics.envs.homeostatic.env import HomeostaticEnv, HomeostaticVectorEnv
from irobotics.rng import seed_to_key

ENV_ID = "irobotics/Homeostatic-v0"


def test_gymnasium_and_sb3_checkers_pass():
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gymnasium.make(ENV_ID)
    check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(HomeostaticEnv(), warn=True)


def test_torchrl_check_env_specs():
    from torchrl.envs.utils import check_env_specs

    from irobotics.envs.homeostatic.torchrl_env import HomeostaticTorchEnv

    env = HomeostaticTorchEnv(5, episode_steps=4)
    env.set_seed(0)
    check_env_specs(env)
    rollout = env.rollout(10, break_when_any_done=False)
    assert rollout["next", "truncated"].sum() == 5 * 2  # every robot truncated at steps 4 and 8


def test_make_vec_uses_the_batched_implementation():
    envs = gymnasium.make_vec(ENV_ID, num_envs=3, vectorization_mode="vector_entry_point", episode_steps=7)
    assert isinstance(envs, HomeostaticVectorEnv) and envs.num_envs == 3 and envs.config.episode_steps == 7


def test_batched_env_equals_single_envs_step_by_step_across_resets():
    n, steps = 5, 40
    vec = HomeostaticVectorEnv(n, episode_steps=15)
    obs, info = vec.reset(seed=11)
    singles = [HomeostaticEnv(episode_steps=15) for _ in range(n)]
    first = [s.reset(seed=11 + i) for i, s in enumerate(singles)]
    np.testing.assert_array_equal(np.stack([o for o, _ in first]), obs)
    np.testing.assert_array_equal(np.stack([i["drives"] for _, i in first]), info["drives"])
    rng = np.random.default_rng(0)
    for t in range(steps):
        actions = rng.integers(0, 7, n)
        obs, rew, term, trunc, info = vec.step(actions)
        for i, env in enumerate(singles):
            o, r, te, tr, inf = env.step(int(actions[i]))
            assert r == rew[i] and te == term[i] and tr == trunc[i], (t, i)
            np.testing.assert_array_equal(inf["drives"], info["drives"][i])
            assert inf["mood_value"] == info["mood_value"][i]
            if tr:
                np.testing.assert_array_equal(info["final_obs"][i], o)
                o, _ = env.reset()
            np.testing.assert_array_equal(o, obs[i])
    assert trunc.dtype == bool


def test_same_seed_same_trajectory_and_different_seed_differs():
    def trajectory(seed):
        env = HomeostaticEnv()
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for a in [0, 2, 3, 3, 6, 5, 1] * 10:
            out.append(env.step(a)[0])
        return np.stack(out)

    np.testing.assert_array_equal(trajectory(3), trajectory(3))
    assert not np.array_equal(trajectory(3), trajectory(4))


@pytest.mark.parametrize("bad", [7, -1, 2.5, "chat", [1, 2], None])
def test_invalid_action_is_a_clear_error(bad):
    env = HomeostaticEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(bad)


def test_vector_env_rejects_wrong_action_shape():
    vec = HomeostaticVectorEnv(3)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        vec.step(np.zeros(2, int))


def test_dynamics_invariants_and_action_effects():
    cfg = HomeostaticConfig(growth_noise=0.0, encourage_prob=0.0)
    p = Params.from_config(cfg)
    n = 7
    state = RobotState.empty(n)
    state.key[:] = seed_to_key(np.arange(n))
    reset_robots(state, np.ones(n, bool), p)
    state.human[:] = True
    state.drives[:] = 0.5
    state.prev_action[:] = np.arange(n)  # continuing each activity: full efficacy
    before = state.drives.copy()
    out = step_robots(state, np.arange(n), p)
    assert np.all((state.drives >= 0) & (state.drives <= 1))
    for a in range(6):
        i = ACTION_TARGET[a]
        # the served drive fell by satisfy_i (then grew by its growth rate)
        expected = before[a, i] - cfg.satisfy[i] + cfg.growth[i] + (cfg.energy_cost[a] if i == 0 else 0)
        if i == 1 and state.temperature[a] > cfg.overheat_threshold:
            expected += cfg.overheat_growth
        assert state.drives[a, i] == pytest.approx(expected), a
    # standing by satisfies nothing: every drive grew
    assert np.all(state.drives[6] > before[6])
    assert out["obs"].dtype == np.float32 and out["obs"].shape == (n, 9)


def test_switching_activity_costs_a_setup_step():
    cfg = HomeostaticConfig(growth_noise=0.0)
    p = Params.from_config(cfg)
    state = RobotState.empty(2)
    state.key[:] = seed_to_key(np.arange(2))
    reset_robots(state, np.ones(2, bool), p)
    state.drives[:] = 0.5
    state.prev_action[:] = [0, 6]  # robot 0 is already charging, robot 1 starts now
    step_robots(state, np.array([0, 0]), p)
    fell = 0.5 + cfg.growth[0] - state.drives[:, 0]
    assert fell[0] == pytest.approx(cfg.satisfy[0])
    assert fell[1] == pytest.approx(cfg.setup_efficacy * cfg.satisfy[0])
