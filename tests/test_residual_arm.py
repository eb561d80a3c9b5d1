"""The RA605 learned residual: zero residual = analytic_best exactly (on x_d and on the force reference), bounds,
checkpoint round trip, bad input."""

from dataclasses import asdict, replace

import numpy as np
import pytest
import torch

from irobotics.agents.residual.arm import KIND, ArmResidualPolicy, build_arm_actor
from irobotics.envs.arm import mismatch
from irobotics.envs.arm.batch import ArmBatch
from irobotics.envs.arm.config import ArmForceConfig
from irobotics.envs.arm.rollout import rollout

CFG = ArmForceConfig(base="analytic_best", observe_controller=True, reward_mode="tracking", press_time=0.8, hold_before=0.5,
                     hold_after=0.4, steady_window=0.4, action_scale=0.0005)
# the published interface: a low-passed force on the impedance force reference
CFG_F = replace(CFG, residual_on="force_ref", residual_force_N=3.0, residual_force_xy_N=0.5, residual_tau=0.2)
OBS = ArmBatch.obs_dim_of(CFG)


def _policy(zero: bool, seed: int = 0, cfg=CFG) -> ArmResidualPolicy:
    torch.manual_seed(seed)
    actor = build_arm_actor([16, 16], ArmBatch.obs_dim_of(cfg))
    if zero:  # mean head at zero: the deterministic action tanh(0) = 0
        with torch.no_grad():
            actor.mu.weight.zero_()
            actor.mu.bias.zero_()
    return ArmResidualPolicy(actor, "residual", {"agent": {"net_arch": [16, 16]}, "env": asdict(cfg), "obs_dim": ArmBatch.obs_dim_of(cfg)})


def _save(tmp_path, pol, cfg=CFG):
    from irobotics.checkpoint import save_checkpoint

    config = {"experiment": "t", "seed": 0, "env": asdict(cfg), "agent": {"net_arch": [16, 16]}, "obs_dim": ArmBatch.obs_dim_of(cfg)}
    return save_checkpoint(tmp_path / "ck", pol.state_dict("residual"), config, kind=KIND, experiment="t", step=1)


@pytest.mark.slow  # 11 s each on 2 cores; the fast set keeps the same check with the gate (and the shield)
@pytest.mark.parametrize("cfg", [CFG, CFG_F], ids=["x_d", "force_ref"])
def test_zero_residual_reproduces_analytic_best_exactly(tmp_path, cfg):
    import irobotics

    pol = irobotics.load_checkpoint(_save(tmp_path, _policy(zero=True, cfg=cfg), cfg))
    conds = mismatch.conditions_from_seeds(cfg, range(2))
    a = rollout(replace(cfg, residual_on="x_d"), conds, policy=None, record=True)  # analytic_best without any residual
    b = rollout(cfg, conds, policy=pol.act, record=True)
    np.testing.assert_array_equal(a["force"], b["force"])
    assert a["force"].max() > 1.0  # contact was made
    c = rollout(cfg, conds, policy=_policy(zero=False, seed=1, cfg=cfg).act, record=True)
    assert np.abs(c["force"] - a["force"]).max() > 0.01  # a non-zero residual does act


def test_residual_moves_x_d_by_exactly_its_bound():
    conds = mismatch.conditions_from_seeds(CFG, [0])
    outs = []
    for a in (np.zeros((1, 3)), np.ones((1, 3))):
        b = ArmBatch(CFG, 1)
        b.reset(conds)
        x_r, s, _ = b._ref(b.t)
        outs.append(b._tick(x_r, s, a).copy())
    np.testing.assert_allclose(outs[1] - outs[0], CFG.action_scale, atol=1e-15)


@pytest.mark.slow
def test_force_residual_is_bounded_low_passed_and_reaches_its_bound():
    b = ArmBatch(CFG_F, 1)
    b.reset(mismatch.conditions_from_seeds(CFG_F, [0]))
    alpha = 1.0 - np.exp(-CFG_F.dt / CFG_F.residual_tau)
    for k in range(1, 2001):
        off_x, off_f = b.layer.residual(np.ones((1, 3)))
        if k in (1, 200):  # first-order low pass: 1 - (1 - alpha)^k of the bound
            np.testing.assert_allclose(off_f[0], (1 - (1 - alpha) ** k) * np.array([0.5, 0.5, 3.0]), rtol=1e-12)
    np.testing.assert_array_equal(off_x, 0.0)  # nothing on x_d
    np.testing.assert_allclose(off_f[0], [0.5, 0.5, 3.0], rtol=1e-4)  # 10 time constants: at the bound, never beyond
    assert np.all(off_f[0] <= [0.5, 0.5, 3.0])
    # the normal residual presses harder: +z raises the contact force (two arms on one condition, residual 0 and +1)
    cfg = replace(CFG_F, press_time=3.0, hold_after=3.0, steady_window=1.0)  # long enough to settle in contact
    cond = mismatch.conditions_from_seeds(cfg, [0])[0]
    r = rollout(cfg, [cond, cond], policy=lambda o: np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]]), record=True)
    late = r["t"] > r["t"][-1] - 1.0
    assert r["force"][late, 0].mean() > 5.0  # in contact
    assert r["force"][late, 1].mean() > r["force"][late, 0].mean() + 1.0


def test_checkpoint_round_trip_and_bad_observations(tmp_path):
    import irobotics

    pol = _policy(zero=False, seed=3)
    loaded = irobotics.load_checkpoint(_save(tmp_path, pol))
    assert isinstance(loaded, ArmResidualPolicy) and loaded.kind == KIND
    obs = np.random.default_rng(0).normal(size=(5, OBS)).astype(np.float32)
    np.testing.assert_array_equal(pol.act(obs), loaded.act(obs))
    out = loaded.act(obs * 100)
    assert np.all(np.abs(out) <= 1.0)
    assert loaded.act(obs[0]).shape == (3,)
    for bad, match in [(np.zeros(20), "shape"), (np.full(OBS, np.nan), "NaN")]:
        with pytest.raises(ValueError, match=match):
            loaded.act(bad)


def test_checkpoint_without_weights_is_refused(tmp_path):
    import irobotics
    from irobotics.checkpoint import save_checkpoint
    from irobotics.errors import CheckpointError

    path = save_checkpoint(tmp_path / "ck", {"other.w": torch.zeros(2)}, {"agent": {"net_arch": [16, 16]}, "env": asdict(CFG),
                                                                          "obs_dim": OBS}, kind=KIND, experiment="t", step=1)
    with pytest.raises((CheckpointError, ValueError), match="residual"):
        irobotics.load_checkpoint(path)


def test_eval_refuses_a_residual_trained_for_another_interface(tmp_path):
    from irobotics.errors import CheckpointError
    from irobotics.tasks import arm

    class Cfg:  # the minimal RunConfig surface _load_residual reads
        env = replace(CFG, fl_ki=CFG.fl_ki + 1.0)
        eval = type("E", (), {"checkpoint_kind": KIND})()
        experiment = "t"

    path = _save(tmp_path, _policy(zero=True))
    with pytest.raises(CheckpointError, match="fl_ki"):
        arm._load_residual(Cfg, path)


@pytest.mark.slow
def test_tiny_training_improves_on_its_untrained_start(one_torch_thread):
    """An unmodelled 0.3 kg payload under the paper's controller leaves a steady force error of ~2 N; the residual
    learns the x_d offset that removes most of it."""
    from irobotics.agents.residual.arm import train_sac_arm
    from irobotics.agents.residual.config import SACResidualConfig

    fixed = dict(mm_stiffness=[5000.0, 5000.0], mm_damping=[1.0, 1.0], mm_tilt_deg=0.0, mm_offset_mm=0.0, mm_friction=[0.0, 0.0],
                 mm_payload_kg=[0.3, 0.3], mm_ft_bias_N=0.0, mm_ft_noise_N=[0.0, 0.0], mm_joint_friction=[1.0, 1.0])
    env = replace(CFG, base="paper", m_d=5.0, b_d=150.0, k_d=2000.0, action_scale=0.002, press_time=0.6, hold_after=0.6, steady_window=0.5,
                  reward_effort=0.0, mismatch=True, **fixed)  # a light, stiff impedance: short press, x_d offsets matter
    agent = SACResidualConfig(total_timesteps=3000, num_envs=4, learning_starts=300, batch_size=128, gradient_steps=2, lr=1e-3, ent_coef="0.005",
                              net_arch=[32, 32], buffer_size=5000, train_rl_only=False, save_every=100_000, time_limit_min=5)

    def score(pol):
        cond = mismatch.conditions_from_seeds(env, [0])[0]
        return float(rollout(env, [cond, cond], policy=pol.act)["force_rmse_N"].mean())

    torch.manual_seed(0)
    untrained = ArmResidualPolicy(build_arm_actor([32, 32], OBS), "residual")
    pol, summary = train_sac_arm(env, agent, seed=0, progress=False)
    assert summary["timesteps"] >= 3000
    before, after = score(untrained), score(pol)
    assert before > 1.5  # the payload leaves a clear force error
    assert after < 0.7 * before, (before, after)


@pytest.mark.parametrize("config", ["train", "eval"])
@pytest.mark.parametrize("experiment", ["arm_residual_force", "arm_residual_surface"])
def test_residual_experiments_compose(config, experiment):
    from hydra import compose, initialize_config_dir

    from irobotics.agents.residual.config import SACResidualConfig
    from irobotics.config import validate
    from irobotics.schemas import register_all

    from .conftest import ROOT

    register_all()
    with initialize_config_dir(str(ROOT / "configs"), version_base="1.3"):
        cfg = validate(compose(config_name=config, overrides=[f"experiment={experiment}"]))
    assert cfg.task == "arm" and isinstance(cfg.agent, SACResidualConfig)
    assert cfg.env.base == "analytic_best" and cfg.env.observe_controller and cfg.eval.checkpoint_kind == KIND
    assert cfg.eval.base_seed() >= 1_000_000  # held out: training and the gain search use seeds below


# the relative reward (env.reward_relative) and the stiffness gate (env.residual_gate_K) on the force-reference residual
CFG_R = replace(CFG_F, reward_relative=True, reward_effort=0.01, residual_gate_K=[2000.0, 8000.0])


@pytest.mark.slow
def test_zero_residual_with_the_gate_reproduces_analytic_best_exactly():
    conds = mismatch.conditions_from_seeds(CFG_R, range(2))
    a = rollout(replace(CFG, residual_on="x_d"), conds, policy=None, record=True)
    b = rollout(CFG_R, conds, policy=lambda o: np.zeros((len(o), 3)), record=True)
    np.testing.assert_array_equal(a["force"], b["force"])


@pytest.mark.slow  # 37 s on 2 cores
def test_relative_reward_batch_equals_single_envs_and_doing_nothing_scores_zero():
    from irobotics.envs.arm.envs import ArmForceRegulationEnv

    conds = mismatch.conditions_from_seeds(CFG_R, [1, 3])  # two whose IK holds in this short press (the single env raises)
    for action in ("random", "zero"):
        batch, absolute = ArmBatch(CFG_R, 2), ArmBatch(replace(CFG_R, reward_relative=False), 2)
        shadow = ArmBatch(replace(CFG_R, reward_relative=False), 2)  # what the relative reward subtracts
        ob = batch.reset(conds)
        absolute.reset(conds)
        shadow.reset(conds)
        envs = [ArmForceRegulationEnv(CFG_R) for _ in conds]
        os_ = np.array([e.reset(seed=0, options={"condition": c})[0] for e, c in zip(envs, conds)])
        np.testing.assert_allclose(ob, os_, atol=1e-9)
        rng = np.random.default_rng(0)
        done, total = False, np.zeros(2)
        while not done:
            a = np.zeros((2, 3))
            if action == "random":  # in-plane jitter and a normal residual that presses up to 2.4 N less
                a[:, :2], a[:, 2] = rng.uniform(-0.3, 0.3, (2, 2)), -0.8
            ob, rb, done, _ = batch.step(a)
            ra, rs = absolute.step(a)[1], shadow.step(np.zeros((2, 3)))[1]
            outs = [e.step(a[i]) for i, e in enumerate(envs)]
            np.testing.assert_allclose(ob, np.array([o[0] for o in outs]), atol=1e-7, rtol=1e-7)
            np.testing.assert_allclose(rb, [o[1] for o in outs], atol=1e-7, rtol=1e-7)
            np.testing.assert_allclose(rb, ra - rs, atol=1e-12)
            if action == "zero":
                np.testing.assert_array_equal(rb, 0.0)  # analytic_best alone scores exactly 0
            total += rb
        if action == "random":
            assert np.all(total > 1.0), total  # the 0.8 s press overshoots by far: pressing less scores above analytic_best


def test_gate_scales_the_residual_force_by_the_stiffness_estimate():
    b = ArmBatch(CFG_R, 3)
    b.reset(mismatch.conditions_from_seeds(CFG_R, range(3)))
    b.layer.loop.rls.samples[:] = 10_000  # the estimate is ready
    b.layer.loop.rls.theta[:, 1] = [1000.0, 4000.0, 20000.0]
    np.testing.assert_allclose(b.layer.authority(), [1.0, 0.5, 0.0], atol=1e-12)
    b.layer.res[:] = 0.0
    b.layer.a_res = 1.0
    _, off_f = b.layer.residual(np.ones((3, 3)))
    np.testing.assert_allclose(off_f[:, 2], [3.0, 1.5, 0.0], atol=1e-12)
    assert np.all(b.layer.res == 1.0)  # the observed low-passed action is the policy's, not the gated force


def test_gate_with_an_open_time_closes_at_once_and_reopens_over_that_time():
    # env.residual_gate_open_s: the gate reads a peak hold of log K that falls across the gate's width in T s
    cfg = replace(CFG_F, residual_gate_K=[2000.0, 8000.0], residual_gate_open_s=0.5)
    b = ArmBatch(cfg, 1)
    b.reset(mismatch.conditions_from_seeds(cfg, [0]))
    rls, layer = b.layer.loop.rls, b.layer
    layer.a_res = 1.0
    rls.samples[:] = 10_000

    def ticks(K, n):
        rls.theta[:, 1] = K
        for _ in range(n):
            _, f = layer.residual(np.ones((1, 3)))
        return f[0, 2] / 3.0

    assert ticks(8000.0, 1) == 0.0  # an estimate at K_zero closes it at once
    assert ticks(1000.0, 1) < 0.01  # a soft estimate does not open it at once
    np.testing.assert_allclose(ticks(1000.0, 249), 0.5, atol=1e-9)  # half the gate's width in half the open time
    np.testing.assert_allclose(ticks(1000.0, 250), 1.0, atol=1e-9)
    assert ticks(20000.0, 1) == 0.0  # a stiff estimate closes it again at once
    instant = ArmBatch(replace(cfg, residual_gate_open_s=0.0), 1)
    instant.reset(mismatch.conditions_from_seeds(cfg, [0]))
    instant.layer.loop.rls.samples[:], instant.layer.loop.rls.theta[:, 1], instant.layer.a_res = 10_000, 1000.0, 1.0
    assert instant.layer.residual(np.ones((1, 3)))[1][0, 2] == 3.0  # without an open time it follows the estimate


def test_gate_hold_keeps_the_press_end_estimate_through_the_hold():
    cfg = replace(CFG_F, residual_gate_K=[2000.0, 8000.0], residual_gate_hold=True)
    b = ArmBatch(cfg, 1)
    b.reset(mismatch.conditions_from_seeds(cfg, [0]))
    rls, layer = b.layer.loop.rls, b.layer
    layer.a_res, rls.samples[:] = 1.0, 10_000
    rls.theta[:, 1] = 4000.0
    layer.s = 0.5  # pressing: the gate follows the estimate
    assert layer.residual(np.ones((1, 3)))[1][0, 2] == pytest.approx(1.5)
    layer.s, rls.theta[:, 1] = 1.0, 20000.0  # the hold: the estimate drifts, the gate does not
    assert layer.residual(np.ones((1, 3)))[1][0, 2] == pytest.approx(1.5)
    follow = ArmBatch(replace(cfg, residual_gate_hold=False), 1)
    follow.reset(mismatch.conditions_from_seeds(cfg, [0]))
    follow.layer.a_res, follow.layer.loop.rls.samples[:], follow.layer.loop.rls.theta[:, 1] = 1.0, 10_000, 20000.0
    follow.layer.s = 1.0
    assert follow.layer.residual(np.ones((1, 3)))[1][0, 2] == 0.0


# the sign shield (env.residual_shield_N) on the normal residual force, beside the gate
CFG_S = replace(CFG_F, residual_gate_K=[2000.0, 8000.0], residual_shield_N=[0.1, 0.3])


def test_shield_scales_only_a_residual_that_pushes_away_from_the_reference():
    b = ArmBatch(CFG_S, 5)
    b.reset(mismatch.conditions_from_seeds(CFG_S, range(5)))
    b.layer.loop.rls.samples[:] = 10_000
    b.layer.loop.rls.theta[:, 1] = 1000.0  # full authority from the gate
    b.layer.a_res = 1.0
    # observed error f_ref - f: a 1 N deficit twice, inside e_full, 0.2 N of excess, 1 N of excess
    b.layer.e_filt[:] = [1.0, 1.0, 0.05, -0.2, -1.0]
    a = np.zeros((5, 3))
    a[:, 2] = [1.0, -1.0, -1.0, 1.0, -1.0]  # +z presses harder
    a[:, 0] = 1.0
    _, off_f = b.layer.residual(a)
    np.testing.assert_allclose(off_f[:, 2], [3.0, 0.0, -3.0, 1.5, -3.0], atol=1e-12)
    np.testing.assert_allclose(off_f[:, 0], 0.5, atol=1e-12)  # the in-plane residual is not shielded
    np.testing.assert_array_equal(b.layer.res, a)  # the observed low-passed action is the policy's


@pytest.mark.slow
def test_zero_residual_with_gate_and_shield_reproduces_analytic_best_exactly():
    conds = mismatch.conditions_from_seeds(CFG_S, range(2))
    a = rollout(replace(CFG, residual_on="x_d"), conds, policy=None, record=True)
    for cfg in (CFG_S, replace(CFG_S, residual_gate_open_s=0.25, residual_gate_hold=True)):
        b = rollout(cfg, conds, policy=lambda o: np.zeros((len(o), 3)), record=True)
        np.testing.assert_array_equal(a["force"], b["force"])


@pytest.mark.slow
def test_shield_keeps_a_policy_that_pulls_away_from_the_force_in_the_hold_close_to_analytic_best():
    # a residual that presses 3 N less once the press is over, on soft contacts (full gate authority): unshielded it
    # leaves a deficit of newtons; shielded it may pull only while the observed error is small
    cfg = ArmForceConfig(base="analytic_best", observe_controller=True, reward_mode="tracking", residual_on="force_ref",
                         residual_force_N=3.0, residual_tau=0.2, residual_gate_K=[30000.0, 40000.0], residual_shield_N=[0.1, 0.3])
    conds = [replace(c, stiffness=1500.0, offset=0.0, ft_noise=0.0) for c in mismatch.conditions_from_seeds(cfg, [1, 3])]
    s_col = ArmBatch.obs_dim_of(cfg) - 4  # the press progress (then the low-passed action)

    def pull(o):
        a = np.zeros((len(o), 3))
        a[:, 2] = np.where(o[:, s_col] >= 1.0, -1.0, 0.0)
        return a

    base = rollout(cfg, conds, policy=None)["force_rmse_N"]
    free = rollout(replace(cfg, residual_shield_N=[]), conds, policy=pull)["force_rmse_N"]
    shielded = rollout(cfg, conds, policy=pull)["force_rmse_N"]
    assert np.all(free > base + 1.0), (free, base)
    assert np.all(shielded < base + 0.05), (shielded, base)  # here the deficit alone keeps it shut


@pytest.mark.slow
def test_gate_window_reads_its_own_rls_on_window_means_and_leaves_the_loop_alone():
    # env.residual_gate_window = w: a second RLS, updated every w ticks with the w-tick means of force and height
    cfg = replace(CFG_F, residual_gate_K=[2000.0, 8000.0], residual_gate_window=10)
    conds = mismatch.conditions_from_seeds(cfg, [0])
    b, ref = ArmBatch(cfg, 1), ArmBatch(replace(cfg, residual_gate_window=1), 1)
    b.reset(conds)
    ref.reset(conds)
    assert ref.layer.gate_rls is None and b.layer.gate_rls.min_samples == 20  # 200 ticks of the loop's start
    fs, zs = [], []
    orig = b.layer.loop.update

    def spy(f_ref, fn, z, active, **kw):
        fs.append(fn.copy())
        zs.append(z.copy())
        return orig(f_ref, fn, z, active, **kw)

    b.layer.loop.update = spy
    done = False
    while not done:
        _, _, done, _ = b.step(np.zeros((1, 3)))
        ref.step(np.zeros((1, 3)))
    np.testing.assert_array_equal(b.layer.loop.rls.theta, ref.layer.loop.rls.theta)  # the loop is untouched
    from irobotics.control.arm.force_loop import StiffnessRLS

    lam = np.exp(-cfg.dt * 10 / cfg.fl_forget)
    oracle = StiffnessRLS(1, b.layer.loop.K_nom, b.layer.loop.z_nom, np.full(1, lam), min_samples=20)
    f, z = np.array(fs), np.array(zs)
    for k in range(0, len(f) - len(f) % 10, 10):
        oracle.update(z[k:k + 10].mean(0), f[k:k + 10].mean(0))
    np.testing.assert_allclose(b.layer.gate_rls.theta, oracle.theta, rtol=1e-12)
    assert np.all(b.layer.gate_K() == b.layer.gate_rls.K) and np.all(ref.layer.gate_K() == ref.layer.loop.rls.K)
    assert not np.allclose(b.layer.gate_K(), ref.layer.gate_K())


def test_training_env_drops_only_the_deployment_guards():
    from irobotics.tasks.arm import training_env

    deployed = replace(CFG_F, residual_gate_K=[2000.0, 3000.0], residual_gate_open_s=0.25, residual_gate_hold=True,
                       residual_gate_window=10, residual_shield_N=[0.1, 0.3])
    trained = training_env(deployed)
    assert trained.mismatch and trained.residual_shield_N == [] and trained.residual_gate_window == 1
    assert (trained.residual_gate_K, trained.residual_gate_open_s, trained.residual_gate_hold) == ([2000.0, 3000.0], 0.25, True)
    assert replace(trained, mismatch=deployed.mismatch, residual_shield_N=[0.1, 0.3], residual_gate_window=10) == deployed


def test_training_env_keeps_the_guards_that_the_deficit_feedforward_goes_through():
    from irobotics.tasks.arm import training_env

    deployed = replace(CFG_F, base="analytic_best", fl_adapt=False, fl_deficit_ff=True, residual_gate_K=[2000.0, 3000.0],
                       residual_gate_window=10, residual_shield_N=[0.1, 0.3])
    trained = training_env(deployed)
    assert trained.mismatch and replace(trained, mismatch=deployed.mismatch) == deployed
