"""``irobotics/OmniResidual-v0``: the fuzzy SMC (Yu and Chen eqs. 27-30) acts, the agent adds a bounded residual to u.

Action (3,) in [-1, 1]: u = sat_u_max(u_smc + ``residual_scale`` a) (``env.base=none``: u = u_max a, the RL
policy alone; ``env.base=pdc``: the residual rides on the PDC). Observation (22,) float32 ((25,) with
``env.dhat_lead > 0``: :func:`observation_space`) and reward: see
:mod:`irobotics.envs.omni.sim`. Each episode draws a random training condition (plant mismatch,
disturbance, reference among ``env.train_scenarios``; with ``env.family=unmodelled`` also its unmodelled effects)
from the env's seeded generator; 10 s, 200 steps
of 50 ms by default, truncated (never terminated). Bad actions (wrong shape, NaN, outside [-1, 1]):
``ValueError``. :class:`OmniResidualVecEnv` is N such robots stepped as one numpy batch, an SB3 ``VecEnv``
(all robots share the episode clock, so they reset together).

``info`` of a step holds what the metrics of :mod:`irobotics.envs.omni.metrics` need, so that an episode's
ISE (31), control energy and chattering are the sums of its steps' ``ise``, ``energy`` and ``chattering``; plus
the state at the end of the step: ``v`` (velocity), ``r`` (its reference), ``u`` (the last input applied),
``pose`` (x, y, phi) and ``pose_ref``. ``render_mode="rgb_array"``: the x-y path of the robot (blue) and of the
reference (black) so far. Seeds, ``step()`` after the end: :mod:`irobotics.envs.conventions`.
"""

from __future__ import annotations

from dataclasses import asdict, replace

import gymnasium
import numpy as np
from gymnasium import spaces

from irobotics.envs.conventions import check_render_mode, check_seed, check_step, path_picture
from irobotics.envs.omni.config import OmniConfig
from irobotics.envs.omni.scenarios import train_conditions
from irobotics.envs.omni.sim import ClosedLoop, obs_dim

ACTION_SPACE = spaces.Box(-1.0, 1.0, (3,), np.float32)


def observation_space(dhat_lead: float = 0.0) -> spaces.Box:
    """22 values, or 25 with the disturbance prediction (``env.dhat_lead > 0``)."""
    return spaces.Box(-np.inf, np.inf, (obs_dim(dhat_lead),), np.float32)


def _config(config, kwargs) -> OmniConfig:
    if config is None:
        return OmniConfig(**kwargs)
    return replace(config, **kwargs) if kwargs else config


class OmniResidualEnv(gymnasium.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(self, config: OmniConfig | None = None, render_mode: str | None = None, **kwargs):
        self.render_mode = check_render_mode(render_mode, "OmniResidualEnv")
        self._over: bool | None = None  # None: not reset yet
        self._path: list[np.ndarray] = []
        self._path_ref: list[np.ndarray] = []
        self.config = _config(config, kwargs)
        self.loop = ClosedLoop(self.config)
        self.observation_space = observation_space(self.config.dhat_lead)
        self.action_space = ACTION_SPACE

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            seed = check_seed(seed, "OmniResidualEnv")
        super().reset(seed=seed)
        obs = self.loop.reset(train_conditions(self.config, self.np_random, 1))
        self._over = False
        self._path, self._path_ref = [self.loop.S[0, 0:2].copy()], [self.loop.cond.ref.integral(self.loop.t)[0, 0:2]]
        return obs[0], {"profile": self.loop.cond.profile[0], **self._state_info()}

    def _state_info(self) -> dict:
        loop = self.loop
        return {"v": loop.S[0, 3:6].copy(), "r": loop._ref_at().r[0].copy(), "u": loop.u_prev[0].copy(),
                "pose": loop.S[0, 0:3].copy(), "pose_ref": loop.cond.ref.integral(loop.t)[0].copy()}

    def step(self, action):
        check_step(self._over, "OmniResidualEnv")
        a = np.asarray(action, dtype=float)
        if a.shape != (3,):
            raise ValueError(f"action: expected shape (3,), got {a.shape}")
        obs, rew = self.loop.step(a[None])
        self._over = bool(self.loop.done)
        info = {k: float(v[0]) for k, v in self.loop.last_step.items()}
        info.update(self._state_info())
        self._path.append(info["pose"][:2])
        self._path_ref.append(info["pose_ref"][:2])
        return obs[0], float(rew[0]), False, self._over, info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return path_picture([np.asarray(self._path_ref), np.asarray(self._path)], [(0, 0, 0), (40, 90, 220)])


def make_vec_env(config: OmniConfig, num_envs: int, seed: int):
    """An SB3 VecEnv of ``num_envs`` robots in one batch (imports SB3 lazily)."""
    from irobotics.envs.batched_vec import BatchedVecEnv

    class OmniResidualVecEnv(BatchedVecEnv):
        def __init__(self):
            super().__init__(num_envs, observation_space(config.dhat_lead), ACTION_SPACE, seed)
            self.config = config
            self.loop = ClosedLoop(config)
            self.steps_per_episode = self.loop.steps_per_episode

        def reset_batch(self):
            return self.loop.reset(train_conditions(self.config, self.rng, self.num_envs))

        def step_batch(self, actions):
            obs, rew = self.loop.step(actions)
            return obs, rew, self.loop.done

    return OmniResidualVecEnv()


def config_dict(config: OmniConfig) -> dict:
    return asdict(config)
