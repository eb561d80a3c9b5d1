"""HIWIN RA605 parameters: DH table, joint limits, masses and the estimated mass properties.

Paper: Tsai, Chan, Lin, Tai, "EtherCAT-based impedance control and force compliance teaching of a 6-DOF
industrial robotic manipulator", iRobotics 2(3), 2019, Sections III, IV and VI.

Conventions
-----------
* Units: metres, radians, kilograms, newtons. Base frame z up, gravity (0, 0, -9.81).
* DH (Table 1, standard DH, read as in the reading guide): link twist alpha, offset d, length a:
  J1 (90 deg, 0.375, 0.030), J2 (0, 0, 0.340), J3 (90, 0, 0.040), J4 (-90, 0.338, 0), J5 (90, 0, 0),
  J6 (0, 0.086, 0); no joint offsets. Eq. (1) is printed with typos (its (2,3) entry reads
  ``s_theta s_alpha``): the standard matrix ``Rz(theta) Tz(d) Tx(a) Rx(alpha)`` is used, eq. (2) is the
  product of the six. Eq. (3) mentions theta_7: the arm has six joints.
* ``fk(q)`` is the pose of the flange (DH frame 6). A tool (the F/T sensor and a probe) may hang below
  the flange: :func:`tcp_to_flange` / :func:`flange_to_tcp` convert.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

DEG = math.pi / 180.0
N_JOINTS = 6
N_BRANCHES = 8


class JointLimitError(ValueError):
    """A joint configuration outside the limits of Table 1."""


class IKError(ValueError):
    """No valid inverse-kinematics solution for a single pose; the message names the reason."""


def _cyl_inertia(mass: float, p0, p1, radius: float):
    """COM and inertia (about the COM, in the body frame) of a solid cylinder from p0 to p1."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    u = axis / length
    i_ax = mass * radius**2 / 2.0
    i_perp = mass * (3 * radius**2 + length**2) / 12.0
    inertia = i_perp * (np.eye(3) - np.outer(u, u)) + i_ax * np.outer(u, u)
    return (p0 + p1) / 2.0, inertia


@dataclass(frozen=True)
class ArmParams:
    """Geometry, limits and mass properties. Paper values: DH, limits, masses, friction; the rest estimated."""

    alpha_deg: tuple = (90.0, 0.0, 90.0, -90.0, 90.0, 0.0)
    d: tuple = (0.375, 0.0, 0.0, 0.338, 0.0, 0.086)
    a: tuple = (0.030, 0.340, 0.040, 0.0, 0.0, 0.0)
    lower_deg: tuple = (-165.0, -55.0, -55.0, -190.0, -115.0, -360.0)
    upper_deg: tuple = (165.0, 185.0, 185.0, 190.0, 115.0, 360.0)
    masses: tuple = (20.0, 6.485, 15.4175, 4.1522, 3.9558, 1.4285)
    radii: tuple = (0.09, 0.06, 0.075, 0.05, 0.045, 0.04)  # estimated link cylinder radii (m)
    armature: tuple = (0.40, 0.40, 0.25, 0.05, 0.05, 0.02)  # reflected rotor inertia J_i (kg m^2), estimated
    damping: tuple = (1.0, 1.0, 0.5, 0.1, 0.1, 0.05)  # viscous B_i of eq. (30) (N m s/rad), estimated
    friction: tuple = (0.3, 0.3, 0.3, 0.3, 0.3, 0.3)  # constant friction (N m), Section VII
    torque_limit: tuple = (400.0, 400.0, 200.0, 60.0, 60.0, 30.0)  # actuator saturation (N m), estimated
    gravity: float = 9.81
    tool_mass: float = 0.2  # F/T sensor + probe (kg); 0 for the bare arm
    tool_length: float = 0.06  # flange to probe tip (TCP) along the flange z axis (m)
    tool_radius: float = 0.01  # probe tip sphere radius (m)

    @property
    def alpha(self) -> np.ndarray:
        return np.asarray(self.alpha_deg) * DEG

    @property
    def lower(self) -> np.ndarray:
        return np.asarray(self.lower_deg) * DEG

    @property
    def upper(self) -> np.ndarray:
        return np.asarray(self.upper_deg) * DEG

    def link_segments(self) -> list[tuple]:
        """Segments (p0, p1) in each body frame over which a link's mass is spread (the estimate)."""
        segs = []
        for i in range(N_JOINTS):
            nxt = np.array([self.a[i], 0.0, self.d[i]])
            if np.linalg.norm(nxt) >= 0.05:
                segs.append((np.zeros(3), nxt))
            else:  # short links (3, 5): a housing along the joint axis, centred between the joints
                mid = nxt / 2.0
                segs.append((mid - [0, 0, 0.06], mid + [0, 0, 0.06]))
        return segs

    def link_inertials(self) -> list[tuple]:
        """(mass, com (3,), inertia about com (3, 3)) per link in its body (joint) frame; no tool."""
        return [(m, *_cyl_inertia(m, p0, p1, r)) for m, (p0, p1), r in zip(self.masses, self.link_segments(), self.radii)]

    def tool_inertial(self) -> tuple:
        """(mass, com, inertia) of the tool in the *flange* frame (a cylinder from the flange to the tip)."""
        com, inertia = _cyl_inertia(max(self.tool_mass, 1e-9), [0, 0, 0], [0, 0, self.tool_length], self.tool_radius)
        return self.tool_mass, com, inertia

    def rnea_inertials(self) -> list[tuple]:
        """Link inertials with the tool merged into link 6 (parallel-axis theorem)."""
        links = self.link_inertials()
        if self.tool_mass <= 0:
            return links
        m6, c6, i6 = links[5]
        mt, ct, it = self.tool_inertial()
        ct = ct + [0.0, 0.0, self.d[5]]  # flange frame -> body 6 frame (pure translation, alpha6 = 0)
        m = m6 + mt
        c = (m6 * c6 + mt * ct) / m

        def shift(mass, com, inertia):
            r = com - c
            return inertia + mass * (np.dot(r, r) * np.eye(3) - np.outer(r, r))

        links[5] = (m, c, shift(m6, c6, i6) + shift(mt, ct, it))
        return links


DEFAULT = ArmParams()
BARE = ArmParams(tool_mass=0.0)


# --------------------------------------------------------------------------------------------------
# input checks
def _as_q(q, name: str = "q") -> np.ndarray:
    arr = np.asarray(q, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != N_JOINTS:
        raise ValueError(f"{name}: expected shape (..., 6), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: contains NaN or inf")
    return arr


def within_limits(q, params: ArmParams = DEFAULT, tol: float = 1e-9) -> np.ndarray:
    """Boolean (...,): every joint inside Table 1's range (closed, with ``tol`` rad slack)."""
    q = np.asarray(q, float)
    return np.all((q >= params.lower - tol) & (q <= params.upper + tol), axis=-1)


def check_joint_limits(q, params: ArmParams = DEFAULT, name: str = "q", tol: float = 1e-9) -> None:
    """Raise :class:`JointLimitError` naming the first joint outside Table 1's range."""
    q = np.asarray(q, float)
    bad = (q < params.lower - tol) | (q > params.upper + tol)
    if np.any(bad):
        idx = np.argwhere(bad)[0]
        j = int(idx[-1])
        value = float(q[tuple(idx)])
        raise JointLimitError(f"{name}: joint {j + 1} = {math.degrees(value):.3f} deg is outside "
                              f"[{params.lower_deg[j]}, {params.upper_deg[j]}] deg (Table 1)")




# recursive Newton-Euler, eqs. (33)-(40)
@lru_cache(maxsize=16)
def _rnea_constants(params: ArmParams):
    links = params.rnea_inertials()
    alphas = [0.0] + list(params.alpha[:5])  # twist of the frame preceding each joint (base: none)
    rot = []
    for al in alphas:
        ca, sa = math.cos(al), math.sin(al)
        rot.append((0.0 if abs(ca) < 1e-15 else ca, 0.0 if abs(sa) < 1e-15 else sa))
    offsets = [(0.0, 0.0, 0.0)] + [(params.a[i], 0.0, params.d[i]) for i in range(5)]
    tip = (params.a[5], 0.0, params.d[5])  # flange in body 6 (alpha6 = 0: same orientation)

    def clean(x):
        x = float(x)
        return 0.0 if abs(x) < 1e-15 else x

    inert = [(float(m), tuple(clean(v) for v in c), tuple(tuple(clean(v) for v in row) for row in I)) for m, c, I in links]
    twist = rot[1:] + [(0.0 if abs(math.cos(params.alpha[5])) < 1e-15 else math.cos(params.alpha[5]),
                        0.0 if abs(math.sin(params.alpha[5])) < 1e-15 else math.sin(params.alpha[5]))]
    return dict(rot=rot, twist=twist, offsets=offsets, tip=tip, links=inert, armature=tuple(map(float, params.armature)),
                gravity=float(params.gravity))

