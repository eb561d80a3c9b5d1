"""RA605 PI kinematic impedance control (Tsai et al. eqs. (23)-(27)): the filter F(D) and the outer loop.

Paper: Tsai, Chan, Lin, Tai, iRobotics 2(3), 2019, Section V.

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
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

from irobotics.robots import ra605
from irobotics.robots.ra605 import DEFAULT, ArmParams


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
