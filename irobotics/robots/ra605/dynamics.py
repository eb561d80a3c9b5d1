"""HIWIN RA605 dynamics: recursive Newton-Euler inverse / inward dynamics, gravity, friction, mass matrix.

Paper: Tsai, Chan, Lin, Tai, "EtherCAT-based impedance control and force compliance teaching of a 6-DOF
industrial robotic manipulator", iRobotics 2(3), 2019, Sections III, IV and VI.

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

import numpy as np

from irobotics.robots.ra605._parallel import _map_chunks
from irobotics.robots.ra605._soa import NumpyBackend, ScalarBackend
from irobotics.robots.ra605.kinematics import fk
from irobotics.robots.ra605.params import DEFAULT, N_JOINTS, ArmParams, _as_q, _rnea_constants, check_joint_limits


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
