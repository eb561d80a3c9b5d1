"""RA605 compliance teaching torques (Tsai et al. Section VI, Fig. 5; inward recursion eqs. (37)-(40)).

Paper: Tsai, Chan, Lin, Tai, iRobotics 2(3), 2019, Section VI.

* :class:`TeachingController` - Section VI / Fig. 5: ``tau = g(q) + tau_friction + K_h J^T f_h`` with the
  hand wrench ``f_h`` from the F/T sensor (tool weight removed) mapped by the inward recursion (eqs.
  37-40). Friction compensation (constant 0.3 N m) is applied in the direction of the hand torque
  while the hand pushes (a compensated-friction arm never stops on its own), plus a small virtual
  joint damping so the arm stays put when released. These two choices are where the issue is silent.
"""

from __future__ import annotations

import numpy as np

from irobotics.robots import ra605
from irobotics.robots.ra605 import DEFAULT, ArmParams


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
