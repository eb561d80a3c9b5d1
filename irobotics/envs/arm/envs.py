"""Gymnasium environments of the RA605 (MuJoCo physics at 1 kHz, the paper's controllers as default policy).

Paper: Tsai et al., iRobotics 2(3), 2019: force regulation on a load cell (Section VIII-A, Fig. 9),
circular trajectory on a compliant surface (Section VII-B, Fig. 7), force-compliance teaching (Section
VI, VIII-B, Figs. 5, 10-11).

Every env runs the analytic controller of :mod:`irobotics.control.arm` in its inner loop; the
action is a *residual* on top of it (zero action = the paper's controller), so that a learned policy
can be added later without touching the controller:

* ``irobotics/ArmForceRegulation-v0`` and ``irobotics/ArmSurfaceTracking-v0``: action (3,) in [-1, 1],
  an offset of the impedance output x_d in metres (times ``action_scale``, default 2 mm), or with
  ``env.residual_on=force_ref`` a force added to the force the impedance filter sees (``residual_force_N`` /
  ``residual_force_xy_N`` per unit), optionally low-passed (``residual_tau``).
* ``irobotics/ArmCompliantTeaching-v0``: action (6,) in [-1, 1], extra joint torques
  (``1000 * action_scale`` N m, default 2 N m).

Observations (float32): q (6), qd (6), TCP position minus the reference (3, m), contact/hand force on
the environment in the base frame (3, N), a task scalar (force / target, or hand force norm / 10 N), and
the episode phase t / T (1): 20 values. One step = ``decimation`` control periods (10 ms by default).
Reward: force regulation ``-|f - f_d| / f_d``; surface tracking ``-(|e_xy| / 1 mm + |f - f_d| / f_d)``;
teaching ``-|p_tcp - p_hand| / 1 cm``. Episodes end by truncation at the scenario's duration.
Actions that are not finite, of the wrong shape, or outside [-1, 1]: ``ValueError``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, replace

import gymnasium
import mujoco
import numpy as np
from gymnasium import spaces

from irobotics.control.arm import HOME, JointPID, PIDGains, PIImpedanceController, TeachingController, joint_inertia
from irobotics.envs.arm import mismatch
from irobotics.envs.arm.config import ArmForceConfig, ArmSurfaceConfig, ArmTeachingConfig
from irobotics.envs.arm.contact import ContactLayer, n_extra_obs
from irobotics.envs.conventions import check_render_mode, check_seed, check_step
from irobotics.robots import ra605

OBS_DIM = 20


def min_jerk(s):
    s = min(max(s, 0.0), 1.0)
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def _make_config(cls, config, kwargs):
    if config is None:
        return cls(**kwargs)
    if kwargs:
        return cls(**{**asdict(config), **kwargs})
    return config


class _ArmEnv(gymnasium.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}
    config_cls = ArmForceConfig
    action_dim = 3

    def __init__(self, config=None, render_mode: str | None = None, record: bool = False, **kwargs):
        self.config = _make_config(self.config_cls, config, kwargs)
        self.render_mode = check_render_mode(render_mode, type(self).__name__)
        self._over: bool | None = None  # None: not reset yet (irobotics.envs.conventions)
        self.record = record
        self.params = ra605.DEFAULT
        self.model = ra605.mujoco_model(self.params, self._contact(), timestep=self.config.dt)
        self.data = mujoco.MjData(self.model)
        self.action_space = spaces.Box(-1.0, 1.0, (self.action_dim,), np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (OBS_DIM,), np.float32)
        c = self.config
        self.gains = PIDGains.design(joint_inertia(HOME, self.params), self.params.damping, c.wn, c.zeta, c.ki_ratio)
        self.steps_per_episode = int(round(c.duration / (c.dt * c.decimation)))
        self._ft_force = self.model.sensor("ft_force").adr[0]
        self._ft_torque = self.model.sensor("ft_torque").adr[0]
        self._renderer = None
        self.trace: dict[str, list] = {}

    # -- helpers --------------------------------------------------------------------------------
    def _contact(self):
        return None

    def _check_action(self, action) -> np.ndarray:
        a = np.asarray(action, dtype=float)
        if a.shape != (self.action_dim,):
            raise ValueError(f"action: expected shape ({self.action_dim},), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action: contains NaN or inf: {a}")
        if np.any(np.abs(a) > 1.0 + 1e-6):
            raise ValueError(f"action: outside the action space [-1, 1]^{self.action_dim}: {a}")
        return a

    def _state(self):
        q = self.data.qpos[:6].copy()
        qd = self.data.qvel[:6].copy()
        T = ra605.fk_scalar(q, self.params)
        return q, qd, T

    def _ft(self):
        return self.data.sensordata[self._ft_force:self._ft_force + 3].copy(), \
            self.data.sensordata[self._ft_torque:self._ft_torque + 3].copy()

    def _reset_arm(self, q0) -> None:
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[:6] = q0
        mujoco.mj_forward(self.model, self.data)

    def _log(self, **kv) -> None:
        if self.record:
            for k, v in kv.items():
                self.trace.setdefault(k, []).append(np.array(v, dtype=float) if not np.isscalar(v) else float(v))

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            self._renderer = mujoco.Renderer(self.model, 480, 640)
        cam = mujoco.MjvCamera()
        cam.lookat[:] = [0.3, 0.0, 0.35]
        cam.distance, cam.azimuth, cam.elevation = 1.8, 135.0, -20.0
        self._renderer.update_scene(self.data, cam)
        return self._renderer.render()

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def _obs(self, q, qd, pos_err, force, scalar) -> np.ndarray:
        phase = self.step_count / max(self.steps_per_episode, 1)
        return np.concatenate([q, qd, pos_err, force, [scalar, phase]]).astype(np.float32)


class _ImpedanceEnv(_ArmEnv):
    """Position-based PI impedance control with the IK in the loop (eqs. 23-31).

    Contact scenarios also take a mismatch :class:`~irobotics.envs.arm.mismatch.Condition` per episode
    (``reset(options={"condition": c})``, or drawn from the env's generator with ``env.mismatch=true``; the
    nominal one otherwise) and run ``env.base`` = paper or analytic_best (:mod:`irobotics.envs.arm.contact`).
    """

    def __init__(self, config=None, render_mode: str | None = None, record: bool = False, **kwargs):
        super().__init__(config, render_mode, record, **kwargs)
        self._handles = mismatch.ModelHandles.of(self.model, self.params)
        if self.config.observe_controller:
            self.observation_space = spaces.Box(-np.inf, np.inf, (OBS_DIM + n_extra_obs(self.config),), np.float32)
        self.condition = mismatch.nominal(self.config)
        # env.reward_relative: a shadow env with zero residual on the same condition (see ContactCommon)
        self._shadow = type(self)(replace(self.config, reward_relative=False)) if self.config.reward_relative else None

    def _relative(self, reward: float) -> float:
        """``reward`` minus the shadow's reward of the same step (zero residual, same condition); unchanged without one."""
        if self._shadow is None:
            return reward
        return float(reward - self._shadow.step(np.zeros(self.action_dim, np.float32))[1])

    def _condition(self, options) -> "mismatch.Condition":
        cond = (options or {}).get("condition")
        if cond is None:
            return mismatch.draw(self.np_random, self.config) if self.config.mismatch else mismatch.nominal(self.config)
        if not isinstance(cond, mismatch.Condition):
            raise ValueError(f"options['condition']: expected a mismatch.Condition, got {type(cond).__name__}")
        return cond

    def contact_force(self) -> float:
        """True contact force of the episode's condition (N, positive pressing)."""
        return mismatch.platen_force(self.model, self.data, self._handles)

    def _obs_full(self, q, qd, pos_err, force, scalar, x_d, x) -> np.ndarray:
        o = self._obs(q, qd, pos_err, force, scalar)
        if not self.config.observe_controller:
            return o
        return np.concatenate([o, self.layer.extra_obs(x_d[None], x[None])[0].astype(np.float32)])

    def _reward(self, f: float, a) -> float | None:
        c = self.config
        if c.reward_mode != "tracking":
            return None
        return float(-((f - self.layer.f_ref) / c.reward_force_N) ** 2 - c.reward_effort * float(np.sum(np.square(a))))

    def _target_depth(self, K_e: float) -> float:
        """Reference depth of x_r below the unloaded surface giving the target force at steady state:
        x_r - x = c_f f (impedance, xi -> 0) and x - x_e = f / K_e (environment)."""
        c = self.config
        return c.target_force * (self.ctrl.filter.c_f + 1.0 / K_e)

    def _start_episode(self, tcp0, contact_z: float, stiffness: float, options=None, t_press_end: float = 0.0) -> np.ndarray:
        """Controllers at ``tcp0``, goal depth from the (nominal) contact stiffness, the episode's condition
        applied to the model, arm at rest: the first observation."""
        self.condition = self._condition(options)
        mismatch.apply(self.model, self._handles, self.condition)
        if self._shadow is not None:
            self._shadow.reset(options={"condition": self.condition})
        self._setup_controllers(tcp0)
        self.z_goal = contact_z - self._target_depth(stiffness)
        c = self.config
        self.layer = ContactLayer(c, [self.condition], self.steps_per_episode * c.decimation + 1,
                                  tool_weight=self.params.tool_mass * self.params.gravity, c_f=self.ctrl.filter.c_f,
                                  K_nom=stiffness, z_contact=contact_z, z_goal=self.z_goal, t_press_end=t_press_end,
                                  xy0=tcp0[:2])
        self._k = 0
        self._reset_arm(self.q0)
        self.q_d = self.q0.copy()
        self.pid.reset(self.q0)
        self.step_count, self.t = 0, 0.0
        self.trace = {}
        q, qd, T = self._state()
        x = T[:3, 3] + self.params.tool_length * T[:3, 2]
        return self._obs_full(q, qd, np.zeros(3), np.zeros(3), 0.0, x, x)

    def _setup_controllers(self, tcp0) -> None:
        c = self.config
        self.ctrl = PIImpedanceController(self.params, m_d=c.m_d, b_d=c.b_d, k_d=c.k_d, K_p=c.K_p, K_i=c.K_i,
                                          compliance=None if c.compliance == 0 else c.compliance, dt=c.dt)
        self.R_d = self._R_down
        self.q0 = PIImpedanceController.joint_target(tcp0, self.R_d, HOME, self.params)
        self.pid = JointPID(self.gains, c.dt, self.params, gravity_ff=c.gravity_ff, prefilter=c.prefilter)

    _R_down = np.diag([-1.0, 1.0, -1.0])  # probe pointing down (flange z = -z_base)

    def _progress(self, t: float) -> float:
        return 1.0

    def _tick(self, x_r, a) -> tuple:
        q, qd, T = self._state()
        x = (T[:3, 3] + self.params.tool_length * T[:3, 2])
        f_e = self.layer.sense(self._k, T[None, :3, :3], self._ft()[0][None])
        x_r2, f_imp = self.layer.setpoint(self.t, x_r[None], self._progress(self.t), f_e, x[None])
        off_x, off_f = self.layer.residual(a[None])
        self._k += 1
        f_e = f_e[0]
        x_d = self.ctrl.update(x_r2[0], x, f_imp[0] + off_f[0]) + off_x[0]
        self.q_d = PIImpedanceController.joint_target(x_d, self.R_d, self.q_d, self.params)
        self.data.ctrl[:6] = self.pid.torque(self.q_d, q, qd)
        mujoco.mj_step(self.model, self.data)
        return q, qd, x, f_e, x_d


class ArmForceRegulationEnv(_ImpedanceEnv):
    """Move along z onto the load cell and hold 19.61 N (Section VIII-A)."""

    config_cls = ArmForceConfig

    def _contact(self):
        c = self.config
        return ra605.ContactSpec("load_cell", tuple(c.cell_position), c.cell_stiffness, c.cell_damping)

    def _progress(self, t: float) -> float:
        c = self.config
        return min_jerk((t - c.hold_before) / c.press_time)

    def _ref(self, t: float) -> np.ndarray:
        c = self.config
        s = min_jerk((t - c.hold_before) / c.press_time)
        z = self.z_start + (self.z_goal - self.z_start) * s
        return np.array([c.cell_position[0], c.cell_position[1], z])

    def load_cell_force(self) -> float:
        """The load cell's reading: the true force of the episode's condition."""
        return self.contact_force()

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            seed = check_seed(seed, type(self).__name__)
        super().reset(seed=seed)
        self._over = False
        c = self.config
        tip = 0.0  # the TCP is the lowest point of the probe-tip sphere (tool_length below the flange)
        self.z_start = c.cell_position[2] + tip + c.start_height
        tcp0 = np.array([c.cell_position[0], c.cell_position[1], self.z_start])
        obs = self._start_episode(tcp0, c.cell_position[2] + tip, c.cell_stiffness, options, c.hold_before + c.press_time)
        return obs, {"load_cell_N": 0.0}

    def step(self, action):
        check_step(self._over, type(self).__name__)
        a = self._check_action(action)
        c = self.config
        for _ in range(c.decimation):
            x_r = self._ref(self.t)
            q, qd, x, f_e, x_d = self._tick(x_r, a)
            self.t += c.dt
            self._log(t=self.t, load_cell=self.load_cell_force(), ft_z=-f_e[2], x=x, x_r=x_r, x_d=x_d,
                      xi=self.ctrl.xi, tau=self.data.ctrl[:6])
        self.step_count += 1
        f = self.load_cell_force()
        q, qd, T = self._state()
        x = T[:3, 3] + self.params.tool_length * T[:3, 2]
        f_e = self.layer.sense(self._k, T[None, :3, :3], self._ft()[0][None])[0]
        obs = self._obs_full(q, qd, x - self._ref(self.t), f_e, f / c.target_force, x_d, x)
        reward = self._reward(f, a)
        reward = -abs(f - c.target_force) / c.target_force if reward is None else reward * self.layer.reward_weight(self.t)
        reward = self._relative(reward)
        trunc = self.step_count >= self.steps_per_episode
        self._over = bool(trunc)
        return obs, float(reward), False, trunc, {"load_cell_N": f, "ft_force_N": float(-f_e[2])}


class ArmSurfaceTrackingEnv(_ImpedanceEnv):
    """The circle of Fig. 7 traced while pressing on a compliant surface."""

    config_cls = ArmSurfaceConfig

    def _contact(self):
        c = self.config
        return ra605.ContactSpec("surface", tuple(c.surface_position), c.surface_stiffness, c.surface_damping,
                                 half_size=(0.15, 0.15, 0.02), friction=c.surface_friction)

    def _ref(self, t: float) -> tuple[np.ndarray, bool]:
        c = self.config
        cx, cy, _ = c.surface_position
        t_circle = t - c.press_time - c.settle_time
        if t_circle <= 0:
            s = min_jerk(t / c.press_time)
            z = self.z_start + (self.z_goal - self.z_start) * s
            return np.array([cx + c.radius, cy, z]), False
        ang = 2 * math.pi * t_circle / c.period
        return np.array([cx + c.radius * math.cos(ang), cy + c.radius * math.sin(ang), self.z_goal]), True

    def _progress(self, t: float) -> float:
        return min_jerk(t / self.config.press_time)

    def surface_force(self) -> float:
        """The true normal force of the episode's condition."""
        return self.contact_force()

    def _circling_weight(self) -> float:
        return 1.0 if self._ref(self.t)[1] else 0.0

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            seed = check_seed(seed, type(self).__name__)
        super().reset(seed=seed)
        self._over = False
        c = self.config
        tip = 0.0  # the TCP is the lowest point of the probe tip
        self.z_start = c.surface_position[2] + tip + 0.005
        tcp0 = np.array([c.surface_position[0] + c.radius, c.surface_position[1], self.z_start])
        obs = self._start_episode(tcp0, c.surface_position[2] + tip, c.surface_stiffness, options, c.press_time + c.settle_time)
        return obs, {"surface_N": 0.0}

    def step(self, action):
        check_step(self._over, type(self).__name__)
        a = self._check_action(action)
        c = self.config
        for _ in range(c.decimation):
            x_r, circling = self._ref(self.t)
            q, qd, x, f_e, x_d = self._tick(x_r, a)
            self.t += c.dt
            self._log(t=self.t, circling=float(circling), x=x, x_r=x_r, x_d=x_d, xi=self.ctrl.xi,
                      force=self.surface_force(), ft_z=-f_e[2])
        self.step_count += 1
        q, qd, T = self._state()
        x = T[:3, 3] + self.params.tool_length * T[:3, 2]
        x_r, _ = self._ref(self.t)
        f = self.surface_force()
        f_e = self.layer.sense(self._k, T[None, :3, :3], self._ft()[0][None])[0]
        e_xy = float(np.linalg.norm((x - x_r)[:2]))
        reward = self._reward(f, a)
        reward = (-(e_xy / 1e-3 + abs(f - c.target_force) / c.target_force) if reward is None else
                  (reward - (e_xy / 1e-3) ** 2 * self._circling_weight()) * self.layer.reward_weight(self.t))
        reward = self._relative(reward)
        obs = self._obs_full(q, qd, x - x_r, f_e, f / c.target_force, x_d, x)
        trunc = self.step_count >= self.steps_per_episode
        self._over = bool(trunc)
        return obs, float(reward), False, trunc, {"surface_N": f, "xy_error_m": e_xy}


class ArmCompliantTeachingEnv(_ArmEnv):
    """Torque mode with gravity + friction compensation and inward dynamics; a simulated hand pushes."""

    config_cls = ArmTeachingConfig
    action_dim = 6

    def __init__(self, config=None, render_mode=None, record=False, **kwargs):
        super().__init__(config, render_mode, record, **kwargs)
        c = self.config
        self.teacher = TeachingController(self.params, hand_gain=c.hand_gain, virtual_damping=c.virtual_damping,
                                          friction_comp=c.friction_comp)
        self._tool_body = self.model.body("tool").id
        pts = np.asarray(c.path, float)
        self._seg_len = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        self._cum = np.concatenate([[0.0], np.cumsum(self._seg_len)])
        self._pts = pts

    def hand_target(self, t: float) -> tuple[np.ndarray, bool]:
        """(target point of the hand, hand in contact)."""
        c = self.config
        s = min(c.hand_speed * t, self._cum[-1])
        k = min(int(np.searchsorted(self._cum, s, side="right")) - 1, len(self._seg_len) - 1)
        u = (s - self._cum[k]) / self._seg_len[k] if self._seg_len[k] > 0 else 0.0
        p = self.p0 + self._pts[k] + u * (self._pts[k + 1] - self._pts[k])
        holding = t < self._cum[-1] / c.hand_speed + c.hold_time
        return p, holding

    @property
    def release_time(self) -> float:
        c = self.config
        return self._cum[-1] / c.hand_speed + c.hold_time

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            seed = check_seed(seed, type(self).__name__)
        super().reset(seed=seed)
        self._over = False
        self.q0 = HOME.copy()
        self._reset_arm(self.q0)
        T = ra605.fk_scalar(self.q0, self.params)
        self.p0 = T[:3, 3] + self.params.tool_length * T[:3, 2]
        self.step_count, self.t = 0, 0.0
        self.trace = {}
        self.hand_force = np.zeros(3)
        q, qd, T = self._state()
        return self._obs(q, qd, np.zeros(3), np.zeros(3), 0.0), {"hand_force_N": 0.0}

    def _tcp(self, T):
        return T[:3, 3] + self.params.tool_length * T[:3, 2]

    def step(self, action):
        check_step(self._over, type(self).__name__)
        a = self._check_action(action)
        c = self.config
        residual = a * c.action_scale * 1000.0
        for _ in range(c.decimation):
            q, qd, T = self._state()
            p = self._tcp(T)
            target, holding = self.hand_target(self.t)
            # simulated hand: a spring-damper on the probe tip towards the path point (world frame)
            jacp = np.zeros((3, self.model.nv))
            mujoco.mj_jac(self.model, self.data, jacp, None, p, self._tool_body)
            v_tcp = jacp[:, :6] @ qd
            F = c.hand_stiffness * (target - p) - c.hand_damping * v_tcp if holding else np.zeros(3)
            self.hand_force = F
            self.data.xfrc_applied[self._tool_body, :3] = F
            com = self.data.xipos[self._tool_body]
            self.data.xfrc_applied[self._tool_body, 3:] = np.cross(p - com, F)  # force acts at the tip
            f_s, n_s = self._ft()
            wrench = self.teacher.hand_wrench(f_s, n_s, T[:3, :3])
            self.data.ctrl[:6] = np.clip(self.teacher.torque(q, qd, wrench) + residual,
                                         -np.asarray(self.params.torque_limit), np.asarray(self.params.torque_limit))
            mujoco.mj_step(self.model, self.data)
            self.t += c.dt
            self._log(t=self.t, p=p, target=target, hand=F, holding=float(holding), q=q, qd=qd,
                      ft=wrench, tau=self.data.ctrl[:6])
        self.step_count += 1
        q, qd, T = self._state()
        p = self._tcp(T)
        target, holding = self.hand_target(self.t)
        err = float(np.linalg.norm(p - target))
        obs = self._obs(q, qd, p - target, self.hand_force, float(np.linalg.norm(self.hand_force)) / 10.0)
        trunc = self.step_count >= self.steps_per_episode
        self._over = bool(trunc)
        return obs, float(-err / 0.01), False, trunc, {"hand_force_N": float(np.linalg.norm(self.hand_force)),
                                                       "holding": holding}
