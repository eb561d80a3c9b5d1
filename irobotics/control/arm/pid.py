"""RA605 joint PID with reference prefilter (Tsai et al. eqs. (30)-(31)).

Paper: Tsai, Chan, Lin, Tai, iRobotics 2(3), 2019, Section V.

* :class:`JointPID` - eqs. (30)-(31). Each joint is modelled as ``1 / (s (J_i s + B_i))``; the PD gains
  place the closed loop at ``s^2 + 2 zeta w_n s + w_n^2``: ``K_P = J w_n^2``, ``K_D = 2 zeta J w_n - B``.
  With the derivative acting on the error the loop has a zero at ``-K_P / K_D``; the prefilter (31)
  ``G_p(s) = (K_P/J) / ((K_D/J) s + K_P/J) = 1 / ((K_D/K_P) s + 1)`` on the reference cancels it. It is
  discretised exactly (zero-order hold). The text calls the loop "PID" and derives PD gains; an
  integral ``K_I = ki_ratio K_P w_n`` (stable for ``ki_ratio < 2 zeta``) removes the steady-state
  error that gravity-model or contact loads leave (set ``ki_ratio = 0`` for the paper's PD). ``J_i`` is
  taken as the diagonal of the mass matrix (with rotor inertia) at a reference pose - derived, the
  paper does not say how J_i is obtained. Gravity and friction feed-forward from the model are optional.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from irobotics.robots import ra605
from irobotics.robots.ra605 import DEFAULT, ArmParams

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
