"""Four-wheel omni-directional mobile robot, eqs. (9)-(11) of Yu and Chen (iRobotics 2(3), 2019).

State of one robot (world frame, the paper's x(t) = [x_dot, y_dot, phi_dot]^T):

    x_ddot   = a1 x_dot - a2 phi_dot y_dot + b_xy u1 + d1
    y_ddot   = a2 phi_dot x_dot + a1 y_dot + b_xy u2 + d2                        (11)
    phi_ddot = a3 phi_dot               + b_phi u3 + d3

with a1 = -c / (I_w + m r^2), a2 = I_w / (I_w + m r^2), a3 = -4 c L^2 / (4 I_w L^2 + I_v r^2) (Table II
parameters; the text's (10) prints the second A_2 where A_3 is meant). The paper has B = I and a
disturbance d entering as Z (u + d) with Z = I (eq. 29).

Derived here (the paper is silent): **parameter mismatch**. The commanded u is the nominal generalised
acceleration; it is turned into wheel torques with the nominal model (tau ~ u (I_w + m0 r0^2) / r0, and
(4 I_w L^2 + I_v0 r0^2) / r0 for the yaw), and the true robot turns the torques back into accelerations
with its own inertias and radius, so the true input gains are

    b_xy  = (r / r0) (I_w + m0 r0^2) / (I_w + m r^2)
    b_phi = (r / r0) (4 I_w L^2 + I_v0 r0^2) / (4 I_w L^2 + I_v r^2)

(both exactly 1 for the nominal robot, which is the paper's B = I), and a1, a2, a3 are those of the true
m, I_v, c, r. The **disturbance** d(t) per axis is a step (amplitude, onset), a sine (amplitude, frequency,
phase) and a Coulomb friction -f_c sat(v / 0.01) (the "friction changes" of the issue).

Integration: fixed-step RK4 over a batch of N robots (numpy, float64), u held over the step (zero-order
hold, saturated at +-u_max). The integrated state per robot is S = [p (3), v (3), z (3)]: the pose
(x, y, phi), the velocities of (11) and z = int (y - r) dt, the integral of the tracking error that both
controllers use (the PDC's eta = -z, eq. 14; the SMC's position error, eq. 29). References r(t) are sums
of a constant and two sinusoids per axis (step, circle and figure eight all have this form), so r and
r_dot are exact at every RK4 stage; on a fixed grid (``cache``) the sinusoids are advanced as phasors
(rotation by w dt/2, no sin/cos per step), equal to direct evaluation to ~1e-13 over an episode (tested).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np

COULOMB_VEL = 0.01  # m/s (rad/s): smoothing of the Coulomb friction sign


@dataclass(frozen=True)
class PlantParams:
    """Table II of the paper (SI units)."""

    I_w: float = 0.02108
    I_v: float = 11.25
    r: float = 0.0245
    c: float = 5.983e-6
    m: float = 9.4
    L: float = 0.178

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise ValueError(f"plant parameter {f.name} must be a finite number, got {v!r}")
            if f.name == "c":
                if v < 0:
                    raise ValueError(f"plant parameter c must be >= 0, got {v}")
            elif v <= 0:
                raise ValueError(f"plant parameter {f.name} must be positive, got {v}")

    @classmethod
    def from_config(cls, cfg) -> "PlantParams":
        return cls(I_w=cfg.I_w, I_v=cfg.I_v, r=cfg.r, c=cfg.c, m=cfg.m, L=cfg.L)

    def coefficients(self) -> tuple[float, float, float]:
        """(a1, a2, a3) of eq. (10)."""
        J = self.I_w + self.m * self.r**2
        a1 = -self.c / J
        a2 = self.I_w / J
        a3 = -4.0 * self.c * self.L**2 / (4.0 * self.I_w * self.L**2 + self.I_v * self.r**2)
        return a1, a2, a3

    def input_gains(self, nominal: "PlantParams") -> tuple[float, float]:
        """(b_xy, b_phi): true acceleration per unit of nominal command (1, 1 when self == nominal)."""
        jx0 = nominal.I_w + nominal.m * nominal.r**2
        jx = self.I_w + self.m * self.r**2
        jp0 = 4 * nominal.I_w * nominal.L**2 + nominal.I_v * nominal.r**2
        jp = 4 * self.I_w * self.L**2 + self.I_v * self.r**2
        k = self.r / nominal.r
        return k * jx0 / jx, k * jp0 / jp


def A_matrix(a1: float, a2: float, a3: float, phi_dot: float) -> np.ndarray:
    """A(x) of eq. (9)/(13): the 3x3 state matrix at a given phi_dot."""
    return np.array([[a1, -a2 * phi_dot, 0.0], [a2 * phi_dot, a1, 0.0], [0.0, 0.0, a3]])


@dataclass
class BatchPlant:
    """Per-robot true coefficients (N,) of (11)."""

    a1: np.ndarray
    a2: np.ndarray
    a3: np.ndarray
    b_xy: np.ndarray
    b_phi: np.ndarray

    @classmethod
    def from_params(cls, params: list[PlantParams], nominal: PlantParams) -> "BatchPlant":
        co = np.array([p.coefficients() for p in params], dtype=float).reshape(-1, 3)
        b = np.array([p.input_gains(nominal) for p in params], dtype=float).reshape(-1, 2)
        return cls(co[:, 0].copy(), co[:, 1].copy(), co[:, 2].copy(), b[:, 0].copy(), b[:, 1].copy())

    @classmethod
    def nominal(cls, params: PlantParams, n: int) -> "BatchPlant":
        return cls.from_params([params] * n, params)

    @property
    def n(self) -> int:
        return len(self.a1)

    def take(self, idx) -> "BatchPlant":
        return BatchPlant(*(getattr(self, f.name)[idx] for f in fields(self)))


def _jsum(x: np.ndarray) -> np.ndarray:
    """Sum over the (short) last axis by slices: much faster than ``x.sum(-1)`` for 1-2 harmonics."""
    out = x[..., 0].copy()
    for j in range(1, x.shape[-1]):
        out += x[..., j]
    return out


@dataclass
class SumOfSines:
    """Per-robot, per-axis signal c0 + sum_j amp_j sin(w_j t + ph_j) (N,3) and its derivative.

    Used for the references r(t) (step, circle, figure eight) and for the sine part of d(t)."""

    c0: np.ndarray  # (N, 3)
    amp: np.ndarray  # (N, 3, J)
    w: np.ndarray  # (N, 3, J) rad/s
    ph: np.ndarray  # (N, 3, J)

    @classmethod
    def constant(cls, c0: np.ndarray, harmonics: int = 2) -> "SumOfSines":
        c0 = np.asarray(c0, dtype=float).reshape(-1, 3)
        z = np.zeros(c0.shape + (harmonics,))
        return cls(c0, z, z.copy(), z.copy())

    def value(self, t: float) -> np.ndarray:
        return self.c0 + (self.amp * np.sin(self.w * t + self.ph)).sum(-1)

    def derivative(self, t: float) -> np.ndarray:
        return (self.amp * self.w * np.cos(self.w * t + self.ph)).sum(-1)

    def integral(self, t: float) -> np.ndarray:
        """int_0^t of the signal (the reference path of Fig. 12)."""
        w = np.where(self.w == 0, 1.0, self.w)
        osc = np.where(self.w == 0, self.amp * np.sin(self.ph) * t,
                       self.amp * (np.cos(self.ph) - np.cos(self.w * t + self.ph)) / w)
        return self.c0 * t + osc.sum(-1)

    def take(self, idx) -> "SumOfSines":
        return SumOfSines(self.c0[idx], self.amp[idx], self.w[idx], self.ph[idx])

    # phasor form, for stepping on a fixed grid without transcendental functions
    def phasor(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        a = self.w * t + self.ph
        return np.sin(a), np.cos(a)

    def rotation(self, h: float) -> tuple[np.ndarray, np.ndarray]:
        return np.cos(self.w * h), np.sin(self.w * h)

    @staticmethod
    def rotate(sc, rot):
        (sn, cs), (ch, sh) = sc, rot
        return sn * ch + cs * sh, cs * ch - sn * sh

    def value_from(self, sc) -> np.ndarray:
        return self.c0 + _jsum(self.amp * sc[0])

    def derivative_from(self, sc) -> np.ndarray:
        return _jsum(self.amp * self.w * sc[1])


@dataclass
class Disturbance:
    """d(t, v) per robot and axis: step + sine + Coulomb friction (acceleration units)."""

    step: np.ndarray  # (N, 3)
    t_step: np.ndarray  # (N,)
    sine: SumOfSines  # c0 = 0, one harmonic
    coulomb: np.ndarray  # (N, 3) >= 0

    @classmethod
    def zero(cls, n: int) -> "Disturbance":
        return cls(np.zeros((n, 3)), np.zeros(n), SumOfSines.constant(np.zeros((n, 3)), 1), np.zeros((n, 3)))

    def time_part(self, t: float) -> np.ndarray:
        return self.step * (t >= self.t_step)[:, None] + self.sine.value(t)

    def time_part_from(self, t: float, sc) -> np.ndarray:
        return self.step * (t >= self.t_step)[:, None] + self.sine.value_from(sc)

    def __call__(self, t: float, v: np.ndarray) -> np.ndarray:
        return self.time_part(t) - self.coulomb * np.clip(v / COULOMB_VEL, -1.0, 1.0)

    def take(self, idx) -> "Disturbance":
        return Disturbance(self.step[idx], self.t_step[idx], self.sine.take(idx), self.coulomb[idx])


def check_finite(S: np.ndarray, what: str = "state") -> None:
    if not np.all(np.isfinite(S)):
        bad = np.unique(np.argwhere(~np.isfinite(S))[:, 0])
        raise ValueError(f"{what} contains NaN or inf (robots {bad[:10].tolist()}{'...' if len(bad) > 10 else ''})")


def accel(plant: BatchPlant, v: np.ndarray, u: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Right-hand side of eq. (11) for velocities v (N,3), applied input u (N,3), disturbance d (N,3)."""
    vx, vy, w = v[:, 0], v[:, 1], v[:, 2]
    out = np.empty_like(v)
    out[:, 0] = plant.a1 * vx - plant.a2 * w * vy + plant.b_xy * u[:, 0] + d[:, 0]
    out[:, 1] = plant.a2 * w * vx + plant.a1 * vy + plant.b_xy * u[:, 1] + d[:, 1]
    out[:, 2] = plant.a3 * w + plant.b_phi * u[:, 2] + d[:, 2]
    return out


def rk4_step(S: np.ndarray, u: np.ndarray, t: float, dt: float, plant: BatchPlant, dist: Disturbance | None,
             ref: SumOfSines | None, cache: dict | None = None, extra=None) -> np.ndarray:
    """One RK4 step of S = [p, v, z] (N,9) with u held; p_dot = v, v_dot = (11), z_dot = v - r(t).

    ``extra`` (optional, ``f(S) -> (N, 3)``): accelerations added to (11), the unmodelled effects of
    :mod:`irobotics.robots.omni.effects`.

    ``cache`` (a dict kept by the caller across consecutive steps) reuses the time-dependent parts
    d(t), r(t) evaluated at the end of the previous step."""
    half = 0.5 * dt
    if cache is None:
        at0 = (dist.time_part(t) if dist is not None else None, ref.value(t) if ref is not None else None)
        ath = (dist.time_part(t + half) if dist is not None else None, ref.value(t + half) if ref is not None else None)
        at1 = (dist.time_part(t + dt) if dist is not None else None, ref.value(t + dt) if ref is not None else None)
    else:
        # phasors of the sinusoids at t (reused from the previous step's end), rotated by w dt/2 twice
        if cache.get("dt") != dt:
            cache.clear()
            cache["dt"] = dt
            cache["rot_d"] = dist.sine.rotation(half) if dist is not None else None
            cache["rot_r"] = ref.rotation(half) if ref is not None else None
        if cache.get("t") != t:
            cache["sc_d"] = dist.sine.phasor(t) if dist is not None else None
            cache["sc_r"] = ref.phasor(t) if ref is not None else None
        out = []
        sc_d, sc_r = cache["sc_d"], cache["sc_r"]
        for j, tt in enumerate((t, t + half, t + dt)):
            if j:
                sc_d = SumOfSines.rotate(sc_d, cache["rot_d"]) if dist is not None else None
                sc_r = SumOfSines.rotate(sc_r, cache["rot_r"]) if ref is not None else None
            out.append((dist.time_part_from(tt, sc_d) if dist is not None else None,
                        ref.value_from(sc_r) if ref is not None else None))
        at0, ath, at1 = out
        cache["t"], cache["sc_d"], cache["sc_r"] = t + dt, sc_d, sc_r
    a1, a2, a3, bxy, bphi = plant.a1, plant.a2, plant.a3, plant.b_xy, plant.b_phi
    bu0, bu1, bu2 = bxy * u[:, 0], bxy * u[:, 1], bphi * u[:, 2]
    coul = dist.coulomb if dist is not None else None

    def f(s, at):
        dtime, rr = at
        v = s[:, 3:6]
        k = np.empty_like(s)
        k[:, 0:3] = v
        vx, vy, w = v[:, 0], v[:, 1], v[:, 2]
        a2w = a2 * w
        k[:, 3] = a1 * vx - a2w * vy + bu0
        k[:, 4] = a2w * vx + a1 * vy + bu1
        k[:, 5] = a3 * w + bu2
        if dtime is not None:
            k[:, 3:6] += dtime
            if coul is not None:
                k[:, 3:6] -= coul * np.clip(v * (1.0 / COULOMB_VEL), -1.0, 1.0)
        if extra is not None:
            k[:, 3:6] += extra(s)
        k[:, 6:9] = v if rr is None else v - rr
        return k

    k1 = f(S, at0)
    k2 = f(S + half * k1, ath)
    k3 = f(S + half * k2, ath)
    k4 = f(S + dt * k3, at1)
    k2 += k3
    k2 *= 2.0
    k2 += k1
    k2 += k4
    k2 *= dt / 6.0
    return S + k2


def perturbed(nominal: PlantParams, **scale) -> PlantParams:
    """``nominal`` with some parameters multiplied: perturbed(p, m=1.2, c=5.0)."""
    return replace(nominal, **{k: getattr(nominal, k) * v for k, v in scale.items()})
