"""HIWIN RA605 kinematics: DH forward kinematics (eqs. 1-2), ZXZ Euler angles (eqs. 3-4), analytic IK.

Paper: Tsai, Chan, Lin, Tai, "EtherCAT-based impedance control and force compliance teaching of a 6-DOF
industrial robotic manipulator", iRobotics 2(3), 2019, Sections III, IV and VI.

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
"""

from __future__ import annotations

import math

import numpy as np

from irobotics.robots.ra605 import _soa as S
from irobotics.robots.ra605._parallel import _map_chunks
from irobotics.robots.ra605._soa import NumpyBackend, ScalarBackend
from irobotics.robots.ra605.params import DEFAULT, N_BRANCHES, N_JOINTS, ArmParams, IKError, _as_q, _rnea_constants, check_joint_limits, within_limits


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
