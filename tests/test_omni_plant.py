"""Omni robot plant (eqs. 9-11) against hand computations and closed forms; memberships (eq. 3)."""

import math

import numpy as np
import pytest

from irobotics.control.omni.ts_fuzzy import check_memberships, memberships, vertices
from irobotics.robots.omni.plant import A_matrix, BatchPlant, Disturbance, PlantParams, SumOfSines, accel, check_finite, perturbed, rk4_step

# by hand from Table II: J = I_w + m r^2 = 0.02108 + 9.4 * 0.0245^2 = 0.02672235
A1_HAND = -5.983e-6 / 0.02672235  # -2.23895e-4
A2_HAND = 0.02108 / 0.02672235  # 0.788853
# 4 c L^2 = 7.58260e-7; 4 I_w L^2 + I_v r^2 = 2.671595e-3 + 6.752813e-3 = 9.424408e-3
A3_HAND = -7.58260e-7 / 9.424408e-3  # -8.04571e-5


def test_coefficients_of_table_ii_by_hand():
    a1, a2, a3 = PlantParams().coefficients()
    assert a1 == pytest.approx(-2.23895e-4, rel=1e-5) and a1 == pytest.approx(A1_HAND, rel=1e-9)
    assert a2 == pytest.approx(0.788853, rel=1e-6)
    assert a3 == pytest.approx(-8.04571e-5, rel=1e-5)


def test_open_loop_rhs_against_eq_11_by_hand():
    plant = BatchPlant.nominal(PlantParams(), 1)
    v = np.array([[0.3, -0.2, 0.5]])
    out = accel(plant, v, np.array([[1.0, 2.0, 3.0]]), np.zeros((1, 3)))[0]
    # x_dd = a1 0.3 - a2 0.5 (-0.2) + 1 ; y_dd = a2 0.5 0.3 + a1 (-0.2) + 2 ; phi_dd = a3 0.5 + 3
    assert out[0] == pytest.approx(-6.71685e-5 + 0.0788853 + 1.0, abs=1e-7)
    assert out[1] == pytest.approx(0.1183279 + 4.47790e-5 + 2.0, abs=1e-7)
    assert out[2] == pytest.approx(3.0 - 4.02286e-5, abs=1e-9)


def test_rk4_matches_the_closed_form_free_response():
    # exaggerated friction so that a1, a3 matter; u = 0, d = 0:
    # phi_dot(t) = w0 e^{a3 t}; theta(t) = w0 (e^{a3 t} - 1) / a3; v_xy(t) = e^{a1 t} R(a2 theta(t)) v_xy(0)
    p = PlantParams(c=0.02)
    a1, a2, a3 = p.coefficients()
    plant = BatchPlant.nominal(p, 1)
    S = np.zeros((1, 9))
    S[0, 3:6] = [0.4, -0.1, 0.8]
    dt, n = 0.01, 500
    for k in range(n):
        S = rk4_step(S, np.zeros((1, 3)), k * dt, dt, plant, None, None)
    t = n * dt
    th = 0.8 * (math.exp(a3 * t) - 1) / a3
    rot = a2 * th
    vx = math.exp(a1 * t) * (0.4 * math.cos(rot) + 0.1 * math.sin(rot))
    vy = math.exp(a1 * t) * (0.4 * math.sin(rot) - 0.1 * math.cos(rot))
    np.testing.assert_allclose(S[0, 3:6], [vx, vy, 0.8 * math.exp(a3 * t)], atol=1e-9)
    assert S[0, 2] == pytest.approx(th, abs=1e-9)  # heading = int phi_dot
    assert abs(a1) > 0.5 and abs(a3) > 0.005  # the test really exercises friction


def test_step_disturbance_and_input_gain_enter_additively():
    p = PlantParams(c=0.0)
    plant = BatchPlant.nominal(p, 1)
    d = Disturbance.zero(1)
    d.step[0], d.t_step[0] = [0.5, -0.25, 0.1], 1.0
    S = np.zeros((1, 9))
    for k in range(300):
        S = rk4_step(S, np.array([[0.2, 0.0, 0.0]]), k * 0.01, 0.01, plant, d, None)
    # phi_dot = 0.1 (t - 1) for t >= 1 (a3 = 0); the step at t = 1.0 is seen by the last RK4 stage of the
    # step ending there (weight dt/6), an O(dt) error of exactly 0.1 * 0.01 / 6
    assert S[0, 5] == pytest.approx(0.1 * 2.0 + 0.1 * 0.01 / 6, abs=1e-12)
    assert S[0, 3] > 0.2 * 3 + 0.5 * 2 - 0.1  # u and d accelerate x


def test_mismatch_input_gains_by_hand():
    nom = PlantParams()
    assert nom.input_gains(nom) == (1.0, 1.0)
    heavy = perturbed(nom, m=1.3)
    # J = 0.02108 + 12.22 * 0.00060025 = 0.028415055; b = 0.02672235 / 0.028415055
    assert heavy.input_gains(nom)[0] == pytest.approx(0.940430, rel=1e-5)
    assert heavy.input_gains(nom)[1] == pytest.approx(1.0)
    big_wheel = perturbed(nom, r=1.05)
    b_xy, _ = big_wheel.input_gains(nom)
    assert b_xy == pytest.approx(1.05 * 0.02672235 / (0.02108 + 9.4 * (0.0245 * 1.05) ** 2), rel=1e-9)


@pytest.mark.parametrize("field, value", [("m", 0.0), ("I_v", -1.0), ("r", float("nan")), ("c", -1e-6), ("L", 0)])
def test_non_positive_parameters_are_rejected(field, value):
    with pytest.raises(ValueError, match=field):
        PlantParams(**{field: value})


def test_nan_states_are_rejected():
    S = np.zeros((4, 9))
    S[2, 4] = np.nan
    with pytest.raises(ValueError, match=r"NaN.*robots \[2\]"):
        check_finite(S)
    from irobotics.envs.omni.config import OmniConfig
    from irobotics.envs.omni.scenarios import eval_conditions
    from irobotics.envs.omni.sim import ClosedLoop

    cond = eval_conditions(OmniConfig(), "regulation", [1, 2], nominal_only=True)
    cond.x0[1, 0] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        ClosedLoop(OmniConfig(), base="none").reset(cond)


def test_sum_of_sines_derivative_and_integral_agree_with_finite_differences():
    s = SumOfSines.constant(np.array([[0.3, -0.1, 0.2]]))
    s.amp[0, :, 0], s.w[0, :, 0], s.ph[0, :, 0] = [0.5, 1.0, 0.2], [1.3, 2.0, 0.7], [0.1, 1.5, 3.0]
    t, h = 2.3, 1e-6
    np.testing.assert_allclose(s.derivative(t), (s.value(t + h) - s.value(t - h)) / (2 * h), atol=1e-7)
    np.testing.assert_allclose(s.integral(t + h) - s.integral(t - h), s.value(t) * 2 * h, atol=1e-10)
    np.testing.assert_allclose(s.integral(0.0), 0.0, atol=1e-15)


# -- memberships ---------------------------------------------------------------------------------
def test_memberships_sum_to_one_and_match_hand_values():
    p = np.linspace(-3, 3, 601)
    for kind in ("triangular", "gaussian"):
        h = memberships(p, kind=kind)
        check_memberships(h)
        np.testing.assert_allclose(h.sum(-1), 1.0, atol=1e-12)
    np.testing.assert_allclose(memberships(-0.5), [0.5, 0.5, 0.0])
    np.testing.assert_allclose(memberships(0.25), [0.0, 0.75, 0.25])
    np.testing.assert_allclose(memberships([-2.0, 2.0]), [[1, 0, 0], [0, 0, 1]])  # saturated shoulders
    g = memberships(0.0, kind="gaussian", sigma=0.5)  # e^-2 : 1 : e^-2, normalised
    np.testing.assert_allclose(g, np.array([math.exp(-2), 1, math.exp(-2)]) / (1 + 2 * math.exp(-2)))


def test_ts_model_is_exact_on_the_premise_range():
    p = PlantParams()
    a1, a2, a3 = p.coefficients()
    A = vertices(p)
    for phi in np.linspace(-1, 1, 21):
        h = memberships(phi)
        np.testing.assert_allclose(sum(hi * Ai for hi, Ai in zip(h, A)), A_matrix(a1, a2, a3, phi), atol=1e-14)
    # rule "about -1": x_dd = a1 x_d - a2 (-1) y_d  ->  +a2 in row 1 (eq. 11)
    assert A[0][0, 1] == pytest.approx(a2) and A[2][0, 1] == pytest.approx(-a2)


def test_invalid_memberships_are_rejected():
    with pytest.raises(ValueError, match="sorted"):
        memberships(0.0, centres=[0.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="partition of unity"):
        check_memberships(np.array([[0.5, 0.3, 0.1]]))
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        check_memberships(np.array([[1.2, -0.2, 0.0]]))
    with pytest.raises(ValueError, match="NaN"):
        memberships(np.nan)
    from irobotics.envs.omni.config import OmniConfig
    from irobotics.errors import ConfigError

    with pytest.raises(ConfigError, match="env.centres"):
        OmniConfig(centres=[1.0, 0.0, -1.0])
    with pytest.raises(ConfigError, match="env.m"):
        OmniConfig(m=-9.4)


def test_phasor_cache_equals_direct_evaluation_over_an_episode():
    from irobotics.envs.omni.config import OmniConfig
    from irobotics.envs.omni.scenarios import train_conditions

    cfg = OmniConfig()
    cond = train_conditions(cfg, np.random.default_rng(5), 6)
    S0 = np.zeros((6, 9))
    S0[:, 3:6] = cond.x0
    u = np.full((6, 3), 0.3)
    Sa, Sb, cache = S0, S0, {}
    for k in range(1000):
        Sa = rk4_step(Sa, u, k * 0.01, 0.01, cond.plant, cond.dist, cond.ref)
        Sb = rk4_step(Sb, u, k * 0.01, 0.01, cond.plant, cond.dist, cond.ref, cache)
    np.testing.assert_allclose(Sb, Sa, atol=1e-9, rtol=0)
    assert np.abs(Sa[:, 3:6]).max() > 0.5  # a non-trivial trajectory
