"""Config schema of the omni-directional mobile robot (Yu and Chen, iRobotics 2(3), 2019, Sections III-V).

Paper values: Table II (I_w, I_v, r, c, m, L), three rules on phi_dot "about -1, 0, 1" (Section III-C),
10 s scenarios and the regulation initial condition (0.2, 0.2, 0.1) (Section V). Everything else (the
actuator limit, the input-constraint LMIs that make the decay rate finite, the SMC gains and boundary
layer, the disturbance and mismatch ranges, the residual env) is a design choice documented in
docs/omni.md and in the module docstrings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Optional

from irobotics.errors import check


@dataclass
class OmniConfig:
    name: str = "omni"
    # -- Table II (SI units) ------------------------------------------------------------------------
    I_w: float = 0.02108  # wheel inertia, kg m^2
    I_v: float = 11.25  # body yaw inertia, kg m^2
    r: float = 0.0245  # wheel radius, m
    c: float = 5.983e-6  # viscous friction, kg m^2 / s
    m: float = 9.4  # mass, kg
    L: float = 0.178  # radius of the ODMR, m
    # -- simulation ----------------------------------------------------------------------------------
    dt: float = 0.01  # fixed RK4 step = control period (zero-order hold), s
    duration: float = 10.0  # s, both scenarios (Section V)
    u_max: float = 5.0  # actuator limit per axis (|u_k| <= u_max, in the units of eq. 11), all controllers
    # -- T-S model and PDC (eqs. 7-8, 12-26) --------------------------------------------------------
    membership: str = "triangular"  # triangular | gaussian (normalised)
    centres: list[float] = field(default_factory=lambda: [-1.0, 0.0, 1.0])  # phi_dot centres of the 3 rules
    gaussian_sigma: float = 0.5
    lmi_solver: str = "CLARABEL"  # CLARABEL | SCS
    lmi_mu: float = 5.0  # input constraint ||u||_2 <= mu for ||e(0)|| <= lmi_phi0 (makes alpha finite)
    lmi_phi0: float = 1.0
    lmi_eps: float = 1e-6  # strictness margin of the LMIs
    alpha_hi: float = 20.0  # bisection bracket for the decay rate
    alpha_tol: float = 1e-3
    design_alpha: Optional[float] = None  # None -> the largest feasible alpha found by bisection
    # -- fuzzy SMC (eqs. 27-30) ---------------------------------------------------------------------
    smc_K: list[float] = field(default_factory=lambda: [2.0, 2.0, 2.0])  # surface s = e_dot + K e
    smc_eta: float = 1.0  # reaching gain
    smc_boundary: float = 0.1  # boundary-layer width Phi of sat(s / Phi)
    # -- scenarios (Section V) ----------------------------------------------------------------------
    regulation_x0: list[float] = field(default_factory=lambda: [0.2, 0.2, 0.1])  # initial x_dot, y_dot, phi_dot
    regulation_ref: list[float] = field(default_factory=lambda: [0.5, 0.5, 0.5])  # step reference
    track_radius: float = 1.0  # circle radius / figure-eight half width, m
    track_period: float = 10.0  # s per lap
    track_phi_rate: float = 0.5  # rad/s (circle: constant; figure eight: amplitude of a sine)
    # -- held-out / training conditions -------------------------------------------------------------
    dist_step_max: float = 1.0  # |step force| per axis (acceleration units)
    dist_sin_max: float = 1.0  # sine amplitude per axis
    dist_freq: list[float] = field(default_factory=lambda: [0.1, 1.0])  # Hz
    dist_coulomb_max: float = 0.3  # Coulomb friction level ("friction changes")
    mismatch_m: float = 0.3  # m x U(1 - 0.3, 1 + 0.3)
    mismatch_I_v: float = 0.3
    mismatch_c: list[float] = field(default_factory=lambda: [0.1, 10.0])  # c x log-uniform
    mismatch_r: float = 0.05
    # -- condition family -------------------------------------------------------------------------------
    # nominal: the mismatch and disturbance above; unmodelled: plus, per robot, the effects the model (11) and the
    # residual's analytic priors leave out (irobotics/robots/omni/effects.py), each drawn uniformly from its range
    # [lo, hi] from the condition's generator after its nominal draws (held-out: per condition; training: after the
    # batch's), so with every range [0, 0] the held-out set and an env's first episode are the nominal family's step
    # for step
    family: str = "nominal"
    unmodelled_delay: list[float] = field(default_factory=lambda: [0.01, 0.03])  # actuator delay, s
    unmodelled_slip: list[float] = field(default_factory=lambda: [0.0, 0.3])  # share of traction lost at large commands
    unmodelled_payload: list[float] = field(default_factory=lambda: [0.0, 0.4])  # extra mass / the robot's mass
    unmodelled_com: list[float] = field(default_factory=lambda: [0.0, 0.08])  # centre-of-mass offset, m (random direction)
    unmodelled_viscous: list[float] = field(default_factory=lambda: [0.0, 1.0])  # viscous friction per axis, 1/s
    unmodelled_coulomb: list[float] = field(default_factory=lambda: [0.0, 0.4])  # Coulomb friction per axis
    # -- residual env (irobotics/OmniResidual-v0) ---------------------------------------------------
    base: str = "smc"  # smc | pdc | none (rl_only)
    residual_scale: float = 1.0  # |residual_k| <= residual_scale (base=none: u_max)
    # absolute: the action is the residual level; increment: the action moves the residual level by at most
    # residual_rate (of its range) per env step, a rate-limited residual with a bounded total variation
    # (base=none, the RL policy alone, always acts directly)
    residual_mode: str = "absolute"
    residual_rate: float = 0.1
    # zoh: the residual is held over the env step; foh: it ramps linearly from the previous env step's level to
    # the new one over the step's control periods (continuous residual, no jump at the step boundary; the RL
    # policy alone, base=none, always holds its action)
    residual_hold: str = "zoh"
    decimation: int = 5  # control periods per env step (the residual is held)
    # > 0: the observation gains the apparent disturbance predicted dhat_lead seconds ahead by an alpha-beta
    # tracker (gains dhat_gains = [g, h]) on the per-step estimate [6:9] (25 values instead of 22): what a
    # residual needs to cancel the disturbance ahead of the SMC's lag instead of after it
    dhat_lead: float = 0.0
    dhat_gains: list[float] = field(default_factory=lambda: [0.3, 0.25])
    # > 0 (needs dhat_lead > 0): the residual level is this analytic prior, -residual_prior x the predicted
    # disturbance / residual_scale, plus the policy's action (clipped to [-1, 1]); the policy learns a correction
    residual_prior: float = 0.0
    # > 0 (base smc): a second analytic prior that softens the SMC's switching term: the residual level gains
    # residual_soften x eta (sat(s / Phi) - sat(s / residual_soft_boundary)) / residual_scale, s the sliding surface
    # (27) at the env step, so the applied switching term is -eta ((1 - b) sat(s / Phi) + b sat(s / Phi2)): a wider
    # boundary layer blended in with weight b = residual_soften; 0 = off
    residual_soften: float = 0.0
    residual_soft_boundary: float = 0.15  # Phi2 of the softened switching term (> smc_boundary)
    # > 0: a third analytic prior, velocity-error feedback: the residual level gains -residual_kp (y - r) /
    # residual_scale at the env step (a proportional term the SMC's switching gain no longer has to supply); 0 = off
    residual_kp: float = 0.0
    # raw: observation [6:9] is the per-step disturbance estimate; tracked: the alpha-beta tracker's level instead
    # (smoother; needs dhat_lead > 0)
    obs_disturbance: str = "raw"
    # > 0: time constant (s) of a first-order low-pass on the policy's part of the residual, per env step
    # (c <- c + T / (residual_filter + T) (a - c)): the correction cannot jump; 0 = off
    residual_filter: float = 0.0
    reward_error: float = 100.0  # weight of int |e|^2 dt over the env step
    reward_effort: float = 0.01  # weight of |a|^2 dt
    reward_smooth: float = 0.1  # weight of |a - a_prev|^2
    reward_tv: float = 1.5  # weight of the total variation of the applied u over the env step (chattering)
    # > 0: the reward is relative to the analytic priors alone (smc_prior: the base + priors, zero action) on the same
    # condition, rolled out at each reset: the error term becomes reward_error x w (err - err_prior) and the TV term
    # reward_tv (TV - TV_prior), per env step, with w = reward_relative / max(ISE_prior, 0.1 reward_relative) per
    # robot, so an episode's error term is reward_error x reward_relative x (ISE / ISE_prior - 1): every condition
    # weighs by its ratio to the priors (the targets' measure), not by its absolute ISE, which leaves the conditions
    # the priors already handle well nearly unweighted. The subtracted prior terms do not depend on the actions
    # (variance reduction only). 0 = off (absolute reward)
    reward_relative: float = 0.0
    train_scenarios: list[str] = field(default_factory=lambda: ["regulation", "circle", "figure8"])

    @property
    def has_prior(self) -> bool:
        """Whether any analytic prior of the residual is on (residual_prior, residual_soften, residual_kp)."""
        return self.residual_prior > 0 or self.residual_soften > 0 or self.residual_kp > 0

    def __post_init__(self) -> None:
        for k in ("I_w", "I_v", "r", "m", "L", "dt", "duration", "u_max", "lmi_mu", "lmi_phi0", "alpha_hi",
                  "alpha_tol", "smc_eta", "smc_boundary", "track_radius", "track_period", "gaussian_sigma"):
            v = getattr(self, k)
            check(isinstance(v, (int, float)) and math.isfinite(v) and v > 0, f"env.{k}", f"must be positive, got {v}")
        check(self.c >= 0, "env.c", f"must be >= 0, got {self.c}")
        check(self.dt <= 0.05, "env.dt", f"must be <= 0.05 s for RK4 and the SMC, got {self.dt}")
        check(self.membership in ("triangular", "gaussian"), "env.membership",
              f"must be triangular or gaussian, got {self.membership!r}")
        check(len(self.centres) == 3, "env.centres", f"needs 3 centres (three rules), got {self.centres}")
        check(all(b > a for a, b in zip(self.centres, self.centres[1:])), "env.centres",
              f"must be strictly increasing (sorted), got {self.centres}")
        check(self.lmi_solver.upper() in ("CLARABEL", "SCS"), "env.lmi_solver", f"must be CLARABEL or SCS, got {self.lmi_solver}")
        check(self.design_alpha is None or self.design_alpha >= 0, "env.design_alpha", f"must be >= 0, got {self.design_alpha}")
        check(len(self.smc_K) == 3 and all(k > 0 for k in self.smc_K), "env.smc_K", f"needs 3 positive gains, got {self.smc_K}")
        check(len(self.regulation_x0) == 3 and len(self.regulation_ref) == 3, "env.regulation_x0/ref", "need 3 values each")
        check(self.base in ("smc", "pdc", "none"), "env.base", f"must be smc, pdc or none, got {self.base!r}")
        check(self.residual_scale >= 0, "env.residual_scale", f"must be >= 0, got {self.residual_scale}")
        check(self.residual_mode in ("absolute", "increment"), "env.residual_mode",
              f"must be absolute or increment, got {self.residual_mode!r}")
        check(0 < self.residual_rate <= 2, "env.residual_rate", f"must be in (0, 2], got {self.residual_rate}")
        check(self.residual_hold in ("zoh", "foh"), "env.residual_hold", f"must be zoh or foh, got {self.residual_hold!r}")
        check(self.decimation >= 1, "env.decimation", f"must be >= 1, got {self.decimation}")
        check(math.isfinite(self.residual_prior) and 0 <= self.residual_prior <= 2, "env.residual_prior",
              f"must be in [0, 2], got {self.residual_prior}")
        check(self.residual_prior == 0 or (self.dhat_lead > 0 and self.residual_mode == "absolute"), "env.residual_prior",
              "needs env.dhat_lead > 0 (the prior cancels the predicted disturbance) and env.residual_mode=absolute")
        check(math.isfinite(self.residual_soften) and 0 <= self.residual_soften <= 1, "env.residual_soften",
              f"must be in [0, 1], got {self.residual_soften}")
        check(self.residual_soften == 0 or self.residual_mode == "absolute", "env.residual_soften", "needs env.residual_mode=absolute")
        check(self.residual_scale > 0 or not self.has_prior, "env.residual_scale",
              "must be > 0 when an analytic prior (env.residual_prior, residual_soften, residual_kp) is on")
        check(math.isfinite(self.residual_kp) and 0 <= self.residual_kp <= 10, "env.residual_kp", f"must be in [0, 10], got {self.residual_kp}")
        check(self.residual_kp == 0 or self.residual_mode == "absolute", "env.residual_kp", "needs env.residual_mode=absolute")
        check(self.residual_soften == 0 or (math.isfinite(self.residual_soft_boundary) and self.residual_soft_boundary > self.smc_boundary),
              "env.residual_soft_boundary", f"must be > env.smc_boundary = {self.smc_boundary}, got {self.residual_soft_boundary}")
        check(math.isfinite(self.residual_filter) and 0 <= self.residual_filter <= 5, "env.residual_filter",
              f"must be in [0, 5] s, got {self.residual_filter}")
        check(self.obs_disturbance in ("raw", "tracked"), "env.obs_disturbance", f"must be raw or tracked, got {self.obs_disturbance!r}")
        check(self.obs_disturbance == "raw" or self.dhat_lead > 0, "env.obs_disturbance", "tracked needs env.dhat_lead > 0 (the tracker)")
        check(math.isfinite(self.dhat_lead) and 0 <= self.dhat_lead <= 2, "env.dhat_lead", f"must be in [0, 2] s, got {self.dhat_lead}")
        check(len(self.dhat_gains) == 2 and 0 < self.dhat_gains[0] <= 1 and 0 < self.dhat_gains[1] < 4 - 2 * self.dhat_gains[0],
              "env.dhat_gains", f"needs [g, h] with 0 < g <= 1 and 0 < h < 4 - 2 g (a stable alpha-beta tracker), got {self.dhat_gains}")
        check(len(self.dist_freq) == 2 and 0 < self.dist_freq[0] <= self.dist_freq[1], "env.dist_freq", f"needs 0 < lo <= hi, got {self.dist_freq}")
        check(len(self.mismatch_c) == 2 and 0 < self.mismatch_c[0] <= self.mismatch_c[1], "env.mismatch_c", f"needs 0 < lo <= hi, got {self.mismatch_c}")
        for k in ("mismatch_m", "mismatch_I_v", "mismatch_r"):
            check(0 <= getattr(self, k) < 1, f"env.{k}", f"must be in [0, 1), got {getattr(self, k)}")
        for k in ("dist_step_max", "dist_sin_max", "dist_coulomb_max", "reward_error", "reward_effort", "reward_smooth", "reward_tv",
                  "reward_relative"):
            check(getattr(self, k) >= 0, f"env.{k}", f"must be >= 0, got {getattr(self, k)}")
        check(math.isfinite(self.reward_relative), "env.reward_relative", f"must be finite, got {self.reward_relative}")
        check(bool(self.train_scenarios) and all(s in ("regulation", "circle", "figure8") for s in self.train_scenarios),
              "env.train_scenarios", f"must be a non-empty subset of regulation, circle, figure8, got {self.train_scenarios}")
        check(self.family in ("nominal", "unmodelled"), "env.family", f"must be nominal or unmodelled, got {self.family!r}")
        for k, hi in (("unmodelled_delay", 0.2), ("unmodelled_slip", 0.9), ("unmodelled_payload", 2.0), ("unmodelled_com", 0.3),
                      ("unmodelled_viscous", 20.0), ("unmodelled_coulomb", 5.0)):
            v = getattr(self, k)
            check(len(v) == 2 and all(isinstance(x, (int, float)) and math.isfinite(x) for x in v) and 0 <= v[0] <= v[1] <= hi,
                  f"env.{k}", f"needs [lo, hi] with 0 <= lo <= hi <= {hi}, got {v}")
        steps = self.duration / (self.dt * self.decimation)
        check(abs(steps - round(steps)) < 1e-6, "env.decimation", "duration must be a whole number of env steps")
