"""N RA605 arms in one process: the force-regulation and surface-tracking scenarios with every controller vectorized.

Paper: Tsai et al., iRobotics 2(3), 2019: PI kinematic impedance control (eqs. 23-27), the analytic IK in the
loop (eqs. 6-22), the joint PID with prefilter (eqs. 30-31), at 1 kHz in MuJoCo; see
:mod:`irobotics.envs.arm.envs` for the single env it equals step for step.

:class:`ArmBatch` keeps one ``MjModel`` / ``MjData`` per arm (each arm runs its own mismatch condition) and
runs the controllers as numpy batches: forward kinematics and gravity of all arms at once
(:func:`irobotics.robots.ra605.fk`, :func:`~irobotics.robots.ra605.gravity`), the eight-branch IK with the
branch closest to the previous command (:func:`~irobotics.robots.ra605.ik`,
:func:`~irobotics.robots.ra605.closest_branch`), the impedance filter, the PI loops and the joint PIDs as
``(N, 3)`` / ``(N, 6)`` arrays, and the analytic_best outer loop of :mod:`irobotics.envs.arm.contact`. All arms
share the episode clock. Observations, rewards and actions are those of the single envs, stacked ``(N, ...)``.
:func:`make_vec_env` wraps it as an SB3 ``VecEnv`` that draws a new training condition per arm and episode.
"""

from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import numpy as np

from irobotics.control.arm import HOME, PIDGains, PIImpedanceController, joint_inertia
from irobotics.envs.arm import mismatch
from irobotics.envs.arm.config import ArmForceConfig, ArmSurfaceConfig
from irobotics.envs.arm.contact import ContactLayer, n_extra_obs
from irobotics.envs.arm.envs import OBS_DIM, min_jerk
from irobotics.envs.conventions import check_step
from irobotics.robots import ra605
from irobotics.robots.ra605.fast import flange_and_gravity

_R_DOWN = np.diag([-1.0, 1.0, -1.0])


class ArmBatch:
    """``n`` arms of one contact scenario (``config`` an ArmForceConfig or ArmSurfaceConfig).

    With ``config.reward_relative`` (and ``shadow`` not False) the batch keeps a shadow batch of the same ``n`` arms
    with zero residual on the same conditions (same F/T noise) and rewards each arm its reward minus its shadow's;
    ``shadow=False`` leaves the shadow out (the reward is then the absolute one: for rollouts that only score)."""

    def __init__(self, config, n: int, shadow: bool | None = None):
        if not isinstance(config, (ArmForceConfig, ArmSurfaceConfig)):
            raise TypeError(f"config: ArmForceConfig or ArmSurfaceConfig, got {type(config).__name__}")
        if n < 1:
            raise ValueError(f"n: must be >= 1, got {n}")
        self.config, self.n = config, int(n)
        self.force = isinstance(config, ArmForceConfig)
        c = config
        self.params = P = ra605.DEFAULT
        if self.force:
            contact = ra605.ContactSpec("load_cell", tuple(c.cell_position), c.cell_stiffness, c.cell_damping)
        else:
            contact = ra605.ContactSpec("surface", tuple(c.surface_position), c.surface_stiffness, c.surface_damping,
                                        half_size=(0.15, 0.15, 0.02), friction=c.surface_friction)
        spec_model = ra605.mujoco_model(P, contact, timestep=c.dt)
        self.models = [spec_model] + [ra605.mujoco_model(P, contact, timestep=c.dt) for _ in range(n - 1)]
        self.datas = [mujoco.MjData(m) for m in self.models]
        self.handles = mismatch.ModelHandles.of(spec_model, P)
        self._ft = spec_model.sensor("ft_force").adr[0]
        self.gains = PIDGains.design(joint_inertia(HOME, P), P.damping, c.wn, c.zeta, c.ki_ratio)
        self.alpha = 1.0 - np.exp(-c.dt / self.gains.tau_prefilter)
        self.limit = np.asarray(P.torque_limit, float)
        imp = PIImpedanceController(P, m_d=c.m_d, b_d=c.b_d, k_d=c.k_d, K_p=c.K_p, K_i=c.K_i,
                                    compliance=None if c.compliance == 0 else c.compliance, dt=c.dt)
        self.Ad, self.Bd, self.c_f = imp.filter.Ad, imp.filter.Bd, imp.filter.c_f
        self.steps_per_episode = int(round(c.duration / (c.dt * c.decimation)))
        self.obs_dim = OBS_DIM + (n_extra_obs(c) if c.observe_controller else 0)
        self.action_dim = 3
        if self.force:
            self.contact_z = c.cell_position[2]
            self.z_start = self.contact_z + c.start_height
            tcp0 = np.array([c.cell_position[0], c.cell_position[1], self.z_start])
            self.K_nom = c.cell_stiffness
            self.t_press_end = c.hold_before + c.press_time
        else:
            self.contact_z = c.surface_position[2]
            self.z_start = self.contact_z + 0.005
            tcp0 = np.array([c.surface_position[0] + c.radius, c.surface_position[1], self.z_start])
            self.K_nom = c.surface_stiffness
            self.t_press_end = c.press_time + c.settle_time
        self.z_goal = self.contact_z - c.target_force * (self.c_f + 1.0 / self.K_nom)
        self.q0 = PIImpedanceController.joint_target(tcp0, _R_DOWN, HOME, P)
        self.xy0 = tcp0[:2].copy()  # where the probe touches down
        self.conditions = [mismatch.nominal(c)] * n
        self.t = 0.0
        self.step_count = 0
        self._over = None  # None: never reset; True: the episode ended (step() raises EpisodeOver)
        use_shadow = getattr(config, "reward_relative", False) if shadow is None else bool(shadow) and config.reward_relative
        self.shadow = ArmBatch(replace(config, reward_relative=False), n) if use_shadow else None

    @staticmethod
    def obs_dim_of(config) -> int:
        return OBS_DIM + (n_extra_obs(config) if config.observe_controller else 0)

    # -- reference -----------------------------------------------------------------------------
    def _ref(self, t: float):
        """(x_r (3,), press progress s, circling)."""
        c = self.config
        if self.force:
            s = min_jerk((t - c.hold_before) / c.press_time)
            return np.array([c.cell_position[0], c.cell_position[1], self.z_start + (self.z_goal - self.z_start) * s]), s, False
        cx, cy, _ = c.surface_position
        t_circle = t - c.press_time - c.settle_time
        if t_circle <= 0:
            s = min_jerk(t / c.press_time)
            return np.array([cx + c.radius, cy, self.z_start + (self.z_goal - self.z_start) * s]), s, False
        ang = 2 * math.pi * t_circle / c.period
        return np.array([cx + c.radius * math.cos(ang), cy + c.radius * math.sin(ang), self.z_goal]), 1.0, True

    # -- episode -------------------------------------------------------------------------------
    def reset(self, conditions: list | None = None, loop_gains: dict | None = None) -> np.ndarray:
        """Start an episode of every arm under ``conditions`` (n of them; None: the nominal one). Returns obs (n, D).

        ``loop_gains``: per-arm overrides of the analytic_best loop (keys kp, ki, kd, adapt, tangential; scalars or
        (n,) arrays), for a gain search in one batch."""
        c = self.config
        if conditions is None:
            conditions = [mismatch.nominal(c)] * self.n
        if len(conditions) != self.n:
            raise ValueError(f"conditions: expected {self.n}, got {len(conditions)}")
        self.conditions = list(conditions)
        for m, d, cond in zip(self.models, self.datas, self.conditions):
            mismatch.apply(m, self.handles, cond)
            mujoco.mj_resetData(m, d)
            d.qpos[:6] = self.q0
            mujoco.mj_forward(m, d)
        n = self.n
        self.layer = ContactLayer(c, self.conditions, self.steps_per_episode * c.decimation + 1,
                                  tool_weight=self.params.tool_mass * self.params.gravity, c_f=self.c_f, K_nom=self.K_nom,
                                  z_contact=self.contact_z, z_goal=self.z_goal, t_press_end=self.t_press_end,
                                  xy0=self.xy0)
        if loop_gains:
            self.layer.set_gains(**loop_gains)
        if self.shadow is not None:
            self.shadow.reset(self.conditions, loop_gains=loop_gains)
        self.ik_failed = np.zeros(n, bool)
        self.imp_state = np.zeros((2, n, 3))
        self.xi_int = np.zeros((n, 3))
        self.xi = np.zeros((n, 3))
        self.q_d = np.tile(self.q0, (n, 1))
        self.r = np.tile(self.q0, (n, 1))
        self.integral = np.zeros((n, 6))
        self.t, self.step_count, self._k = 0.0, 0, 0
        self._over = False
        self.x_d = None
        q, qd = self._state()
        x = self._tcp(ra605.fk(q, check_limits=False))
        self.last = {"x_d": x, "x": x}
        return self._obs(q, qd, np.zeros((n, 3)), np.zeros((n, 3)), np.zeros(n), x, x)

    def _state(self):
        q = np.array([d.qpos[:6] for d in self.datas])
        qd = np.array([d.qvel[:6] for d in self.datas])
        return q, qd

    def _tcp(self, T):
        return T[:, :3, 3] + self.params.tool_length * T[:, :3, 2]

    def contact_force(self) -> np.ndarray:
        """(n,) true contact force of each arm's condition (N, positive pressing)."""
        j = self.handles.platen_joint
        qa = self.models[0].jnt_qposadr[j]
        return np.array([-d.qpos[qa] * m.jnt_stiffness[j] for m, d in zip(self.models, self.datas)])

    def check_actions(self, actions) -> np.ndarray:
        a = np.asarray(actions, dtype=float)
        if a.shape != (self.n, self.action_dim):
            raise ValueError(f"actions: expected shape ({self.n}, {self.action_dim}), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError("actions: contain NaN or inf")
        if np.any(np.abs(a) > 1.0 + 1e-6):
            raise ValueError("actions: outside the action space [-1, 1]")
        return a

    def _tick(self, x_r, s, a):
        """One 1 kHz control period with the residual action ``a`` (n, 3) in [-1, 1] (see ContactLayer.residual)."""
        c, P, g = self.config, self.params, self.gains
        q, qd = self._state()
        T, grav = flange_and_gravity(q, P)
        R = T[:, :3, :3]
        x = self._tcp(T)
        f_s = np.array([d.sensordata[self._ft:self._ft + 3] for d in self.datas])
        f_e = self.layer.sense(self._k, R, f_s)
        xr, f_imp = self.layer.setpoint(self.t, np.broadcast_to(x_r, (self.n, 3)), s, f_e, x)
        off_x, off_f = self.layer.residual(a)
        f_imp = f_imp + off_f
        self._k += 1
        # impedance filter F(D) (eq. 24) and the PI loop (eqs. 25-26)
        self.imp_state = np.einsum("ij,jnk->ink", self.Ad, self.imp_state) + self.Bd[:, None, None] * f_imp[None]
        y = self.imp_state[0]
        self.xi = xr - x - y
        self.xi_int = self.xi_int + self.xi * c.dt
        x_d = xr - y + c.K_p * self.xi + c.K_i * self.xi_int + off_x
        # IK (eq. 27), branch closest to the previous command
        Td = np.zeros((self.n, 4, 4))
        Td[:, :3, :3] = _R_DOWN
        Td[:, :3, 3] = x_d - P.tool_length * _R_DOWN[:, 2]
        Td[:, 3, 3] = 1.0
        qb, valid = ra605.ik(Td, P)
        q_new, found = ra605.closest_branch(qb, valid, self.q_d, P)
        self.ik_failed |= ~found  # such an arm keeps its previous command (the single env raises IKError)
        self.q_d = q_new
        # joint PID with prefilter (eqs. 30-31), gravity feed-forward
        r_prev = self.r
        self.r = r_prev + self.alpha * (self.q_d - r_prev) if c.prefilter else self.q_d.copy()
        e = self.r - q
        e_dot = (self.r - r_prev) / c.dt - qd
        self.integral = self.integral + e * c.dt
        tau = g.kp * e + g.kd * e_dot + g.ki * self.integral
        if c.gravity_ff:
            tau = tau + grav
        sat = np.clip(tau, -self.limit, self.limit)
        self.integral = self.integral - np.where(sat != tau, e * c.dt, 0.0)
        for m, d, u in zip(self.models, self.datas, sat):
            d.ctrl[:6] = u
            mujoco.mj_step(m, d)
        self.last = {"x_d": x_d, "x": x, "f_e": f_e, "x_r": xr}
        return x_d

    def step(self, actions):
        """actions (n, 3) in [-1, 1] -> (obs (n, D), reward (n,), truncated (bool, all arms), info dict of arrays)."""
        check_step(self._over, "ArmBatch")
        a = self.check_actions(actions)
        c = self.config
        for _ in range(c.decimation):
            x_r, s, _ = self._ref(self.t)
            x_d = self._tick(x_r, s, a)
            self.t += c.dt
        self.step_count += 1
        q, qd = self._state()
        T, _ = flange_and_gravity(q, self.params)
        x = self._tcp(T)
        f_s = np.array([d.sensordata[self._ft:self._ft + 3] for d in self.datas])
        # the observation's force: the sensed force at the step's end (same noise sample as the next tick)
        f_e = self.layer.sense(self._k, T[:, :3, :3], f_s)
        f = self.contact_force()
        x_r, _, circling = self._ref(self.t)
        fd = c.target_force
        tracking = c.reward_mode == "tracking"
        if tracking:
            reward = -((f - self.layer.f_ref) / c.reward_force_N) ** 2 - c.reward_effort * np.sum(a**2, axis=1)
        if self.force:
            if not tracking:
                reward = -np.abs(f - fd) / fd
            info = {"load_cell_N": f, "ft_force_N": -f_e[:, 2]}
        else:
            e_xy = np.linalg.norm((x - x_r)[:, :2], axis=1)
            reward = -(e_xy / 1e-3 + np.abs(f - fd) / fd) if not tracking else reward - (e_xy / 1e-3) ** 2 * float(circling)
            info = {"surface_N": f, "xy_error_m": e_xy}
        if tracking:
            reward = reward * self.layer.reward_weight(self.t)
        if self.shadow is not None:  # relative to the base controller alone on the same condition
            reward = reward - self.shadow.step(np.zeros((self.n, self.action_dim)))[1]
        obs = self._obs(q, qd, x - x_r, f_e, f / fd, x_d, x)
        self._over = self.step_count >= self.steps_per_episode
        return obs, reward.astype(float), self._over, info

    def _obs(self, q, qd, pos_err, force, scalar, x_d, x) -> np.ndarray:
        phase = np.full((self.n, 1), self.step_count / max(self.steps_per_episode, 1))
        o = np.concatenate([q, qd, pos_err, force, scalar[:, None], phase], axis=1)
        if self.config.observe_controller:
            o = np.concatenate([o, self.layer.extra_obs(x_d, x)], axis=1)
        return o.astype(np.float32)


def make_vec_env(config, num_envs: int, seed: int):
    """An SB3 VecEnv of ``num_envs`` arms in one :class:`ArmBatch`; each episode draws new training conditions
    from ``default_rng(seed)`` (``config.mismatch``; the nominal one otherwise). Imports SB3 lazily."""
    from gymnasium import spaces

    from irobotics.envs.batched_vec import BatchedVecEnv

    class ArmBatchVecEnv(BatchedVecEnv):
        def __init__(self):
            self.batch = ArmBatch(config, num_envs)
            super().__init__(num_envs, spaces.Box(-np.inf, np.inf, (self.batch.obs_dim,), np.float32),
                             spaces.Box(-1.0, 1.0, (3,), np.float32), seed)
            self.steps_per_episode = self.batch.steps_per_episode

        def reset_batch(self):
            draws = [mismatch.draw(self.rng, config) for _ in range(self.num_envs)] if config.mismatch else None
            return self.batch.reset(draws)

        def step_batch(self, actions):
            obs, rew, done, _ = self.batch.step(actions)
            return obs, rew, done

    return ArmBatchVecEnv()
