"""RA605 kinematics against independent oracles: MuJoCo's site pose, scipy's Euler angles, fk o ik."""

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from irobotics.robots import ra605 as A

P = A.DEFAULT


def random_q(n, seed=0, wrist_margin=0.05):
    rng = np.random.default_rng(seed)
    q = rng.uniform(P.lower, P.upper, (n, 6))
    return q[np.abs(np.sin(q[:, 4])) > wrist_margin]


def test_fk_equals_mujoco_flange_site():
    model = A.mujoco_model(P)
    data = mujoco.MjData(model)
    q = random_q(300, seed=1, wrist_margin=0.0)
    T = A.fk(q)
    sid = model.site("flange").id
    tcp = model.site("tcp").id
    for i in range(len(q)):
        data.qpos[:6] = q[i]
        mujoco.mj_kinematics(model, data)
        np.testing.assert_allclose(data.site_xpos[sid], T[i, :3, 3], atol=1e-9)
        np.testing.assert_allclose(data.site_xmat[sid].reshape(3, 3), T[i, :3, :3], atol=1e-9)
        np.testing.assert_allclose(data.site_xpos[tcp], A.flange_to_tcp(T[i])[:3, 3], atol=1e-9)
    np.testing.assert_allclose(A.fk_scalar(q[0]), T[0], atol=1e-12)


def test_wrist_centre_matches_eqs_6_to_8():
    q = random_q(50, seed=2)
    T = A.fk(q)
    pw = T[:, :3, 3] - P.d[5] * T[:, :3, 2]
    c1, s1 = np.cos(q[:, 0]), np.sin(q[:, 0])
    c2, s2 = np.cos(q[:, 1]), np.sin(q[:, 1])
    c23, s23 = np.cos(q[:, 1] + q[:, 2]), np.sin(q[:, 1] + q[:, 2])
    a1, a2, a3, d1, d4 = P.a[0], P.a[1], P.a[2], P.d[0], P.d[3]
    r = a1 + a2 * c2 + a3 * c23 + d4 * s23
    np.testing.assert_allclose(pw[:, 0], c1 * r, atol=1e-12)
    np.testing.assert_allclose(pw[:, 1], s1 * r, atol=1e-12)
    np.testing.assert_allclose(pw[:, 2], d1 + a2 * s2 - d4 * c23 + a3 * s23, atol=1e-12)


def test_euler_zxz_against_scipy():
    q = random_q(200, seed=3)
    T = A.fk(q)
    eul = A.euler_zxz(T)
    ref = Rotation.from_matrix(T[:, :3, :3]).as_euler("ZXZ")  # intrinsic z-x-z = Rz Rx Rz
    np.testing.assert_allclose(A.euler_zxz_matrix(eul), T[:, :3, :3], atol=1e-12)
    np.testing.assert_allclose(A.euler_zxz_matrix(ref), T[:, :3, :3], atol=1e-12)
    np.testing.assert_allclose(A.pose(T[:, :3, 3], eul), T, atol=1e-12)
    # gimbal case beta = 0: still a valid decomposition
    Rz = A.euler_zxz_matrix([0.3, 0.0, 0.4])
    np.testing.assert_allclose(A.euler_zxz_matrix(A.euler_zxz(Rz)), Rz, atol=1e-12)


def test_ik_round_trip_and_branch_completeness():
    q = random_q(20000, seed=4)
    T = A.fk(q)
    qb, valid, info = A.ik(T, return_info=True)
    assert qb.shape == (len(q), 8, 6) and valid.shape == (len(q), 8)
    assert np.all(np.isfinite(qb))
    Tb = A.fk(qb, check_limits=False)
    pos = np.linalg.norm(Tb[..., :3, 3] - T[:, None, :3, 3], axis=-1)[valid] * 1e3  # mm
    rot = np.abs(Tb[..., :3, :3] - T[:, None, :3, :3]).max(axis=(-1, -2))[valid]
    assert pos.mean() <= 1e-9 and pos.max() <= 1e-6, (pos.mean(), pos.max())
    assert rot.max() <= 1e-9
    # every valid branch is inside the limits; the original configuration is one of the branches
    assert A.within_limits(qb[valid]).all()
    d = np.abs(np.angle(np.exp(1j * (qb - q[:, None, :])))).max(-1)
    hit = (d < 1e-6) & valid
    assert hit.any(axis=1).all()
    # every reachable, non-singular branch solves the pose, limits or not, and they are distinct solutions
    ok = info["reachable"] & ~info["singular_wrist"] & ~info["singular_elbow"] & ~info["singular_shoulder"]
    err_all = np.linalg.norm(Tb[..., :3, 3] - T[:, None, :3, 3], axis=-1)[ok]
    assert err_all.max() <= 1e-9
    full = ok.all(axis=1)
    assert full.mean() > 0.5  # both theta1 solutions reachable for most poses
    qa = qb[full][:200]
    gaps = np.abs(np.angle(np.exp(1j * (qa[:, :, None, :] - qa[:, None, :, :])))).max(-1) + np.eye(8) * 10
    assert gaps.min() > 1e-6


def test_ik_single_and_closest_branch():
    q = random_q(200, seed=5)
    T = A.fk(q)
    for i in range(0, 200, 20):
        qs = A.ik_single(T[i], q_ref=q[i] + 0.01)
        np.testing.assert_allclose(qs, q[i], atol=1e-8)
    qb, valid = A.ik(T)
    best, found = A.closest_branch(qb, valid, q + 1e-3)
    assert found.all()
    np.testing.assert_allclose(best, q, atol=1e-8)


def test_singularities_are_flagged_never_nan():
    # wrist: theta5 = 0
    qw = np.array([0.2, 1.2, 0.3, 0.0, 0.0, -0.3])
    _, valid, info = A.ik(A.fk(qw), return_info=True)
    sw = info["singular_wrist"]
    assert sw.reshape(4, 2).all(axis=1).any() and not valid[sw].any()
    narrow = A.ArmParams(lower_deg=tuple(np.rad2deg(qw) - 5), upper_deg=tuple(np.rad2deg(qw) + 5))
    with pytest.raises(A.IKError, match="wrist"):
        A.ik_single(A.fk(qw), params=narrow)
    with pytest.raises(A.IKError, match="limits"):
        A.ik_single(A.fk(qw + [0, 0, 0, 0, 0.5, 0]), params=narrow)
    # shoulder: wrist centre on the base z axis
    T = np.eye(4)
    T[:3, 3] = [0.0, 0.0, 0.9 - P.d[5]]
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])
    qb, valid, info = A.ik(T, return_info=True)
    assert info["singular_shoulder"].all() and not valid.any() and np.isfinite(qb).all()
    with pytest.raises(A.IKError, match="shoulder|unreachable"):
        A.ik_single(T)
    # elbow stretched: theta3 = atan2(d4, a3) - pi puts a2 and the forearm in line
    q3 = np.arctan2(P.d[3], P.a[2]) - np.pi + 2 * np.pi
    qe = np.array([0.1, 1.0, q3 - 2 * np.pi if q3 > np.pi else q3, 0.3, 0.5, 0.2])
    _, _, info = A.ik(A.fk(qe, check_limits=False), return_info=True)
    assert info["singular_elbow"].any()
    # unreachable
    far = np.eye(4)
    far[:3, 3] = [2.0, 0.0, 0.5]
    qb, valid, info = A.ik(far, return_info=True)
    assert not valid.any() and not info["reachable"].any() and np.isfinite(qb).all()
    with pytest.raises(A.IKError, match="unreachable"):
        A.ik_single(far)


def test_bad_input():
    T = A.fk(random_q(4, seed=6)[:3])
    bad = T.copy()
    bad[0, 0, 0] = np.nan
    bad[1, :3, :3] *= 1.01  # not orthonormal
    bad[2, :3, 0] *= -1  # reflection
    qb, valid, info = A.ik(bad, return_info=True)
    assert np.isfinite(qb).all() and not valid.any() and info["bad_input"].all()
    with pytest.raises(ValueError, match="shape"):
        A.ik(np.eye(3))
    with pytest.raises(A.IKError, match="NaN"):
        A.ik_single(bad[0])
    with pytest.raises(A.IKError, match="orthonormal"):
        A.ik_single(bad[1])
    with pytest.raises(ValueError, match="shape"):
        A.fk(np.zeros(5))
    with pytest.raises(ValueError, match="NaN"):
        A.fk([0, 0, np.inf, 0, 0, 0])
    with pytest.raises(A.JointLimitError, match="joint 1"):
        A.fk(np.deg2rad([170, 0, 0, 0, 0, 0]))
    with pytest.raises(A.JointLimitError, match="joint 5"):
        A.inverse_dynamics(np.deg2rad([0, 0, 0, 0, 120, 0]), np.zeros(6), np.zeros(6))
    A.fk(np.deg2rad([170, 0, 0, 0, 0, 0]), check_limits=False)  # allowed when asked for
