"""Fuzzy SMC (eqs. 27-30): the law by hand, reaching the surface in finite time, and the paper's claim."""

import numpy as np
import pytest

from irobotics.control.omni.smc import FuzzySMC
from irobotics.envs.omni import metrics as M
from irobotics.envs.omni.config import OmniConfig
from irobotics.envs.omni.scenarios import eval_conditions
from irobotics.envs.omni.sim import rollout
from irobotics.robots.omni.plant import PlantParams


def test_control_law_by_hand():
    cfg = OmniConfig(smc_K=[2.0, 2.0, 2.0], smc_eta=1.0, smc_boundary=0.1)
    smc = FuzzySMC.from_config(cfg)
    assert smc.boundary == 0.1
    a1, a2, a3 = PlantParams().coefficients()
    S = np.zeros((1, 9))
    S[0, 3:6] = [0.3, 0.1, 0.5]
    S[0, 6:9] = [0.1, 0.0, -0.02]
    ref = eval_conditions(cfg, "regulation", [0], nominal_only=True).ref  # r = (0.5, 0.5, 0.5), r_dot = 0
    # e_dot = y - r = (-0.2, -0.4, 0); s = e_dot + 2 z = (0, -0.4, -0.04); sat(s / 0.1) = (0, -1, -0.4)
    Ax = [a1 * 0.3 - a2 * 0.5 * 0.1, a2 * 0.5 * 0.3 + a1 * 0.1, a3 * 0.5]
    expected = [-Ax[0] + 0.4 - 0.0, -Ax[1] + 0.8 + 1.0, -Ax[2] - 0.0 + 0.4]
    np.testing.assert_allclose(smc(S, 0.0, ref)[0], expected, atol=1e-12)
    np.testing.assert_allclose(smc.surface(S, 0.0, ref)[0], [0.0, -0.4, -0.04], atol=1e-12)


def test_reaches_the_boundary_layer_in_finite_time_under_a_bounded_disturbance():
    cfg = OmniConfig(smc_eta=1.0, smc_boundary=0.05, dt=0.005, decimation=10)
    cond = eval_conditions(cfg, "regulation", [0], nominal_only=True)
    cond.dist.step[0], cond.dist.t_step[0] = [0.5, -0.5, 0.5], 0.0  # |d| = 0.5 < eta
    tr = rollout(cfg, cond, "smc")
    s, t = tr["s"][:, 0], tr["t"]
    s0 = np.abs(s[0])  # (0.3, 0.3, 0.4)
    t_reach = s0 / (cfg.smc_eta - 0.5)  # |s|_dot <= -(eta - |d|) outside the layer
    for k in range(3):
        inside = np.abs(s[:, k]) <= cfg.smc_boundary + 1e-9
        first = t[np.argmax(inside)]
        assert inside.any() and first <= t_reach[k] + cfg.dt
        assert inside[t >= first].all()  # and stays there
    # inside the layer s_dot = -eta s / Phi + d  ->  s = Phi d / eta
    np.testing.assert_allclose(s[-1], cfg.smc_boundary * np.array([0.5, -0.5, 0.5]) / cfg.smc_eta, atol=1e-4)


def test_nominal_regulation_converges_and_smc_beats_pdc_in_both_scenarios():
    cfg = OmniConfig(alpha_tol=0.02)
    out = {}
    for sc, seeds in (("regulation", [0]), ("tracking", [0, 1])):
        cond = eval_conditions(cfg, sc, seeds, nominal_only=True)
        for base in ("pdc", "smc"):
            tr = rollout(cfg, cond, base)
            out[(sc, base)] = M.ise(tr["r"] - tr["v"], cfg.dt)
            if sc == "regulation" and base == "smc":
                assert np.abs(tr["r"][-1] - tr["v"][-1]).max() < 1e-4
    for sc in ("regulation", "tracking"):
        assert np.all(out[(sc, "smc")] < out[(sc, "pdc")]), sc  # the paper's claim (Section V, Fig. 13)


def test_metrics_against_hand_values():
    dt = 0.1
    e = np.zeros((5, 1, 3))
    e[:, 0, 0] = [1.0, 0.5, 0.0, 0.0, 0.0]
    assert M.ise(e, dt)[0] == pytest.approx((1 + 0.25) * 0.1)
    u = np.zeros((4, 1, 3))
    u[:, 0, 1] = [0.0, 1.0, -1.0, -1.0]
    assert M.chattering(u)[0] == pytest.approx(3.0)
    assert M.control_energy(u, dt)[0] == pytest.approx(0.3)
    assert M.settling_time(e, dt)[0] == pytest.approx(0.2)  # last sample outside 2 % of |e(0)| is k = 1
    e2 = e.copy()
    e2[-1, 0, 0] = 0.5
    assert np.isnan(M.settling_time(e2, dt)[0])
