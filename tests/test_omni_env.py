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
    env.loop.start_recording()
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


def test_increment_mode_rate_limits_the_residual_level():
    """env.residual_mode=increment: the action moves the level by residual_rate at most, the level stays in
    [-1, 1], and u_total - u_smc equals residual_scale * level (to the input saturation)."""
    cfg = OmniConfig(**SHORT, residual_mode="increment", residual_rate=0.1, residual_scale=0.5)
    env = OmniResidualEnv(cfg)
    env.reset(seed=2)
    env.loop.start_recording()
    levels = [np.zeros(3)]
    for a in [np.ones(3)] * 12 + [-np.ones(3)] * 3 + [np.zeros(3)] * 5:
        obs, *_ = env.step(a.astype(np.float32))
        levels.append(obs[16:19].astype(float))  # the observation carries the applied level
    levels = np.array(levels)
    steps = np.abs(np.diff(levels, axis=0))
    assert steps.max() <= 0.1 + 1e-6 and np.abs(levels).max() <= 1.0 + 1e-6
    np.testing.assert_allclose(levels[10], 1.0, atol=1e-6)  # saturates after 10 steps of +1
    np.testing.assert_allclose(levels[15], 0.7, atol=1e-6)  # then three steps of -1
    np.testing.assert_allclose(levels[15:], 0.7, atol=1e-6)  # a zero action holds the level
    tr = env.loop.traces()
    held = np.repeat(levels[1:], cfg.decimation, axis=0)  # (T, 3): the level held over each env step
    u, ub = tr["u"][:, 0], tr["u_base"][:, 0]  # robot 0
    unsat = np.all(np.abs(u) < cfg.u_max - 1e-9, axis=1)
    assert unsat.sum() > 50
    np.testing.assert_allclose((u - ub)[unsat], 0.5 * held[unsat], atol=1e-6)
    # the RL policy alone (base=none) acts directly in either mode
    from irobotics.envs.omni.sim import ClosedLoop

    assert not ClosedLoop(cfg, base="none").incremental and ClosedLoop(cfg).incremental
    with pytest.raises(Exception, match="residual_mode"):
        OmniConfig(residual_mode="delta")


def test_first_order_hold_ramps_the_residual_between_env_steps():
    """env.residual_hold=foh: within an env step the applied residual goes linearly from the previous step's
    level to the new action (reaching it on the step's last period); zoh holds it. Same action sequence."""
    from irobotics.envs.omni.sim import ClosedLoop

    actions = [np.full(3, 0.8), np.full(3, -0.4), np.full(3, -0.4), np.zeros(3)]
    out = {}
    for hold in ("zoh", "foh"):
        cfg = OmniConfig(**SHORT, residual_hold=hold, residual_scale=0.5)
        env = OmniResidualEnv(cfg)
        env.reset(seed=5)
        env.loop.start_recording()
        for a in actions:
            env.step(a.astype(np.float32))
        tr = env.loop.traces()
        u, ub = tr["u"][:, 0], tr["u_base"][:, 0]
        assert np.all(np.abs(u) < cfg.u_max - 1e-9)
        out[hold] = (u - ub) / 0.5  # the applied residual level, (T, 3)
    n = OmniConfig().decimation
    levels = np.array([np.zeros(3)] + actions)
    frac = (np.arange(n) + 1) / n
    want = np.concatenate([levels[k] + (levels[k + 1] - levels[k]) * frac[:, None] for k in range(len(actions))])
    np.testing.assert_allclose(out["foh"], want, atol=1e-6)  # actions pass through float32
    np.testing.assert_allclose(out["zoh"], np.repeat(levels[1:], n, axis=0), atol=1e-6)
    # the ramp moves the residual by the same total amount but without a jump larger than a period's share
    assert np.abs(np.diff(out["foh"], axis=0)).max() <= 1.2 / n + 1e-6 < np.abs(np.diff(out["zoh"], axis=0)).max()
    assert not ClosedLoop(OmniConfig(residual_hold="foh"), base="none").ramp and ClosedLoop(OmniConfig(residual_hold="foh")).ramp
    with pytest.raises(Exception, match="residual_hold"):
        OmniConfig(residual_hold="spline")


def test_disturbance_prediction_is_an_alpha_beta_tracker_on_the_estimate():
    """env.dhat_lead > 0: the observation has 25 values; [22:25] is the alpha-beta prediction of the per-step
    disturbance estimate [6:9], recomputed here by hand from the estimates the env reported; the checkers pass."""
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    from irobotics.envs.omni.sim import D_SCALE

    g, h, lead = 0.3, 0.2, 0.6
    cfg = OmniConfig(**SHORT, dhat_lead=lead, dhat_gains=[g, h])
    env = OmniResidualEnv(cfg)
    check_env(env, skip_render_check=True)
    sb3_check_env(env, warn=True)
    obs, _ = env.reset(seed=7)
    assert obs.shape == (25,) and env.observation_space.shape == (25,)
    np.testing.assert_array_equal(obs[22:], 0.0)
    tracked = OmniResidualEnv(OmniConfig(**SHORT, dhat_lead=lead, dhat_gains=[g, h], obs_disturbance="tracked"))
    tracked.reset(seed=7)
    T = cfg.dt * cfg.decimation
    level = slope = np.zeros(3)
    rng = np.random.default_rng(0)
    for _ in range(12):
        a = rng.uniform(-0.3, 0.3, 3).astype(np.float32)
        obs, *_ = env.step(a)
        obs_t, *_ = tracked.step(a)
        dhat = env.loop.dhat[0]
        np.testing.assert_allclose(obs[6:9], dhat / D_SCALE, rtol=1e-6, atol=1e-7)
        pred = level + slope * T
        level, slope = pred + g * (dhat - pred), slope + h * (dhat - pred) / T
        np.testing.assert_allclose(obs[22:25], (level + slope * (lead + T / 2)) / D_SCALE, rtol=1e-5, atol=1e-6)
        # obs_disturbance=tracked: the same episode, [6:9] holds the tracker's level instead of the raw estimate
        np.testing.assert_allclose(obs_t[6:9], level / D_SCALE, rtol=1e-5, atol=1e-6)
        np.testing.assert_array_equal(np.delete(obs_t, [6, 7, 8]), np.delete(obs, [6, 7, 8]))
    assert np.abs(obs[22:25]).max() > 0 and not np.allclose(obs_t[6:9], obs[6:9])
    assert OmniResidualEnv(OmniConfig(**SHORT)).observation_space.shape == (22,)
    for bad in ([0.0, 0.2], [0.5, 3.5], [0.3]):
        with pytest.raises(Exception, match="dhat_gains"):
            OmniConfig(dhat_gains=bad)
    with pytest.raises(Exception, match="dhat_lead"):
        OmniConfig(dhat_lead=-0.1)
    with pytest.raises(Exception, match="obs_disturbance"):
        OmniConfig(obs_disturbance="tracked")  # no tracker without dhat_lead


def test_residual_prior_cancels_the_predicted_disturbance_and_the_action_adds_to_it():
    """env.residual_prior=k: with the policy's action a, the residual held over a step is
    scale * clip(a - k p / scale) with p the predicted disturbance the policy observed before the step."""
    from irobotics.envs.omni.sim import D_SCALE

    k, scale = 0.4, 0.5
    cfg = OmniConfig(**SHORT, dhat_lead=0.3, residual_prior=k, residual_scale=scale)
    env = OmniResidualEnv(cfg)
    obs, _ = env.reset(seed=11)
    env.loop.start_recording()
    rng = np.random.default_rng(1)
    want = []
    for _ in range(8):
        a = rng.uniform(-0.2, 0.2, 3).astype(np.float32)
        want.append(np.clip(a - k * obs[22:25] * D_SCALE / scale, -1, 1))
        obs, *_ = env.step(a)
    tr = env.loop.traces()
    got = (tr["u"][:, 0] - tr["u_base"][:, 0]) / scale
    np.testing.assert_allclose(got, np.repeat(want, cfg.decimation, axis=0), atol=1e-5)
    assert np.abs(np.asarray(want)).max() > 0.05  # the prior did act
    with pytest.raises(Exception, match="residual_prior"):
        OmniConfig(residual_prior=0.2)  # without the prediction


def test_residual_soften_is_the_smc_with_a_wider_boundary_layer():
    """env.residual_soften=1 with the residual applied every control period (decimation 1, zoh) and a zero action:
    u = u_smc(Phi) + eta (sat(s/Phi) - sat(s/Phi2)) is the fuzzy SMC whose boundary layer is Phi2, so the closed
    loop must follow a plain SMC with smc_boundary = Phi2 step for step; with soften b < 1 the held residual is
    b eta (sat(s/Phi) - sat(s/Phi2)), s computed from the observation (e, z) before the step."""
    from irobotics.envs.omni.scenarios import eval_conditions
    from irobotics.envs.omni.sim import E_SCALE, Z_SCALE, ClosedLoop, rollout

    short = {**SHORT, "decimation": 1}
    soft = OmniConfig(**short, residual_soften=1.0, residual_soft_boundary=0.3)
    wide = OmniConfig(**short, smc_boundary=0.3)
    for sc in ("regulation", "tracking"):
        cond = eval_conditions(soft, sc, [3, 4, 5])
        a = rollout(soft, cond, "smc", policy=lambda o: np.zeros((len(o), 3)))
        b = rollout(wide, cond, "smc")
        np.testing.assert_allclose(a["u"], b["u"], atol=1e-9)
        np.testing.assert_allclose(a["v"], b["v"], atol=1e-9)
        assert not np.allclose(a["u"], rollout(soft, cond, "smc")["u"], atol=1e-3)  # it changed the SMC's u
    beta, phi2 = 0.4, 0.2
    cfg = OmniConfig(**SHORT, residual_soften=beta, residual_soft_boundary=phi2)
    env = OmniResidualEnv(cfg)
    obs, _ = env.reset(seed=5)
    env.loop.start_recording()
    K, eta, phi = np.asarray(cfg.smc_K), cfg.smc_eta, cfg.smc_boundary
    want = []
    for _ in range(8):
        s = obs[0:3] * E_SCALE + K * obs[3:6] * Z_SCALE
        a = np.full(3, 0.1, dtype=np.float32)
        want.append(np.clip(a + beta * eta * (np.clip(s / phi, -1, 1) - np.clip(s / phi2, -1, 1)) / cfg.residual_scale, -1, 1))
        obs, *_ = env.step(a)
    tr = env.loop.traces()
    got = (tr["u"][:, 0] - tr["u_base"][:, 0]) / cfg.residual_scale
    np.testing.assert_allclose(got, np.repeat(want, cfg.decimation, axis=0), atol=1e-5)
    assert np.abs(np.asarray(want) - 0.1).max() > 0.05  # the softening did act
    with pytest.raises(Exception, match="residual_soft_boundary"):
        OmniConfig(residual_soften=0.5, residual_soft_boundary=0.05)  # not wider than smc_boundary
    with pytest.raises(Exception, match="residual_soften"):
        OmniConfig(residual_soften=1.5)
    with pytest.raises(ValueError, match="residual_soften"):
        ClosedLoop(cfg, base="pdc")
    assert ClosedLoop(cfg, base="none").soften == 0  # the RL policy alone gets no prior


def test_residual_kp_feeds_back_the_velocity_error_with_the_other_priors():
    """env.residual_kp with the two other priors: the held residual level is
    clip(a - k p / scale + b eta (sat(s/Phi) - sat(s/Phi2)) / scale - kp e / scale), every term built by hand from
    the observation the policy saw before the step (p = [22:25], e = [0:3], s = e + K z)."""
    from irobotics.envs.omni.sim import D_SCALE, E_SCALE, Z_SCALE

    k, beta, phi2, kp, scale = 0.2, 0.5, 0.2, 0.7, 0.8
    cfg = OmniConfig(**SHORT, dhat_lead=0.6, residual_prior=k, residual_soften=beta, residual_soft_boundary=phi2,
                     residual_kp=kp, residual_scale=scale)
    env = OmniResidualEnv(cfg)
    obs, _ = env.reset(seed=7)
    env.loop.start_recording()
    K, eta, phi = np.asarray(cfg.smc_K), cfg.smc_eta, cfg.smc_boundary
    rng = np.random.default_rng(3)
    want, fb = [], []
    for _ in range(10):
        a = rng.uniform(-0.1, 0.1, 3).astype(np.float32)
        e, z = obs[0:3] * E_SCALE, obs[3:6] * Z_SCALE
        fb.append(kp * e / scale)
        s = e + K * z
        level = (-k * obs[22:25] * D_SCALE + beta * eta * (np.clip(s / phi, -1, 1) - np.clip(s / phi2, -1, 1)) - kp * e) / scale
        want.append(np.clip(a + level, -1, 1))
        obs, *_ = env.step(a)
    tr = env.loop.traces()
    got = (tr["u"][:, 0] - tr["u_base"][:, 0]) / scale
    np.testing.assert_allclose(got, np.repeat(want, cfg.decimation, axis=0), atol=1e-5)
    assert np.abs(np.asarray(fb)).max() > 0.05  # the feedback term did act
    with pytest.raises(Exception, match="residual_kp"):
        OmniConfig(residual_kp=-0.5)
    with pytest.raises(Exception, match="residual_scale"):
        OmniConfig(residual_scale=0.0, residual_kp=0.5)  # a prior needs a residual range to act in


def test_residual_filter_low_passes_the_policy_part():
    """env.residual_filter=tau: the policy's part c of the residual level follows c <- c + T/(tau+T) (a - c)."""
    tau, scale = 0.15, 0.5
    cfg = OmniConfig(**SHORT, residual_filter=tau, residual_scale=scale)
    env = OmniResidualEnv(cfg)
    env.reset(seed=2)
    env.loop.start_recording()
    T = cfg.dt * cfg.decimation
    actions = [np.full(3, 0.8), np.full(3, 0.8), np.full(3, -0.6), np.zeros(3)]
    c, want = np.zeros(3), []
    for a in actions:
        c = c + T / (tau + T) * (a - c)
        want.append(c)
        env.step(a.astype(np.float32))
    tr = env.loop.traces()
    got = (tr["u"][:, 0] - tr["u_base"][:, 0]) / scale
    np.testing.assert_allclose(got, np.repeat(want, cfg.decimation, axis=0), atol=1e-6)
    assert 0 < want[0][0] < 0.8
    with pytest.raises(Exception, match="residual_filter"):
        OmniConfig(residual_filter=-1.0)
