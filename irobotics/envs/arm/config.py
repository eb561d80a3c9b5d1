"""Configs of the three RA605 environments (Tsai et al., iRobotics 2(3), 2019, Sections V-VIII).

Paper values: k_d = b_d = m_d = 100, K_P = 0.75, K_I = 0.01 (Section VII-B), 1 kHz control (Section II),
target force 19.61 N (Section VIII-A), friction 0.3 N m (Section VII). Everything else (environment
stiffness - the printed 0.5 N/m is implausible -, approach profile, joint-loop bandwidth, hand model,
teaching gains) is a design choice of this project, documented in docs/arm.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from irobotics.errors import check


@dataclass
class ArmCommon:
    dt: float = 0.001  # control and physics period (1 kHz, Section II)
    decimation: int = 10  # control periods per env step (the action is held for decimation * dt)
    # joint loops, eqs. (30)-(31)
    wn: float = 60.0  # rad/s
    zeta: float = 1.0
    ki_ratio: float = 0.1  # K_I = ki_ratio * K_P * w_n (0: the paper's PD)
    prefilter: bool = True
    gravity_ff: bool = True
    # impedance, eqs. (23)-(29)
    m_d: float = 100.0
    b_d: float = 100.0
    k_d: float = 100.0
    compliance: float = 0.0  # c_f (m/N) of F(D); 0 -> 1/k_d (physical impedance); 1.0 -> the literal text
    K_p: float = 0.75
    K_i: float = 0.01
    action_scale: float = 0.002  # residual action -> metres (force / surface) or N m x 1000 (teaching)

    def _check_common(self) -> None:
        check(0 < self.dt <= 0.01, "env.dt", f"must be in (0, 0.01] s, got {self.dt}")
        check(self.decimation >= 1, "env.decimation", f"must be >= 1, got {self.decimation}")
        check(self.wn > 0 and self.zeta > 0, "env.wn/env.zeta", f"must be positive, got {self.wn}, {self.zeta}")
        check(self.wn * self.dt < 0.3, "env.wn", f"w_n * dt = {self.wn * self.dt:.3f} is too large for a discrete loop (< 0.3)")
        check(0 <= self.ki_ratio < 2 * self.zeta, "env.ki_ratio", f"must be in [0, 2 zeta) for stability, got {self.ki_ratio}")
        for k in ("m_d", "b_d", "k_d"):
            check(getattr(self, k) > 0, f"env.{k}", f"must be positive, got {getattr(self, k)}")
        check(self.compliance >= 0, "env.compliance", f"must be >= 0 (0 = 1/k_d), got {self.compliance}")
        check(self.K_p >= 0 and self.K_i >= 0, "env.K_p/env.K_i", f"must be >= 0, got {self.K_p}, {self.K_i}")
        check(self.action_scale >= 0, "env.action_scale", f"must be >= 0, got {self.action_scale}")


def _pair(cfg, k: str, lo: float = 0.0) -> None:
    v = getattr(cfg, k)
    check(len(v) == 2 and lo <= v[0] <= v[1], f"env.{k}", f"needs [lo, hi] with {lo} <= lo <= hi, got {v}")


@dataclass
class ContactCommon(ArmCommon):
    """Fields of the two contact scenarios: the base controller, the analytic_best force loop, the mismatch
    protocol (irobotics/envs/arm/mismatch.py) and the residual's observation and reward."""

    # paper: the PI kinematic impedance controller with the nominal model; analytic_best: plus the outer force
    # loop of irobotics/control/arm/force_loop.py (tare, stiffness RLS, PID on the set-point)
    base: str = "paper"
    fl_kp: float = 0.2  # force-loop gains (dimensionless, 1/s, s); chosen on dev seeds (docs/arm.md)
    fl_ki: float = 2.0
    fl_kd: float = 0.0
    fl_adapt: bool = True  # online stiffness / surface-height estimate (RLS)
    fl_forget: float = 2.0  # s, RLS forgetting time constant
    fl_tare: bool = True  # F/T tare in free air during the first tare_time seconds
    fl_deriv_tau: float = 0.02  # s, low pass of the force-error derivative
    fl_tangential: float = 1.0  # factor on the in-plane force fed to F(D) (1: the paper's full impedance)
    tare_time: float = 0.4  # s (must end before contact)
    # surface tracking: the contact law with a tilted plane in the regressor, f = K_e (h_0 + g . (xy - xy_0) - z),
    # fitted online by RLS with forgetting time fl_plane_forget (s); the plane's rise from the touch-down point to
    # the reference point is added to the set-point's z (irobotics/control/arm/force_loop.py:PlaneRLS)
    fl_plane: bool = False
    fl_plane_forget: float = 10.0
    fl_plane_window: int = 20  # control ticks averaged per sample (the F/T reading rings at ~450 Hz)
    # with fl_adapt=false: the press's goal depth still follows the RLS estimates of K_e and x_e
    # (x_e_hat - f_d (c_f + 1 / K_hat), ramped in with the press) and keeps their press-end values afterwards, where
    # the estimates drift (the hold: no excitation; the circle: the tilted, moving surface); the gain stays nominal
    fl_goal_hold: bool = False
    # false: the force loop's integrator runs only from the end of the press (conditional integration). During the
    # press the reference is the nominal model's force profile, which the real contact's lags and leads; integrated,
    # that transient winds the integrator up by tens of N s, and after the press it unwinds only at the slow
    # low-frequency gain of the compliant impedance, leaving a steady offset through the regulation window
    fl_integrate_press: bool = True
    # analytic_best: the steady-state force deficit that the RLS estimates (K_hat, x_e_hat) predict for the nominal press,
    # f_d - (f_d (c_f + 1 / K_nom) + x_e_hat - z_nom) / (c_f + 1 / K_hat), fed forward on the normal force the impedance
    # filter F(D) sees (divided by its steady-state share c_f K_hat / (1 + c_f K_hat)), ramped in with the press; through
    # the residual's safety gate (residual_gate_K, ..._open_s, ..._hold, ..._window) and sign shield (residual_shield_N),
    # which are then part of analytic_best. On soft contacts it shortens the settling after the press
    fl_deficit_ff: bool = False
    # mismatch protocol: reset draws a condition from the env's generator (options={"condition": c} overrides)
    mismatch: bool = False
    mm_stiffness: list[float] = field(default_factory=lambda: [1000.0, 20000.0])  # N/m, log-uniform
    mm_damping: list[float] = field(default_factory=lambda: [0.25, 2.0])  # factor on the nominal, log-uniform
    mm_tilt_deg: float = 3.0
    mm_offset_mm: float = 3.0
    mm_friction: list[float] = field(default_factory=lambda: [0.0, 0.3])
    mm_payload_kg: list[float] = field(default_factory=lambda: [0.0, 0.3])
    mm_ft_bias_N: float = 1.0
    mm_ft_noise_N: list[float] = field(default_factory=lambda: [0.0, 0.3])
    mm_joint_friction: list[float] = field(default_factory=lambda: [0.5, 2.0])
    # residual interface: observe_controller adds 6 values to the observation for residual_on=x_d (tared force
    # error / f_d, its filtered derivative x 0.1 s / f_d, log(K_hat / K_nom) of the loop (0 without adaptation), the
    # force-loop correction (mm), x_d - x along z (mm), the reference force / f_d) and 13 for residual_on=force_ref
    # (the same with log(K_rls / K_nom) of the RLS stiffness estimate whether or not the loop adapts, then the RLS surface
    # height offset (mm), the force error low-passed over 0.1 s / f_d, the loop's force-error integral / (f_d 1 s),
    # the press progress, and the low-passed residual action (3)); reward "tracking": -((f - f_ref) / reward_force_N)^2 - effort |a|^2 (f the true
    # force; surface: also -(in-plane error / 1 mm)^2 on the circle)
    observe_controller: bool = False
    # where the residual acts: x_d (an offset of the impedance output, action_scale m per unit) or force_ref (a force
    # added to the force the impedance filter F(D) sees, residual_force_N along the normal z and residual_force_xy_N
    # in the plane per unit; +z presses harder); residual_tau: first-order low pass (s) of the action (0: none)
    residual_on: str = "x_d"
    residual_force_N: float = 3.0
    residual_force_xy_N: float = 0.0
    residual_tau: float = 0.0
    reward_mode: str = "paper"  # paper | tracking
    reward_force_N: float = 1.0
    reward_effort: float = 0.0
    reward_press_weight: float = 1.0  # tracking: factor on the reward before the regulation window (the press)
    # reward relative to analytic_best (or the paper's controller, by base) on the same condition: every arm runs beside
    # a shadow copy with zero residual (same condition, same F/T noise sequence) and is rewarded its reward minus the
    # shadow's, so that doing nothing scores exactly 0 and harming a contact the base handles well costs directly
    # (tracking: -w ((e_res / reward_force_N)^2 - (e_base / reward_force_N)^2) - w effort |a|^2). Doubles the simulation.
    reward_relative: bool = False
    # safety gate on the residual's authority from the RLS stiffness estimate the policy observes: [K_full, K_zero] N/m,
    # full authority up to K_full, none from K_zero on, linear in log K between ([]: no gate; residual_on=force_ref only)
    residual_gate_K: list[float] = field(default_factory=list)
    # how the gate follows the estimate: 0 at once; T > 0: it closes at once and opens no faster than across its
    # width (log K_zero to log K_full) in T s, so a dip of the estimate (the first samples of a stiff contact)
    # shorter than that leaves it closed
    residual_gate_open_s: float = 0.0
    # keep what the gate reads at its press-end value through the hold (the RLS estimate drifts there, where the probe
    # barely moves and the regressor carries no information on the stiffness); false: follow it throughout
    residual_gate_hold: bool = False
    # control ticks the gate's own stiffness estimate averages the tared normal force and the probe height over before
    # each update of its RLS (same forgetting time and start as the loop's): 1 reads the loop's RLS (per-tick samples);
    # n > 1 a second RLS on n-tick means, which removes the stiff probe-platen contact's ringing at ~450 Hz from the
    # F/T reading (zero mean, tens of newtons) that biases the per-tick estimate low. The policy observes the loop's RLS
    residual_gate_window: int = 1
    # sign shield on the residual's normal force from the observed force error e (f_ref minus the tared force,
    # low-passed over 0.1 s): [e_full, e_zero] N; a residual that would push the force further from the reference
    # (sign opposite to e) keeps full authority while |e| <= e_full, none from e_zero on, linear between ([]: no
    # shield; residual_on=force_ref only). A residual pushing toward the reference is never scaled.
    residual_shield_N: list[float] = field(default_factory=list)

    def _check_contact(self) -> None:
        self._check_common()
        check(self.base in ("paper", "analytic_best"), "env.base", f"must be paper or analytic_best, got {self.base!r}")
        for k in ("fl_kp", "fl_ki", "fl_kd"):
            check(getattr(self, k) >= 0, f"env.{k}", f"must be >= 0, got {getattr(self, k)}")
        check(self.fl_forget > 0 and self.fl_deriv_tau >= 0, "env.fl_forget/fl_deriv_tau", "must be > 0 / >= 0")
        check(0 <= self.fl_tangential <= 1, "env.fl_tangential", f"must be in [0, 1], got {self.fl_tangential}")
        check(self.tare_time > 0, "env.tare_time", f"must be > 0, got {self.tare_time}")
        check(isinstance(self.fl_plane, bool), "env.fl_plane", f"must be true or false, got {self.fl_plane!r}")
        check(self.fl_plane_forget > 0, "env.fl_plane_forget", f"must be > 0 s, got {self.fl_plane_forget}")
        check(isinstance(self.fl_goal_hold, bool), "env.fl_goal_hold", f"must be true or false, got {self.fl_goal_hold!r}")
        check(not (self.fl_goal_hold and self.fl_adapt), "env.fl_goal_hold",
              "needs env.fl_adapt=false (fl_adapt already adapts the goal depth and the gain, live)")
        check(isinstance(self.fl_integrate_press, bool), "env.fl_integrate_press",
              f"must be true or false, got {self.fl_integrate_press!r}")
        check(isinstance(self.fl_deficit_ff, bool), "env.fl_deficit_ff", f"must be true or false, got {self.fl_deficit_ff!r}")
        w = self.fl_plane_window
        check(isinstance(w, int) and not isinstance(w, bool) and w >= 1, "env.fl_plane_window",
              f"must be an integer >= 1 (control ticks), got {w!r}")
        _pair(self, "mm_stiffness", 1e-9)
        _pair(self, "mm_damping", 1e-9)
        for k in ("mm_friction", "mm_payload_kg", "mm_ft_noise_N"):
            _pair(self, k)
        _pair(self, "mm_joint_friction")
        check(0 <= self.mm_tilt_deg <= 10, "env.mm_tilt_deg", f"must be in [0, 10], got {self.mm_tilt_deg}")
        check(0 <= self.mm_offset_mm <= 4, "env.mm_offset_mm", f"must be in [0, 4] (the probe starts 5 mm above), got {self.mm_offset_mm}")
        check(self.mm_ft_bias_N >= 0, "env.mm_ft_bias_N", f"must be >= 0, got {self.mm_ft_bias_N}")
        check(self.residual_on in ("x_d", "force_ref"), "env.residual_on", f"must be x_d or force_ref, got {self.residual_on!r}")
        check(self.residual_force_N >= 0 and self.residual_force_xy_N >= 0, "env.residual_force_N/residual_force_xy_N",
              f"must be >= 0, got {self.residual_force_N}, {self.residual_force_xy_N}")
        check(self.residual_tau >= 0, "env.residual_tau", f"must be >= 0 s, got {self.residual_tau}")
        check(self.reward_mode in ("paper", "tracking"), "env.reward_mode", f"must be paper or tracking, got {self.reward_mode!r}")
        check(self.reward_effort >= 0, "env.reward_effort", f"must be >= 0, got {self.reward_effort}")
        check(0 <= self.reward_press_weight <= 1, "env.reward_press_weight", f"must be in [0, 1], got {self.reward_press_weight}")
        check(self.reward_force_N > 0, "env.reward_force_N", f"must be > 0, got {self.reward_force_N}")
        check(isinstance(self.reward_relative, bool), "env.reward_relative", f"must be true or false, got {self.reward_relative!r}")
        g = list(self.residual_gate_K)
        check(not g or (len(g) == 2 and 0 < g[0] < g[1]), "env.residual_gate_K",
              f"needs [] (no gate) or [K_full, K_zero] with 0 < K_full < K_zero (N/m), got {g}")
        check(not g or self.residual_on == "force_ref", "env.residual_gate_K", "needs env.residual_on=force_ref")
        check(self.residual_gate_open_s >= 0, "env.residual_gate_open_s", f"must be >= 0 s, got {self.residual_gate_open_s}")
        check(not self.residual_gate_open_s or g, "env.residual_gate_open_s", "needs env.residual_gate_K")
        check(isinstance(self.residual_gate_hold, bool), "env.residual_gate_hold", f"must be true or false, got {self.residual_gate_hold!r}")
        check(not self.residual_gate_hold or g, "env.residual_gate_hold", "needs env.residual_gate_K")
        w = self.residual_gate_window
        check(isinstance(w, int) and not isinstance(w, bool) and w >= 1, "env.residual_gate_window",
              f"must be an integer >= 1 (control ticks), got {w!r}")
        check(w == 1 or g, "env.residual_gate_window", "needs env.residual_gate_K")
        sh = list(self.residual_shield_N)
        check(not sh or (len(sh) == 2 and 0 <= sh[0] < sh[1]), "env.residual_shield_N",
              f"needs [] (no shield) or [e_full, e_zero] with 0 <= e_full < e_zero (N), got {sh}")
        check(not sh or self.residual_on == "force_ref", "env.residual_shield_N", "needs env.residual_on=force_ref")


@dataclass
class ArmForceConfig(ContactCommon):
    name: str = "arm_force"
    target_force: float = 19.61  # N (2 kgf)
    cell_position: list[float] = field(default_factory=lambda: [0.45, 0.0, 0.25])  # top of the load cell (m)
    cell_stiffness: float = 5000.0  # N/m
    cell_damping: float = 200.0  # N s/m (a damped scale: keeps the contact mode of the 100 kg impedance damped)
    start_height: float = 0.005  # probe tip above the cell at the start (m)
    hold_before: float = 0.5  # s
    press_time: float = 6.0  # s, minimum-jerk reference from start to the goal
    hold_after: float = 4.0  # s
    steady_window: float = 2.0  # s at the end averaged for the steady-state force

    def __post_init__(self) -> None:
        self._check_contact()
        check(self.base == "paper" or not self.fl_tare or self.tare_time <= self.hold_before, "env.tare_time",
              f"must be <= env.hold_before = {self.hold_before} (free air, arm at rest), got {self.tare_time}")
        check(self.target_force > 0, "env.target_force", f"must be positive, got {self.target_force}")
        check(not self.fl_plane, "env.fl_plane", "surface tracking only (the probe does not move in the plane here)")
        check(len(self.cell_position) == 3, "env.cell_position", f"needs x, y, z, got {self.cell_position}")
        check(self.cell_stiffness > 0, "env.cell_stiffness", f"must be positive, got {self.cell_stiffness}")
        check(self.cell_damping >= 0, "env.cell_damping", f"must be >= 0, got {self.cell_damping}")
        check(self.start_height >= 0, "env.start_height", f"must be >= 0, got {self.start_height}")
        check(self.press_time > 0 and self.hold_before >= 0 and self.hold_after > 0, "env.press_time/hold",
              "press_time and hold_after must be positive, hold_before >= 0")
        check(0 < self.steady_window <= self.hold_after, "env.steady_window",
              f"must be in (0, hold_after={self.hold_after}], got {self.steady_window}")

    @property
    def duration(self) -> float:
        return self.hold_before + self.press_time + self.hold_after


@dataclass
class ArmSurfaceConfig(ContactCommon):
    name: str = "arm_surface"
    target_force: float = 10.0  # N normal contact force while tracking
    surface_position: list[float] = field(default_factory=lambda: [0.45, 0.0, 0.25])  # top centre (m)
    surface_stiffness: float = 3000.0  # N/m
    surface_damping: float = 50.0
    surface_friction: float = 0.0  # 0: frictionless probe-surface contact
    radius: float = 0.05  # m, circle of Fig. 7
    period: float = 3.0  # s per lap (the paper simulates 3 s)
    laps: int = 2
    press_time: float = 6.0
    settle_time: float = 1.0

    def __post_init__(self) -> None:
        self._check_contact()
        check(self.base == "paper" or not self.fl_tare or self.tare_time < self.press_time / 6, "env.tare_time",
              f"must end before contact (< press_time / 6 = {self.press_time / 6:.3g} s), got {self.tare_time}")
        check(self.target_force > 0, "env.target_force", f"must be positive, got {self.target_force}")
        check(len(self.surface_position) == 3, "env.surface_position", f"needs x, y, z, got {self.surface_position}")
        check(self.surface_stiffness > 0, "env.surface_stiffness", f"must be positive, got {self.surface_stiffness}")
        check(self.surface_friction >= 0, "env.surface_friction", f"must be >= 0, got {self.surface_friction}")
        check(0 < self.radius <= 0.12, "env.radius", f"must be in (0, 0.12] m (surface size), got {self.radius}")
        check(self.period > 0 and self.laps >= 1, "env.period/laps", "period must be positive and laps >= 1")
        check(self.press_time > 0 and self.settle_time >= 0, "env.press_time", "must be positive")

    @property
    def duration(self) -> float:
        return self.press_time + self.settle_time + self.laps * self.period


@dataclass
class ArmTeachingConfig(ArmCommon):
    name: str = "arm_teaching"
    hand_gain: float = 4.0  # K_h: joint torque per unit of J^T f_h
    hand_stiffness: float = 150.0  # N/m, simulated hand pulling the probe towards its path point
    hand_damping: float = 8.0  # N s/m
    hand_speed: float = 0.05  # m/s along the path
    path: list[list[float]] = field(default_factory=lambda: [[0.0, 0.0, 0.0], [0.0, 0.10, 0.0], [0.0, 0.10, 0.06],
                                                             [-0.06, 0.10, 0.06]])  # offsets from the start TCP (m)
    hold_time: float = 1.0  # hand holds at the end of the path
    release_time: float = 2.0  # s after release over which drift is measured
    virtual_damping: list[float] = field(default_factory=lambda: [6.0, 6.0, 3.0, 0.5, 0.5, 0.2])
    friction_comp: bool = True
    record_fps: int = 50  # LeRobot recording rate

    def __post_init__(self) -> None:
        self._check_common()
        check(self.hand_gain > 0, "env.hand_gain", f"must be positive, got {self.hand_gain}")
        check(self.hand_stiffness > 0 and self.hand_damping >= 0, "env.hand_stiffness/hand_damping", "must be positive / >= 0")
        check(self.hand_speed > 0, "env.hand_speed", f"must be positive, got {self.hand_speed}")
        check(len(self.path) >= 2 and all(len(p) == 3 for p in self.path), "env.path", "needs >= 2 points of 3 coordinates")
        check(len(self.virtual_damping) == 6 and all(v >= 0 for v in self.virtual_damping), "env.virtual_damping",
              "needs 6 non-negative values")
        check(self.record_fps >= 1 and round(1.0 / (self.dt * self.record_fps)) * self.dt * self.record_fps > 0.999,
              "env.record_fps", f"1/record_fps must be a multiple of dt, got {self.record_fps}")
        check(self.hold_time >= 0 and self.release_time > 0, "env.hold_time/release_time", "must be >= 0 / positive")

    @property
    def path_length(self) -> float:
        import numpy as np

        p = np.asarray(self.path, float)
        return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())

    @property
    def duration(self) -> float:
        return self.path_length / self.hand_speed + self.hold_time + self.release_time
