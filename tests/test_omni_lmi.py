"""PDC by the decay-rate LMIs (7)-(8): the solution satisfies them numerically, every vertex is stable,
V = e'Pe decreases along simulated trajectories, and infeasible requests fail with status and alpha."""

import numpy as np
import pytest

from irobotics.control.omni.ts_fuzzy import LMIInfeasibleError, augment, design_pdc, vertices
from irobotics.envs.omni.config import OmniConfig
from irobotics.robots.omni.plant import PlantParams


@pytest.fixture(scope="module")
def design():
    return design_pdc(PlantParams(), alpha_tol=1e-2)


def test_augmented_matrices_have_the_shape_of_eqs_21_23():
    A = vertices(PlantParams())
    Ae, Be = augment(A[1])
    assert Ae.shape == (6, 6) and Be.shape == (6, 3)
    np.testing.assert_array_equal(Ae[3:, :3], -np.eye(3))  # eta_dot = r - y
    np.testing.assert_array_equal(Ae[:, 3:], 0.0)
    np.testing.assert_array_equal(Be, np.vstack([np.eye(3), np.zeros((3, 3))]))


def test_lmi_solution_satisfies_the_inequalities_numerically(design):
    P, Q, a, s = design.P, design.Q, design.alpha, design.s
    assert s == 2 and design.alpha_max > 0.5
    assert np.linalg.eigvalsh(P).min() > 0 and np.linalg.eigvalsh(Q).min() > -1e-9
    B = design.B
    G = lambda i, j: design.A[i] - B @ design.K[j]  # noqa: E731
    for i in range(3):  # (7)
        lhs = G(i, i).T @ P + P @ G(i, i) + (s - 1) * Q + 2 * a * P
        assert np.linalg.eigvalsh(0.5 * (lhs + lhs.T)).max() < 1e-8
    for i, j in [(0, 1), (1, 2)]:  # (8), the pairs that fire together with triangular sets
        H = 0.5 * (G(i, j) + G(j, i))
        lhs = H.T @ P + P @ H - Q + 2 * a * P
        assert np.linalg.eigvalsh(0.5 * (lhs + lhs.T)).max() < 1e-8
    # input constraint: ||K_i e|| <= mu for ||e|| <= phi0 with X >= phi0^2 I  <=>  K_i X K_i' <= mu^2 I
    X = np.linalg.inv(P)
    assert np.linalg.eigvalsh(X).min() >= design.phi0**2 - 1e-6
    for K in design.K:
        assert np.linalg.eigvalsh(K @ X @ K.T).max() <= design.mu**2 * (1 + 1e-6)


def test_every_rule_vertex_is_stable_with_the_decay_rate(design):
    for i in range(3):
        eig = np.linalg.eigvals(design.A[i] - design.B @ design.K[i])
        assert eig.real.max() <= -design.alpha + 1e-6
    assert design.verify()["ok"]


def test_lyapunov_function_decreases_along_simulated_trajectories(design):
    from irobotics.control.omni.ts_fuzzy import PDCController
    from irobotics.robots.omni.plant import BatchPlant, rk4_step

    ctrl = PDCController(design)
    rng = np.random.default_rng(0)
    n = 32
    S = np.zeros((n, 9))
    S[:, 3:6] = rng.uniform(-0.5, 0.5, (n, 3))  # ||e(0)|| < phi0 = 1, |phi_dot| < 1
    S[:, 6:9] = rng.uniform(-0.3, 0.3, (n, 3))
    plant = BatchPlant.nominal(PlantParams(), n)
    e = lambda S: np.concatenate([S[:, 3:6], -S[:, 6:9]], 1)  # noqa: E731  (r = 0: e = [x, eta])
    V = lambda S: np.einsum("ni,ij,nj->n", e(S), design.P, e(S))  # noqa: E731
    V0, prev, dt = V(S), V(S), 0.01
    for k in range(400):
        u = ctrl(S, k * dt, None)  # -sum_i h_i K_i [x, eta]
        assert np.abs(S[:, 5]).max() <= 1.0  # stays where the T-S model is exact
        assert np.linalg.norm(u, axis=1).max() <= design.mu + 1e-9  # the input constraint holds
        S = rk4_step(S, u, k * dt, dt, plant, None, None)
        now = V(S)
        assert np.all(now <= prev * (1 + 1e-9)), k
        assert np.all(now <= V0 * np.exp(-2 * design.alpha * (k + 1) * dt) * 1.02)
        prev = now
    assert V(S).max() < 1e-3 * V0.max()


def test_infeasible_alpha_reports_status_and_alpha(design):
    alpha = design.alpha_max + 0.5
    with pytest.raises(LMIInfeasibleError, match=rf"alpha={alpha:.6g}.*status 'infeasible"):
        design_pdc(PlantParams(), alpha_tol=0.2, alpha=alpha)


def test_infeasible_at_zero_alpha_reports_status_and_alpha():
    # mu = 0 forces K = 0: the open-loop integrators (eta_dot = -x) cannot be made strictly stable
    with pytest.raises(LMIInfeasibleError, match=r"alpha=0:.*status"):
        design_pdc(PlantParams(), mu=1e-9)


def test_design_from_config_uses_scs_too():
    from irobotics.control.omni.ts_fuzzy import design_from_config

    d = design_from_config(OmniConfig(lmi_solver="SCS", alpha_tol=0.05, alpha_hi=2.0))
    assert d.verify()["ok"] and 0.5 < d.alpha_max <= 2.0
