"""The analytic_best estimators of irobotics/control/arm/force_loop.py against least squares on the same samples."""

import numpy as np

from irobotics.control.arm.force_loop import ForceLoop, PlaneRLS, StiffnessRLS


def _circle(n_samples: int, rng, r: float = 0.05):
    ang = np.linspace(0.0, 4 * np.pi, n_samples)
    return np.stack([r * np.cos(ang) - r, r * np.sin(ang)], axis=1) + rng.normal(0.0, 1e-4, (n_samples, 2))


def test_stiffness_rls_without_forgetting_is_least_squares_on_the_contact_law():
    rng = np.random.default_rng(0)
    K, x_e, z_nom = 7000.0, 0.2495, 0.25
    z = x_e - rng.uniform(0.0, 3e-3, 400)
    f = K * (x_e - z) + rng.normal(0.0, 0.2, 400)
    rls = StiffnessRLS(1, 3000.0, z_nom, lam=1.0, min_samples=200)
    for zi, fi in zip(z, f):
        rls.update(np.array([zi]), np.array([fi]))
    A = np.stack([np.ones_like(z), -(z - z_nom)], axis=1)
    theta = np.linalg.lstsq(A, f[f > 1.0] if np.all(f > 1.0) else f, rcond=None)[0]
    np.testing.assert_allclose(rls.theta[0], theta, rtol=1e-3)
    assert abs(rls.K[0] / K - 1) < 0.01 and abs(rls.x_e[0] - x_e) < 2e-5


def test_plane_rls_recovers_a_tilted_surface_and_its_rise_along_the_path():
    rng = np.random.default_rng(1)
    g, h0, K, z_nom = np.array([0.04, -0.02]), 0.2510, np.array([1500.0, 15000.0]), 0.25
    xy0 = np.array([0.5, 0.0])
    xy = _circle(600, rng) + xy0
    plane = PlaneRLS(2, xy0, z_nom, lam=1.0, sigma=1e-6)  # a negligible prior: exact samples give the plane exactly
    rows = []
    for p in xy:
        f = 10.0 + rng.normal(0.0, 1.0, 2)
        z = h0 + (p - xy0) @ g - f / K  # probe height under the force f on a spring of stiffness K
        plane.update(np.tile(p, (2, 1)), z, f, K)
        rows.append((p, z, f))
    np.testing.assert_allclose(plane.slope, np.tile(g, (2, 1)), atol=1e-9)
    np.testing.assert_allclose(plane.theta[:, 0], h0 - z_nom, atol=1e-9)
    here = np.array([[0.45, 0.05], [0.52, -0.03]])
    np.testing.assert_allclose(plane.rise(here), (here - xy0) @ g, atol=1e-10)
    # the samples of arm 1 with a wrong stiffness: least squares on z + f / K_wrong, not the true plane
    wrong = PlaneRLS(1, xy0, z_nom, lam=1.0, sigma=1e-6)  # a negligible prior
    for p, z, f in rows:
        wrong.update(p[None], z[1:], f[1:], np.array([K[1] / 2]))
    A = np.array([[1.0, *(p - xy0)] for p, _, _ in rows])
    h = np.array([z[1] + f[1] / (K[1] / 2) for _, z, f in rows]) - z_nom
    np.testing.assert_allclose(wrong.theta[0], np.linalg.lstsq(A, h, rcond=None)[0], rtol=1e-6, atol=1e-9)


def test_plane_rls_takes_no_sample_out_of_contact_or_inactive_and_clips_the_slope():
    plane = PlaneRLS(2, [0.0, 0.0], 0.25, lam=1.0, g_max=0.1)
    before = plane.theta.copy()
    plane.update(np.array([[0.01, 0.0], [0.01, 0.0]]), np.array([0.26, 0.26]), np.array([0.5, 10.0]), np.array([1e3, 1e3]),
                 np.array([True, False]))  # arm 0 under f_min, arm 1 inactive
    np.testing.assert_array_equal(plane.theta, before)
    for k in range(200):
        xy = np.array([[np.cos(k / 10), np.sin(k / 10)]]) * 0.05
        plane.update(np.repeat(xy, 2, 0), 0.25 + 0.5 * xy[:, 0].repeat(2) - 0.01, np.full(2, 10.0), np.full(2, 1e3))
    assert np.all(plane.slope[:, 0] == 0.1) and np.all(np.abs(plane.theta[:, 1] - 0.5) < 1e-3)


def test_held_goal_follows_the_estimates_until_hold_then_keeps_them_and_the_gain_stays_nominal():
    c_f, K_nom, z_nom, f_d, K_true, x_e = 0.009, 5000.0, 0.25, 10.0, 1200.0, 0.2485
    loop = ForceLoop(1, c_f=c_f, K_nom=K_nom, z_nom=z_nom, f_d=f_d, dt=1e-3, adapt=False, goal_hold=True)
    plain = ForceLoop(1, c_f=c_f, K_nom=K_nom, z_nom=z_nom, f_d=f_d, dt=1e-3, adapt=False)

    def goal(K, xe):
        return (xe - f_d * (c_f + 1 / K)) - (z_nom - f_d * (c_f + 1 / K_nom))

    for z in np.linspace(x_e - 0.001, x_e - 0.009, 400):  # a press into a soft surface 1.5 mm below the nominal
        f = np.array([K_true * (x_e - z)])
        loop.update(0.0, f, np.array([z]), np.array([True]))
        plain.update(0.0, f, np.array([z]), np.array([True]))
    assert loop.rls.ready.all()
    np.testing.assert_allclose(loop.goal_correction(), goal(loop.rls.K, loop.rls.x_e), atol=1e-12)
    np.testing.assert_allclose(loop.goal_correction(), goal(K_true, x_e), atol=1e-6)  # exact samples: the true law
    np.testing.assert_array_equal(plain.goal_correction(), 0.0)  # no adaptation, no held goal: the nominal depth
    np.testing.assert_array_equal(loop.K_hat(), K_nom)  # the gain stays nominal
    loop.hold()
    before = loop.goal_correction().copy()
    for z in np.linspace(x_e - 0.009, x_e - 0.005, 3000):  # the estimates move on (here: a surface 3 mm higher)
        loop.update(0.0, np.array([K_true * (x_e + 0.003 - z)]), np.array([z]), np.array([True]))
    assert abs(loop.rls.x_e[0] - x_e) > 5e-4
    np.testing.assert_array_equal(loop.goal_correction(), before)


def test_conditional_integration_keeps_the_integrator_while_the_proportional_part_acts():
    # integrate=False on one arm: its integral stays 0 while its set-point answers k_p e; the other arm integrates
    dt, K_nom, kp, ki = 1e-3, 5000.0, 0.5, 4.0
    loop = ForceLoop(2, c_f=0.01, K_nom=K_nom, z_nom=0.25, f_d=10.0, dt=dt, kp=kp, ki=ki, adapt=False)
    f_ref, f_meas = np.array([10.0, 10.0]), np.array([8.0, 8.0])
    for _ in range(100):
        dz = loop.update(f_ref, f_meas, np.full(2, 0.245), np.array([True, True]), integrate=np.array([False, True]))
    np.testing.assert_allclose(loop.integral, [0.0, 100 * 2.0 * dt])
    np.testing.assert_allclose(dz, [-kp * 2.0 / K_nom, -(kp * 2.0 + ki * 0.2) / K_nom])
    loop.update(f_ref, f_meas, np.full(2, 0.245), np.array([False, False]), integrate=True)  # not active: no integration
    np.testing.assert_allclose(loop.integral, [0.0, 0.2])


def test_deficit_force_is_zero_on_the_nominal_contact_and_restores_f_d_at_steady_state():
    # a force u on F(D)'s input moves the steady state by c_f u of depth, which reaches the contact through the springs
    # in series: f = (x_e_offset + f_d (c_f + 1/K_nom) + c_f u) / (c_f + 1/K) must equal f_d on every contact
    from irobotics.control.arm.force_loop import deficit_force

    f_d, c_f, K_nom = 20.0, 0.01, 5000.0
    assert abs(deficit_force(K_nom, 0.0, f_d, c_f, K_nom)) < 1e-12
    K = np.array([1000.0, 2500.0, 5000.0, 20000.0])[:, None]
    off = np.array([-3e-3, 0.0, 2e-3])[None, :]
    u = deficit_force(K, off, f_d, c_f, K_nom)
    np.testing.assert_allclose((off + f_d * (c_f + 1 / K_nom) + c_f * u) / (c_f + 1 / K), f_d, rtol=1e-12)
    assert np.all(u[0] > 0) and u[-1, 1] < 0  # a soft contact is short of force, a stiffer one than nominal over
