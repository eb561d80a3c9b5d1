"""irobotics/OmniResidual-v0: gymnasium and SB3 checkers, bad actions, seeding, reward = -(w_e ISE + w_tv TV)."""

import gymnasium
import numpy as np
import pytest

import irobotics.envs  # noqa: F401
from irobotics.envs.omni import metrics as M
from irobotics.envs.omni.config import OmniConfig
from irobotics.envs.omni.envs import OmniResidualEnv, make_vec_env

SHORT = dict(duration=1.0)


def test_checkers_and_bad_actions():
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gymnasium.make("irobotics/OmniResidual-v0", **SHORT).unwrapped
    check_env(env, skip_render_check=True)
    sb3_check_env(env, warn=True)
    env.reset(seed=0)
    for bad, match in [(np.full(3, 1.5), "outside"), (np.zeros(4), "shape"), (np.full(3, np.nan), "NaN")]:
        with pytest.raises(ValueError, match=match):
            env.step(bad)


def test_same_seed_same_episode_and_truncation():
    a, b = OmniResidualEnv(**SHORT), OmniResidualEnv(**SHORT)
    oa, _ = a.reset(seed=3)
    ob, _ = b.reset(seed=3)
    np.testing.assert_array_equal(oa, ob)
    rng = np.random.default_rng(0)
    n = 0
    while True:
        act = rng.uniform(-1, 1, 3).astype(np.float32)
        ra, rb = a.step(act), b.step(act)
        np.testing.assert_array_equal(ra[0], rb[0])
        n += 1
        assert not ra[2]
        if ra[3]:
            break
    assert n == 20  # 1 s / (5 x 10 ms)
    with pytest.raises(RuntimeError, match="reset"):
        a.step(np.zeros(3, np.float32))


def test_zero_residual_return_is_minus_weighted_ise_and_chattering():
    cfg = OmniConfig(**SHORT)
    env = OmniResidualEnv(cfg)
    env.reset(seed=1)
    env.loop.record = True
    env.loop.trace = {k: [] for k in ("t", "v", "r", "u", "u_base", "p", "p_ref", "s")}
    ret, done = 0.0, False
    while not done:
        _, r, _, done, _ = env.step(np.zeros(3, np.float32))
        ret += r
    tr = env.loop.traces()
    ise = M.ise(tr["r"] - tr["v"], cfg.dt)[0]
    tv = M.chattering(tr["u"])[0]
    assert ise > 0 and tv > 0
    assert ret == pytest.approx(-(cfg.reward_error * ise + cfg.reward_tv * tv), rel=1e-9)


def test_vec_env_batches_robots_and_reports_truncation():
    venv = make_vec_env(OmniConfig(**SHORT), 8, seed=0)
    obs = venv.reset()
    assert obs.shape == (8, 22) and obs.dtype == np.float32
    for k in range(20):
        obs, rew, done, infos = venv.step(np.zeros((8, 3)))
    assert done.all() and all(i["TimeLimit.truncated"] and i["terminal_observation"].shape == (22,) for i in infos)
    assert rew.shape == (8,) and np.all(rew <= 0)
    # memberships in the observation form a partition of unity
    np.testing.assert_allclose(obs[:, 10:13].sum(1), 1.0, atol=1e-6)
