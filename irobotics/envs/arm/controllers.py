"""Controllers of the RA605 paper: joint PID with prefilter, PI kinematic impedance control, teaching torques.

Paper: Tsai et al., iRobotics 2(3), 2019, Section V (eqs. 23-31) and Section VI (Fig. 5).

* :class:`JointPID` - eqs. (30)-(31). Each joint is modelled as ``1 / (s (J_i s + B_i))``; the PD gains
  place the closed loop at ``s^2 + 2 zeta w_n s + w_n^2``: ``K_P = J w_n^2``, ``K_D = 2 zeta J w_n - B``.
  With the derivative acting on the error the loop has a zero at ``-K_P / K_D``; the prefilter (31)
  ``G_p(s) = (K_P/J) / ((K_D/J) s + K_P/J) = 1 / ((K_D/K_P) s + 1)`` on the reference cancels it. It is
  discretised exactly (zero-order hold). The text calls the loop "PID" and derives PD gains; an
  integral ``K_I = ki_ratio K_P w_n`` (stable for ``ki_ratio < 2 zeta``) removes the steady-state
  error that gravity-model or contact loads leave (set ``ki_ratio = 0`` for the paper's PD). ``J_i`` is
  taken as the diagonal of the mass matrix (with rotor inertia) at a reference pose - derived, the
  paper does not say how J_i is obtained. Gravity and friction feed-forward from the model are optional.
* :class:`ImpedanceFilter` - the filter F(D) of eq. (24), ``K_d [M_d D^2 + B_d D + K_d]^{-1}``. As printed
  it has unit DC gain, i.e. maps newtons to metres 1:1, which only makes sense with the paper's
  0.5 N/m environment. Derived from first principles: the filter output must be a displacement, so it
  is ``c_f K_d [M_d D^2 + B_d D + K_d]^{-1}`` with a compliance ``c_f`` (m/N); the default
  ``c_f = 1 / k_d`` makes it the physical target impedance ``M_d x'' + B_d x' + K_d x = f`` (with
  ``k_d = b_d = m_d = 100``: natural frequency 1 rad/s and the damping ratio 0.5 the paper quotes);
  ``compliance = 1.0`` reproduces the literal text. Exact discretisation (matrix exponential, ZOH).
* :class:`PIImpedanceController` - eqs. (25)-(27): ``xi = x_r - x - F(D) f_e`` and
  ``x_d = x_r - F(D) f_e + K_p xi + K_i int xi``; ``q_d`` from the analytic IK (branch closest to the
  previous command). The integral is in continuous time (per second), as in a Simulink model. The
  impedance acts on the translation; the orientation follows the reference.
* :class:`TeachingController` - Section VI / Fig. 5: ``tau = g(q) + tau_friction + K_h J^T f_h`` with the
  hand wrench ``f_h`` from the F/T sensor (tool weight removed) mapped by the inward recursion (eqs.
  37-40). Friction compensation (constant 0.3 N m) is applied in the direction of the hand torque
  while the hand pushes (a compensated-friction arm never stops on its own), plus a small virtual
  joint damping so the arm stays put when released. These two choices are where the issue is silent.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from irobotics.envs.arm import ra605
from irobotics.envs.arm.ra605 import ArmParams, DEFAULT

HOME = np.deg2rad([0.0, 60.0, 20.0, 0.0, -80.0, 0.0])  # tool pointing down, ~0.45 m in front of the base


def joint_inertia(q_ref=HOME, params: ArmParams = DEFAULT) -> np.ndarray:
    """J_i of eq. (30): the diagonal of M(q_ref) (rotor inertia included)."""
    return np.diag(ra605.mass_matrix(q_ref, params)).copy()


@dataclass
class PIDGains:
    kp: np.ndarray
    kd: np.ndarray
    ki: np.ndarray
    tau_prefilter: np.ndarray  # K_D / K_P (s)

    @classmethod
    def design(cls, J, B, wn, zeta=1.0, ki_ratio=0.1) -> "PIDGains":
        J, B = np.asarray(J, float), np.asarray(B, float)
        wn = np.broadcast_to(np.asarray(wn, float), J.shape)
        kp = J * wn**2  # eq. (30) design: K_P = J w_n^2
        kd = 2.0 * zeta * J * wn - B  # K_D = 2 zeta J w_n - B
        if np.any(kd <= 0):
            raise ValueError(f"K_D = 2 zeta J w_n - B must be positive, got {kd} (raise w_n or zeta)")
        if not 0 <= ki_ratio < 2 * zeta:
            raise ValueError(f"ki_ratio must be in [0, 2 zeta) for a stable PID, got {ki_ratio}")
        return cls(kp=kp, kd=kd, ki=ki_ratio * kp * wn, tau_prefilter=kd / kp)


class JointPID:
    """Six independent PID position loops in torque mode with the prefilter of eq. (31)."""

    def __init__(self, gains: PIDGains, dt: float, params: ArmParams = DEFAULT, gravity_ff: bool = True,
                 friction_ff: bool = False, prefilter: bool = True, torque_limit=None):
        self.g, self.dt, self.params = gains, float(dt), params
        self.gravity_ff, self.friction_ff, self.use_prefilter = gravity_ff, friction_ff, prefilter
        self.alpha = 1.0 - np.exp(-self.dt / gains.tau_prefilter)  # exact ZOH of 1/(tau s + 1)
        self.limit = np.asarray(params.torque_limit if torque_limit is None else torque_limit, float)
        self.reset(None)

    def reset(self, q) -> None:
        self.r = None if q is None else np.array(q, float)
        self.integral = np.zeros(ra605.N_JOINTS)

    def torque(self, q_d, q, qd) -> np.ndarray:
        q_d = np.asarray(q_d, float)
        if q_d.shape != (6,) or not np.all(np.isfinite(q_d)):
            raise ValueError(f"q_d: expected 6 finite joint angles, got {q_d}")
        if self.r is None:
            self.r = np.array(q, float)
        r_prev = self.r
        self.r = r_prev + self.alpha * (q_d - r_prev) if self.use_prefilter else q_d.copy()
        e = self.r - q
        e_dot = (self.r - r_prev) / self.dt - qd
        self.integral += e * self.dt
        tau = self.g.kp * e + self.g.kd * e_dot + self.g.ki * self.integral
        if self.gravity_ff:
            tau = tau + ra605.inverse_dynamics_scalar(q, params=self.params)
        if self.friction_ff:
            tau = tau + np.asarray(self.params.friction) * np.sign(e_dot + qd)
        sat = np.clip(tau, -self.limit, self.limit)
        # anti-windup: undo this step's integration on saturated joints
        self.integral -= np.where(sat != tau, e * self.dt, 0.0)
        return sat


class ImpedanceFilter:
    """y = F(D) f with F(D) = c_f K_d [M_d D^2 + B_d D + K_d]^{-1} per axis (eq. 24), exact ZOH."""

    def __init__(self, m_d: float, b_d: float, k_d: float, dt: float, compliance: float | None = None, dims: int = 3):
        if min(m_d, b_d, k_d) <= 0:
            raise ValueError(f"m_d, b_d, k_d must be positive, got {m_d}, {b_d}, {k_d}")
        self.c_f = 1.0 / k_d if compliance is None else float(compliance)
        A = np.array([[0.0, 1.0], [-k_d / m_d, -b_d / m_d]])
        Bm = np.array([[0.0], [k_d * self.c_f / m_d]])
        M = expm(np.block([[A, Bm], [np.zeros((1, 3))]]) * dt)
        self.Ad, self.Bd = M[:2, :2], M[:2, 2]
        self.dims = dims
        self.reset()

    def reset(self) -> None:
        self.state = np.zeros((2, self.dims))  # rows: y, y_dot

    def step(self, f) -> np.ndarray:
        self.state = self.Ad @ self.state + np.outer(self.Bd, np.asarray(f, float))
        return self.state[0].copy()

    @property
    def y(self) -> np.ndarray:
        return self.state[0].copy()


class PIImpedanceController:
    """Eqs. (25)-(27): outer PI kinematic impedance loop producing q_d through the analytic IK."""

    def __init__(self, params: ArmParams = DEFAULT, *, m_d=100.0, b_d=100.0, k_d=100.0, K_p=0.75, K_i=0.01,
                 compliance=None, dt=0.001):
        self.params, self.dt = params, dt
        self.K_p, self.K_i = float(K_p), float(K_i)
        self.filter = ImpedanceFilter(m_d, b_d, k_d, dt, compliance)
        self.reset()

    def reset(self) -> None:
        self.filter.reset()
        self.xi_int = np.zeros(3)
        self.xi = np.zeros(3)
        self.x_d = None

    def update(self, x_r, x, f_e) -> np.ndarray:
        """One control period. ``x_r``, ``x``: TCP positions (3,); ``f_e``: contact force on the
        environment (3,), base frame. Returns x_d (3,)."""
        y = self.filter.step(f_e)  # F(D) f_e
        self.xi = x_r - x - y  # eq. (25)
        self.xi_int += self.xi * self.dt
        self.x_d = x_r - y + self.K_p * self.xi + self.K_i * self.xi_int  # eq. (26)
        return self.x_d

    @staticmethod
    def joint_target(x_d, R_d, q_prev, params: ArmParams = DEFAULT) -> np.ndarray:
        """Eq. (27): q_d = K^{-1}(x_d) for the TCP pose (x_d, R_d), branch closest to q_prev."""
        T = np.eye(4)
        T[:3, :3] = R_d
        T[:3, 3] = x_d
        return ra605.ik_single(ra605.tcp_to_flange(T, params), q_ref=q_prev, params=params)


class TeachingController:
    """Torque-mode compliance teaching (Fig. 5): gravity + friction compensation + inward dynamics."""

    def __init__(self, params: ArmParams = DEFAULT, *, hand_gain: float = 4.0, virtual_damping=(6.0, 6.0, 3.0, 0.5, 0.5, 0.2),
                 friction_comp: bool = True, push_threshold: float = 0.5):
        self.params = params
        self.hand_gain = float(hand_gain)
        self.virtual_damping = np.asarray(virtual_damping, float)
        self.friction_comp = friction_comp
        self.push_threshold = float(push_threshold)

    def hand_wrench(self, ft_force, ft_torque, R_flange) -> np.ndarray:
        """Hand wrench on the tool in the flange frame from the F/T reading (tool weight removed).

        ``ft_force``/``ft_torque``: MuJoCo's force/torque sensors at the flange (force the tool receives
        from link 6, in the sensor frame). At rest without a hand that is ``-m_t g`` in the sensor frame,
        with torque ``c_t x (-m_t g)``; the hand wrench is the remainder, negated onto the tool side.
        """
        m_t, c_t, _ = self.params.tool_inertial()
        g_s = R_flange.T @ np.array([0.0, 0.0, -self.params.gravity])
        f_static = -m_t * g_s
        n_static = np.cross(c_t, -m_t * g_s)
        f_h = -(np.asarray(ft_force) - f_static)
        n_h = -(np.asarray(ft_torque) - n_static)
        return np.concatenate([f_h, n_h])

    def torque(self, q, qd, wrench_flange) -> np.ndarray:
        tau_g = ra605.inverse_dynamics_scalar(q, params=self.params)  # gravity compensation
        # inward dynamics (eqs. 37-40) of the hand wrench alone: J^T f_h
        tau_h = -ra605.inverse_dynamics_scalar(q, f_ext=wrench_flange, params=self.params, gravity=False)
        tau = tau_g + self.hand_gain * tau_h - self.virtual_damping * qd
        if self.friction_comp:
            pushing = np.abs(tau_h) > self.push_threshold * np.asarray(self.params.friction)
            tau = tau + np.where(pushing, np.asarray(self.params.friction) * np.sign(tau_h), 0.0)
        return np.clip(tau, -np.asarray(self.params.torque_limit), np.asarray(self.params.torque_limit))
