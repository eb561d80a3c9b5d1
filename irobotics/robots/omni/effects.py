"""Unmodelled effects of the omni-directional robot: what the analytic model (11) of Yu and Chen (iRobotics 2(3),
2019) and the residual's analytic priors leave out, and a learned residual can pick up.

Per robot (all drawn by :func:`irobotics.envs.omni.scenarios.draw_effects`; every one zero = the model (11)):

* **actuator delay** tau (s): the plant receives u(t - tau) (linear interpolation between control periods of the
  commanded inputs, zero before the start).
* **wheel slip** s in [0, 1): the traction a wheel transmits falls with the command, u_eff = u (1 - s tanh(|u| / U_GRIP))
  per axis (the full command at small u, (1 - s) of it at large u).
* **payload shift**: an extra mass fraction mu (translation gain 1 / (1 + mu)) sitting at a centre-of-mass offset
  rho (body frame, m) from the geometric centre: the centripetal term -phi_dot^2 R(phi) rho on the translational
  accelerations and the yaw acceleration (rho_w x u_eff) / R_GYR^2 of the translational force acting off centre.
* **velocity-dependent friction**: viscous -b v and Coulomb -f_c sat(v / COULOMB_VEL) per axis (acceleration units).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from irobotics.robots.omni.plant import COULOMB_VEL

U_GRIP = 1.0  # command (acceleration units) at which slip takes tanh(1) = 76 % of its full share
R_GYR = 0.4  # m: radius of gyration of the robot about its centre (yaw coupling of an off-centre force)


@dataclass
class Effects:
    """(N,) or (N, 3) per-robot unmodelled effects; see the module docstring."""

    delay: np.ndarray  # (N,) s
    slip: np.ndarray  # (N,)
    payload: np.ndarray  # (N,) extra mass fraction mu >= 0
    com: np.ndarray  # (N, 2) centre-of-mass offset in the body frame, m
    viscous: np.ndarray  # (N, 3) 1/s
    coulomb: np.ndarray  # (N, 3) acceleration units

    @classmethod
    def zero(cls, n: int) -> "Effects":
        return cls(np.zeros(n), np.zeros(n), np.zeros(n), np.zeros((n, 2)), np.zeros((n, 3)), np.zeros((n, 3)))

    @property
    def n(self) -> int:
        return len(self.delay)

    def take(self, idx) -> "Effects":
        return Effects(*(getattr(self, f.name)[idx] for f in fields(self)))

    @staticmethod
    def cat(items: list["Effects"]) -> "Effects":
        return Effects(*(np.concatenate([getattr(i, f.name) for i in items]) for f in fields(Effects)))


class EffectsState:
    """The delay line of one batch of robots and the effects applied per control period of ``dt``."""

    def __init__(self, eff: Effects, dt: float):
        self.eff, self.dt = eff, dt
        lag = eff.delay / dt
        self.n_lag = np.floor(lag + 1e-9).astype(int)
        self.frac = np.clip(lag - self.n_lag, 0.0, 1.0)
        self.hist = np.zeros((int(self.n_lag.max(initial=0)) + 2, eff.n, 3))  # hist[j]: the command j periods ago
        self.rows = np.arange(eff.n)

    def input(self, u: np.ndarray) -> np.ndarray:
        """The input the plant receives this period for the command ``u`` (N, 3): delayed, then slipped, then the
        translational part divided by the payload's mass factor."""
        h = self.hist
        h[1:] = h[:-1].copy()
        h[0] = u
        f = self.frac[:, None]
        ud = (1.0 - f) * h[self.n_lag, self.rows] + f * h[self.n_lag + 1, self.rows]
        e = self.eff
        ue = ud * (1.0 - e.slip[:, None] * np.tanh(np.abs(ud) / U_GRIP))
        ue[:, 0:2] /= (1.0 + e.payload)[:, None]
        return ue

    def extra(self, u_eff: np.ndarray):
        """``f(S) -> (N, 3)``: the accelerations the effects add to (11) at state S = [p, v, z], input ``u_eff`` held."""
        e = self.eff

        def f(S: np.ndarray) -> np.ndarray:
            v, phi, w = S[:, 3:6], S[:, 2], S[:, 5]
            c, s = np.cos(phi), np.sin(phi)
            rx = c * e.com[:, 0] - s * e.com[:, 1]
            ry = s * e.com[:, 0] + c * e.com[:, 1]
            out = -e.viscous * v - e.coulomb * np.clip(v * (1.0 / COULOMB_VEL), -1.0, 1.0)
            w2 = w * w
            out[:, 0] -= w2 * rx
            out[:, 1] -= w2 * ry
            out[:, 2] += (rx * u_eff[:, 1] - ry * u_eff[:, 0]) / R_GYR**2
            return out

        return f
