"""Analytic RA605 controllers against closed forms: the joint PID with its prefilter (eqs. 30-31), the
impedance filter F(D) (eq. 24) and the compliance-teaching torques (Section VI)."""

import numpy as np
import pytest

from irobotics.control.arm import HOME, ImpedanceFilter, JointPID, PIDGains, TeachingController, joint_inertia
from irobotics.robots import ra605
from irobotics.robots.ra605 import DEFAULT

J = joint_inertia()  # J_i of eq. (30): diagonal of M(HOME), rotor inertia included
B = np.asarray(DEFAULT.damping, float)  # viscous B_i of eq. (30)


# -- joint PID + prefilter (eqs. 30-31) ----------------------------------------------------------
def second_order_step(t, wn, zeta):
    """Unit-step response of w_n^2 / (s^2 + 2 zeta w_n s + w_n^2)."""
    if np.isclose(zeta, 1.0):
        return 1.0 - (1.0 + wn * t) * np.exp(-wn * t)
    wd = wn * np.sqrt(1.0 - zeta**2)
    return 1.0 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / np.sqrt(1.0 - zeta**2) * np.sin(wd * t))


def joint_step_response(wn, zeta, dt, duration, step=0.1, prefilter=True):
    """Six independent joints 1 / (s (J s + B)), each driven by the controller's torque (held over each period
    and integrated exactly), for a step of ``step`` rad in the reference; returns (t, response / step)."""
    gains = PIDGains.design(J, B, wn, zeta, ki_ratio=0.0)
    ctrl = JointPID(gains, dt, gravity_ff=False, friction_ff=False, prefilter=prefilter, torque_limit=np.full(6, 1e12))
    q0 = np.deg2rad([10.0, 60.0, 20.0, -5.0, -80.0, 30.0])
    ctrl.reset(q0)
    q, v = q0.copy(), np.zeros(6)
    a = B / J  # J v' + B v = tau  ->  v' = -a v + tau / J
    e = np.exp(-a * dt)
    phi = (1.0 - e) / a
    n = int(round(duration / dt))
    out = np.empty((n + 1, 6))
    out[0] = q
    for k in range(n):
        u = ctrl.torque(q0 + step, q, v) / B  # the velocity the constant torque drives towards
        q, v = q + v * phi + u * (dt - phi), v * e + u * (1.0 - e)
        out[k + 1] = q
    return np.arange(n + 1) * dt, (out - q0) / step


def test_pid_gains_follow_eq_30():
    wn, zeta = 60.0, 0.8
    g = PIDGains.design(J, B, wn, zeta, ki_ratio=0.0)
    np.testing.assert_allclose(g.kp, J * wn**2, rtol=1e-12)
    np.testing.assert_allclose(g.kd, 2 * zeta * J * wn - B, rtol=1e-12)
    np.testing.assert_allclose(g.tau_prefilter, g.kd / g.kp, rtol=1e-12)
    np.testing.assert_array_equal(g.ki, 0.0)
    np.testing.assert_allclose(PIDGains.design(J, B, wn, zeta, ki_ratio=0.1).ki, 0.1 * J * wn**2 * wn, rtol=1e-12)


# max |closed loop - closed form| over the step response, in units of the step: the discrete controller
# (period dt, backward-difference derivative) departs from the continuous loop by O(w_n dt), here w_n dt = 2e-3.
PID_STEP_TOL = 1.5e-3


@pytest.mark.parametrize("zeta", [1.0, 0.7])
def test_prefiltered_pd_loop_is_the_standard_second_order_system(zeta):
    wn, dt = 20.0, 1e-4
    t, y = joint_step_response(wn, zeta, dt, duration=0.6)
    err = np.abs(y - second_order_step(t, wn, zeta)[:, None]).max()
    assert err < PID_STEP_TOL, err
    # and the difference is discretisation only: ten times the period, about ten times the difference
    t10, y10 = joint_step_response(wn, zeta, 10 * dt, duration=0.6)
    err10 = np.abs(y10 - second_order_step(t10, wn, zeta)[:, None]).max()
    assert 5 * err < err10 < 20 * err, (err, err10)


def test_without_the_prefilter_the_zero_shows():
    wn, zeta, dt = 20.0, 1.0, 1e-4
    t, y = joint_step_response(wn, zeta, dt, duration=0.6, prefilter=False)
    assert np.abs(y - second_order_step(t, wn, zeta)[:, None]).max() > 0.1


# -- impedance filter F(D) (eq. 24) -------------------------------------------------------------
def test_impedance_filter_dc_gain_is_the_compliance():
    m_d, b_d, k_d, dt = 2.0, 30.0, 400.0, 1e-3  # w_n = 14.1 rad/s, zeta = 0.53
    f = np.array([5.0, -3.0, 12.0])
    filt = ImpedanceFilter(m_d, b_d, k_d, dt)
    assert filt.c_f == pytest.approx(1.0 / k_d)
    for _ in range(3000):  # 3 s, 20 time constants
        y = filt.step(f)
    np.testing.assert_allclose(y, f / k_d, rtol=1e-8)
    literal = ImpedanceFilter(m_d, b_d, k_d, dt, compliance=1.0)  # the paper's unit-DC-gain filter as printed
    for _ in range(3000):
        y = literal.step(f)
    np.testing.assert_allclose(y, f, rtol=1e-8)


@pytest.mark.parametrize("m_d, b_d, k_d", [(100.0, 100.0, 100.0), (2.0, 30.0, 400.0), (1.0, 50.0, 100.0)])
def test_impedance_filter_poles_are_those_of_the_target_impedance(m_d, b_d, k_d):
    dt = 1e-3
    filt = ImpedanceFilter(m_d, b_d, k_d, dt)
    poles = np.roots([m_d, b_d, k_d])
    eig = np.linalg.eigvals(filt.Ad)
    expected = np.exp(poles * dt)
    np.testing.assert_allclose(np.sort_complex(eig), np.sort_complex(expected), rtol=1e-10, atol=1e-12)


def test_impedance_filter_step_response_is_exact_at_the_samples():
    """Paper values m_d = b_d = k_d = 100 (w_n 1 rad/s, zeta 0.5): the discrete step response equals the
    continuous one c_f k_d / (m_d s^2 + b_d s + k_d) at every sample (zero-order hold is exact for a step)."""
    dt, f = 1e-3, 7.0
    filt = ImpedanceFilter(100.0, 100.0, 100.0, dt, dims=1)
    y = np.array([filt.step([f])[0] for _ in range(5000)])
    t = dt * np.arange(1, 5001)
    np.testing.assert_allclose(y, f / 100.0 * second_order_step(t, 1.0, 0.5), atol=1e-12)


# -- compliance teaching (Section VI) -----------------------------------------------------------
def test_released_hand_leaves_gravity_compensation_and_virtual_damping_only():
    ctrl = TeachingController()
    assert ctrl.friction_comp
    rng = np.random.default_rng(0)
    lo, hi = DEFAULT.lower, DEFAULT.upper
    for _ in range(20):
        q = rng.uniform(0.8 * lo, 0.8 * hi)
        qd = rng.normal(0.0, 0.3, 6)
        expected = ra605.inverse_dynamics_scalar(q, params=DEFAULT) - ctrl.virtual_damping * qd
        expected = np.clip(expected, -np.asarray(DEFAULT.torque_limit), np.asarray(DEFAULT.torque_limit))
        np.testing.assert_allclose(ctrl.torque(q, qd, np.zeros(6)), expected, rtol=1e-12, atol=1e-12)
    # while the hand pushes, friction is compensated in the direction of the hand torque
    q, qd = HOME.copy(), np.zeros(6)
    w = np.array([0.0, 20.0, 0.0, 0.0, 0.0, 0.0])
    tau_h = -ra605.inverse_dynamics_scalar(q, f_ext=w, params=DEFAULT, gravity=False)
    pushing = np.abs(tau_h) > ctrl.push_threshold * np.asarray(DEFAULT.friction)
    assert pushing.any()
    diff = ctrl.torque(q, qd, w) - (ra605.inverse_dynamics_scalar(q, params=DEFAULT) + ctrl.hand_gain * tau_h)
    np.testing.assert_allclose(diff, np.where(pushing, np.asarray(DEFAULT.friction) * np.sign(tau_h), 0.0), atol=1e-9)


# The hand drags the probe 5 cm at 5 cm/s and lets go while the arm still moves (0.09 rad/s); the virtual
# damping and the joint friction must stop it: every joint speed below STOP_SPEED from STOP_WITHIN after the
# release to the end (1.5 s after it). Measured: 1.1e-3 rad/s at 0.6 s, 1e-7 at 0.7 s; compensating friction
# against the motion (no hand) or dropping the virtual damping leaves 0.015-0.02 rad/s at 0.75 s.
STOP_SPEED = 1e-3  # rad/s
STOP_WITHIN = 0.75  # s after release


def test_teaching_arm_stops_after_release():
    from irobotics.envs.arm.envs import ArmCompliantTeachingEnv

    env = ArmCompliantTeachingEnv(path=[[0, 0, 0], [0, 0.05, 0]], hold_time=0.0, release_time=1.5, record=True)
    env.reset(seed=0)
    while not env.step(np.zeros(6, np.float32))[3]:
        pass
    tr = {k: np.asarray(v) for k, v in env.trace.items()}
    rel = int(np.argmax(tr["holding"] < 0.5))
    assert tr["holding"][:rel].all() and not tr["holding"][rel:].any()
    speed = np.abs(tr["qd"]).max(axis=1)
    assert speed[rel] > 0.05  # released while moving
    after = tr["t"] >= tr["t"][rel] + STOP_WITHIN
    assert tr["t"][-1] - tr["t"][rel] > 1.4 and after.sum() > 500
    assert speed[after].max() < STOP_SPEED, speed[after].max()
