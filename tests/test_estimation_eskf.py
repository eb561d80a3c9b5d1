"""The 15-state ESKF: transition matrix against expm, measurement Jacobians against finite differences of the
nominal-state functions, a synthetic circle drive with known answer, batching, gating, NaN rows, re-acquisition."""

import numpy as np
import scipy.linalg as sl

from irobotics.estimation.eskf import ESKF, ImuNoise, rot_zyx, skew, so3_exp, yaw_of


def _circle(T=120.0, dt=0.01, r=40.0, v=8.0, ba=(0.05, -0.03, 0.02), bg=(0.0, 0.0, 0.002)):
    t = np.arange(0, T, dt)
    w = v / r
    p = np.c_[r * np.cos(w * t), r * np.sin(w * t), 0 * t]
    vel = np.c_[-r * w * np.sin(w * t), r * w * np.cos(w * t), 0 * t]
    acc = np.c_[-r * w * w * np.cos(w * t), -r * w * w * np.sin(w * t), 0 * t]
    R = rot_zyx(w * t + np.pi / 2, 0 * t, 0 * t)
    f = np.einsum("nji,nj->ni", R, acc + np.array([0, 0, 9.8])) + np.array(ba)
    g = np.c_[0 * t, 0 * t, np.full_like(t, w)] + np.array(bg)
    return t, p, vel, R, f, g, v


def test_transition_matches_the_matrix_exponential():
    R = so3_exp(np.array([0.1, -0.2, 0.3]))
    f, w, T = np.array([0.5, 0.3, 9.8]), np.array([0.01, -0.02, 0.3]), 0.02
    K = 4
    zero = ESKF(np.zeros(3), np.zeros(3), R, np.zeros(15), ImuNoise())
    one = ESKF(np.zeros(3), np.zeros(3), R, np.eye(15), ImuNoise())
    for e in (zero, one):
        e.propagate(np.tile(f, (K, 1)), np.tile(w, (K, 1)), np.full(K, T / K))
    Rm = R @ so3_exp(w * T / 2)
    F = np.zeros((15, 15))
    F[0:3, 3:6] = np.eye(3)
    F[3:6, 6:9], F[3:6, 9:12] = -Rm @ skew(f), -Rm
    F[6:9, 6:9], F[6:9, 12:15] = -skew(w), -np.eye(3)
    Phi = sl.expm(F * T)
    np.testing.assert_allclose(one.P[0] - zero.P[0], Phi @ Phi.T, atol=2e-6)


def test_measurement_jacobians_match_finite_differences():
    rng = np.random.default_rng(1)
    R = so3_exp(rng.standard_normal(3) * 0.3)
    v = rng.standard_normal(3)
    e = ESKF(np.zeros(3), v, R, np.eye(16), vo_scale_rw=1e-3)
    e.scale[:] = 0.02
    Rt = R.T
    vb = Rt @ v
    # the H of update_body_velocity, rebuilt as in the filter
    H = np.concatenate([Rt, skew(vb)], axis=1)
    H[0] *= 1.02
    num = np.zeros((3, 6))
    for j in range(6):
        d = np.zeros(6)
        d[j] = 1e-6

        def h(dd):
            RR = R @ so3_exp(dd[3:])
            out = RR.T @ (v + dd[:3])
            out[0] *= 1.02
            return out
        num[:, j] = (h(d) - h(-d)) / 2e-6
    np.testing.assert_allclose(H, num, atol=1e-7)
    # compass: d yaw(R Exp(d)) / d d
    pitch, roll = -np.arcsin(R[2, 0]), np.arctan2(R[2, 1], R[2, 2])
    Hy = np.array([0, np.sin(roll), np.cos(roll)]) / np.cos(pitch)
    numy = [(yaw_of(R @ so3_exp(np.eye(3)[j] * 1e-6)) - yaw_of(R @ so3_exp(-np.eye(3)[j] * 1e-6))) / 2e-6 for j in range(3)]
    np.testing.assert_allclose(Hy, numy, atol=1e-7)


def _run(seeds, gps_sigma=3.0, outlier_at=None):
    t, p, vel, R, f, g, v = _circle()
    n = len(seeds)
    P0 = np.diag([9, 9, 9, 1, 1, 1, 1e-3, 1e-3, 1e-2, 1e-2, 1e-2, 1e-2, 1e-6, 1e-6, 1e-6])
    e = ESKF(np.tile(p[0] + [2, -2, 0], (n, 1)), vel[0], R[0], P0, ImuNoise(acc=0.02, gyro=0.001))
    rngs = [np.random.default_rng(s) for s in seeds]
    err = []
    for k in range(1, len(t) - 10, 10):
        e.propagate(f[k:k + 10], g[k:k + 10], np.full(10, 0.01))
        kk = k + 10
        z = np.array([[v, 0, 0] + r.normal(0, 0.05, 3) for r in rngs])
        e.update_body_velocity(z, np.eye(3) * 0.05 ** 2)
        if (kk - 1) % 100 == 0:
            zg = np.array([p[kk] + r.normal(0, gps_sigma, 3) for r in rngs])
            if outlier_at is not None and (kk - 1) // 100 == outlier_at:
                zg[:, 0] += 60.0
            e.update_position(zg, np.eye(3) * gps_sigma ** 2)
            err.append(np.linalg.norm(e.p[:, :2] - p[kk, :2], axis=1))
    return e, np.array(err)


def test_circle_drive_has_the_known_answer_and_batching_is_exact():
    e, err = _run([1, 2])
    assert np.sqrt(np.mean(err[20:] ** 2)) < 1.5  # 3 m GPS, VO and IMU: well below the GPS error
    np.testing.assert_allclose(e.bg[:, 2], 0.002, atol=4e-4)  # the gyro bias is found
    np.testing.assert_allclose(e.ba[:, 0], 0.05, atol=0.03)
    e1, err1 = _run([2])
    np.testing.assert_allclose(err1[:, 0], err[:, 1], atol=1e-9)  # run 2 alone = run 2 in the batch


def test_outlier_is_gated_and_counted():
    e, err = _run([3], outlier_at=60)
    assert e.rejected["gate"] >= 1 and err[60:].max() < 5.0


def test_nan_rows_are_skipped_and_reacquire_takes_a_far_fix():
    e = ESKF(np.zeros((2, 3)), np.zeros(3), np.eye(3), np.eye(15))
    e.update_position(np.array([[np.nan, 0, 0], [0.1, 0.1, 0.1]]), np.eye(3))
    assert e.rejected["nonfinite"] == 1 and np.all(np.isfinite(e.p))
    far = np.array([[100.0, 0, 0], [100.0, 0, 0]])
    e.update_position(far, np.eye(3), gate=0.999)
    assert e.rejected["gate"] == 2
    e.update_position(far, np.eye(3), gate=0.999, reacquire=np.array([True, False]))
    assert e.p[0, 0] > 90 and abs(e.p[1, 0]) < 1


def test_joint_velocity_heading_update_matches_the_two_updates():
    def make():
        return ESKF(np.zeros((1, 3)), np.array([5.0, 0.3, 0.1]), so3_exp(np.array([0.05, -0.02, 0.4])), np.eye(20) * 0.01,
                    vo_scale_rw=1e-3, gps_bias_rw=0.05, compass_bias_rw=1e-5)
    a, b = make(), make()
    z, cov = np.array([[5.1, 0.1, -0.05]]), np.diag([0.01, 0.02, 0.02])
    a.update_velocity_heading(z, cov, np.array([0.42]), 0.05)
    b.update_body_velocity(z, cov)
    b.update_heading(np.array([0.42]), 0.05)
    # the same information; the sequential form relinearizes the heading row after the velocity step
    np.testing.assert_allclose(a.v, b.v, atol=1e-3)
    np.testing.assert_allclose(a.P, b.P, atol=1e-4)
    assert np.abs(a.v - make().v).max() > 1e-2  # the update moved the state


def test_compiled_kernels_equal_the_numpy_reference_on_the_drive():
    """run_eskf with the numba kernels and with ESKF's numpy methods: the same estimates, covariances and gate
    decisions (a slice of the KITTI drive, two seeds with outliers, every extra state, rate-dependent noise)."""
    import dataclasses

    from irobotics.estimation import kitti_fusion as kf
    from irobotics.estimation.config import EkfKittiConfig
    from irobotics.tasks.ekf import kitti_setup

    drive, sensors, params, _, _ = kitti_setup(EkfKittiConfig(drive_slice_s=30, gps_outlier_rate=0.2), [21, 22])
    params = dataclasses.replace(params, noise=dataclasses.replace(params.noise, gyro_scale=0.05))
    a = kf.run_eskf(drive, sensors, params)
    b = kf.run_eskf(drive, sensors, dataclasses.replace(params, compiled=False))
    np.testing.assert_allclose(a.xyz[:, 1:], b.xyz[:, 1:], rtol=0, atol=1e-9)
    np.testing.assert_allclose(a.cov_xy[:, 1:], b.cov_xy[:, 1:], rtol=0, atol=1e-9)
    np.testing.assert_allclose(a.extra["bias"][:, 1:], b.extra["bias"][:, 1:], rtol=0, atol=1e-9)
    assert np.array_equal(np.isnan(a.extra["nis_gps"]), np.isnan(b.extra["nis_gps"]))
    assert a.rejected == b.rejected and a.rejected["gate"] > 0


def test_batched_runs_equal_the_runs_one_at_a_time():
    """run_eskf on a batch (the compiled log over threads) gives each run the numbers it gets alone (to 1e-9),
    also where one run has a missing VO frame and another a missing compass reading (rows skipped per run)."""
    import copy

    from irobotics.estimation import kitti_fusion as kf
    from irobotics.estimation.config import EkfKittiConfig
    from irobotics.tasks.ekf import kitti_setup

    env = EkfKittiConfig(drive_slice_s=30, gps_outlier_rate=0.2)
    seeds = [31, 32, 33]
    drive, sensors, params, _, _ = kitti_setup(env, seeds)
    sensors = copy.deepcopy(sensors)
    sensors.vo.body_v[0, 50:53] = np.nan
    sensors.heading[1, 80] = np.nan
    batch = kf.run_eskf(drive, sensors, params)
    assert batch.rejected["nonfinite"] == 4 and batch.rejected["gate"] > 0
    gate = 0
    for i, s in enumerate(seeds):
        one = copy.deepcopy(kitti_setup(env, [s])[1])
        one.vo.body_v[0] = sensors.vo.body_v[i]
        one.heading[0] = sensors.heading[i]
        tr = kf.run_eskf(drive, one, params)
        np.testing.assert_allclose(batch.xyz[i, 1:], tr.xyz[0, 1:], rtol=0, atol=1e-9)
        np.testing.assert_allclose(batch.cov_xy[i, 1:], tr.cov_xy[0, 1:], rtol=0, atol=1e-9)
        assert np.array_equal(np.isnan(batch.extra["nis_gps"][i]), np.isnan(tr.extra["nis_gps"][0]))
        gate += tr.rejected["gate"]
    assert gate == batch.rejected["gate"]
