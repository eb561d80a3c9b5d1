"""The paper's EKF (Cai, Kao, Lin): motion model (2)-(7) and G_t against finite differences and the closed form, a
straight-line drive with a known answer, FilterPy's ExtendedKalmanFilter as the oracle, bad measurements."""

import numpy as np
import pytest
from filterpy.kalman import ExtendedKalmanFilter

from irobotics.errors import ConfigError
from irobotics.estimation.paper_ekf import PAPER_R_T, PaperEKF, motion_jacobian, motion_model, speed, speed_jacobian, wrap


@pytest.mark.parametrize("w", [0.4, -1.3, 1e-5, 0.0])
def test_jacobian_matches_finite_differences(w):
    s = np.array([1.0, -2.0, 0.7, 1.2, -0.4, w])
    dt = 0.5
    G = motion_jacobian(s, dt)
    num = np.zeros((6, 6))
    for j in range(6):
        e = np.zeros(6)
        e[j] = 1e-6
        num[:, j] = (motion_model(s + e, dt) - motion_model(s - e, dt)) / 2e-6
    np.testing.assert_allclose(G, num, atol=1e-8)
    h = np.zeros(6)
    for j in range(6):
        e = np.zeros(6)
        e[j] = 1e-6
        h[j] = (speed(s + e) - speed(s - e)) / 2e-6
    np.testing.assert_allclose(speed_jacobian(s), h, atol=1e-8)


def test_motion_model_is_the_papers_closed_form():
    x, y, th, w, dt = 3.0, 4.0, 0.3, 0.4, 0.7
    v = 1.5
    s = np.array([x, y, th, v * np.cos(th), v * np.sin(th), w])
    out = motion_model(s, dt)
    assert out[0] == pytest.approx(x - v / w * np.sin(th) + v / w * np.sin(th + w * dt), abs=1e-12)  # (2)
    assert out[1] == pytest.approx(y + v / w * np.cos(th) - v / w * np.cos(th + w * dt), abs=1e-12)  # (3), guide reading
    assert out[2] == pytest.approx(th + w * dt)  # (4)
    assert out[3:5] == pytest.approx([v * np.cos(th + w * dt), v * np.sin(th + w * dt)])  # (5)-(6)
    assert out[5] == w  # (7)


def test_straight_line_drive_has_the_known_answer():
    """1 m/s along 45 degrees for 20 s with exact GPS, heading and speed: the estimate is on the line."""
    th = np.pi / 4
    f = PaperEKF(np.array([[0, 0, th, np.cos(th), np.sin(th), 0.0]]), np.eye(6) * 0.01)
    for k in range(1, 201):
        f.predict(0.1)
        f.update_speed(np.array([1.0]), 0.05)
        f.update_heading(np.array([th]), 0.01)
        if k % 10 == 0:
            t = k * 0.1
            f.update_gps(np.array([[t * np.cos(th), t * np.sin(th)]]), 1.0)
    np.testing.assert_allclose(f.x[0, :2], [20 * np.cos(th), 20 * np.sin(th)], atol=1e-6)
    assert f.x[0, 2] == pytest.approx(th, abs=1e-9)
    assert np.all(np.linalg.eigvalsh(f.P[0]) > 0)


class _Oracle(ExtendedKalmanFilter):
    """FilterPy's EKF with the paper's nonlinear g (FilterPy's predict is linear unless predict_x is overridden)."""

    def __init__(self, x0, P0, Q):
        super().__init__(dim_x=6, dim_z=1)
        self.x = x0.reshape(6, 1).copy()
        self.P = P0.copy()
        self.Q = Q
        self.dt = 0.0

    def predict_x(self, u=0):
        self.x = motion_model(self.x[:, 0], self.dt).reshape(6, 1)


def test_filterpy_oracle_gives_the_same_estimates():
    rng = np.random.default_rng(0)
    x0 = np.array([0.0, 0.0, 0.3, 0.5, 0.1, 0.05])
    P0 = np.diag([4.0, 4.0, 0.1, 0.5, 0.5, 0.01])
    Rt = np.diag(PAPER_R_T)
    ours = PaperEKF(x0[None], P0, PAPER_R_T)
    ref = _Oracle(x0, P0, Rt)
    Hgps = np.zeros((2, 6))
    Hgps[0, 0] = Hgps[1, 1] = 1
    Himu = np.zeros((2, 6))
    Himu[0, 2] = Himu[1, 5] = 1

    def imu_residual(a, b):
        r = a - b
        r[0] = wrap(r[0])
        return r

    for k in range(300):
        dt = 0.1 + 0.02 * rng.random()
        ours.predict(dt)
        ref.dt = dt
        ref.F = motion_jacobian(ref.x[:, 0], dt)
        ref.Q = Rt * dt
        ref.predict()
        v, th, w = 0.5 + 0.1 * rng.standard_normal(), 0.3 + 0.05 * k + 0.1 * rng.standard_normal(), 0.05 + 0.01 * rng.standard_normal()
        ours.update_speed(np.array([v]), 0.1)
        ref.update(np.array([[v]]), lambda x: speed_jacobian(x[:, 0])[None], lambda x: np.array([[speed(x[:, 0])]]), R=np.array([[0.01]]))
        if k % 2:
            ours.update_heading_rate(np.array([th]), np.array([w]), 0.05, 0.02)
        else:
            ours.update_heading(np.array([th]), 0.05)
            ours.update_yaw_rate(np.array([w]), 0.02)
        ref.update(np.array([[th], [w]]), lambda x: Himu, lambda x: Himu @ x, R=np.diag([0.05 ** 2, 0.02 ** 2]), residual=imu_residual)
        if k % 10 == 0:
            z = ours.x[0, :2] + rng.standard_normal(2) * 3
            ours.update_gps(z[None], 3.0)
            ref.update(z.reshape(2, 1), lambda x: Hgps, lambda x: Hgps @ x, R=np.eye(2) * 9.0)
        np.testing.assert_allclose(ours.x[0], ref.x[:, 0], rtol=0, atol=1e-9)
        np.testing.assert_allclose(ours.P[0], ref.P, rtol=0, atol=1e-9)


def test_bad_measurements_are_rejected_and_counted():
    f = PaperEKF(np.zeros((2, 6)), np.eye(6), gate=9.0)
    f.predict(0.1)
    f.update_gps(np.array([[np.nan, 1.0], [0.5, 0.5]]), 3.0)
    assert f.rejected["nonfinite"] == 1
    f.update_gps(np.array([[1e6, 0.0], [0.1, 0.1]]), 3.0)  # a fix far outside the map: gated
    assert f.rejected["gate"] == 1
    assert np.all(np.isfinite(f.x)) and abs(f.x[0, 0]) < 10
    with pytest.raises(ConfigError, match="x0"):
        PaperEKF(np.zeros((1, 5)), np.eye(6))


def test_one_run_path_equals_the_batched_path():
    rng = np.random.default_rng(4)
    x0 = np.array([[0.0, 0.0, 0.3, 0.5, 0.1, 0.05], [1.0, -1.0, -0.2, 0.4, 0.0, -0.1]])
    both = PaperEKF(x0, np.eye(6))
    one = PaperEKF(x0[1:], np.eye(6))
    for k in range(100):
        z = rng.standard_normal(4)
        for f in (both, one):
            f.predict(0.1)
            f.update_speed(np.full(f.n, 0.5 + 0.1 * z[0]), 0.1)
            f.update_heading_rate(np.full(f.n, 0.2 * z[1] + 3.1), np.full(f.n, 0.05 * z[2]), 0.05, 0.02)  # near +-pi
            f.update_gps(np.full((f.n, 2), z[3]), 3.0)
    np.testing.assert_allclose(one.x[0], both.x[1], atol=1e-10)
    np.testing.assert_allclose(one.P[0], both.P[1], atol=1e-10)


def test_joint_vo_imu_update_equals_filterpy_with_the_same_rows():
    x0 = np.array([0.0, 0.0, 3.0, -0.5, 0.1, 0.05])
    P0 = np.diag([4.0, 4.0, 0.1, 0.5, 0.5, 0.01])
    ours = PaperEKF(x0[None], P0)
    ref = _Oracle(x0, P0, np.diag(PAPER_R_T))
    Himu = np.zeros((2, 6))
    Himu[0, 2] = Himu[1, 5] = 1

    def res(a, b):
        r = a - b
        r[1] = wrap(r[1])
        return r

    for k in range(50):
        ours.predict(0.1)
        ref.dt, ref.F, ref.Q = 0.1, motion_jacobian(ref.x[:, 0], 0.1), np.diag(PAPER_R_T) * 0.1
        ref.predict()
        z = np.array([0.5, -3.1 + 0.01 * k, 0.05])  # heading across +-pi
        ours.update_vo_imu(z[:1], z[1:2], z[2:], 0.1, 0.05, 0.02)
        ref.update(z.reshape(3, 1), lambda x: np.vstack([speed_jacobian(x[:, 0])[None], Himu]),
                   lambda x: np.vstack([[[speed(x[:, 0])]], Himu @ x]), R=np.diag([0.01, 0.05 ** 2, 0.02 ** 2]), residual=res)
        np.testing.assert_allclose(ours.x[0], ref.x[:, 0], atol=1e-9)
        np.testing.assert_allclose(ours.P[0], ref.P, atol=1e-9)
    both = PaperEKF(np.stack([x0, x0]), P0)  # the batched path (one reading at a time) agrees closely
    one = PaperEKF(x0[None], P0)
    for f in (both, one):
        f.predict(0.1)
        f.update_vo_imu(np.full(f.n, 0.5), np.full(f.n, 2.9), np.full(f.n, 0.05), 0.1, 0.05, 0.02)
    np.testing.assert_allclose(both.x[0], one.x[0], atol=1e-3)


def _log(seed=5, K=400, nan_every=37):
    """A synthetic log: VO frames at 10 Hz with IMU heading (across +-pi) and yaw rate, GPS at 1 Hz with an outage
    and a fix with a missing coordinate; a few NaN readings."""
    rng = np.random.default_rng(seed)
    t_vo = 0.1 * np.arange(1, K + 1) + 0.003 * rng.random(K)
    v = 0.5 + 0.1 * rng.standard_normal(K)
    th = wrap(2.8 + 0.01 * np.arange(K) + 0.05 * rng.standard_normal(K))
    w = 0.1 + 0.02 * rng.standard_normal(K)
    v[::nan_every] = np.nan
    th[5::nan_every] = np.nan
    t_gps = np.arange(1.0, K * 0.1, 1.0)
    fixes = np.cumsum(rng.standard_normal((len(t_gps), 2)) * 0.5, axis=0) + rng.standard_normal((len(t_gps), 2)) * 3
    fixes[10:16] = np.nan
    fixes[20, 1] = np.nan
    ev = sorted([(t, 0, k) for k, t in enumerate(t_vo)] + [(t, 1, m) for m, t in enumerate(t_gps)])
    return ev, v, th, w, fixes


def _reference_loop(f, ev, v, th, w, fixes, sv=0.1, st=0.05, sw=0.02, sg=3.0):
    """The numpy step methods, event by event (the readable reference of PaperEKF.filter_log)."""
    out = np.full((f.n, len(fixes), 2), np.nan)
    cov = np.full((f.n, len(fixes), 2, 2), np.nan)
    t_prev = 0.0
    for t, kind, k in ev:
        f.predict(t - t_prev)
        t_prev = t
        if kind == 0:
            f.update_vo_imu(np.full(f.n, v[k]), np.full(f.n, th[k]), np.full(f.n, w[k]), sv, st, sw)
        else:
            f.update_gps(np.tile(fixes[k], (f.n, 1)), sg)
            out[:, k], cov[:, k] = f.x[:, :2], f.P[:, :2, :2]
    return out, cov


def _compiled(f, ev, v, th, w, fixes, sv=0.1, st=0.05, sw=0.02, sg=3.0):
    ev_t, ev_kind, ev_idx = (np.array([e[i] for e in ev]) for i in range(3))
    xy, _, cov = f.filter_log(0.0, ev_t, ev_kind, ev_idx, np.tile(v, (f.n, 1)), np.tile(th, (f.n, 1)), w,
                              np.tile(fixes, (f.n, 1, 1)), sv, st, sw, sg)
    return xy, cov


def test_compiled_log_equals_the_numpy_reference_and_filterpy():
    ev, v, th, w, fixes = _log()
    x0 = np.array([0.0, 0.0, 2.8, -0.4, 0.15, 0.1])
    P0 = np.diag([9.0, 9.0, 0.05, 1.0, 1.0, 0.01])
    comp, ref = PaperEKF(x0[None], P0), PaperEKF(x0[None], P0)
    xy_c, cov_c = _compiled(comp, ev, v, th, w, fixes)
    xy_r, cov_r = _reference_loop(ref, ev, v, th, w, fixes)
    have = np.isfinite(xy_r)
    assert have.sum() > 50 and np.array_equal(have, np.isfinite(xy_c))
    np.testing.assert_allclose(xy_c[have], xy_r[have], rtol=0, atol=1e-9)
    np.testing.assert_allclose(comp.P, ref.P, rtol=0, atol=1e-9)
    assert comp.rejected == ref.rejected and comp.rejected["nonfinite"] > 0 and comp.accepted == ref.accepted
    # FilterPy with the same rows (a missing reading: the rows that are there, one at a time, as ours)
    fp = _Oracle(x0, P0, np.diag(PAPER_R_T))
    Hg = np.zeros((2, 6))
    Hg[0, 0] = Hg[1, 1] = 1
    t_prev = 0.0
    for t, kind, k in ev:
        fp.dt = t - t_prev
        t_prev = t
        fp.F, fp.Q = motion_jacobian(fp.x[:, 0], fp.dt), np.diag(PAPER_R_T) * fp.dt
        fp.predict()
        if kind == 0:
            rows = [(v[k], 0.1, lambda x: speed_jacobian(x[:, 0])[None], lambda x: np.array([[speed(x[:, 0])]]), False),
                    (th[k], 0.05, lambda x: np.eye(6)[2:3], lambda x: x[2:3], True),
                    (w[k], 0.02, lambda x: np.eye(6)[5:6], lambda x: x[5:6], False)]
            ok = [r for r in rows if np.isfinite(r[0])]
            if len(ok) == 3:
                fp.update(np.array([[v[k]], [th[k]], [w[k]]]), lambda x: np.vstack([r[2](x) for r in rows]),
                          lambda x: np.vstack([r[3](x) for r in rows]), R=np.diag([0.01, 0.05 ** 2, 0.02 ** 2]),
                          residual=lambda a, b: np.vstack([a[0] - b[0], wrap(a[1] - b[1]), a[2] - b[2]]))
            else:
                for z, s, H, h, ang in ok:
                    fp.update(np.array([[z]]), H, h, R=np.array([[s * s]]), residual=(lambda a, b: wrap(a - b)) if ang else np.subtract)
        elif np.isfinite(fixes[k]).all():
            fp.update(fixes[k].reshape(2, 1), lambda x: Hg, lambda x: Hg @ x, R=np.eye(2) * 9.0)
            np.testing.assert_allclose(xy_c[0, k], fp.x[:2, 0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(comp.x[0], fp.x[:, 0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(comp.P[0], fp.P, rtol=0, atol=1e-9)


def test_compiled_log_with_a_gate_equals_the_batched_reference():
    ev, v, th, w, fixes = _log(seed=6)
    fixes[30] += 80.0  # an outlier for the gate
    x0 = np.array([[0.0, 0.0, 2.8, -0.4, 0.15, 0.1], [1.0, 2.0, 2.7, -0.5, 0.1, 0.0]])
    P0 = np.diag([9.0, 9.0, 0.05, 1.0, 1.0, 0.01])
    comp, ref = PaperEKF(x0, P0, gate=9.0), PaperEKF(x0, P0, gate=9.0)
    xy_c, cov_c = _compiled(comp, ev, v, th, w, fixes)
    xy_r, cov_r = _reference_loop(ref, ev, v, th, w, fixes)
    have = np.isfinite(xy_r)
    np.testing.assert_allclose(xy_c[have], xy_r[have], rtol=0, atol=1e-9)
    np.testing.assert_allclose(cov_c[have.all(-1)], cov_r[have.all(-1)], rtol=0, atol=1e-9)
    assert comp.rejected == ref.rejected and comp.rejected["gate"] >= 2
