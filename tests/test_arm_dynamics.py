"""RA605 Newton-Euler dynamics against MuJoCo's mj_inverse, Pinocchio's rnea and the Lagrangian."""

import mujoco
import numpy as np
import pytest

from irobotics.robots import ra605 as A

P = A.DEFAULT


def rigid_model(params=P):
    model = A.mujoco_model(params)
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT) | int(mujoco.mjtDisableBit.mjDSBL_DAMPER)
    return model


def states(n, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(P.lower, P.upper, (n, 6)), rng.normal(0, 1.5, (n, 6)), rng.normal(0, 3, (n, 6))


@pytest.mark.parametrize("params", [A.DEFAULT, A.BARE], ids=["with_tool", "bare_arm"])
def test_inverse_dynamics_equals_mj_inverse(params):
    model = rigid_model(params)
    data = mujoco.MjData(model)
    q, qd, qdd = states(100, 0)
    tau = A.inverse_dynamics(q, qd, qdd, params=params)
    for i in range(len(q)):
        data.qpos[:6], data.qvel[:6], data.qacc[:6] = q[i], qd[i], qdd[i]
        mujoco.mj_inverse(model, data)
        np.testing.assert_allclose(tau[i], data.qfrc_inverse[:6], atol=1e-8)


@pytest.mark.parametrize("frame", ["flange", "world"])
def test_external_wrench_against_mujoco(frame):
    model = rigid_model()
    data = mujoco.MjData(model)
    q, qd, qdd = states(40, 1)
    w = np.random.default_rng(2).normal(0, 20, (40, 6))
    tau = A.inverse_dynamics(q, qd, qdd, w, frame=frame)
    tau_in = A.inward_dynamics(q, w, frame=frame)
    sid = model.site("flange").id
    for i in range(len(q)):
        data.qpos[:6], data.qvel[:6], data.qacc[:6] = q[i], qd[i], qdd[i]
        mujoco.mj_inverse(model, data)
        R = data.site_xmat[sid].reshape(3, 3)
        wf = w[i] if frame == "world" else np.concatenate([R @ w[i, :3], R @ w[i, 3:]])
        jt = np.zeros(model.nv)
        mujoco.mj_applyFT(model, data, wf[:3], wf[3:], data.site_xpos[sid], model.site_bodyid[sid], jt)
        np.testing.assert_allclose(tau[i], data.qfrc_inverse[:6] - jt[:6], atol=1e-8)
        np.testing.assert_allclose(tau_in[i], jt[:6], atol=1e-8)  # = J^T f


def test_pinocchio_rnea_from_the_same_parameters():
    pin = pytest.importorskip("pinocchio")
    from irobotics.robots.ra605.pinocchio_model import pinocchio_model

    model = pinocchio_model(P)
    data = model.createData()
    q, qd, qdd = states(50, 3)
    tau = A.inverse_dynamics(q, qd, qdd)
    for i in range(len(q)):
        np.testing.assert_allclose(tau[i], pin.rnea(model, data, q[i], qd[i], qdd[i]), atol=1e-8)


def test_exported_mjcf_is_the_same_arm(tmp_path):
    """The MJCF text (MuJoCo writes 6 significant digits) read by Pinocchio gives the dynamics of the model."""
    pin = pytest.importorskip("pinocchio")
    path = tmp_path / "ra605.xml"
    path.write_text(A.mjcf(P))
    model = pin.buildModelFromMJCF(str(path))
    data = model.createData()
    q, qd, qdd = states(50, 3)
    tau = A.inverse_dynamics(q, qd, qdd)
    for i in range(len(q)):
        np.testing.assert_allclose(pin.rnea(model, data, q[i], qd[i], qdd[i]), tau[i], rtol=1e-5, atol=1e-5)


def test_scalar_path_equals_batched():
    q, qd, qdd = states(20, 4)
    w = np.random.default_rng(5).normal(0, 5, (20, 6))
    tau = A.inverse_dynamics(q, qd, qdd, w)
    for i in range(20):
        np.testing.assert_allclose(A.inverse_dynamics_scalar(q[i], qd[i], qdd[i], w[i]), tau[i], atol=1e-10)
    np.testing.assert_allclose(A.gravity(q), A.inverse_dynamics(q, 0 * qd, 0 * qdd), atol=1e-12)


def test_lagrangian_finite_differences():
    """tau = M qdd + C qd + g with C qd = Mdot qd - 1/2 d/dq (qd^T M qd) and g = dV/dq (MuJoCo COMs)."""
    model = A.mujoco_model(P)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(6)
    h = 1e-6
    for _ in range(5):
        q = rng.uniform(P.lower * 0.8, P.upper * 0.8)
        qd = rng.normal(0, 1, 6)
        M = A.mass_matrix(q)
        np.testing.assert_allclose(M, M.T, atol=1e-10)
        assert np.all(np.linalg.eigvalsh(M) > 0)
        Mdot = (A.mass_matrix(q + h * qd) - A.mass_matrix(q - h * qd)) / (2 * h)
        dT = np.array([(qd @ A.mass_matrix(q + h * e) @ qd - qd @ A.mass_matrix(q - h * e) @ qd) / (4 * h) for e in np.eye(6)])
        coriolis = A.inverse_dynamics(q, qd, np.zeros(6)) - A.gravity(q)
        np.testing.assert_allclose(coriolis, Mdot @ qd - dT, atol=1e-5)

        def potential(qq):
            data.qpos[:6] = qq
            mujoco.mj_kinematics(model, data)
            return -np.sum(model.body_mass[:, None] * data.xipos * model.opt.gravity)

        dV = np.array([(potential(q + h * e) - potential(q - h * e)) / (2 * h) for e in np.eye(6)])
        np.testing.assert_allclose(A.gravity(q), dV, atol=1e-5)


def test_friction_is_constant_and_opposes_motion():
    f = A.friction([1.0, -2.0, 0.0, 1e-3, -5.0, 3.0])
    np.testing.assert_allclose(f, [-0.3, 0.3, 0.0, -0.3, 0.3, -0.3])
    assert np.all(np.abs(A.friction(np.full(6, 0.5), velocity_eps=0.01)) <= 0.3)


def test_gravity_compensation_holds_a_pose_in_mujoco():
    model = A.mujoco_model(P, frictionloss=False)
    data = mujoco.MjData(model)
    q0 = np.deg2rad([10.0, 70.0, 10.0, 20.0, -60.0, 30.0])
    data.qpos[:6] = q0
    mujoco.mj_forward(model, data)
    for _ in range(1000):  # 1 s
        data.ctrl[:6] = A.inverse_dynamics_scalar(data.qpos[:6], params=P)
        mujoco.mj_step(model, data)
    assert np.abs(data.qpos[:6] - q0).max() < 1e-6
    # and without compensation it falls
    data.qpos[:6], data.qvel[:] = q0, 0
    for _ in range(200):
        data.ctrl[:6] = 0
        mujoco.mj_step(model, data)
    assert np.abs(data.qpos[:6] - q0).max() > 1e-2


def test_bad_dynamics_input():
    with pytest.raises(ValueError, match="shape"):
        A.inverse_dynamics(np.zeros(6), np.zeros(5), np.zeros(6))
    with pytest.raises(ValueError, match="NaN"):
        A.gravity([0, 0, np.nan, 0, 0, 0])
    with pytest.raises(ValueError, match="f_ext"):
        A.inverse_dynamics(np.zeros(6), np.zeros(6), np.zeros(6), f_ext=np.zeros(3))
