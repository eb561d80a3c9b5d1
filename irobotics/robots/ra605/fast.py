"""Batched flange pose and gravity torques of many RA605 configurations in few numpy operations.

Paper: Tsai, Chan, Lin, Tai, iRobotics 2(3), 2019: the DH chain of eqs. (1)-(2) and the gravity part of the
Newton-Euler equations (eqs. 32-40, Section VI's gravity compensation).

The 1 kHz batched controllers need the flange pose and ``g(q)`` of N arms every millisecond. The SOA code of
:mod:`.kinematics` / :mod:`.dynamics` spends its time in Python per operation (fine for big batches, slow for
N ~ 100 at 1 kHz), so here the body frames come from the chain ``T_i = T_{i-1} Tz(d) Tx(a) Rx(alpha) Rz(q_i)``
on ``(N, 3, 3)`` / ``(N, 3)`` arrays (the same product as eq. 2), and gravity from the Jacobian-transpose sum
``g_i(q) = g [z_i x (sum_{k >= i} m_k p_ck - M_i o_i)]_z`` (``z_i``, ``o_i``: axis and origin of joint i,
``p_ck`` the centres of mass, tool merged into link 6). Both agree with :func:`~.kinematics.fk` and
:func:`~.dynamics.gravity` to rounding (tested).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from irobotics.robots.ra605.params import DEFAULT, N_JOINTS, ArmParams


@lru_cache(maxsize=8)
def _consts(params: ArmParams):
    links = params.rnea_inertials()
    masses = np.array([m for m, _, _ in links])
    coms = np.array([c for _, c, _ in links])  # (6, 3) in each body frame
    rx = []
    for al in params.alpha:
        ca, sa = math.cos(al), math.sin(al)
        rx.append(np.array([[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]]))
    offsets = [np.array([params.a[i], 0.0, params.d[i]]) for i in range(N_JOINTS)]
    return masses, coms, rx, offsets, float(params.gravity)


def frames(q, params: ArmParams = DEFAULT):
    """Body frames of the six joints: rotations (6, N, 3, 3) and origins (6, N, 3) for ``q (N, 6)``."""
    masses, coms, rx, offsets, _ = _consts(params)
    n = q.shape[0]
    R = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
    p = np.zeros((n, 3))
    Rs, ps = [], []
    c_all, s_all = np.cos(q), np.sin(q)
    for i in range(N_JOINTS):
        if i > 0:
            p = p + R @ offsets[i - 1]
            R = R @ rx[i - 1]
        c, s = c_all[:, i:i + 1], s_all[:, i:i + 1]
        c0, c1 = R[:, :, 0], R[:, :, 1]
        R = np.stack([c * c0 + s * c1, c * c1 - s * c0, R[:, :, 2]], axis=2)
        Rs.append(R)
        ps.append(p)
    return Rs, ps


def flange_and_gravity(q, params: ArmParams = DEFAULT):
    """``(T (N, 4, 4) flange poses, g (N, 6) gravity torques)`` of ``q (N, 6)`` (no limit check)."""
    masses, coms, rx, offsets, grav = _consts(params)
    q = np.asarray(q, float)
    Rs, ps = frames(q, params)
    n = q.shape[0]
    T = np.zeros((n, 4, 4))
    R6 = Rs[-1] @ rx[-1]
    T[:, :3, :3] = R6
    T[:, :3, 3] = ps[-1] + Rs[-1] @ offsets[-1]
    T[:, 3, 3] = 1.0
    mp = np.zeros((n, 3))  # sum over the subtree of m_k p_ck
    M = 0.0
    tau = np.empty((n, N_JOINTS))
    for i in reversed(range(N_JOINTS)):
        mp = mp + masses[i] * (ps[i] + Rs[i] @ coms[i])
        M += masses[i]
        z = Rs[i][:, :, 2]
        r = mp - M * ps[i]
        tau[:, i] = grav * (z[:, 0] * r[:, 1] - z[:, 1] * r[:, 0])
    return T, tau
