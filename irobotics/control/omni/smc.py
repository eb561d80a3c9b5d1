"""T-S fuzzy sliding-mode control of the omni robot, eqs. (27)-(30) of Yu and Chen (2019).

Eq. (29) writes the robot as xi1_dot = xi2, xi2_dot = Q(xi) + Z(xi)(u + d), Z = I, with xi1 the pose and
xi2 = x = [x_dot, y_dot, phi_dot] (the reading guide's second row of Q: a2 phi_dot x_dot + a1 y_dot).
Q(xi) = A(phi_dot) x is the T-S blend sum_i h_i A_i x of (10) (exact on [c1, c3] for triangular sets).

Per axis, with the tracking error of the pose e = int (y - r) dt (= z of :mod:`plant`) and of the velocity
e_dot = y - r, the surface of (27) is s = e_dot + K e, and (28)/(30) give

    u = u_eq + u_re,
    u_eq = (sum_i h_i B_i)^-1 [ -sum_i h_i A_i x + r_dot - K e_dot ]     (x_ddot_d of (30) = r_dot)
    u_re = -eta (sum_i h_i B_i)^-1 sat(s / Phi),

so s_dot = -eta sat(s / Phi) + d on the nominal model: the surface is reached in finite time
(|s(0)| / (eta - |d|_max) at most) while |d| < eta, and inside the boundary layer |s| <= Phi the control
is continuous (no chattering). sgn of (28) is replaced by sat with width Phi (a config value); Phi -> 0
recovers (28). B_i = I. The sign of e (actual minus desired) is the one that makes (30) as printed stable.
"""

from __future__ import annotations

import numpy as np

from irobotics.control.omni.ts_fuzzy import check_centres, memberships, vertices
from irobotics.robots.omni.plant import PlantParams


def sat(x: np.ndarray) -> np.ndarray:
    return np.clip(x, -1.0, 1.0)


class FuzzySMC:
    def __init__(self, params: PlantParams, K=(2.0, 2.0, 2.0), eta: float = 1.0, boundary: float = 0.1,
                 centres=(-1.0, 0.0, 1.0), kind: str = "triangular", sigma: float = 0.5):
        K = np.asarray(K, dtype=float)
        if K.shape != (3,) or np.any(K <= 0):
            raise ValueError(f"smc: K needs 3 positive gains, got {K.tolist()}")
        if not eta > 0:
            raise ValueError(f"smc: eta must be positive, got {eta}")
        if not boundary > 0:
            raise ValueError(f"smc: boundary layer width must be positive, got {boundary}")
        self.K, self.eta, self.boundary = K, float(eta), float(boundary)
        self.centres, self.kind, self.sigma = check_centres(centres), kind, sigma
        self.A = np.stack(vertices(params, self.centres))  # (3 rules, 3, 3)

    @classmethod
    def from_config(cls, cfg) -> "FuzzySMC":
        return cls(PlantParams.from_config(cfg), cfg.smc_K, cfg.smc_eta, cfg.smc_boundary, cfg.centres, cfg.membership,
                   cfg.gaussian_sigma)

    def surface(self, S: np.ndarray, t: float, ref) -> np.ndarray:
        return (S[:, 3:6] - ref.value(t)) + self.K * S[:, 6:9]

    def __call__(self, S: np.ndarray, t: float, ref) -> np.ndarray:
        x, z = S[:, 3:6], S[:, 6:9]
        h = memberships(x[:, 2], self.centres, self.kind, self.sigma)
        Ah = h @ self.A.reshape(3, 9)  # sum_i h_i A_i, (N, 9)
        Ax = np.stack([Ah[:, 3 * j] * x[:, 0] + Ah[:, 3 * j + 1] * x[:, 1] + Ah[:, 3 * j + 2] * x[:, 2]
                       for j in range(3)], axis=1)
        edot = x - ref.value(t)
        s = edot + self.K * z
        # sum_i h_i B_i = I
        return -Ax + ref.derivative(t) - self.K * edot - self.eta * sat(s / self.boundary)
