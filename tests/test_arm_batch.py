"""Batched RA605 contact envs (irobotics/envs/arm/batch.py), the mismatch protocol and the analytic_best loop."""

import numpy as np
import pytest

from irobotics.envs.arm import mismatch
from irobotics.envs.arm.batch import ArmBatch, make_vec_env
from irobotics.envs.arm.config import ArmForceConfig, ArmSurfaceConfig
from irobotics.envs.arm.envs import ArmForceRegulationEnv, ArmSurfaceTrackingEnv
from irobotics.errors import ConfigError

SHORT_FORCE = dict(press_time=0.8, hold_before=0.5, hold_after=0.3, steady_window=0.3)
SHORT_SURF = dict(press_time=1.2, settle_time=0.1, period=0.3, laps=1, tare_time=0.15)


@pytest.mark.slow
@pytest.mark.parametrize("env_cls, cfg_cls, kw", [(ArmForceRegulationEnv, ArmForceConfig, SHORT_FORCE),
                                                  (ArmSurfaceTrackingEnv, ArmSurfaceConfig, SHORT_SURF)])
@pytest.mark.parametrize("base", ["paper", "analytic_best"])
def test_batch_equals_n_single_envs_step_for_step(env_cls, cfg_cls, kw, base):
    # paper: the residual on x_d; analytic_best: on the impedance force reference, low-passed, with in-plane authority
    res = {} if base == "paper" else dict(residual_on="force_ref", residual_force_N=3.0, residual_force_xy_N=0.5, residual_tau=0.05)
    cfg = cfg_cls(base=base, observe_controller=True, reward_mode="tracking", reward_effort=0.01, **kw, **res)
    conds = mismatch.conditions_from_seeds(cfg, range(3))
    batch = ArmBatch(cfg, 3)
    ob = batch.reset(conds)
    envs = [env_cls(cfg) for _ in conds]
    os_ = np.array([e.reset(seed=0, options={"condition": c})[0] for e, c in zip(envs, conds)])
    np.testing.assert_allclose(ob, os_, atol=1e-9)
    rng = np.random.default_rng(0)
    done, pressed = False, 0.0
    key = "load_cell_N" if cfg_cls is ArmForceConfig else "surface_N"
    while not done:
        a = rng.uniform(-0.3, 0.3, (3, 3))
        ob, rb, done, info = batch.step(a)
        outs = [e.step(a[i]) for i, e in enumerate(envs)]
        np.testing.assert_allclose(ob, np.array([o[0] for o in outs]), atol=1e-7, rtol=1e-7)
        np.testing.assert_allclose(rb, [o[1] for o in outs], atol=1e-7, rtol=1e-7)
        assert all(o[3] == done for o in outs)
        np.testing.assert_allclose(info[key], [o[4][key] for o in outs], atol=1e-7)
        pressed = max(pressed, float(info[key].max()))
    assert pressed > 1.0  # the probe was in contact


@pytest.mark.slow
def test_batch_equals_single_envs_with_the_plane_feedforward_and_the_held_goal():
    cfg = ArmSurfaceConfig(base="analytic_best", observe_controller=True, fl_plane=True, fl_plane_window=5, fl_adapt=False,
                           fl_goal_hold=True, fl_integrate_press=False,
                           **(SHORT_SURF | dict(press_time=2.0, settle_time=0.2, period=1.0)))
    conds = mismatch.conditions_from_seeds(cfg, range(2))
    batch = ArmBatch(cfg, 2)
    ob = batch.reset(conds)
    envs = [ArmSurfaceTrackingEnv(cfg) for _ in conds]
    np.testing.assert_allclose(ob, [e.reset(seed=0, options={"condition": c})[0] for e, c in zip(envs, conds)], atol=1e-9)
    done, ff = False, 0.0
    while not done:
        ob, rb, done, _ = batch.step(np.zeros((2, 3)))
        outs = [e.step(np.zeros(3)) for e in envs]
        np.testing.assert_allclose(ob, [o[0] for o in outs], atol=1e-7, rtol=1e-7)
        np.testing.assert_allclose(rb, [o[1] for o in outs], atol=1e-7, rtol=1e-7)
        np.testing.assert_allclose(batch.layer.plane_ff, [e.layer.plane_ff[0] for e in envs], atol=1e-12)
        np.testing.assert_allclose(batch.layer.goal_corr, [e.layer.goal_corr[0] for e in envs], atol=1e-12)
        np.testing.assert_allclose(batch.layer.loop.integral, [e.layer.loop.integral[0] for e in envs], atol=1e-9)
        if batch.t < batch.t_press_end:
            np.testing.assert_array_equal(batch.layer.loop.integral, 0.0)  # conditional integration: none in the press
        ff = max(ff, float(np.abs(batch.layer.plane_ff).max()))
    assert ff > 1e-5  # the feed-forward acted
    assert batch.layer.loop.held is not None and np.all(batch.layer.goal_corr != 0.0)  # the goal was held, and moved


@pytest.mark.slow
def test_plane_feedforward_finds_the_tilt_and_cuts_the_force_error():
    # one soft and one stiff dev condition, the full circle: the slope within 10 % of the true gradient, less error
    from dataclasses import replace

    from irobotics.envs.arm.rollout import rollout

    cfg = ArmSurfaceConfig(base="analytic_best", fl_kp=0.3, fl_ki=1.0, fl_adapt=False, fl_tangential=0.3, fl_plane=True)
    conds = mismatch.conditions_from_seeds(cfg, [500004, 500007])
    assert conds[0].stiffness < 2000 < 15000 < conds[1].stiffness
    b = ArmBatch(cfg, 2, shadow=False)
    with_plane = rollout(cfg, conds, batch=b)
    g_true = np.array([[-np.tan(c.tilt[1]), np.tan(c.tilt[0])] for c in conds])  # platen tilted about x, then y
    err = np.linalg.norm(b.layer.plane.slope - g_true, axis=1) / np.linalg.norm(g_true, axis=1)
    assert np.all(err < 0.1), err
    without = rollout(replace(cfg, fl_plane=False), conds)
    assert np.all(with_plane["force_rmse_N"] < 0.9 * without["force_rmse_N"]), (with_plane, without)


@pytest.mark.slow
def test_held_goal_depth_removes_the_soft_contacts_offset():
    # two soft dev conditions: the press-end stiffness estimate within 15 %, the goal frozen from then on, the force
    # RMSE over the circle at least 40 % lower than with the nominal goal depth
    from dataclasses import replace

    from irobotics.envs.arm.rollout import rollout

    cfg = ArmSurfaceConfig(base="analytic_best", fl_kp=0.3, fl_ki=0.6, fl_adapt=False, fl_tangential=0.3, fl_plane=True,
                           fl_goal_hold=True)
    conds = mismatch.conditions_from_seeds(cfg, [500004, 500005])
    K_true = np.array([c.stiffness for c in conds])
    assert np.all(K_true < 2000)
    b = ArmBatch(cfg, 2, shadow=False)
    held = rollout(cfg, conds, batch=b)
    K_held, x_e_held = b.layer.loop.held
    assert np.all(np.abs(K_held / K_true - 1.0) < 0.15), K_held
    loop = b.layer.loop
    expected = (x_e_held - loop.f_d * (loop.c_f + 1 / K_held)) - (loop.z_nom - loop.f_d * (loop.c_f + 1 / loop.K_nom))
    np.testing.assert_allclose(b.layer.goal_corr, expected, atol=1e-12)  # what the circle used: the press-end values
    assert not np.allclose(loop.rls.K, K_held)  # while the live estimate moved on
    nominal = rollout(replace(cfg, fl_goal_hold=False), conds)
    assert np.all(held["force_rmse_N"] < 0.6 * nominal["force_rmse_N"]), (held, nominal)


@pytest.mark.slow
def test_integrating_from_the_press_end_removes_the_windup_offset():
    # the nominal contact (no mismatch) with the held goal: integrated through the press, the loop's integrator winds
    # up on the press transient and the force sits well below f_d through the window; integrating from the press end
    # on, the same gains bring the measured and the true force to within 0.05 N of f_d over the last second
    from dataclasses import replace

    cfg = ArmForceConfig(base="analytic_best", fl_kp=1.0, fl_ki=20.0, fl_adapt=False, fl_goal_hold=True,
                         fl_integrate_press=False)
    cond = [mismatch.nominal(cfg)]

    def last_second(c):
        b = ArmBatch(c, 1, shadow=False)
        b.reset(cond)
        done, true, meas, t = False, [], [], []
        while not done:
            _, _, done, _ = b.step(np.zeros((1, 3)))
            true.append(b.contact_force()[0])
            meas.append(-b.layer.f_meas[0, 2])
            t.append(b.t)
        w = np.array(t) > t[-1] - 1.0
        return np.mean(np.array(true)[w]) - c.target_force, np.mean(np.array(meas)[w]) - c.target_force

    true_off, meas_off = last_second(cfg)
    assert abs(true_off) < 0.05 and abs(meas_off) < 0.05, (true_off, meas_off)
    wound_true, _ = last_second(replace(cfg, fl_integrate_press=True))
    assert wound_true < -0.1, wound_true


@pytest.mark.slow
def test_batch_equals_single_envs_with_the_deficit_feedforward():
    # a gate open over the whole stiffness range, the shield on: the deficit force of each single env equals the batch's
    gate = dict(residual_gate_K=[30000.0, 40000.0], residual_shield_N=[0.1, 0.3])
    cfg = ArmForceConfig(base="analytic_best", observe_controller=True, residual_on="force_ref", fl_kp=0.6, fl_ki=160.0,
                         fl_adapt=False, fl_goal_hold=True, fl_integrate_press=False, fl_deficit_ff=True, **gate,
                         **(SHORT_FORCE | dict(press_time=1.5)))
    conds = mismatch.conditions_from_seeds(cfg, range(2))
    batch = ArmBatch(cfg, 2)
    batch.reset(conds)
    envs = [ArmForceRegulationEnv(cfg) for _ in conds]
    for e, c in zip(envs, conds):
        e.reset(seed=0, options={"condition": c})
    done, ff = False, 0.0
    rng = np.random.default_rng(1)
    while not done:
        a = rng.uniform(-0.2, 0.2, (2, 3))
        ob, rb, done, _ = batch.step(a)
        outs = [e.step(a[i]) for i, e in enumerate(envs)]
        np.testing.assert_allclose(ob, [o[0] for o in outs], atol=1e-7, rtol=1e-7)
        np.testing.assert_allclose(rb, [o[1] for o in outs], atol=1e-7, rtol=1e-7)
        np.testing.assert_allclose(batch.layer.ff, [e.layer.ff[0] for e in envs], atol=1e-9)
        ff = max(ff, float(np.abs(batch.layer.ff).max()))
    assert ff > 0.05  # it acted


@pytest.mark.slow
def test_deficit_feedforward_speeds_the_soft_contacts_settling_and_leaves_the_gated_ones():
    # analytic_best with the experiment's guards (gains before the re-search) on a soft dev condition (1.1 kN/m) and a stiff
    # one (19.8 kN/m) beyond the gate: the soft one's force RMSE at least 25 % lower with the deficit fed forward; the
    # stiff one's unchanged to the last bit
    from dataclasses import replace

    from irobotics.envs.arm.rollout import rollout

    cfg = ArmForceConfig(base="analytic_best", residual_on="force_ref", fl_kp=0.6, fl_ki=160.0, fl_adapt=False,
                         fl_goal_hold=True, fl_integrate_press=False, fl_deficit_ff=True, residual_gate_K=[2000.0, 3000.0],
                         residual_gate_open_s=0.25, residual_gate_hold=True, residual_gate_window=10,
                         residual_shield_N=[0.1, 0.3])
    conds = mismatch.conditions_from_seeds(cfg, [500005, 500007])
    assert conds[0].stiffness < 2000 and conds[1].stiffness > 15000
    b = ArmBatch(cfg, 2, shadow=False)
    on = rollout(cfg, conds, batch=b)
    assert b.layer.ff[0] != 0.0 and b.layer.ff[1] == 0.0
    off = rollout(replace(cfg, fl_deficit_ff=False), conds)
    assert on["force_rmse_N"][0] < 0.75 * off["force_rmse_N"][0], (on, off)
    assert on["force_rmse_N"][1] == off["force_rmse_N"][1]


def test_mismatch_sampler_is_seeded_and_respects_its_ranges():
    cfg = ArmForceConfig()
    a = mismatch.conditions_from_seeds(cfg, range(200))
    assert a == mismatch.conditions_from_seeds(cfg, range(200))
    assert a[0] != a[1]
    K = np.array([c.stiffness for c in a])
    assert K.min() >= 1000 and K.max() <= 20000 and K.max() / K.min() > 10  # over a decade
    assert np.median(K) < 6000  # log-uniform, not uniform
    d = np.array([c.damping for c in a]) / cfg.cell_damping
    assert d.min() >= 0.25 - 1e-12 and d.max() <= 2.0 + 1e-12
    tilt = np.array([np.hypot(*c.tilt) for c in a])
    assert tilt.max() <= np.radians(3.0) + 1e-12
    for name, lo, hi in [("offset", -3e-3, 3e-3), ("friction", 0, 0.3), ("payload", 0, 0.3), ("ft_noise", 0, 0.3)]:
        v = np.array([getattr(c, name) for c in a])
        assert v.min() >= lo and v.max() <= hi and v.max() - v.min() > 0.8 * (hi - lo), name
    bias = np.array([c.ft_bias for c in a])
    assert np.abs(bias).max() <= 1.0
    jf = np.array([c.joint_friction for c in a])
    assert jf.min() >= 0.5 and jf.max() <= 2.0


def test_condition_is_applied_to_the_model_and_nominal_restores_it():
    cfg = ArmForceConfig(**SHORT_FORCE)
    env = ArmForceRegulationEnv(cfg)
    env.reset(seed=0)
    before = (env.model.jnt_stiffness.copy(), env.model.body_pos.copy(), env.model.body_quat.copy(), env.model.body_mass.copy(),
              env.model.dof_frictionloss.copy(), env.model.qpos_spring.copy())
    cond = mismatch.Condition(stiffness=12000.0, damping=77.0, tilt=(0.02, -0.01), offset=0.002, friction=0.2, payload=0.25,
                              joint_friction=(2.0,) * 6)
    env.reset(options={"condition": cond})
    h = env._handles
    assert env.model.jnt_stiffness[h.platen_joint] == 12000.0
    assert env.model.dof_damping[h.platen_dof] == 77.0
    assert env.model.body_mass[h.tool_body] == pytest.approx(h.tool_mass0 + 0.25)
    assert env.model.geom_condim[h.tip_geom] == 3
    np.testing.assert_allclose(env.model.dof_frictionloss[:6], 2 * before[4][:6])
    # the unloaded platen top (centre) is offset by 2 mm and tilted; the spring holds it there at rest
    import mujoco

    mujoco.mj_forward(env.model, env.data)
    top = env.data.xpos[h.platen_body] + env.data.xmat[h.platen_body].reshape(3, 3) @ [0, 0, env.model.geom_size[h.platen_geom][2]]
    np.testing.assert_allclose(top, np.array(cfg.cell_position) + [0, 0, 0.002], atol=1e-9)
    env.reset(seed=0)  # nominal again
    after = (env.model.jnt_stiffness, env.model.body_pos, env.model.body_quat, env.model.body_mass, env.model.dof_frictionloss,
             env.model.qpos_spring)
    for x, y in zip(before, after):
        np.testing.assert_allclose(x, y, atol=1e-15)
    with pytest.raises(ValueError, match="condition"):
        env.reset(options={"condition": {"stiffness": 1.0}})


def test_nominal_condition_reproduces_the_paper_env():
    """The nominal condition applied to the model changes nothing: the first steps match a fresh model's."""
    cfg = ArmForceConfig(**SHORT_FORCE)
    env = ArmForceRegulationEnv(cfg)
    o1 = env.reset(seed=0)[0]
    env.reset(options={"condition": mismatch.conditions_from_seeds(cfg, [7])[0]})
    for _ in range(5):
        env.step(np.zeros(3))
    o2 = env.reset(seed=0)[0]
    np.testing.assert_array_equal(o1, o2)


def test_batch_rejects_bad_actions_and_conditions():
    from irobotics.envs.conventions import EpisodeOver

    b = ArmBatch(ArmForceConfig(**SHORT_FORCE), 2)
    with pytest.raises(EpisodeOver, match="reset"):
        b.step(np.zeros((2, 3)))
    b.reset()
    for bad, match in [(np.full((2, 3), 1.5), "outside"), (np.zeros((2, 4)), "shape"), (np.full((2, 3), np.nan), "NaN")]:
        with pytest.raises(ValueError, match=match):
            b.step(bad)
    with pytest.raises(ValueError, match="conditions"):
        b.reset([mismatch.nominal(b.config)])
    with pytest.raises(TypeError, match="config"):
        ArmBatch(object(), 2)


@pytest.mark.parametrize("field, value", [("base", "pid"), ("fl_ki", -1.0), ("mm_stiffness", [5.0, 1.0]), ("mm_offset_mm", 9.0),
                                          ("reward_mode", "x"), ("fl_tangential", 2.0), ("residual_on", "x_r"),
                                          ("residual_force_N", -1.0), ("residual_tau", -0.1), ("reward_relative", 1),
                                          ("residual_gate_K", [5000.0]), ("residual_gate_K", [8000.0, 2000.0]),
                                          ("residual_gate_K", [0.0, 2000.0]), ("residual_gate_K", [2000.0, 8000.0]),
                                          ("residual_shield_N", [0.3]), ("residual_shield_N", [0.3, 0.1]),
                                          ("residual_shield_N", [-0.1, 0.3]), ("residual_shield_N", [0.1, 0.3]),
                                          ("residual_gate_open_s", -0.1), ("residual_gate_open_s", 0.25),
                                          ("residual_gate_hold", True), ("residual_gate_hold", 1),
                                          ("residual_gate_window", 10), ("residual_gate_window", 0),
                                          ("residual_gate_window", 2.5), ("residual_gate_window", True),
                                          ("fl_plane", True), ("fl_plane", 1), ("fl_plane_forget", 0.0),
                                          ("fl_plane_window", 0), ("fl_plane_window", 2.5), ("fl_goal_hold", True),
                                          ("fl_goal_hold", 1), ("fl_integrate_press", 0), ("fl_deficit_ff", 1)])
def test_bad_contact_config_names_the_field(field, value):
    with pytest.raises(ConfigError, match=f"env.{field}"):
        ArmForceConfig(**{field: value})


def test_vec_env_passes_sb3_checks_and_redraws_conditions():
    from stable_baselines3.common.vec_env import VecEnv

    cfg = ArmForceConfig(mismatch=True, observe_controller=True, **SHORT_FORCE)
    venv = make_vec_env(cfg, 2, seed=3)
    assert isinstance(venv, VecEnv)
    obs = venv.reset()
    assert obs.shape == (2, 26) and obs.dtype == np.float32
    first = list(venv.batch.conditions)
    done = np.zeros(2, bool)
    while not done.all():
        obs, rew, done, infos = venv.step(np.zeros((2, 3)))
    assert "terminal_observation" in infos[0]
    assert venv.batch.conditions != first


@pytest.mark.parametrize("env_cls, kw", [(ArmForceRegulationEnv, SHORT_FORCE), (ArmSurfaceTrackingEnv, SHORT_SURF)])
def test_mismatch_envs_pass_the_checkers(env_cls, kw):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = env_cls(base="analytic_best", mismatch=True, observe_controller=True, reward_mode="tracking", **kw)
    check_env(env, skip_render_check=True)
    sb3_check_env(env, warn=True)
    assert env.observation_space.shape == (26,)
    assert env_cls(observe_controller=True, residual_on="force_ref", **kw).observation_space.shape == (33,)
    env.reset(seed=5)
    c1 = env.condition
    env.reset(seed=5)
    assert env.condition == c1  # the drawn condition follows the reset seed
    env.reset(seed=6)
    assert env.condition != c1
