"""What the single and the batched contact envs share: the sensed force under a condition, the analytic_best
outer loop around the impedance controller and its deficit feed-forward (``env.fl_deficit_ff``: the steady-state
force deficit the RLS estimates predict, on the impedance's force input), the force reference, where the residual acts
and its extra observation.

Everything is an array over ``N`` arms (``N = 1`` in the single envs), so the two envs run the same code here.
Paper: Tsai et al., iRobotics 2(3), 2019, eqs. (23)-(27) (the impedance loop this wraps); the outer loop is
:mod:`irobotics.control.arm.force_loop`.
"""

from __future__ import annotations

import numpy as np

from irobotics.control.arm.force_loop import ForceLoop, ForceTare, PlaneRLS, StiffnessRLS, deficit_force
from irobotics.envs.arm.mismatch import Condition, ft_noise

N_EXTRA_OBS = 13  # residual_on = force_ref; x_d: the first 6 (N_EXTRA_OBS_XD), with the loop's own K_hat


def n_extra_obs(cfg) -> int:
    """Length of the controller observation ``observe_controller`` adds for ``cfg.residual_on``."""
    return N_EXTRA_OBS if cfg.residual_on == "force_ref" else N_EXTRA_OBS_XD


N_EXTRA_OBS_XD = 6
F_CONTACT = 2.0  # N of tared force above which the force loop integrates before the press ends (contact)
ERR_TAU = 0.1  # s, low pass of the observed force error (the F/T noise is white at 1 kHz)


class ContactLayer:
    """Per-episode state of ``N`` arms: F/T bias and noise of their conditions, tare, force loop."""

    def __init__(self, cfg, conditions: list[Condition], ticks: int, *, tool_weight: float, c_f: float, K_nom: float,
                 z_contact: float, z_goal: float, t_press_end: float, xy0=(0.0, 0.0)):
        n = len(conditions)
        self.cfg, self.n = cfg, n
        self.bias = np.array([c.ft_bias for c in conditions], float)
        self.noise = np.stack([ft_noise(c, ticks) for c in conditions])  # (N, ticks, 3)
        self.tool_weight = float(tool_weight)
        self.z_contact, self.z_goal, self.t_press_end = float(z_contact), float(z_goal), float(t_press_end)
        self.best = cfg.base == "analytic_best"
        self.tare = ForceTare(n)
        self.tared = False
        self.loop = ForceLoop(n, c_f=c_f, K_nom=K_nom, z_nom=z_contact, f_d=cfg.target_force, dt=cfg.dt, kp=cfg.fl_kp,
                              ki=cfg.fl_ki, kd=cfg.fl_kd, adapt=cfg.fl_adapt, forget=cfg.fl_forget, deriv_tau=cfg.fl_deriv_tau,
                              goal_hold=cfg.fl_goal_hold)
        self.goal_corr = np.zeros(n)
        # fl_integrate_press=false: conditional integration, the integrator runs from the end of the press on
        self.integrate_press = cfg.fl_integrate_press
        # fl_deficit_ff: the steady-state deficit of the nominal press under the RLS estimates, fed forward on F(D)'s input
        self.deficit_ff = self.best and cfg.fl_deficit_ff
        self.ff = np.zeros(n)  # its normal force this tick, after the gate and the shield (N)
        # fl_plane (surface): the plane estimate of the surface height, its rise along the reference fed forward
        self.plane = PlaneRLS(n, xy0, z_contact, np.exp(-cfg.dt * cfg.fl_plane_window / cfg.fl_plane_forget)) \
            if self.best and cfg.fl_plane else None
        self.plane_ff = np.zeros(n)
        self.plane_K = np.full(n, float(K_nom))  # the stiffness its samples use: the RLS estimate held at the press end
        self._plane_sum, self._plane_k = np.zeros((n, 4)), 0
        self.f_meas = np.zeros((n, 3))
        self.f_ref = 0.0
        self.tangential = np.full(n, float(cfg.fl_tangential))
        self.s = 0.0
        self.e_filt = np.zeros(n)
        self.a_err = 1.0 - np.exp(-cfg.dt / ERR_TAU)
        self.res = np.zeros((n, 3))  # the low-passed residual action (units of the action)
        self.a_res = 1.0 - np.exp(-cfg.dt / cfg.residual_tau) if cfg.residual_tau > 0 else 1.0
        if cfg.residual_on == "force_ref":
            self.res_x, self.res_f = np.zeros(3), np.array([cfg.residual_force_xy_N, cfg.residual_force_xy_N, cfg.residual_force_N])
        else:
            self.res_x, self.res_f = np.full(3, float(cfg.action_scale)), np.zeros(3)
        gate = list(cfg.residual_gate_K)
        self.gate = (float(np.log(gate[0])), float(np.log(gate[1]))) if gate else None
        self.gate_open_s = float(cfg.residual_gate_open_s)
        self.gate_hold = cfg.residual_gate_hold
        self.gate_tracked = self.gate is not None and (self.gate_open_s > 0 or self.gate_hold)  # reads gate_logK
        self.gate_logK = np.full(n, np.log(K_nom))  # what the gate reads (the RLS reports K_nom until it is ready)
        w = cfg.residual_gate_window
        self.gate_window, self.gate_rls = w, None
        if self.gate is not None and w > 1:  # the gate's own RLS on w-tick means (same forgetting time and start)
            lam = np.full(n, np.exp(-cfg.dt * w / cfg.fl_forget))
            self.gate_rls = StiffnessRLS(n, K_nom, z_contact, lam, min_samples=-(-self.loop.rls.min_samples // w))
            self._win_f, self._win_z, self._win_k = np.zeros(n), np.zeros(n), 0
        shield = list(cfg.residual_shield_N)
        self.shield = (float(shield[0]), float(shield[1])) if shield else None

    _GAINS = ("kp", "ki", "kd", "adapt", "tangential")

    def set_gains(self, **gains) -> None:
        """Per-arm analytic_best settings (kp, ki, kd, adapt, tangential), scalars or (N,) arrays."""
        for k, v in gains.items():
            if k not in self._GAINS:
                raise ValueError(f"loop_gains: unknown key {k!r} (known: {', '.join(self._GAINS)})")
            dtype = bool if k == "adapt" else float
            arr = np.broadcast_to(np.asarray(v, dtype), (self.n,)).copy()
            if k == "tangential":
                self.tangential = arr
            else:
                setattr(self.loop, k, arr)

    def sense(self, k: int, R, f_sensor) -> np.ndarray:
        """Force on the environment (N, 3), base frame, from the F/T force reading (N, 3) in the flange frame R
        (N, 3, 3) at control tick ``k``: bias and noise of the condition added, the nominal tool weight removed."""
        f = np.einsum("nij,nj->ni", R, f_sensor + self.bias + self.noise[:, min(k, self.noise.shape[1] - 1)])
        f[:, 2] -= self.tool_weight
        return f

    def force_ref(self, t: float, z_ref_nominal: float) -> float:
        """The force the nominal model predicts for the nominal reference height (the press profile), f_d after it."""
        if t >= self.t_press_end:
            return float(self.cfg.target_force)
        s = (self.z_contact - z_ref_nominal) / (self.z_contact - self.z_goal)
        return float(self.cfg.target_force * min(max(s, 0.0), 1.0))

    def setpoint(self, t: float, x_r, s: float, f_e, x):
        """(x_r (N, 3), the force the impedance filter sees (N, 3)): paper: unchanged; analytic_best: tare, force
        loop, adapted goal and (``fl_plane``) the surface plane's rise on x_r's z, in-plane force scaled by
        ``fl_tangential``. ``s`` is the press progress."""
        self.f_ref = self.force_ref(t, float(x_r[0, 2]))
        self.s = float(s)
        if not self.best:
            self.f_meas = f_e
            self.e_filt = self.e_filt + self.a_err * ((self.f_ref + f_e[:, 2]) - self.e_filt)
            return x_r, f_e
        cfg = self.cfg
        if t < cfg.tare_time and cfg.fl_tare:
            self.tare.add(f_e)
        elif not self.tared and cfg.fl_tare:
            self.tare.freeze()
            self.tared = True
        f = f_e - self.tare.bias
        self.f_meas = f
        fn = -f[:, 2]
        self.e_filt = self.e_filt + self.a_err * ((self.f_ref - fn) - self.e_filt)
        active = ((fn > F_CONTACT) | (t >= self.t_press_end)) & (t >= cfg.tare_time)
        if self.loop.goal_hold and self.loop.held is None and t >= self.t_press_end:
            self.loop.hold()
        dz = self.loop.update(self.f_ref, fn, x[:, 2], active, integrate=self.integrate_press or t >= self.t_press_end)
        if self.gate_rls is not None:
            self._window(fn, x[:, 2])
        self.goal_corr = self.loop.goal_correction()
        x_r = x_r.copy()
        if self.plane is not None:
            self._plane_step(t, x, fn)
            self.plane_ff = self.plane.rise(x_r[:, :2])
        x_r[:, 2] += dz + self.goal_corr * s + self.plane_ff
        f_imp = f.copy()
        f_imp[:, :2] *= self.tangential[:, None]
        return x_r, f_imp

    def _plane_step(self, t: float, x, fn) -> None:
        """One tick of the plane estimate: its stiffness is the loop's RLS estimate, held from the end of the press
        on; over the circle it takes the ``fl_plane_window``-tick means of the probe position and the tared normal
        force (the F/T reading rings at ~450 Hz; per-tick samples bias the slope on soft contacts)."""
        circling = t >= self.t_press_end
        if not circling:
            self.plane_K = self.loop.rls.K
        self._plane_sum += np.concatenate([x, fn[:, None]], axis=1)
        self._plane_k += 1
        if self._plane_k == self.cfg.fl_plane_window:
            m = self._plane_sum / self._plane_k
            self._plane_sum, self._plane_k = np.zeros((self.n, 4)), 0
            self.plane.update(m[:, :2], m[:, 2], m[:, 3], self.plane_K, circling)

    def _window(self, fn, z) -> None:
        self._win_f += fn
        self._win_z += z
        self._win_k += 1
        if self._win_k == self.gate_window:
            self.gate_rls.update(self._win_z / self._win_k, self._win_f / self._win_k)
            self._win_f, self._win_z, self._win_k = np.zeros(self.n), np.zeros(self.n), 0

    def gate_K(self) -> np.ndarray:
        """(N,) the stiffness estimate the gate follows: the loop's RLS, or with ``residual_gate_window`` > 1 its own."""
        return (self.gate_rls if self.gate_rls is not None else self.loop.rls).K

    def reward_weight(self, t: float) -> float:
        """Factor on the tracking reward at time ``t``: ``reward_press_weight`` until the press ends, then 1."""
        return 1.0 if t > self.t_press_end else float(self.cfg.reward_press_weight)

    def residual(self, a) -> tuple[np.ndarray, np.ndarray]:
        """One control tick of the residual action ``a`` (N, 3) in [-1, 1] (held over the env step): low-passed
        (``residual_tau``), then (offset of x_d (N, 3) in m, force added to what F(D) sees (N, 3) in N), one of them
        zero by ``residual_on``; with ``fl_deficit_ff`` analytic_best's own deficit force is added to the second. A zero
        action adds exactly nothing: the analytic controller unchanged."""
        self.res = a if self.a_res == 1.0 else self.res + self.a_res * (a - self.res)
        f = self.res * self.res_f
        if self.gate is not None or self.shield is not None:
            if self.gate_tracked:
                self._follow_gate()
            f = f * self.authority()[:, None]
            if self.shield is not None:
                f[:, 2] *= self.shield_factor(f[:, 2])
        if self.deficit_ff:
            self.ff = self.deficit_force()
            f[:, 2] += self.ff
        return self.res * self.res_x, f

    def deficit_force(self) -> np.ndarray:
        """(N,) ``fl_deficit_ff``: the normal force fed to F(D) for the deficit that the RLS estimates predict for the
        nominal press at steady state, times the press progress, through the gate and the shield."""
        lp = self.loop
        u = deficit_force(lp.rls.K, lp.rls.x_e - lp.z_nom, lp.f_d, lp.c_f, lp.K_nom) * self.s * self.authority()
        return u * self.shield_factor(u) if self.shield is not None else u

    def shield_factor(self, f_z) -> np.ndarray:
        """(N,) factor of ``residual_shield_N`` = [e_full, e_zero] on a normal residual force ``f_z`` (N,): 1 when it
        presses toward the reference (same sign as the observed error e_filt = f_ref - f, +z presses harder) or while
        |e_filt| <= e_full, 0 from e_zero on, linear between."""
        lo, hi = self.shield
        against = f_z * self.e_filt < 0.0
        return np.where(against, np.clip((hi - np.abs(self.e_filt)) / (hi - lo), 0.0, 1.0), 1.0)

    def _follow_gate(self) -> None:
        """One tick of what the gate reads: the RLS log K, through the peak hold of ``residual_gate_open_s``; left
        as it is from the end of the press on with ``residual_gate_hold``."""
        if self.gate_hold and self.s >= 1.0:
            return
        logK = np.log(self.gate_K())
        if self.gate_open_s > 0:
            lo, hi = self.gate
            logK = np.maximum(logK, self.gate_logK - (hi - lo) * self.cfg.dt / self.gate_open_s)
        self.gate_logK = logK

    def authority(self) -> np.ndarray:
        """(N,) factor on the residual force of ``residual_gate_K`` = [K_full, K_zero]: 1 while the stiffness the
        gate reads is at most K_full, 0 from K_zero on, linear in log K between (all ones without a gate). The gate
        reads the RLS estimate, or with ``residual_gate_open_s`` its peak hold as of the last :meth:`residual` tick,
        kept at its press-end value through the hold with ``residual_gate_hold``."""
        if self.gate is None:
            return np.ones(self.n)
        lo, hi = self.gate
        logK = self.gate_logK if self.gate_tracked else np.log(self.gate_K())
        return np.clip((hi - logK) / (hi - lo), 0.0, 1.0)

    def extra_obs(self, x_d, x) -> np.ndarray:
        """(N, 13) float64 (x_d residual: (N, 6)): see :class:`~irobotics.envs.arm.config.ContactCommon`
        ``observe_controller``."""
        fd = self.cfg.target_force
        fn = -self.f_meas[:, 2]
        rls = self.loop.rls
        zero = np.zeros(self.n)
        if self.cfg.residual_on != "force_ref":
            return np.stack([(self.f_ref - fn) / fd, -0.1 * self.loop.de / fd if self.best else zero,
                             np.log(self.loop.K_hat() / self.loop.K_nom), self.loop.dz * 1e3,
                             (x_d[:, 2] - x[:, 2]) * 1e3, np.full(self.n, self.f_ref / fd)], axis=1)
        return np.concatenate([np.stack([
            (self.f_ref - fn) / fd, -0.1 * self.loop.de / fd if self.best else zero, np.log(rls.K / self.loop.K_nom),
            self.loop.dz * 1e3, (x_d[:, 2] - x[:, 2]) * 1e3, np.full(self.n, self.f_ref / fd), (rls.x_e - rls.z_nom) * 1e3,
            self.e_filt / fd, self.loop.integral / fd, np.full(self.n, self.s)], axis=1), self.res], axis=1)
