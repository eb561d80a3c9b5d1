"""T-S fuzzy model and PDC of the omni robot, designed by the decay-rate LMIs (7)-(8) (Yu and Chen 2019).

* Memberships of phi_dot, "about -1, 0, 1" (Section III-C; Fig. 3 is missing): triangular sets on the
  sorted centres c1 < c2 < c3 with saturated shoulders (default), or normalised Gaussians. Both are a
  partition of unity (eq. 3); :func:`check_memberships` rejects anything else.
* Rules (10), (21)-(23). Derived from first principles instead of copied: the vertex matrices are
  A_i = A(c_i), the matrix of (11) at the centre of rule i. With triangular sets sum_i h_i c_i = phi_dot on
  [c1, c3], and A(.) is affine in phi_dot, so sum_i h_i A_i = A(phi_dot) exactly: the T-S model is the
  plant itself there (tested). The text's A~_1 (rule "about -1") shows the off-diagonal signs of
  A(+1) and its A~_3 those of A(-1), the second matrix labelled A_2 is A_3, A~_1 lacks its sixth row
  and rule 3 prints F_2, G_2: read as in the reading guide (rule i uses F_i, G_i).
* Augmented integral-error system (12)-(20): e = [x - x_inf, eta - eta_inf] in R^6,
  A~_i = [[A_i, 0], [-C, 0]], B~ = [[I3], [0]] (6x3), C = I3, eta_dot = r - y (eq. 14 is garbled: the
  servo integrator of Fig. 2 is meant).
* PDC (24)-(26), with the sign convention of (7): G_ij = A~_i - B~ K_j, u = -sum_i h_i K_i e,
  K_i = [F_i G_i]; on the plant u = -sum_i h_i (F_i x + G_i eta).
* Decay-rate LMIs with the relaxed conditions (7)-(8) (Tanaka and Wang 2001, Thm. 2.x), multiplied on both
  sides by X = P^-1 with M_i = K_i X, Y = X Q X:

      A~_i X + X A~_i' - B~ M_i - M_i' B~' + (s - 1) Y + 2 alpha X < 0                      (7)
      (A~_i X + X A~_i' - B~ M_j - M_j' B~' + A~_j X + X A~_j' - B~ M_i - M_i' B~')/2 - Y + 2 alpha X <= 0,
      i < j, for the pairs that can fire together                                           (8)
      X > 0, Y >= 0,

  s = the number of rules that fire at once (2 for triangular sets, 3 for Gaussians). The system is fully
  actuated, so without a bound on the gains any decay rate is feasible; this project adds the input
  constraint of Tanaka and Wang (Sec. 3.x): ||u(t)||_2 <= mu whenever ||e(0)||_2 <= phi0, i.e.
  X >= phi0^2 I and [[X, M_i'], [M_i, mu^2 I]] >= 0. That makes alpha_max finite; it is found by bisection.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from irobotics.robots.omni.plant import A_matrix, PlantParams


class LMIInfeasibleError(ValueError):
    """The decay-rate LMIs have no solution; the message carries the solver status and the alpha tried."""

    def __init__(self, status: str, alpha: float, detail: str = ""):
        self.status, self.alpha = status, alpha
        super().__init__(f"PDC LMIs (7)-(8) infeasible at alpha={alpha:.6g}: solver status {status!r}{detail}")


# -- memberships -------------------------------------------------------------------------------------
def check_centres(centres) -> np.ndarray:
    c = np.asarray(centres, dtype=float)
    if c.shape != (3,) or not np.all(np.isfinite(c)):
        raise ValueError(f"memberships: need 3 finite centres, got {centres!r}")
    if not np.all(np.diff(c) > 0):
        raise ValueError(f"memberships: centres must be strictly increasing (sorted), got {c.tolist()}")
    return c


def memberships(phi_dot, centres=(-1.0, 0.0, 1.0), kind: str = "triangular", sigma: float = 0.5) -> np.ndarray:
    """h_i(phi_dot), (..., 3); each row sums to one (eq. 3)."""
    c = check_centres(centres)
    p = np.asarray(phi_dot, dtype=float)
    if not np.all(np.isfinite(p)):
        raise ValueError("memberships: phi_dot contains NaN or inf")
    if kind == "triangular":
        h1 = np.clip((c[1] - p) / (c[1] - c[0]), 0.0, 1.0)
        h3 = np.clip((p - c[1]) / (c[2] - c[1]), 0.0, 1.0)
        h = np.stack([h1, 1.0 - h1 - h3, h3], axis=-1)
    elif kind == "gaussian":
        if not sigma > 0:
            raise ValueError(f"memberships: gaussian sigma must be positive, got {sigma}")
        w = np.exp(-0.5 * ((p[..., None] - c) / sigma) ** 2)
        h = w / w.sum(-1, keepdims=True)
    else:
        raise ValueError(f"memberships: unknown kind {kind!r} (triangular or gaussian)")
    return h


def check_memberships(h, tol: float = 1e-9) -> np.ndarray:
    """Raise ValueError unless h (..., p) is a partition of unity with entries in [0, 1]."""
    h = np.asarray(h, dtype=float)
    if not np.all(np.isfinite(h)):
        raise ValueError("memberships contain NaN or inf")
    if np.any(h < -tol) or np.any(h > 1 + tol):
        raise ValueError(f"memberships must lie in [0, 1] (eq. 3), got min {h.min():.3g}, max {h.max():.3g}")
    s = h.sum(-1)
    if np.any(np.abs(s - 1.0) > 1e-6):
        raise ValueError(f"memberships are not a partition of unity (eq. 3): sums range {s.min():.6g}..{s.max():.6g}")
    return h


def fired_pairs(kind: str) -> list[tuple[int, int]]:
    """Pairs (i, j), i < j, that can have h_i h_j > 0."""
    return [(0, 1), (1, 2)] if kind == "triangular" else [(0, 1), (0, 2), (1, 2)]


def fired_at_once(kind: str) -> int:
    return 2 if kind == "triangular" else 3


# -- model ---------------------------------------------------------------------------------------------
def vertices(params: PlantParams, centres=(-1.0, 0.0, 1.0)) -> list[np.ndarray]:
    """A_i = A(c_i) of (10) (3x3)."""
    a1, a2, a3 = params.coefficients()
    return [A_matrix(a1, a2, a3, ci) for ci in check_centres(centres)]


def augment(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(A~, B~) of eqs. (15)-(19) and (21)-(23): [[A, 0], [-C, 0]] (6x6) and [[I3], [0]] (6x3)."""
    Ae = np.zeros((6, 6))
    Ae[:3, :3] = A
    Ae[3:, :3] = -np.eye(3)
    Be = np.zeros((6, 3))
    Be[:3, :3] = np.eye(3)
    return Ae, Be


# -- LMIs ----------------------------------------------------------------------------------------------
@dataclass
class PDCDesign:
    alpha: float  # decay rate the gains were designed for
    alpha_max: float  # largest feasible decay rate (bisection)
    K: list[np.ndarray]  # K_i = [F_i G_i] (3x6), u = -sum h_i K_i e
    P: np.ndarray  # 6x6, V = e' P e
    Q: np.ndarray  # 6x6 of (7)-(8)
    X: np.ndarray
    Y: np.ndarray
    A: list[np.ndarray]  # augmented vertices A~_i
    B: np.ndarray
    s: int
    pairs: list[tuple[int, int]]
    status: str
    mu: float
    phi0: float
    history: list[tuple[float, str]] = field(default_factory=list)

    @property
    def F(self) -> list[np.ndarray]:
        return [k[:, :3] for k in self.K]

    @property
    def G(self) -> list[np.ndarray]:
        return [k[:, 3:] for k in self.K]

    def lmi_blocks(self) -> dict[str, np.ndarray]:
        """Left-hand sides of (7)-(8) in the P form (must be <= 0), and P, Q (>= 0)."""
        P, Q, a, s = self.P, self.Q, self.alpha, self.s
        out = {"P": P, "Q": Q}
        G = lambda i, j: self.A[i] - self.B @ self.K[j]  # noqa: E731
        for i in range(len(self.A)):
            Gi = G(i, i)
            out[f"(7) i={i + 1}"] = Gi.T @ P + P @ Gi + (s - 1) * Q + 2 * a * P
        for i, j in self.pairs:
            H = 0.5 * (G(i, j) + G(j, i))
            out[f"(8) i={i + 1} j={j + 1}"] = H.T @ P + P @ H - Q + 2 * a * P
        return out

    def verify(self, tol: float = 1e-7) -> dict:
        """Numerical check: eigenvalues of every LMI block and of every closed-loop vertex."""
        blocks = self.lmi_blocks()
        scale = max(1.0, float(np.abs(self.P).max()))
        eig = {k: np.linalg.eigvalsh(0.5 * (v + v.T)) for k, v in blocks.items()}
        ok_lmi = all(e.max() <= tol * scale for k, e in eig.items() if k not in ("P", "Q"))
        ok_pd = eig["P"].min() > 0 and eig["Q"].min() >= -tol * scale
        vert = {}
        for i in range(len(self.A)):
            for j in range(len(self.A)):
                vert[(i, j)] = np.linalg.eigvals(self.A[i] - self.B @ self.K[j])
        vertex_re = {f"{i + 1}{j + 1}": float(v.real.max()) for (i, j), v in vert.items()}
        ok_vert = all(vertex_re[f"{i + 1}{i + 1}"] <= -self.alpha + 1e-6 for i in range(len(self.A)))
        return {"lmi_max_eig": {k: float(e.max()) for k, e in eig.items() if k not in ("P", "Q")},
                "P_min_eig": float(eig["P"].min()), "Q_min_eig": float(eig["Q"].min()),
                "vertex_max_real": vertex_re, "ok": bool(ok_lmi and ok_pd and ok_vert),
                "ok_lmi": bool(ok_lmi), "ok_pd": bool(ok_pd), "ok_vertices": bool(ok_vert)}


def _solve(A: list[np.ndarray], B: np.ndarray, alpha: float, s: int, pairs, mu: float, phi0: float, solver: str,
           eps: float):
    import cvxpy as cp

    n, m = B.shape
    X = cp.Variable((n, n), symmetric=True)
    Y = cp.Variable((n, n), symmetric=True)
    M = [cp.Variable((m, n)) for _ in A]
    I = np.eye(n)

    def sym(E):
        return 0.5 * (E + E.T)

    def He(i, j):
        return A[i] @ X + X @ A[i].T - B @ M[j] - M[j].T @ B.T

    cons = [X >> phi0**2 * I, Y >> 0]
    for i in range(len(A)):
        cons.append(sym(He(i, i) + (s - 1) * Y + 2 * alpha * X) << -eps * I)
        cons.append(sym(cp.bmat([[X, M[i].T], [M[i], mu**2 * np.eye(m)]])) >> 0)
    for i, j in pairs:
        cons.append(sym(0.5 * (He(i, j) + He(j, i)) - Y + 2 * alpha * X) << 0)
    prob = cp.Problem(cp.Minimize(0), cons)
    try:
        with warnings.catch_warnings():  # "solution may be inaccurate": the status and verify() decide
            warnings.simplefilter("ignore")
            prob.solve(solver=solver.upper())
    except cp.error.SolverError as exc:
        return f"solver_error: {exc}", None
    if prob.status not in ("optimal",):
        return prob.status, None
    Xv, Yv = X.value, Y.value
    P = np.linalg.inv(0.5 * (Xv + Xv.T))
    K = [Mi.value @ P for Mi in M]
    return prob.status, (0.5 * (Xv + Xv.T), 0.5 * (Yv + Yv.T), P, K)


def _design_at(A, B, alpha, s, pairs, mu, phi0, solver, eps, alpha_max=None, history=None):
    status, sol = _solve(A, B, alpha, s, pairs, mu, phi0, solver, eps)
    if history is not None:
        history.append((float(alpha), status))
    if sol is None:
        return status, None
    X, Y, P, K = sol
    Q = P @ Y @ P
    d = PDCDesign(alpha, alpha if alpha_max is None else alpha_max, K, P, 0.5 * (Q + Q.T), X, Y, A, B, s, list(pairs),
                  status, mu, phi0, history if history is not None else [])
    if not d.verify()["ok"]:
        return f"{status} (but fails the numerical check)", None
    return status, d


def design_pdc(params: PlantParams, *, centres=(-1.0, 0.0, 1.0), kind: str = "triangular", mu: float = 5.0,
               phi0: float = 1.0, solver: str = "CLARABEL", eps: float = 1e-6, alpha_hi: float = 20.0,
               alpha_tol: float = 1e-3, alpha: float | None = None) -> PDCDesign:
    """Largest feasible decay rate by bisection on [0, alpha_hi], then the gains at ``alpha`` (default: that).

    Raises :class:`LMIInfeasibleError` (status and alpha) if the LMIs are infeasible at alpha = 0 or at the
    requested ``alpha``."""
    A = [augment(Ai)[0] for Ai in vertices(params, centres)]
    B = augment(np.zeros((3, 3)))[1]
    s, pairs = fired_at_once(kind), fired_pairs(kind)
    hist: list[tuple[float, str]] = []
    status, best = _design_at(A, B, 0.0, s, pairs, mu, phi0, solver, eps, history=hist)
    if best is None:
        raise LMIInfeasibleError(status, 0.0, f" (mu={mu}, phi0={phi0})")
    lo, hi = 0.0, float(alpha_hi)
    st, d = _design_at(A, B, hi, s, pairs, mu, phi0, solver, eps, history=hist)
    if d is not None:
        lo, best = hi, d
    else:
        while hi - lo > alpha_tol:
            mid = 0.5 * (lo + hi)
            st, d = _design_at(A, B, mid, s, pairs, mu, phi0, solver, eps, history=hist)
            if d is None:
                hi = mid
            else:
                lo, best = mid, d
    alpha_max = lo
    if alpha is not None and abs(alpha - best.alpha) > 1e-12:
        st, best = _design_at(A, B, float(alpha), s, pairs, mu, phi0, solver, eps, history=hist)
        if best is None:
            raise LMIInfeasibleError(st, float(alpha), f" (alpha_max={alpha_max:.4g})")
    best.alpha_max = alpha_max
    best.history = hist
    return best


def design_from_config(cfg) -> PDCDesign:
    return design_pdc(PlantParams.from_config(cfg), centres=cfg.centres, kind=cfg.membership, mu=cfg.lmi_mu,
                      phi0=cfg.lmi_phi0, solver=cfg.lmi_solver, eps=cfg.lmi_eps, alpha_hi=cfg.alpha_hi,
                      alpha_tol=cfg.alpha_tol, alpha=cfg.design_alpha)


class PDCController:
    """u = -sum_i h_i(phi_dot) (F_i x + G_i eta), eta = int (r - y) dt = -z (eqs. 14, 20, 24-26)."""

    def __init__(self, design: PDCDesign, centres=(-1.0, 0.0, 1.0), kind: str = "triangular", sigma: float = 0.5):
        self.design = design
        self.K = np.stack(design.K)  # (3 rules, 3, 6)
        self.centres, self.kind, self.sigma = check_centres(centres), kind, sigma

    def __call__(self, S: np.ndarray, t: float, ref) -> np.ndarray:
        v, z = S[:, 3:6], S[:, 6:9]
        h = memberships(v[:, 2], self.centres, self.kind, self.sigma)  # (N, 3)
        e = np.concatenate([v, -z], axis=1)  # [x, eta]
        Kh = h @ self.K.reshape(3, 18)  # sum_i h_i K_i, (N, 18)
        u = np.zeros((len(e), 3))
        for j in range(3):
            for k in range(6):
                u[:, j] -= Kh[:, 6 * j + k] * e[:, k]
        return u
