"""HIWIN RA605: DH kinematics, analytic inverse kinematics, recursive Newton-Euler dynamics, MuJoCo model.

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

Inverse kinematics (Section IV, eqs. 6-22), derived again from first principles
-------------------------------------------------------------------------------
* Wrist centre ``p_w = p - d6 a`` (eqs. 6-8, checked). theta1 = atan2(p_wy, p_wx) or that + pi (eq. 9).
* The paper divides by cos(theta1) (eqs. 10-17), which is singular at theta1 = +-90 deg; here the wrist
  centre is projected on the arm plane instead, ``r = c1 p_wx + s1 p_wy`` (signed), ``u = r - a1``,
  ``v = p_wz - d1``. Squaring (6) and (8) gives ``a3 c3 + d4 s3 = (u^2 + v^2 - a2^2 - a3^2 - d4^2)/(2 a2)``
  (the text prints 2 a3 d4 s3 and a wrong square root in (12)-(13), see the reading guide), so
  ``theta3 = atan2(d4, a3) +- acos(K / sqrt(a3^2 + d4^2))``.
* theta2 from the linear system ``[u; v] = [[A, B], [-B, A]] [c2; s2]`` with ``A = a2 + a3 c3 + d4 s3``,
  ``B = d4 c3 - a3 s3``: ``theta2 = atan2(B u + A v, A u - B v)``. Eq. (16) gives the same c2; eq. (17)
  takes acos and loses the sign, so atan2 is used.
* ``R36 = R03^T R`` (eqs. 18-19). Eq. (20) has a_x and a_z swapped; theta5 = atan2(+-sqrt(r13^2 + r23^2),
  r33) instead of +-acos (better conditioned), theta4 = atan2(r23, r13) and theta6 = atan2(r32, -r31)
  divided by sign(s5) (eqs. 21-22).
* Eight branches, index ``4 i1 + 2 i3 + i5``: i1 = 0 theta1 = atan2(...), 1 the +pi solution; i3 = 0 the
  +acos, 1 the -acos elbow; i5 = 0 theta5 >= 0, 1 theta5 < 0. Every angle is wrapped into the joint's
  range of Table 1 when a 2 pi shift puts it there (theta2, theta3 reach 185 deg; theta4 190 deg;
  theta6 360 deg), otherwise left in (-pi, pi].

Bad input (documented behaviour)
--------------------------------
* Wrong shapes, NaN/inf joint values: ``ValueError`` (every function). ``q`` outside the limits of Table
  1: :class:`JointLimitError` (a ``ValueError``) from :func:`fk`, :func:`inverse_dynamics`,
  :func:`gravity` unless ``check_limits=False`` (simulation loops that may overshoot a limit by a hair).
* Batched :func:`ik`: NaN/inf poses, non-orthonormal or reflected rotations, a bottom row other than
  (0, 0, 0, 1), unreachable poses, singular branches and branches outside the limits come back with
  finite q and ``valid = False`` (the reason per branch is in ``info`` with ``return_info=True``); the
  batched IK never returns NaN. Only a wrong shape raises. :func:`ik_single` raises :class:`IKError`
  naming the reason.

Dynamics (Section VI, eqs. 32-40)
---------------------------------
:func:`inverse_dynamics` is the recursive Newton-Euler algorithm of Craig (the paper's eqs. 33-40 are
Craig's equations, frames at the joints: the frames of the MuJoCo bodies, z along each joint axis),
outward eqs. (33)-(36), inward eqs. (37)-(40). Eq. (35) is printed with ``omega x P`` where
``omega_dot x P`` is meant; eq. (36)/(38) as in Craig. Rotor inertia (``armature``) is added as
``J_i qdd_i`` as MuJoCo does. The paper gives masses (read "kgw" as kg) but no centres of mass or
inertia tensors: each link is estimated as a uniform solid cylinder between its joint and the next
joint (or along its joint axis for the short links 3 and 5), radius in :class:`ArmParams`; the tool
(F/T sensor + probe) is a cylinder below the flange, merged into link 6 for the recursion. Friction:
constant 0.3 N m (Coulomb) per joint, eq. of Section VI-B; viscous joint damping B_i of eq. (30) is a
separate term of the model (``damping``).
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from irobotics.envs.arm import _soa as S
from irobotics.envs.arm._soa import NumpyBackend, ScalarBackend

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


# --------------------------------------------------------------------------------------------------
# batching: chunks of configurations over a small thread pool (numpy releases the GIL in ufuncs)
CHUNK = 16384
_POOL: ThreadPoolExecutor | None = None


def _threads() -> int:
    return max(1, int(os.environ.get("IROBOTICS_ARM_THREADS", min(2, os.cpu_count() or 1))))


def _map_chunks(fn, n: int, threads: int | None = None):
    threads = _threads() if threads is None else threads
    bounds = [(s, min(s + CHUNK, n)) for s in range(0, n, CHUNK)]
    if threads <= 1 or len(bounds) <= 1:
        for b in bounds:
            fn(*b)
        return
    global _POOL
    if _POOL is None or _POOL._max_workers != threads:
        _POOL = ThreadPoolExecutor(max_workers=threads)
    list(_POOL.map(lambda b: fn(*b), bounds))


# --------------------------------------------------------------------------------------------------
# forward kinematics, eqs. (1)-(2)
def _fk_soa(B, q, params: ArmParams):
    """Flange pose as 12 components (R row-major, then p) for one config (scalars) or a batch (arrays)."""
    R = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    p = (0.0, 0.0, 0.0)
    twists = _rnea_constants(params)["twist"]
    for i in range(N_JOINTS):
        c, s = B.cos(q[i]), B.sin(q[i])
        ca, sa = twists[i]
        # A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha): rotation columns and translation
        cols = ((c, s, 0.0), (B.mul(-s, ca), B.mul(c, ca), sa), (B.mul(s, sa), B.mul(-c, sa), ca))
        t = (B.mul(params.a[i], c), B.mul(params.a[i], s), params.d[i])
        p = B.vadd(p, B.matvec(R, t))
        newcols = [B.matvec(R, col) for col in cols]
        R = tuple(tuple(newcols[j][r] for j in range(3)) for r in range(3))
    return R, p


def fk(q, params: ArmParams = DEFAULT, check_limits: bool = True) -> np.ndarray:
    """Flange pose ``T (..., 4, 4)`` (metres) of joint angles ``q (..., 6)`` (eq. 2)."""
    q = _as_q(q)
    if check_limits:
        check_joint_limits(q, params)
    shape = q.shape[:-1]
    flat = q.reshape(-1, N_JOINTS)
    out = np.zeros((flat.shape[0], 4, 4))
    out[:, 3, 3] = 1.0
    qt = flat.T

    def run(lo, hi):
        R, p = _fk_soa(NumpyBackend, [qt[j, lo:hi] for j in range(N_JOINTS)], params)
        for r in range(3):
            for c in range(3):
                out[lo:hi, r, c] = R[r][c]
            out[lo:hi, r, 3] = p[r]

    _map_chunks(run, flat.shape[0])
    return out.reshape(*shape, 4, 4)


def fk_scalar(q, params: ArmParams = DEFAULT) -> np.ndarray:
    """:func:`fk` for one configuration, with Python floats (fast inside a 1 kHz loop); no limit check."""
    R, p = _fk_soa(ScalarBackend, [float(x) for x in q], params)
    return np.array([[*R[0], p[0]], [*R[1], p[1]], [*R[2], p[2]], [0.0, 0.0, 0.0, 1.0]])


def flange_to_tcp(T, params: ArmParams = DEFAULT) -> np.ndarray:
    T = np.array(T, float)
    T[..., :3, 3] = T[..., :3, 3] + params.tool_length * T[..., :3, 2]
    return T


def tcp_to_flange(T, params: ArmParams = DEFAULT) -> np.ndarray:
    T = np.array(T, float)
    T[..., :3, 3] = T[..., :3, 3] - params.tool_length * T[..., :3, 2]
    return T


# --------------------------------------------------------------------------------------------------
# Euler angles, eqs. (3)-(4): R = Rz(alpha) Rx(beta) Rz(gamma)
def euler_zxz(T) -> np.ndarray:
    """(alpha, beta, gamma) (..., 3) of a pose or rotation (eqs. 3-4), beta in [0, pi].

    h4 = atan2(a_x, -a_y), h5 = atan2(sqrt(a_x^2 + a_y^2), a_z), h6 = atan2(n_z, o_z) (eq. 3 writes the
    quotients; atan2 keeps the quadrant). Eq. (4) is printed with typos ((2,1) and (2,2) entries); the
    product Rz Rx Rz is used. At beta = 0 (or pi) only alpha +- gamma is defined: alpha = 0 is returned.
    """
    T = np.asarray(T, float)
    if T.shape[-2:] not in ((3, 3), (4, 4)):
        raise ValueError(f"T: expected shape (..., 4, 4) or (..., 3, 3), got {T.shape}")
    if not np.all(np.isfinite(T)):
        raise ValueError("T: contains NaN or inf")
    R = T[..., :3, :3]
    ax, ay, az = R[..., 0, 2], R[..., 1, 2], R[..., 2, 2]
    sb = np.hypot(ax, ay)
    beta = np.arctan2(sb, az)
    regular = sb > 1e-12
    alpha = np.where(regular, np.arctan2(ax, -ay), 0.0)
    gamma = np.where(regular, np.arctan2(R[..., 2, 0], R[..., 2, 1]),
                     np.arctan2(R[..., 1, 0], R[..., 0, 0]) * np.where(az >= 0, 1.0, -1.0))
    return np.stack([alpha, beta, gamma], axis=-1)


def euler_zxz_matrix(angles) -> np.ndarray:
    """Rotation (..., 3, 3) = Rz(alpha) Rx(beta) Rz(gamma) (eq. 4)."""
    a = np.asarray(angles, float)
    if a.shape[-1] != 3:
        raise ValueError(f"angles: expected shape (..., 3), got {a.shape}")
    ca, sa, cb, sb, cg, sg = (np.cos(a[..., 0]), np.sin(a[..., 0]), np.cos(a[..., 1]), np.sin(a[..., 1]),
                              np.cos(a[..., 2]), np.sin(a[..., 2]))
    return np.stack([
        np.stack([ca * cg - sa * cb * sg, -ca * sg - sa * cb * cg, sa * sb], -1),
        np.stack([sa * cg + ca * cb * sg, -sa * sg + ca * cb * cg, -ca * sb], -1),
        np.stack([sb * sg, sb * cg, cb], -1)], -2)


def pose(position, euler) -> np.ndarray:
    """Homogeneous T (..., 4, 4) from a position (..., 3) and ZXZ Euler angles (..., 3) (eq. 3 inverted)."""
    p = np.asarray(position, float)
    R = euler_zxz_matrix(euler)
    T = np.zeros(np.broadcast_shapes(p.shape[:-1], R.shape[:-2]) + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


# --------------------------------------------------------------------------------------------------
# inverse kinematics, eqs. (6)-(22)
TOL_ORTHO = 1e-6  # max |R^T R - I| entry for a rotation to be accepted
TOL_WRIST = 1e-6  # |sin theta5| below this: wrist singular
TOL_SHOULDER = 1e-6  # wrist centre this close (m) to the base axis: shoulder singular
TOL_ELBOW = 1e-9  # 1 - |cos(theta3 - phi)| below this: elbow stretched / folded


def _wrap(x, B):
    """Into (-pi, pi]."""
    two_pi = 2.0 * math.pi
    return x - two_pi * B.where(x > math.pi, 1.0, 0.0) + two_pi * B.where(x <= -math.pi, 1.0, 0.0)


def _ik_soa(B, R, p, params: ArmParams):
    """Eight branches. Returns a list (branch-major) of (6 angles, reach, wrist, shoulder, elbow)."""
    a1, a2, a3 = params.a[0], params.a[1], params.a[2]
    d1, d4, d6 = params.d[0], params.d[3], params.d[5]
    pi, two_pi = math.pi, 2.0 * math.pi
    nx, ny, nz = R[0][0], R[1][0], R[2][0]
    ox, oy, oz = R[0][1], R[1][1], R[2][1]
    ax, ay, az = R[0][2], R[1][2], R[2][2]
    pwx, pwy, pwz = p[0] - d6 * ax, p[1] - d6 * ay, p[2] - d6 * az  # eqs. (6)-(8), right-hand sides
    rxy = B.sqrt(pwx * pwx + pwy * pwy)
    shoulder = rxy < TOL_SHOULDER
    if B.any(shoulder):  # theta1 undefined: take theta1 = 0 there (flagged)
        safe = B.where(shoulder, 1.0, rxy)
        c1a = B.where(shoulder, 1.0, pwx / safe)
        s1a = B.where(shoulder, 0.0, pwy / safe)
    else:
        c1a, s1a = pwx / rxy, pwy / rxy
    th1a = B.atan2(s1a, c1a)
    th1b = th1a + pi - two_pi * (th1a > 0)
    # projections of the rotation columns on the arm plane of branch a (branch b: negated), so that
    # R36 = R03^T R needs no full 3x3 product: R03 columns are (c1 c23, s1 c23, s23), (s1, -c1, 0),
    # (c1 s23, s1 s23, -c23).
    Xa, Ya = c1a * ax + s1a * ay, s1a * ax - c1a * ay
    Xn, Yn = c1a * nx + s1a * ny, s1a * nx - c1a * ny
    Xo = c1a * ox + s1a * oy
    rho = math.hypot(a3, d4)
    phi = math.atan2(d4, a3)
    cphi, sphi = math.cos(phi), math.sin(phi)
    v = pwz - d1
    out = []
    for i1 in range(2):
        sign1 = 1.0 if i1 == 0 else -1.0
        th1 = th1a if i1 == 0 else th1b
        u = sign1 * rxy - a1
        K = (u * u + v * v - a2 * a2 - rho * rho) / (2.0 * a2 * rho)
        reach = B.abs(K) <= 1.0 + 1e-12
        Kc = B.clip(K, -1.0, 1.0)
        elbow = ((1.0 - B.abs(Kc)) < TOL_ELBOW) & reach
        sd = B.sqrt(1.0 - Kc * Kc)
        delta = B.acos(Kc)
        X1, Y1, Xn1, Yn1, Xo1 = (Xa, Ya, Xn, Yn, Xo) if i1 == 0 else (-Xa, -Ya, -Xn, -Yn, -Xo)
        for i3 in range(2):
            sg = 1.0 if i3 == 0 else -1.0
            if i3 == 0:  # phi + delta in [phi, phi + pi]: wrap above pi
                th3 = phi + delta
                th3 = th3 - two_pi * (th3 > pi)
            else:  # phi - delta in [phi - pi, phi] is inside (-pi, pi]
                th3 = phi - delta
            c3 = cphi * Kc - sg * sphi * sd
            s3 = sphi * Kc + sg * cphi * sd
            A = a2 + a3 * c3 + d4 * s3
            Bq = d4 * c3 - a3 * s3
            c2n = A * u - Bq * v
            s2n = Bq * u + A * v
            nn = B.sqrt(c2n * c2n + s2n * s2n)
            if B.any(nn < 1e-300):  # wrist centre on the joint-2 axis (folded elbow): flagged singular
                nsafe = B.where(nn < 1e-300, 1.0, nn)
                c2 = B.where(nn < 1e-300, 1.0, c2n / nsafe)
                s2 = B.where(nn < 1e-300, 0.0, s2n / nsafe)
            else:
                c2, s2 = c2n / nn, s2n / nn
            th2 = B.atan2(s2, c2)
            c23 = c2 * c3 - s2 * s3
            s23 = s2 * c3 + c2 * s3
            r13 = c23 * X1 + s23 * az
            r23 = Y1
            r33 = s23 * X1 - c23 * az
            r31 = s23 * Xn1 - c23 * nz
            r32 = s23 * Xo1 - c23 * oz
            s5 = B.sqrt(r13 * r13 + r23 * r23)
            wrist = s5 < TOL_WRIST
            th5 = B.atan2(s5, r33)
            th4 = B.atan2(r23, r13)
            th6 = B.atan2(r32, -r31)
            if B.any(wrist):  # only theta4 + theta6 = atan2(r21, r11) is defined: theta4 = 0
                r11 = c23 * Xn1 + s23 * nz
                th4 = B.where(wrist, 0.0, th4)
                th6 = B.where(wrist, B.atan2(Yn1, r11), th6)
            out.append(((th1, th2, th3, th4, th5, th6), reach, wrist, shoulder, elbow))
            th4b = th4 + pi - two_pi * (th4 > 0)
            th6b = th6 + pi - two_pi * (th6 > 0)
            out.append(((th1, th2, th3, th4b, -th5, th6b), reach, wrist, shoulder, elbow))
    return out


def _into_limits(q: np.ndarray, params: ArmParams) -> np.ndarray:
    """Shift angles by 2 pi into the joint range where that is possible (q in (-pi, pi])."""
    lo, hi = params.lower, params.upper
    q = np.where(q < lo, q + 2 * np.pi, q)
    q = np.where(q > hi, q - 2 * np.pi, q)
    return q


def _pose_ok_soa(c):
    """(N,) bool from the 12 pose components (R row-major with p) plus the bottom row (4 more):
    finite, orthonormal within TOL_ORTHO, right-handed, bottom row (0, 0, 0, 1)."""
    finite = np.isfinite(c).all(axis=0)
    r = [np.where(finite, c[k], 0.0) for k in range(16)]
    c0, c1, c2 = (r[0], r[4], r[8]), (r[1], r[5], r[9]), (r[2], r[6], r[10])
    err = np.abs(S.dot(c0, c0) - 1.0)
    for a, b in ((c1, c1), (c2, c2)):
        err = np.maximum(err, np.abs(S.dot(a, b) - 1.0))
    for a, b in ((c0, c1), (c0, c2), (c1, c2)):
        err = np.maximum(err, np.abs(S.dot(a, b)))
    det = S.dot(S.cross(c0, c1), c2)
    bottom = np.maximum(np.maximum(np.abs(r[12]), np.abs(r[13])), np.maximum(np.abs(r[14]), np.abs(r[15] - 1.0)))
    return finite & (err <= TOL_ORTHO) & (det > 0) & (bottom <= 1e-9)


def _pose_ok(T: np.ndarray) -> np.ndarray:
    """(N,) bool for poses (N, 4, 4); see :func:`_pose_ok_soa`."""
    return _pose_ok_soa(np.ascontiguousarray(T.reshape(T.shape[0], 16).T))


_IDENTITY16 = np.eye(4).reshape(16)


def ik(T, params: ArmParams = DEFAULT, return_info: bool = False):
    """All eight IK branches of flange poses ``T (..., 4, 4)``: ``q (..., 8, 6)``, ``valid (..., 8)``.

    ``valid`` is False for bad poses (NaN/inf, non-orthonormal, reflected), unreachable poses, singular
    branches (wrist, shoulder, elbow) and branches outside the joint limits; q is always finite. With
    ``return_info=True`` a third value, a dict of boolean (..., 8) arrays: ``bad_input``, ``reachable``,
    ``singular_wrist``, ``singular_shoulder``, ``singular_elbow``, ``within_limits``.
    Batches are processed in cache-sized chunks on a thread pool (``IROBOTICS_ARM_THREADS``, default 2).
    """
    T = np.asarray(T, dtype=float)
    if T.ndim < 2 or T.shape[-2:] != (4, 4):
        raise ValueError(f"T: expected shape (..., 4, 4), got {T.shape}")
    shape = T.shape[:-2]
    comps = np.ascontiguousarray(T.reshape(-1, 16).T)  # (16, N)
    N = comps.shape[1]
    q_out = np.empty((N_BRANCHES, N_JOINTS, N))
    flags = np.empty((6, N_BRANCHES, N), dtype=bool)  # ok, reach, wrist, shoulder, elbow, inside
    lo_lim, hi_lim = params.lower, params.upper
    two_pi = 2.0 * math.pi

    def run(lo, hi):
        c = comps[:, lo:hi]
        ok = _pose_ok_soa(c)
        if not ok.all():
            c = np.where(ok, c, _IDENTITY16[:, None])
        R = ((c[0], c[1], c[2]), (c[4], c[5], c[6]), (c[8], c[9], c[10]))
        p = (c[3], c[7], c[11])
        for b, (q, reach, wrist, shoulder, elbow) in enumerate(_ik_soa(NumpyBackend, R, p, params)):
            inside = None
            for j in range(N_JOINTS):
                qj = q[j]
                if lo_lim[j] > -math.pi:  # shift into the range (cheap where-free arithmetic)
                    qj = qj + two_pi * (qj < lo_lim[j])
                if hi_lim[j] < math.pi:
                    qj = qj - two_pi * (qj > hi_lim[j])
                q_out[b, j, lo:hi] = qj
                inj = (qj >= lo_lim[j] - 1e-9) & (qj <= hi_lim[j] + 1e-9) if (lo_lim[j] > -math.pi or hi_lim[j] < math.pi) else None
                if inj is not None:
                    inside = inj if inside is None else inside & inj
            flags[0, b, lo:hi] = ok
            flags[1, b, lo:hi] = reach
            flags[2, b, lo:hi] = wrist
            flags[3, b, lo:hi] = shoulder
            flags[4, b, lo:hi] = elbow
            flags[5, b, lo:hi] = True if inside is None else inside

    _map_chunks(run, N)
    ok, reach, wrist, shoulder, elbow, inside = flags
    valid = ok & reach & ~wrist & ~shoulder & ~elbow & inside
    q_view = q_out.transpose(2, 0, 1).reshape(*shape, N_BRANCHES, N_JOINTS)
    valid = valid.T.reshape(*shape, N_BRANCHES)
    if not return_info:
        return q_view, valid
    info = {k: v.T.reshape(*shape, N_BRANCHES) for k, v in dict(
        bad_input=~ok, reachable=reach & ok, singular_wrist=wrist & ok, singular_shoulder=shoulder & ok,
        singular_elbow=elbow & ok, within_limits=inside).items()}
    return q_view, valid, info


def _ik_scalar(T: np.ndarray, params: ArmParams):
    """Eight branches of one pose with Python floats; (q (8, 6), flags (8, 4)) (no input checks)."""
    R = tuple(tuple(float(T[r, c]) for c in range(3)) for r in range(3))
    p = tuple(float(T[r, 3]) for r in range(3))
    rows = _ik_soa(ScalarBackend, R, p, params)
    q = np.array([r[0] for r in rows], float)
    flags = np.array([r[1:] for r in rows], bool)
    return _into_limits(q, params), flags


def closest_branch(q_branches, valid, q_ref, params: ArmParams = DEFAULT, weights=None):
    """The valid branch nearest to ``q_ref`` (weighted L2 in joint space); (q (..., 6), found (...,)).

    Joints whose range exceeds 2 pi (4 and 6) also consider the +-2 pi alternative of each branch that
    stays inside the limits, so a continuous motion never jumps by a turn. Where no branch is valid,
    ``q_ref`` itself is returned with ``found = False``.
    """
    qb = np.asarray(q_branches, float)
    valid = np.asarray(valid, bool)
    q_ref = np.asarray(q_ref, float)
    w = np.ones(N_JOINTS) if weights is None else np.asarray(weights, float)
    # unwrap every joint towards the reference when the shifted angle stays in range
    diff = qb - q_ref[..., None, :]
    for shift in (-2 * np.pi, 2 * np.pi):
        alt = qb + shift
        ok = (alt >= params.lower) & (alt <= params.upper) & (np.abs(alt - q_ref[..., None, :]) < np.abs(diff))
        qb = np.where(ok, alt, qb)
        diff = qb - q_ref[..., None, :]
    cost = np.where(valid, np.sum(w * diff**2, axis=-1), np.inf)
    best = np.argmin(cost, axis=-1)
    q = np.take_along_axis(qb, best[..., None, None], axis=-2)[..., 0, :]
    found = np.any(valid, axis=-1)
    return np.where(found[..., None], q, q_ref), found


def ik_single(T, q_ref=None, params: ArmParams = DEFAULT) -> np.ndarray:
    """One flange pose -> joint angles (6,), the valid branch closest to ``q_ref`` (first valid if None).

    Raises :class:`IKError` naming why no branch is valid, ``ValueError`` for a wrong shape.
    """
    T = np.asarray(T, float)
    if T.shape != (4, 4):
        raise ValueError(f"T: expected shape (4, 4), got {T.shape}")
    if not np.all(np.isfinite(T)):
        raise IKError("pose contains NaN or inf")
    R = T[:3, :3]
    if (np.abs(R.T @ R - np.eye(3)).max() > TOL_ORTHO or np.linalg.det(R) <= 0
            or np.abs(T[3] - [0.0, 0.0, 0.0, 1.0]).max() > 1e-9):
        raise IKError("rotation is not orthonormal / right-handed, or the bottom row is not (0, 0, 0, 1)")
    q, flags = _ik_scalar(T, params)
    reach, wrist, shoulder, elbow = flags.T
    inside = within_limits(q, params)
    valid = reach & ~wrist & ~shoulder & ~elbow & inside
    if not valid.any():
        if not reach.any():
            pw = T[:3, 3] - params.d[5] * T[:3, 2]
            raise IKError(f"unreachable: wrist centre {np.round(pw, 4).tolist()} m is outside the workspace")
        cand = reach & inside
        if not cand.any() and (shoulder | wrist | elbow)[reach].all():
            cand = reach  # the singularity, not the limits, is the reason
        if not cand.any():
            raise IKError("every reachable branch is outside the joint limits of Table 1")
        if shoulder[cand].all():
            raise IKError("singular: shoulder (wrist centre on the base axis, theta1 undefined)")
        if wrist[cand].all():
            raise IKError("singular: wrist (theta5 = 0, only theta4 + theta6 defined)")
        if elbow[cand].all():
            raise IKError("singular: elbow stretched or folded (theta3 at the boundary of its workspace)")
        raise IKError("singular: every branch inside the limits is at a wrist, shoulder or elbow singularity")
    if q_ref is None:
        return q[np.argmax(valid)]
    qr = _as_q(q_ref, "q_ref")
    return closest_branch(q, valid, qr, params)[0]


# --------------------------------------------------------------------------------------------------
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


def _rnea_soa(B, q, qd, qdd, tip_wrench, consts, gravity: bool = True):
    """tau (6 components). ``qd``/``qdd`` may be None (zero); ``tip_wrench`` (f, n) exerted by link 6 on
    the outside at the flange, in the flange frame, or None."""
    rot, offsets, links = consts["rot"], consts["offsets"], consts["links"]
    zero3 = (0.0, 0.0, 0.0)
    w, wd = zero3, zero3
    vd = (0.0, 0.0, consts["gravity"]) if gravity else zero3  # base acceleration -g (Craig's trick)
    cs = []
    Fs, Ns = [], []
    for i in range(N_JOINTS):
        c, s = B.cos(q[i]), B.sin(q[i])
        cs.append((c, s))
        ca, sa = rot[i]
        P = offsets[i]
        qdi = 0.0 if qd is None else qd[i]
        qddi = 0.0 if qdd is None else qdd[i]
        # eq. (35): linear acceleration of this frame's origin, then rotate into the new frame
        acc = B.vadd(B.cross(wd, P), B.cross(w, B.cross(w, P)), vd)
        vd = B.rotz_t(c, s, B.rotx_t(ca, sa, acc))
        w_rot = B.rotz_t(c, s, B.rotx_t(ca, sa, w))
        # eqs. (33)-(34)
        wd_rot = B.rotz_t(c, s, B.rotx_t(ca, sa, wd))
        w = (w_rot[0], w_rot[1], B.add(w_rot[2], qdi))
        wd = (B.add(wd_rot[0], B.mul(w_rot[1], qdi)), B.sub(wd_rot[1], B.mul(w_rot[0], qdi)), B.add(wd_rot[2], qddi))
        m, com, I = links[i]
        # acceleration of the centre of mass and eq. (36)
        acc_c = B.vadd(B.cross(wd, com), B.cross(w, B.cross(w, com)), vd)
        Fs.append(B.vscale(m, acc_c))
        Ns.append(B.vadd(B.matvec(I, wd), B.cross(w, B.matvec(I, w))))
    # inward recursion, eqs. (37)-(40)
    if tip_wrench is None:
        f, nmom = zero3, zero3
    else:
        f, nmom = tip_wrench
    P_next = consts["tip"]
    tau = [None] * N_JOINTS
    for i in reversed(range(N_JOINTS)):
        if i < N_JOINTS - 1:
            c, s = cs[i + 1]
            ca, sa = rot[i + 1]
            f_rot = B.rotx(ca, sa, B.rotz(c, s, f))
            n_rot = B.rotx(ca, sa, B.rotz(c, s, nmom))
            P_next = offsets[i + 1]
        else:
            f_rot, n_rot = f, nmom  # flange frame has the orientation of body 6
        m, com, I = links[i]
        f_new = B.vadd(f_rot, Fs[i])
        n_new = B.vadd(Ns[i], n_rot, B.cross(com, Fs[i]), B.cross(P_next, f_rot))
        f, nmom = f_new, n_new
        tau[i] = B.add(nmom[2], B.mul(consts["armature"][i], 0.0 if qdd is None else qdd[i]))
    return tau


def _prepare_wrench(f_ext, q_flat, frame: str, params: ArmParams, n: int):
    """Tip wrench (f, n) exerted BY link 6 on the environment in the flange frame: minus ``f_ext``."""
    w = np.asarray(f_ext, float)
    if w.shape[-1] != 6:
        raise ValueError(f"f_ext: expected shape (..., 6) (force, moment), got {w.shape}")
    if not np.all(np.isfinite(w)):
        raise ValueError("f_ext: contains NaN or inf")
    w = np.broadcast_to(w, (n, 6)) if w.ndim == 1 else w.reshape(n, 6)
    if frame == "world":
        R = fk(q_flat, params, check_limits=False)[:, :3, :3]
        w = np.concatenate([np.einsum("nji,nj->ni", R, w[:, :3]), np.einsum("nji,nj->ni", R, w[:, 3:])], axis=1)
    elif frame != "flange":
        raise ValueError(f"frame: 'flange' or 'world', got {frame!r}")
    return np.ascontiguousarray(-w.T)


def inverse_dynamics(q, qd, qdd, f_ext=None, params: ArmParams = DEFAULT, *, frame: str = "flange",
                     check_limits: bool = True) -> np.ndarray:
    """Joint torques ``tau (..., 6)`` for (q, qd, qdd) (..., 6): recursive Newton-Euler, eqs. (33)-(40).

    ``f_ext (..., 6)``: the wrench (force, moment about the flange origin) that the environment applies
    *on* the flange, expressed in the flange frame (``frame="flange"``, what the wrist F/T sensor reads)
    or the base frame (``frame="world"``). Then ``tau = M qdd + c + g - J^T f_ext``. Rigid body plus rotor
    inertia; friction and viscous damping are :func:`friction` / ``params.damping``.
    """
    q = _as_q(q)
    qd = _as_q(qd, "qd")
    qdd = _as_q(qdd, "qdd")
    shape = np.broadcast_shapes(q.shape, qd.shape, qdd.shape)
    if check_limits:
        check_joint_limits(q, params)
    q, qd, qdd = (np.broadcast_to(x, shape).reshape(-1, N_JOINTS) for x in (q, qd, qdd))
    n = q.shape[0]
    wt = None if f_ext is None else _prepare_wrench(f_ext, q, frame, params, n)
    return _rnea_batched(q, qd, qdd, wt, params, gravity=True).reshape(shape)


def _rnea_batched(q, qd, qdd, wt, params, gravity=True):
    n = q.shape[0]
    consts = _rnea_constants(params)
    qt, qdt = np.ascontiguousarray(q.T), None if qd is None else np.ascontiguousarray(qd.T)
    qddt = None if qdd is None else np.ascontiguousarray(qdd.T)
    tau = np.empty((N_JOINTS, n))

    def run(lo, hi):
        qq = [qt[j, lo:hi] for j in range(N_JOINTS)]
        vv = None if qdt is None else [qdt[j, lo:hi] for j in range(N_JOINTS)]
        aa = None if qddt is None else [qddt[j, lo:hi] for j in range(N_JOINTS)]
        tip = None if wt is None else ((wt[0, lo:hi], wt[1, lo:hi], wt[2, lo:hi]), (wt[3, lo:hi], wt[4, lo:hi], wt[5, lo:hi]))
        res = _rnea_soa(NumpyBackend, qq, vv, aa, tip, consts, gravity)
        for j in range(N_JOINTS):
            tau[j, lo:hi] = res[j]

    _map_chunks(run, n)
    return tau.T


def inverse_dynamics_scalar(q, qd=None, qdd=None, f_ext=None, params: ArmParams = DEFAULT, gravity: bool = True) -> np.ndarray:
    """:func:`inverse_dynamics` of one configuration with Python floats (for 1 kHz loops); flange-frame
    ``f_ext``; no input checks (the caller has checked)."""
    consts = _rnea_constants(params)
    tip = None
    if f_ext is not None:
        w = [-float(x) for x in f_ext]
        tip = (tuple(w[:3]), tuple(w[3:]))
    tau = _rnea_soa(ScalarBackend, [float(x) for x in q], None if qd is None else [float(x) for x in qd],
                    None if qdd is None else [float(x) for x in qdd], tip, consts, gravity)
    return np.array(tau, float)


def gravity(q, params: ArmParams = DEFAULT, check_limits: bool = True) -> np.ndarray:
    """Gravity torques g(q) (..., 6): inverse dynamics with zero velocity and acceleration (Section VI)."""
    q = _as_q(q)
    if check_limits:
        check_joint_limits(q, params)
    shape = q.shape
    return _rnea_batched(q.reshape(-1, N_JOINTS), None, None, None, params).reshape(shape)


def inward_dynamics(q, f_ext, params: ArmParams = DEFAULT, *, frame: str = "flange", check_limits: bool = True) -> np.ndarray:
    """Joint torques produced by an external flange wrench ``f_ext`` (= J^T f_ext): the inward recursion
    eqs. (37)-(40) alone (no motion, no gravity), as used for force-compliance teaching (Fig. 5)."""
    q = _as_q(q)
    if check_limits:
        check_joint_limits(q, params)
    shape = q.shape
    flat = q.reshape(-1, N_JOINTS)
    wt = _prepare_wrench(f_ext, flat, frame, params, flat.shape[0])
    return -_rnea_batched(flat, None, None, wt, params, gravity=False).reshape(shape)


def friction(qd, params: ArmParams = DEFAULT, velocity_eps: float = 0.0) -> np.ndarray:
    """Constant (Coulomb) joint friction 0.3 N m * sign(qd) (Section VII), opposing the motion.

    Returned as the torque the friction *exerts* (negative for positive qd). ``velocity_eps > 0`` smooths
    the sign with tanh(qd / eps). Compensation adds ``-friction(qd)``.
    """
    qd = _as_q(qd, "qd")
    fc = np.asarray(params.friction, float)
    sgn = np.sign(qd) if velocity_eps <= 0 else np.tanh(qd / velocity_eps)
    return -fc * sgn


def mass_matrix(q, params: ArmParams = DEFAULT) -> np.ndarray:
    """M(q) (6, 6) from six RNEA calls (tau(q, 0, e_i) - g(q)), rotor inertia included."""
    q = _as_q(q)
    eye = np.eye(N_JOINTS)
    taus = inverse_dynamics(np.broadcast_to(q, (N_JOINTS, N_JOINTS)), np.zeros((N_JOINTS, N_JOINTS)), eye, params=params,
                            check_limits=False)
    return (taus - gravity(q, params, check_limits=False)).T


# --------------------------------------------------------------------------------------------------
# MuJoCo model
@dataclass(frozen=True)
class ContactSpec:
    """A spring-mounted platen: a load-cell block or a compliant surface (``f_e = K_e (x_e - z)``).

    The platen top sits at ``position`` (x, y, z of the top centre) when unloaded; it slides along z on a
    spring of ``stiffness`` (N/m) with ``damping`` (N s/m). The probe-platen contact itself is made
    stiff (``solref``), so the measured force is the spring's.
    """

    kind: str = "load_cell"  # "load_cell" or "surface"
    position: tuple = (0.45, 0.0, 0.25)
    stiffness: float = 5000.0
    damping: float = 50.0
    half_size: tuple = (0.05, 0.05, 0.02)
    mass: float = 0.5
    friction: float = 0.0  # probe-platen friction coefficient (0: frictionless, condim 1)
    solref: tuple = (0.002, 1.0)


def _fmt(v) -> str:
    return " ".join(f"{float(x):.12g}" for x in np.ravel(v))


def _inertial_xml(mass, com, inertia) -> str:
    I = np.asarray(inertia)
    full = [I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]
    return f'<inertial pos="{_fmt(com)}" mass="{mass:.12g}" fullinertia="{_fmt(full)}"/>'


def mjcf(params: ArmParams = DEFAULT, contact: ContactSpec | None = None, timestep: float = 0.001,
         frictionloss: bool = True) -> str:
    """The MJCF text of the arm, generated from the same DH parameters and mass properties as the
    kinematics and dynamics (body frames at the joints: body i+1 sits at Tz(d_i) Tx(a_i) Rx(alpha_i) of
    body i). Torque-mode motors, joint limits, friction, a 6-axis F/T sensor at the flange and optionally
    a spring-mounted load cell or compliant surface."""
    links = params.link_inertials()
    segs = params.link_segments()
    colors = ["0.9 0.9 0.9 1", "0.95 0.55 0.1 1", "0.9 0.9 0.9 1", "0.95 0.55 0.1 1", "0.9 0.9 0.9 1", "0.3 0.3 0.3 1"]
    body_xml = ""
    close = ""
    for i in range(N_JOINTS):
        if i == 0:
            pos, quat = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0)
        else:
            al = params.alpha[i - 1]
            pos = (params.a[i - 1], 0.0, params.d[i - 1])
            quat = (math.cos(al / 2), math.sin(al / 2), 0.0, 0.0)
        m, com, I = links[i]
        p0, p1 = segs[i]
        fl = params.friction[i] if frictionloss else 0.0
        body_xml += (
            f'<body name="link{i + 1}" pos="{_fmt(pos)}" quat="{_fmt(quat)}">'
            f'<joint name="j{i + 1}" type="hinge" axis="0 0 1" range="{params.lower_deg[i]} {params.upper_deg[i]}" '
            f'limited="true" armature="{params.armature[i]}" damping="{params.damping[i]}" frictionloss="{fl}"/>'
            f'{_inertial_xml(m, com, I)}'
            f'<geom type="capsule" fromto="{_fmt(p0)} {_fmt(p1)}" size="{params.radii[i] * 0.8:.6g}" rgba="{colors[i]}" '
            f'contype="0" conaffinity="0" group="1"/>')
        close += "</body>"
    flange = f'<site name="flange" pos="{_fmt((params.a[5], 0.0, params.d[5]))}" size="0.006" rgba="1 0 0 1"/>'
    tool = ""
    if params.tool_mass > 0:
        mt, ct, it = params.tool_inertial()
        L, r = params.tool_length, params.tool_radius
        tool = (f'<body name="tool" pos="{_fmt((params.a[5], 0.0, params.d[5]))}">'
                f'{_inertial_xml(mt, ct, it)}'
                f'<site name="ft_sensor" pos="0 0 0" size="0.008" rgba="0 0 1 1"/>'
                f'<site name="tcp" pos="0 0 {L:.12g}" size="0.004" rgba="0 1 0 1"/>'
                f'<geom name="probe_shaft" type="cylinder" fromto="0 0 0 0 0 {L - r:.12g}" size="{r * 0.6:.6g}" '
                f'contype="0" conaffinity="0" rgba="0.2 0.2 0.8 1"/>'
                f'<geom name="probe_tip" type="sphere" pos="0 0 {L - r:.12g}" size="{r:.12g}" contype="1" conaffinity="1" '
                f'condim="{1 if (contact is None or contact.friction == 0) else 3}" '
                f'friction="{0 if contact is None else contact.friction} 0.005 0.0001" '
                f'solref="{_fmt(contact.solref if contact else (0.002, 1.0))}" rgba="0.2 0.2 0.8 1"/>'
                f'</body>')
    env_xml = ""
    if contact is not None:
        if contact.kind not in ("load_cell", "surface"):
            raise ValueError(f"contact.kind: 'load_cell' or 'surface', got {contact.kind!r}")
        hx, hy, hz = contact.half_size
        x, y, z = contact.position
        pre = contact.mass * params.gravity / contact.stiffness  # spring preload: unloaded top at z
        color = "0.2 0.7 0.3 1" if contact.kind == "load_cell" else "0.6 0.6 0.9 0.8"
        env_xml = (f'<body name="platen" pos="{_fmt((x, y, z - hz))}">'
                   f'<joint name="platen_z" type="slide" axis="0 0 1" stiffness="{contact.stiffness:.12g}" '
                   f'damping="{contact.damping:.12g}" springref="{pre:.12g}"/>'
                   f'<geom name="platen" type="box" size="{_fmt((hx, hy, hz))}" mass="{contact.mass:.12g}" '
                   f'contype="1" conaffinity="1" condim="{1 if contact.friction == 0 else 3}" '
                   f'friction="{contact.friction} 0.005 0.0001" solref="{_fmt(contact.solref)}" rgba="{color}"/>'
                   f'</body>'
                   f'<body name="platen_base" pos="{_fmt((x, y, (z - 2 * hz - 0.02) / 2))}">'
                   f'<geom type="box" size="{_fmt((hx * 0.8, hy * 0.8, max((z - 2 * hz - 0.02) / 2, 0.005)))}" '
                   f'contype="0" conaffinity="0" rgba="0.3 0.3 0.3 1"/></body>')
    actuators = "".join(
        f'<motor name="m{i + 1}" joint="j{i + 1}" gear="1" ctrllimited="true" '
        f'ctrlrange="{-params.torque_limit[i]} {params.torque_limit[i]}"/>' for i in range(N_JOINTS))
    sensors = ""
    if params.tool_mass > 0:
        sensors = '<force name="ft_force" site="ft_sensor"/><torque name="ft_torque" site="ft_sensor"/>'
    if contact is not None:
        sensors += '<jointpos name="platen_z" joint="platen_z"/>'
    return f"""<mujoco model="hiwin_ra605">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="{timestep:.12g}" gravity="0 0 {-params.gravity:.12g}" integrator="implicitfast"/>
  <visual><global offwidth="640" offheight="480"/></visual>
  <worldbody>
    <light pos="0.5 -1 2" dir="-0.3 0.5 -1"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba="0.85 0.85 0.85 1" contype="0" conaffinity="0"/>
    <geom name="pedestal" type="cylinder" fromto="0 0 0 0 0 0.18" size="0.11" rgba="0.4 0.4 0.4 1" contype="0" conaffinity="0"/>
    {body_xml}{flange}{tool}{close}
    {env_xml}
  </worldbody>
  <actuator>{actuators}</actuator>
  <sensor>{sensors}</sensor>
</mujoco>"""


def mujoco_model(params: ArmParams = DEFAULT, contact: ContactSpec | None = None, timestep: float = 0.001,
                 frictionloss: bool = True):
    """The ``mujoco.MjModel`` of the arm (see :func:`mjcf`). Arm joints are qpos[0:6]."""
    import mujoco

    return mujoco.MjModel.from_xml_string(mjcf(params, contact, timestep, frictionloss))
