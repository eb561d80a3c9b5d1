"""The strongest analytic answer to unknown contact for the RA605 impedance controller: an outer force loop.

Paper: Tsai, Chan, Lin, Tai, iRobotics 2(3), 2019, Section V (eqs. 23-29) is the inner loop it wraps: the PI
kinematic impedance controller holds ``x_r - x = F(D) f_e``, so at steady state the contact force is
``(x_e - x_r) / (c_f + 1 / K_e)`` and is right only when the environment's position ``x_e`` and stiffness
``K_e`` are the nominal ones. The paper's controller is given those; under an unknown contact this module
adds the textbook corrections (none of them is in the paper):

* :class:`ForceTare` - the F/T reading averaged in free air before contact is the sensor's bias plus any
  unmodelled payload weight; it is subtracted afterwards.
* :class:`StiffnessRLS` - recursive least squares with exponential forgetting on the contact law
  ``f = K_e (x_e - z)`` (parameters ``K_e delta`` and ``K_e``, ``delta = x_e - z_nominal``): online estimates of
  the environment stiffness ``K_e`` and the surface height ``x_e``, used for the goal depth of the press and
  for the force loop's gain.
* :class:`PlaneRLS` - on a surface the probe slides over, the same law with a tilted surface in the regressor,
  ``f = K_e (h_0 + g . (xy - xy_0) - z)``: its slope ``g`` gives the surface's rise along the path ahead, fed
  forward on the set-point (a tilted surface otherwise reaches the force only through the force loop's lag).
* :class:`ForceLoop` - an outer PID force loop on the impedance set-point ``x_r`` (normal axis):
  ``dz_r = -(k_p e + k_i int e dt + k_d de/dt) / K_hat``, ``e = f_ref - f_meas`` (filtered derivative). Above
  the impedance's 1 rad/s the arm follows ``x_r`` stiffly, so the force answers a set-point change with the
  environment's stiffness: dividing by ``K_hat`` makes the loop's crossover ``k_i`` rad/s whatever the
  stiffness, and the gains dimensionless (k_p), per second (k_i) and seconds (k_d). The goal depth of the press
  is the steady-state law solved for the estimates, ``x_e_hat - f_d (c_f + 1 / K_hat)``; with ``goal_hold`` it uses
  them whatever the gain does and keeps their values from :meth:`ForceLoop.hold` on (the press moves the probe
  along the normal at one point; the hold and the circle that follow it do not inform the flat-surface estimate).
  Conditional integration (``integrate`` of :meth:`ForceLoop.update`; ``env.fl_integrate_press=false`` runs the
  integrator from the end of the press only) keeps the press's transient out of the integrator: wound up there, it
  would unwind through the impedance's low-frequency gain ``1 / (c_f + 1 / K_e)``, far below ``K_e``.

Every class is vectorized: one instance runs ``N`` arms (arrays of shape ``(N,)``); ``N = 1`` for a single
env. Gains may be scalars or ``(N,)`` arrays (a grid search runs every candidate in one batch).
"""

from __future__ import annotations

import numpy as np


def rls_step(theta, P, phi, y, lam, mask):
    """One recursive-least-squares update with forgetting factor ``lam`` (scalar or (N,)) of ``N`` independent fits:
    parameters ``theta`` (N, p), covariance ``P`` (N, p, p), regressor ``phi`` (N, p), measurement ``y`` (N,); arms
    where ``mask`` (N,) is false keep their state. Returns the new ``(theta, P)``."""
    lam = np.asarray(lam)
    Pphi = np.einsum("nij,nj->ni", P, phi)
    gain = Pphi / (lam + np.einsum("ni,ni->n", phi, Pphi))[:, None]
    err = y - np.einsum("ni,ni->n", phi, theta)
    theta_new = theta + gain * err[:, None]
    P_new = (P - np.einsum("ni,nj->nij", gain, Pphi)) / np.reshape(lam, (-1, 1, 1))
    return np.where(mask[:, None], theta_new, theta), np.where(mask[:, None, None], P_new, P)


class ForceTare:
    """Mean of the measured force over the free-air window; ``bias`` (N, 3) once :meth:`freeze` is called."""

    def __init__(self, n: int):
        self.sum = np.zeros((n, 3))
        self.count = 0
        self.bias = np.zeros((n, 3))

    def add(self, f) -> None:
        self.sum += f
        self.count += 1

    def freeze(self) -> None:
        if self.count:
            self.bias = self.sum / self.count


class StiffnessRLS:
    """RLS estimate of ``K_e`` and ``x_e`` from ``f = K_e (x_e - z)``, per arm, with forgetting factor ``lam``.

    Regressor ``phi = (1, -(z - z_nom))``, parameters ``theta = (K_e (x_e - z_nom), K_e)``; updated only where
    the measured force exceeds ``f_min``. ``K`` and ``x_e`` are the nominal values until ``min_samples``
    contact samples have been seen, then the estimates clipped to ``[K_lo, K_hi]`` and ``z_nom +- offset_max``.
    """

    def __init__(self, n: int, K0: float, z_nom: float, lam: float, f_min: float = 1.0, min_samples: int = 200,
                 K_lo: float = 200.0, K_hi: float = 1e5, offset_max: float = 0.01):
        self.z_nom, self.lam, self.f_min, self.min_samples = float(z_nom), lam, float(f_min), int(min_samples)
        self.K0, self.K_lo, self.K_hi, self.offset_max = float(K0), K_lo, K_hi, offset_max
        self.theta = np.zeros((n, 2))
        self.theta[:, 1] = K0
        self.P = np.zeros((n, 2, 2))
        self.P[:, 0, 0] = 50.0**2
        self.P[:, 1, 1] = (2.0 * K0) ** 2
        self.samples = np.zeros(n, dtype=int)

    def update(self, z, f) -> None:
        """``z`` (N,) probe height, ``f`` (N,) measured normal force (positive pressing)."""
        m = f > self.f_min
        if not m.any():
            return
        phi = np.stack([np.ones_like(z), -(z - self.z_nom)], axis=1)  # (N, 2)
        self.theta, self.P = rls_step(self.theta, self.P, phi, f, self.lam, m)
        self.samples += m

    @property
    def ready(self) -> np.ndarray:
        return self.samples >= self.min_samples

    @property
    def K(self) -> np.ndarray:
        return np.where(self.ready, np.clip(self.theta[:, 1], self.K_lo, self.K_hi), self.K0)

    @property
    def x_e(self) -> np.ndarray:
        off = np.clip(self.theta[:, 0] / np.maximum(self.theta[:, 1], self.K_lo), -self.offset_max, self.offset_max)
        return self.z_nom + np.where(self.ready, off, 0.0)


class PlaneRLS:
    """RLS estimate of the surface height as a plane ``h(xy) = h_0 + g . (xy - xy_0)`` per arm, forgetting ``lam``.

    Samples are the contact heights ``z + f / K`` (probe height plus the contact's deflection under a stiffness
    estimate ``K``) at the probe's ``xy``, taken where the measured force exceeds ``f_min``. Regressor
    ``phi = (1, x - x_0, y - y_0)``, parameters ``theta = (h_0 - z_nom, g_x, g_y)``, prior ``theta = 0`` with
    standard deviations ``h_std`` (m) and ``g_std`` for a sample noise of ``sigma`` (m). The slope is clipped to
    ``+-g_max``.
    """

    def __init__(self, n: int, xy0, z_nom: float, lam, f_min: float = 2.0, sigma: float = 1e-3, h_std: float = 5e-3,
                 g_std: float = 0.1, g_max: float = 0.2):
        self.xy0 = np.broadcast_to(np.asarray(xy0, float), (n, 2)).copy()
        self.z_nom, self.lam, self.f_min, self.g_max = float(z_nom), lam, float(f_min), float(g_max)
        self.theta = np.zeros((n, 3))
        self.P = np.zeros((n, 3, 3))
        self.P[:] = np.diag([h_std**2, g_std**2, g_std**2]) / sigma**2

    def update(self, xy, z, f, K, active=True) -> None:
        """``xy`` (N, 2) probe position, ``z`` (N,) height, ``f`` (N,) normal force (positive pressing), ``K`` (N,)
        stiffness estimate, ``active`` (N,) bool or scalar: where to take the sample (also needs f > f_min)."""
        m = (f > self.f_min) & np.asarray(active, bool)
        if not np.any(m):
            return
        phi = np.concatenate([np.ones((len(z), 1)), xy - self.xy0], axis=1)
        h = z + f / K - self.z_nom
        self.theta, self.P = rls_step(self.theta, self.P, phi, h, self.lam, m)

    @property
    def slope(self) -> np.ndarray:
        """(N, 2) the height's gradient ``g`` (dimensionless), clipped to ``+-g_max``."""
        return np.clip(self.theta[:, 1:], -self.g_max, self.g_max)

    def rise(self, xy) -> np.ndarray:
        """(N,) height of the plane at ``xy`` (N, 2) above its height at ``xy_0``: ``g . (xy - xy_0)``."""
        return np.einsum("ni,ni->n", self.slope, xy - self.xy0)


def deficit_force(K, x_e_offset, f_d: float, c_f: float, K_nom: float):
    """The force on the impedance filter's input that makes up, at steady state, the deficit of the nominal press on a
    contact of stiffness ``K`` whose surface lies ``x_e_offset`` (m) above the nominal one (scalars or arrays): the
    deficit ``f_d - (f_d (c_f + 1 / K_nom) + x_e_offset) / (c_f + 1 / K)`` over the share ``c_f K / (1 + c_f K)`` of
    such a force that reaches the contact (``env.fl_deficit_ff``)."""
    deficit = f_d - (f_d * (c_f + 1.0 / K_nom) + x_e_offset) / (c_f + 1.0 / K)
    return deficit * (1.0 + c_f * K) / (c_f * K)


class ForceLoop:
    """Outer PID force loop on the normal axis of the impedance set-point, with optional stiffness adaptation.

    :meth:`update` takes the force reference ``f_ref`` (N,), the measured normal force ``f_meas`` (N,), the probe
    height ``z`` (N,), whether the loop acts (``active`` (N,) bool: in contact or past the press) and whether its
    integrator runs (``integrate``),
    and returns the set-point correction ``dz`` (N,) (metres, added to x_r's z) and the goal-depth correction of
    the adapted model ``dgoal`` (N,) (the press then aims at ``x_e_hat - f_d (c_f + 1 / K_hat)``).
    """

    def __init__(self, n: int, *, c_f: float, K_nom: float, z_nom: float, f_d: float, dt: float, kp=0.0, ki=1.0, kd=0.0,
                 adapt=True, forget: float = 2.0, deriv_tau: float = 0.02, i_max: float = 200.0, goal_hold: bool = False):
        self.n, self.c_f, self.K_nom, self.z_nom, self.f_d, self.dt = n, float(c_f), float(K_nom), float(z_nom), float(f_d), float(dt)
        self.kp, self.ki, self.kd = (np.broadcast_to(np.asarray(g, float), (n,)).copy() for g in (kp, ki, kd))
        self.adapt = np.broadcast_to(np.asarray(adapt, bool), (n,)).copy()
        lam = np.exp(-dt / np.broadcast_to(np.asarray(forget, float), (n,)))
        self.rls = StiffnessRLS(n, K_nom, z_nom, lam)
        self.a_deriv = 1.0 - np.exp(-dt / deriv_tau) if deriv_tau > 0 else 1.0
        self.i_max = float(i_max)
        self.goal_hold, self.held = bool(goal_hold), None
        self.integral = np.zeros(n)
        self.e_prev = None
        self.de = np.zeros(n)
        self.dz = np.zeros(n)

    def K_hat(self) -> np.ndarray:
        return np.where(self.adapt, self.rls.K, self.K_nom)

    def hold(self) -> None:
        """Keep the estimates the goal depth uses (``goal_hold``) at their present values from now on."""
        self.held = (self.rls.K.copy(), self.rls.x_e.copy())

    def goal_correction(self) -> np.ndarray:
        """Adapted goal depth minus the nominal one (0 where adaptation is off or not ready). With ``goal_hold`` the
        goal follows the RLS estimates whatever ``adapt`` says (which then sets the gain only), frozen by :meth:`hold`."""
        if self.goal_hold:
            K, x_e = self.held if self.held is not None else (self.rls.K, self.rls.x_e)
        else:
            K = self.K_hat()
            x_e = np.where(self.adapt, self.rls.x_e, self.z_nom)
        return (x_e - self.f_d * (self.c_f + 1.0 / K)) - (self.z_nom - self.f_d * (self.c_f + 1.0 / self.K_nom))

    def update(self, f_ref, f_meas, z, active, integrate=True) -> np.ndarray:
        """``integrate`` (N,) bool or scalar: where the integrator runs (it also needs ``active``); conditional
        integration, e.g. only once the reference has reached its set value, keeps the press's transient out of it."""
        self.rls.update(z, f_meas)
        e = f_ref - f_meas
        raw = np.zeros(self.n) if self.e_prev is None else (e - self.e_prev) / self.dt
        self.e_prev = e
        self.de = self.de + self.a_deriv * (raw - self.de)
        self.integral = np.clip(self.integral + np.where(active & np.asarray(integrate, bool), e * self.dt, 0.0), -self.i_max,
                                self.i_max)
        gain = 1.0 / self.K_hat()
        u = self.kp * e + self.ki * self.integral + self.kd * self.de
        self.dz = np.where(active, -gain * u, -gain * self.ki * self.integral)
        return self.dz
