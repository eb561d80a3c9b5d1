"""Scenarios of Section V (Yu and Chen 2019) and the seeded conditions they run under.

* **regulation** (V-A): step velocity reference (``env.regulation_ref``, default 0.5, 0.5, 0.5; the text
  says only "step input signal"), initial x_dot, y_dot, phi_dot = 0.2, 0.2, 0.1 (the reading guide), 10 s.
* **tracking** (V-B, Figs. 9-12; the reference profiles are missing from the text): velocity references of
  a circle (x = R cos wt, y = R sin wt, phi_dot = const) and of a figure eight (x = R sin wt,
  y = R/2 sin 2wt, phi_dot = Phi sin wt), w = 2 pi / ``track_period``, starting at rest, 10 s. The held-out
  set alternates the two (condition i: circle if i is even).

A *condition* is one robot's plant mismatch and disturbance (and, in training, a random reference):
m, I_v x U(1 -+ 0.3), c x log-U(0.1, 10), r x U(1 -+ 0.05); per axis a step of U(-1, 1) x ``dist_step_max``
at U(0.1, 0.8) x duration (1-8 s), a sine of amplitude U(0, ``dist_sin_max``), frequency U(``dist_freq``) Hz and random phase,
and Coulomb friction U(0, ``dist_coulomb_max``). Condition i of a set seeded ``seed_base`` uses
``numpy.random.default_rng(seed_base + i)``; evaluation seeds start at 1,000,000 (``eval.seed_base``),
training draws from ``default_rng(seed)`` with seed < 1e6, so the held-out conditions are never trained on.

``env.family=unmodelled`` adds per robot the unmodelled effects of :mod:`irobotics.robots.omni.effects` (actuator
delay, wheel slip, payload shift, viscous + Coulomb friction), each uniform on its ``env.unmodelled_*`` range,
drawn after the nominal family's draws (:func:`draw_effects`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from irobotics.robots.omni.effects import Effects
from irobotics.robots.omni.plant import BatchPlant, Disturbance, PlantParams, SumOfSines, perturbed

SCENARIOS = ("regulation", "tracking")


@dataclass
class Conditions:
    plant: BatchPlant
    dist: Disturbance
    ref: SumOfSines
    x0: np.ndarray  # (N, 3) initial velocities
    profile: list[str]  # per robot: regulation | circle | figure8
    effects: Effects | None = None  # env.family=unmodelled: the unmodelled effects (None: the model (11) alone)

    @property
    def n(self) -> int:
        return len(self.x0)


def reference(profile: str, cfg, radius: float | None = None, period: float | None = None,
              phi_rate: float | None = None, step=None) -> SumOfSines:
    """One robot's velocity reference as a sum of sinusoids (exact r and r_dot at any t)."""
    R = cfg.track_radius if radius is None else radius
    T = cfg.track_period if period is None else period
    Pr = cfg.track_phi_rate if phi_rate is None else phi_rate
    w = 2 * math.pi / T
    ref = SumOfSines.constant(np.zeros((1, 3)))
    if profile == "regulation":
        ref.c0[0] = cfg.regulation_ref if step is None else step
    elif profile == "circle":  # x_dot = -R w sin wt, y_dot = R w cos wt
        ref.amp[0, 0, 0], ref.w[0, 0, 0], ref.ph[0, 0, 0] = R * w, w, math.pi
        ref.amp[0, 1, 0], ref.w[0, 1, 0], ref.ph[0, 1, 0] = R * w, w, math.pi / 2
        ref.c0[0, 2] = Pr
    elif profile == "figure8":  # x_dot = R w cos wt, y_dot = R w cos 2wt, phi_dot = Pr sin wt
        ref.amp[0, 0, 0], ref.w[0, 0, 0], ref.ph[0, 0, 0] = R * w, w, math.pi / 2
        ref.amp[0, 1, 0], ref.w[0, 1, 0], ref.ph[0, 1, 0] = R * w, 2 * w, math.pi / 2
        ref.amp[0, 2, 0], ref.w[0, 2, 0] = Pr, w
    else:
        raise ValueError(f"unknown reference profile {profile!r} (regulation, circle, figure8)")
    return ref


def _cat(items, cls):
    if cls is SumOfSines:
        return SumOfSines(*(np.concatenate([getattr(i, k) for i in items]) for k in ("c0", "amp", "w", "ph")))
    if cls is Disturbance:
        return Disturbance(np.concatenate([i.step for i in items]), np.concatenate([i.t_step for i in items]),
                           _cat([i.sine for i in items], SumOfSines), np.concatenate([i.coulomb for i in items]))
    raise TypeError(cls)


def draw_mismatch(rng: np.random.Generator, cfg, nominal: PlantParams) -> PlantParams:
    lo, hi = cfg.mismatch_c
    return perturbed(nominal, m=rng.uniform(1 - cfg.mismatch_m, 1 + cfg.mismatch_m),
                     I_v=rng.uniform(1 - cfg.mismatch_I_v, 1 + cfg.mismatch_I_v),
                     c=math.exp(rng.uniform(math.log(lo), math.log(hi))),
                     r=rng.uniform(1 - cfg.mismatch_r, 1 + cfg.mismatch_r))


def draw_disturbance(rng: np.random.Generator, cfg) -> Disturbance:
    d = Disturbance.zero(1)
    d.step[0] = rng.uniform(-1, 1, 3) * cfg.dist_step_max
    d.t_step[0] = rng.uniform(0.1 * cfg.duration, 0.8 * cfg.duration)
    d.sine.amp[0, :, 0] = rng.uniform(0, 1, 3) * cfg.dist_sin_max
    d.sine.w[0, :, 0] = 2 * math.pi * rng.uniform(cfg.dist_freq[0], cfg.dist_freq[1], 3)
    d.sine.ph[0, :, 0] = rng.uniform(0, 2 * math.pi, 3)
    d.coulomb[0] = rng.uniform(0, 1, 3) * cfg.dist_coulomb_max
    return d


def draw_effects(rng: np.random.Generator, cfg) -> Effects:
    """One robot's unmodelled effects (env.family=unmodelled), each uniform on its env.unmodelled_* range."""
    def u(name, size=None):
        lo, hi = getattr(cfg, f"unmodelled_{name}")
        return rng.uniform(lo, hi, size)

    e = Effects.zero(1)
    e.delay[0], e.slip[0], e.payload[0] = u("delay"), u("slip"), u("payload")
    rho, ang = u("com"), rng.uniform(0, 2 * math.pi)
    e.com[0] = rho * math.cos(ang), rho * math.sin(ang)
    e.viscous[0], e.coulomb[0] = u("viscous", 3), u("coulomb", 3)
    return e


def _assemble(cfg, params, dists, refs, x0, profiles, effects=None) -> Conditions:
    nominal = PlantParams.from_config(cfg)
    return Conditions(BatchPlant.from_params(params, nominal), _cat(dists, Disturbance), _cat(refs, SumOfSines),
                      np.asarray(x0, dtype=float).reshape(-1, 3), list(profiles),
                      Effects.cat(effects) if effects else None)


def eval_conditions(cfg, scenario: str, seeds, *, nominal_only: bool = False) -> Conditions:
    """The held-out set: condition i from ``default_rng(seeds[i])``; ``nominal_only``: no mismatch, no d."""
    if scenario not in SCENARIOS:
        raise ValueError(f"unknown scenario {scenario!r}; known: {SCENARIOS}")
    nominal = PlantParams.from_config(cfg)
    params, dists, refs, x0, prof, effects = [], [], [], [], [], []
    unmodelled = cfg.family == "unmodelled"
    for i, seed in enumerate(seeds):
        rng = np.random.default_rng(int(seed))
        params.append(nominal if nominal_only else draw_mismatch(rng, cfg, nominal))
        dists.append(Disturbance.zero(1) if nominal_only else draw_disturbance(rng, cfg))
        p = "regulation" if scenario == "regulation" else ("circle" if i % 2 == 0 else "figure8")
        refs.append(reference(p, cfg))
        x0.append(cfg.regulation_x0 if p == "regulation" else [0.0, 0.0, 0.0])
        prof.append(p)
        if unmodelled:  # drawn after the nominal family's draws, which stay what they are
            effects.append(Effects.zero(1) if nominal_only else draw_effects(rng, cfg))
    return _assemble(cfg, params, dists, refs, x0, prof, effects)


def train_conditions(cfg, rng: np.random.Generator, n: int) -> Conditions:
    """Random training conditions: the eval mismatch/disturbance ranges, plus random references."""
    nominal = PlantParams.from_config(cfg)
    params, dists, refs, x0, prof = [], [], [], [], []
    for _ in range(n):
        params.append(draw_mismatch(rng, cfg, nominal))
        dists.append(draw_disturbance(rng, cfg))
        p = cfg.train_scenarios[int(rng.integers(len(cfg.train_scenarios)))]
        if p == "regulation":
            refs.append(reference(p, cfg, step=rng.uniform(-0.8, 0.8, 3)))
            x0.append(rng.uniform(-0.5, 0.5, 3))
        else:
            refs.append(reference(p, cfg, radius=rng.uniform(0.5, 1.5), period=rng.uniform(6.0, 14.0),
                                  phi_rate=rng.uniform(-0.8, 0.8)))
            x0.append(rng.uniform(-0.2, 0.2, 3))
        prof.append(p)
    # env.family=unmodelled: the batch's effects drawn after all of its nominal draws (the same first batch)
    effects = [draw_effects(rng, cfg) for _ in range(n)] if cfg.family == "unmodelled" else None
    return _assemble(cfg, params, dists, refs, x0, prof, effects)
