"""Batched closed loop of the omni robot (Yu and Chen, iRobotics 2(3), 2019): plant (eqs. 9-11, RK4) + analytic controller + optional action.

One :class:`ClosedLoop` runs N robots in lock-step. Each *env step* holds the action for ``decimation``
control periods of ``dt``; in every period the base controller (``pdc``: eqs. 14-26, ``smc``: eqs.
27-30, ``none``) computes u_base from the state, the action adds ``scale * a`` (``a`` in [-1, 1]^3;
``scale`` = ``residual_scale``, or ``u_max`` when there is no base controller: the RL policy alone), u is
saturated at +-u_max and held over one RK4 step. With ``env.residual_mode=increment`` (residual only)
the action moves the residual level instead, ``a_level <- clip(a_level + residual_rate * a, -1, 1)``: a
rate-limited residual whose total variation per step is at most ``residual_rate * scale`` per axis. With
``env.residual_hold=foh`` the residual ramps linearly from the previous step's level to the new one over the
step's ``decimation`` periods (first-order hold) instead of jumping at the step boundary. With
``env.residual_prior > 0`` (and ``env.dhat_lead > 0``) the residual level is ``a - residual_prior * p / scale``
(clipped), ``p`` the predicted disturbance of the observation [22:25]: an analytic prior that cancels the
disturbance ahead of time, which the action corrects. With ``env.residual_soften = b > 0`` (base smc) the level
gains ``b eta (sat(s / Phi) - sat(s / Phi2)) / scale``, s the sliding surface of eq. (27) at the start of the step
and ``Phi2 = env.residual_soft_boundary``: a second prior that blends a wider boundary layer into the SMC's
switching term (less chattering, a little more error, which the first prior more than makes up). With
``env.residual_kp > 0`` the level also gains ``-residual_kp (y - r) / scale``: velocity-error feedback, the third
prior. With ``env.residual_filter = tau > 0`` the action's part
passes a first-order low-pass first, ``c <- c + T / (tau + T) (a - c)`` per env step. With ``env.family=unmodelled`` the
conditions carry unmodelled effects (:mod:`irobotics.robots.omni.effects`): the plant receives the delayed, slipped
input and gains the payload's and friction's accelerations, while the controllers, the priors and the observation's
disturbance estimate still use the commanded u and the model (11). The same loop is the gymnasium env, the SB3 vector env
and the evaluation of all four controllers (PDC and SMC are the zero action), so what is trained is
what is scored.

Observation (float32, 22 values; the issue's "error state, phi_dot, memberships, previous u", plus what
a residual needs to see a disturbance and the reference):
  [0:3]  e = y - r (velocity error) / 0.5        [3:6]  z = int (y - r) dt (pose error) / 0.5
  [6:9]  apparent disturbance over the last env step, (v(t) - v(t - T) - int (A_nom(phi_dot) v + u) dt) / T / 2
  [9]    phi_dot                                  [10:13] memberships h_1..h_3 (eq. 3)
  [13:16] previous applied u / u_max              [16:19] previous action a
  [19:22] r_dot (reference acceleration)
  [22:25] only with env.dhat_lead > 0: the apparent disturbance predicted dhat_lead s ahead, / 2, by an
          alpha-beta tracker (level l, slope s; gains g, h) on [6:9]: with the prediction p = l + s T and
          the residual q = dhat - p, l <- p + g q, s <- s + h q / T, then l + s (dhat_lead + T / 2) (the
          estimate is the mean over the last step, T / 2 old); env.obs_disturbance=tracked puts the level l
          in [6:9] instead of the raw estimate
Reward per env step: -(w_e int |r - y|^2 dt + w_u |a|^2 T + w_du |a - a_prev|^2 + w_tv TV(u)), T = decimation
dt, TV(u) the total variation of the applied u over the step: summed over an episode the first term is
w_e times the ISE of eq. (31) and the last w_tv times the chattering metric (a: the policy's residual
level, without the analytic priors). With ``env.reward_relative = I0 > 0`` the error and TV terms are relative to the
analytic priors alone (the base + priors, zero action) on the same condition, rolled out at each reset:
-(w_e w (int |r - y|^2 dt - its prior value) + ... + w_tv (TV(u) - TV_prior)), w = I0 / max(ISE_prior, I0 / 10) per
robot, so that each episode's error term is w_e I0 (ISE / ISE_prior - 1), the per-condition ratio the targets score.
"""

from __future__ import annotations

import functools
from dataclasses import replace

import numpy as np

from irobotics.control.omni.smc import FuzzySMC, sat
from irobotics.control.omni.ts_fuzzy import PDCController, design_from_config, memberships
from irobotics.envs.omni.scenarios import Conditions
from irobotics.robots.omni.effects import EffectsState
from irobotics.robots.omni.plant import PlantParams, check_finite, rk4_step

OBS_DIM = 22  # without the disturbance prediction (env.dhat_lead = 0)


def obs_dim(dhat_lead: float) -> int:
    """Observation length: 22, or 25 with the disturbance prediction (``env.dhat_lead > 0``)."""
    return OBS_DIM + (3 if dhat_lead > 0 else 0)
E_SCALE, Z_SCALE, D_SCALE = 0.5, 0.5, 2.0


class _Key:
    """Hashable view of the config fields the PDC design depends on."""

    FIELDS = ("I_w", "I_v", "r", "c", "m", "L", "membership", "centres", "gaussian_sigma", "lmi_solver", "lmi_mu",
              "lmi_phi0", "lmi_eps", "alpha_hi", "alpha_tol", "design_alpha")

    def __init__(self, cfg):
        self.cfg = cfg
        self.vals = tuple(tuple(v) if isinstance(v, list) else v for v in (getattr(cfg, f) for f in self.FIELDS))

    def __hash__(self):
        return hash(self.vals)

    def __eq__(self, other):
        return self.vals == other.vals


def pdc_design(cfg):
    """The PDC design of ``cfg`` (bisection + gains), cached per plant/LMI settings."""
    return _design_cache(_Key(cfg))


@functools.lru_cache(maxsize=8)
def _design_cache(key: _Key):
    return design_from_config(key.cfg)


class _RefAt:
    """r and r_dot at the current time, computed once per control period (the controllers' ``ref``)."""

    __slots__ = ("r", "rd")

    def __init__(self, r, rd):
        self.r, self.rd = r, rd

    def value(self, t):
        return self.r

    def derivative(self, t):
        return self.rd


class ClosedLoop:
    def __init__(self, cfg, base: str | None = None, scale: float | None = None, prior: bool = True):
        self.cfg = cfg
        self.base_name = cfg.base if base is None else base
        self.nominal = PlantParams.from_config(cfg)
        self.a_nom = self.nominal.coefficients()
        if self.base_name == "pdc":
            self.base = PDCController(pdc_design(cfg), cfg.centres, cfg.membership, cfg.gaussian_sigma)
        elif self.base_name == "smc":
            self.base = FuzzySMC.from_config(cfg)
        elif self.base_name == "none":
            self.base = None
        else:
            raise ValueError(f"base controller must be pdc, smc or none, got {self.base_name!r}")
        self.scale = (cfg.u_max if self.base_name == "none" else cfg.residual_scale) if scale is None else scale
        self.incremental = cfg.residual_mode == "increment" and self.base_name != "none"
        self.ramp = cfg.residual_hold == "foh" and self.base_name != "none"
        self.prior = cfg.residual_prior if self.base_name != "none" and prior else 0.0  # prior=False: the base alone
        self.soften = cfg.residual_soften if self.base_name != "none" and prior else 0.0
        self.kp = cfg.residual_kp if self.base_name != "none" and prior else 0.0
        self.has_prior = self.prior > 0 or self.soften > 0 or self.kp > 0  # cfg.has_prior, unless off here
        if self.soften > 0 and self.base_name != "smc":
            raise ValueError(f"env.residual_soften softens the fuzzy SMC's switching term: needs base smc, got {self.base_name!r}")
        T = cfg.dt * cfg.decimation
        self.filter = T / (cfg.residual_filter + T) if cfg.residual_filter > 0 and self.base_name != "none" else 0.0
        self.dt, self.dec = cfg.dt, cfg.decimation
        self.steps_per_episode = int(round(cfg.duration / (cfg.dt * cfg.decimation)))
        self.record = False

    # -- episode -----------------------------------------------------------------------------------
    def reset(self, cond: Conditions, record: bool = False) -> np.ndarray:
        self.cond = cond
        n = cond.n
        self.S = np.zeros((n, 9))
        self.S[:, 3:6] = cond.x0
        check_finite(self.S)
        self.k = 0
        self._cache = {}
        self.a_prev = np.zeros((n, 3))  # the residual level (with the prior, if any)
        self.corr_prev = np.zeros((n, 3))  # the policy's part of it
        self.u_prev = np.zeros((n, 3))
        self.dhat = np.zeros((n, 3))
        self.d_level, self.d_slope = np.zeros((n, 3)), np.zeros((n, 3))  # alpha-beta tracker of dhat (dhat_lead > 0)
        self.effects = EffectsState(cond.effects, self.dt) if cond.effects is not None else None
        self.record, self.trace = False, None
        self.relative = self._prior_reference(cond) if self.cfg.reward_relative > 0 else None
        if record:
            self.start_recording()
        return self.obs()

    def _prior_reference(self, cond: Conditions) -> dict:
        """env.reward_relative > 0: the analytic priors alone (this base + priors, zero action) on ``cond``, per env step:
        their error ``err`` and TV ``tv`` (steps, N), and the per-robot weight ``w`` of the error term."""
        if getattr(self, "_ref_loop", None) is None:
            self._ref_loop = ClosedLoop(replace(self.cfg, reward_relative=0.0), base=self.base_name, scale=self.scale,
                                        prior=self.has_prior)
        ref = self._ref_loop
        ref.reset(cond)
        zero = np.zeros((cond.n, 3))
        err, tv = [], []
        while not ref.done:
            ref.step(zero)
            err.append(ref.last_step["ise"]), tv.append(ref.last_step["chattering"])
        err, tv = np.asarray(err), np.asarray(tv)
        i0 = self.cfg.reward_relative
        return {"err": err, "tv": tv, "w": i0 / np.maximum(err.sum(0), 0.1 * i0)}

    def start_recording(self) -> None:
        """Record the traces (``traces()``) from the next control period on."""
        self.record = True
        self.trace = {k: [] for k in ("t", "v", "r", "u", "u_base", "p", "p_ref", "s")}

    @property
    def n(self) -> int:
        return self.S.shape[0]

    @property
    def t(self) -> float:
        return self.k * self.dt

    @property
    def done(self) -> bool:
        return self.k >= self.steps_per_episode * self.dec

    def _ref_at(self) -> _RefAt:
        t, c = self.t, self._cache
        if c.get("t") == t and c.get("sc_r") is not None:
            sc = c["sc_r"]
            return _RefAt(self.cond.ref.value_from(sc), self.cond.ref.derivative_from(sc))
        return _RefAt(self.cond.ref.value(t), self.cond.ref.derivative(t))

    def _nominal_rhs(self, v: np.ndarray, u: np.ndarray) -> np.ndarray:
        a1, a2, a3 = self.a_nom
        return np.stack([a1 * v[:, 0] - a2 * v[:, 2] * v[:, 1] + u[:, 0],
                         a2 * v[:, 2] * v[:, 0] + a1 * v[:, 1] + u[:, 1], a3 * v[:, 2] + u[:, 2]], axis=1)

    def check_action(self, a) -> np.ndarray:
        a = np.asarray(a, dtype=float)
        if a.shape != (self.n, 3):
            raise ValueError(f"action: expected shape ({self.n}, 3), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError("action: contains NaN or inf")
        if np.any(np.abs(a) > 1.0 + 1e-6):
            raise ValueError(f"action: outside the action space [-1, 1]^3 (max |a| = {np.abs(a).max():.4g})")
        return np.clip(a, -1.0, 1.0)

    def step(self, a) -> tuple[np.ndarray, np.ndarray]:
        """Advance one env step; returns (obs, reward)."""
        if self.done:
            raise RuntimeError("episode is over: call reset()")
        a = self.check_action(a)
        if self.incremental:  # the action moves the residual level (rate-limited residual)
            a = np.clip(self.a_prev + self.cfg.residual_rate * a, -1.0, 1.0)
        corr = a  # what the policy sets: the effort and smoothness terms of the reward penalize this
        if self.filter > 0:  # first-order low-pass on the policy's part (state: the previous step's part)
            corr = a = self.corr_prev + self.filter * (corr - self.corr_prev)
        if self.has_prior:  # analytic priors, which the action corrects
            a = np.clip(a + self.prior_level(), -1.0, 1.0)
        c, cond, dt = self.cfg, self.cond, self.dt
        err = np.zeros(self.n)
        v0 = self.S[:, 3:6].copy()
        pred = np.zeros((self.n, 3))
        tv = np.zeros(self.n)
        energy = np.zeros(self.n)
        u_last = self.u_prev if self.k > 0 else None
        for j in range(self.dec):
            t = self.t
            ra = self._ref_at()
            r = ra.r
            ub = self.base(self.S, t, ra) if self.base is not None else np.zeros((self.n, 3))
            aj = self.a_prev + (a - self.a_prev) * ((j + 1) / self.dec) if self.ramp else a
            u = np.clip(ub + self.scale * aj, -c.u_max, c.u_max)
            v = self.S[:, 3:6]
            err += ((r - v) ** 2).sum(1) * dt
            energy += (u**2).sum(1) * dt
            pred += self._nominal_rhs(v, u) * dt
            if u_last is not None:
                tv += np.abs(u - u_last).sum(1)
            u_last = u
            if self.record:
                tr = self.trace
                tr["t"].append(t), tr["v"].append(v.copy()), tr["r"].append(r), tr["u"].append(u), tr["u_base"].append(ub)
                tr["p"].append(self.S[:, 0:3].copy()), tr["p_ref"].append(cond.ref.integral(t))
                tr["s"].append((v - r) + np.asarray(c.smc_K) * self.S[:, 6:9])
            if self.effects is None:
                self.S = rk4_step(self.S, u, t, dt, cond.plant, cond.dist, cond.ref, self._cache)
            else:  # env.family=unmodelled: what the plant receives differs from the command, and extra accelerations
                ue = self.effects.input(u)
                self.S = rk4_step(self.S, ue, t, dt, cond.plant, cond.dist, cond.ref, self._cache, self.effects.extra(ue))
            self.k += 1
        check_finite(self.S, "omni state")
        T = dt * self.dec
        self.dhat = (self.S[:, 3:6] - v0 - pred) / T
        if c.dhat_lead > 0:
            g, h = c.dhat_gains
            p = self.d_level + self.d_slope * T
            q = self.dhat - p
            self.d_level, self.d_slope = p + g * q, self.d_slope + h * q / T
        err_term, tv_term = err, tv
        if self.relative is not None:  # relative to the priors alone on the same condition (env.reward_relative)
            step = self.k // self.dec - 1
            err_term = self.relative["w"] * (err - self.relative["err"][step])
            tv_term = tv - self.relative["tv"][step]
        reward = -(c.reward_error * err_term + c.reward_effort * (corr**2).sum(1) * T
                   + c.reward_smooth * ((corr - self.corr_prev) ** 2).sum(1) + c.reward_tv * tv_term)
        self.a_prev, self.corr_prev, self.u_prev = a, corr, u
        # this step's share of the episode metrics (irobotics.envs.omni.metrics): their sums over the steps
        self.last_step = {"ise": err, "energy": energy, "chattering": tv}
        return self.obs(), reward

    def obs(self) -> np.ndarray:
        c = self.cfg
        v, z = self.S[:, 3:6], self.S[:, 6:9]
        ra = self._ref_at()
        r = ra.r
        h = memberships(v[:, 2], c.centres, c.membership, c.gaussian_sigma)
        dist = self.d_level if c.obs_disturbance == "tracked" else self.dhat
        parts = [(v - r) / E_SCALE, z / Z_SCALE, dist / D_SCALE, v[:, 2:3], h, self.u_prev / c.u_max, self.a_prev, ra.rd]
        if c.dhat_lead > 0:
            parts.append(self.predicted_disturbance() / D_SCALE)
        o = np.concatenate(parts, axis=1)
        return o.astype(np.float32)

    def prior_level(self) -> np.ndarray:
        """(N, 3) the analytic priors' residual level (before clipping): -residual_prior p / scale, cancelling the
        predicted disturbance, plus residual_soften eta (sat(s / Phi) - sat(s / Phi2)) / scale, the softened
        switching term, plus -residual_kp (y - r) / scale, velocity-error feedback."""
        level = np.zeros((self.n, 3))
        if self.prior > 0:
            level -= self.prior * self.predicted_disturbance()
        ra = self._ref_at()
        if self.soften > 0:
            smc = self.base
            s = smc.surface(self.S, self.t, ra)  # eq. (27)
            level += self.soften * smc.eta * (sat(s / smc.boundary) - sat(s / self.cfg.residual_soft_boundary))
        if self.kp > 0:
            level -= self.kp * (self.S[:, 3:6] - ra.r)
        return level / self.scale

    def predicted_disturbance(self) -> np.ndarray:
        """(N, 3) the apparent disturbance dhat_lead s ahead, from the alpha-beta tracker (dhat_lead > 0)."""
        c = self.cfg
        return self.d_level + self.d_slope * (c.dhat_lead + c.dt * c.decimation / 2)

    def traces(self) -> dict:
        return {k: np.asarray(v) for k, v in self.trace.items()}


def rollout(cfg, cond: Conditions, base: str, policy=None, scale: float | None = None) -> dict:
    """Run a whole episode; ``policy(obs (N, obs_dim(cfg.dhat_lead))) -> (N, 3)`` or None (the base controller
    alone: zero action and no residual prior). Returns the traces."""
    loop = ClosedLoop(replace(cfg, reward_relative=0.0), base=base, scale=scale, prior=policy is not None)  # reward unused
    obs = loop.reset(cond, record=True)
    zero = np.zeros((cond.n, 3))
    while not loop.done:
        obs, _ = loop.step(zero if policy is None else np.asarray(policy(obs), dtype=float).reshape(cond.n, 3))
    return loop.traces()
