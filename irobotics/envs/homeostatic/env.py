"""Gymnasium environments of the homeostatic social robot (Wu et al. 2019, Sec. III-B).

``HomeostaticEnv`` is one robot; ``HomeostaticVectorEnv`` steps N robots at once with numpy and is
exactly equivalent to N ``HomeostaticEnv`` seeded ``seed, seed + 1, ...`` (per-robot counter-based
random streams, :mod:`irobotics.rng`).

Observation (float32, 9): the six motivation intensities (survival, rest, relationship,
achievement, social interaction, asking) in [0, 1], then the stimuli SOver, SHum, SEnc in {0, 1}.
The stimuli are observed because the same motivation means a different drive with and without a
human or encouragement (Table II), and security (eq. 5) is judged on drives.
Actions (Discrete(7)): charging, resting, finding people, singing or dancing, asking question,
chatting, standing by. Reward: eq. (2) + eq. (3). Episodes never terminate; they are truncated after
``episode_steps``. ``info``: drives, stimuli, temperature, mood value and label (eq. 4), secure (the vector env
adds ``SyncVectorEnv``'s ``_key`` masks). ``render_mode="rgb_array"``: bars of the six drives with the insecure
line at 0.9 (red above it) and the mood value. Seeds, ``step()`` after the end: :mod:`irobotics.envs.conventions`.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from irobotics.envs.conventions import bar_chart, check_render_mode, check_seed, check_step, config_of, with_masks
from irobotics.envs.homeostatic.config import ACTIONS, HomeostaticConfig
from irobotics.envs.homeostatic.drives import Params, RobotState, observation, reset_robots, step_robots
from irobotics.envs.homeostatic.metrics import is_secure
from irobotics.envs.homeostatic.mood import is_positive, mood_value
from irobotics.rng import seed_to_key

OBS_DIM = 9
OBSERVATION_SPACE = spaces.Box(0.0, 1.0, shape=(OBS_DIM,), dtype=np.float32)
ACTION_SPACE = spaces.Discrete(len(ACTIONS))


def make_config(config: HomeostaticConfig | dict | None = None, **overrides: Any) -> HomeostaticConfig:
    """A validated config from a dataclass, a mapping (e.g. a Hydra node) or keyword overrides."""
    return config_of(HomeostaticConfig, config, overrides, "homeostatic env")


def validate_actions(action: Any, n: int) -> np.ndarray:
    """Integer actions in [0, 6] of shape (n,), or a ``ValueError`` naming the bad value."""
    arr = np.asarray(action)
    if arr.shape not in ((n,), () if n == 1 else (n,)):
        raise ValueError(f"action must have shape ({n},) for {n} robot(s), got shape {arr.shape}")
    if not (np.issubdtype(arr.dtype, np.integer) or (np.issubdtype(arr.dtype, np.floating) and np.all(arr == np.round(arr)))):
        raise ValueError(f"action must be an integer index into {ACTIONS}, got {action!r}")
    arr = arr.reshape(n).astype(np.int64)
    bad = (arr < 0) | (arr >= len(ACTIONS))
    if bad.any():
        raise ValueError(f"action {arr[bad][0]} is outside Discrete({len(ACTIONS)}): valid actions are 0..6 = {ACTIONS}")
    return arr


def robot_info(state: RobotState, out: dict[str, np.ndarray] | None, p: Params) -> dict[str, np.ndarray]:
    """The ``info`` arrays of N robots, after a step (``out`` from ``step_robots``) or a reset (None)."""
    st = state.stimuli(p) if out is None else out["stimuli"]
    v = out["mood_value"] if out is not None else mood_value(state.drives, st[:, 2], state.emotion, p.mood_weights,
                                                                p.cfg.mood_mu, p.cfg.mood_epsilon)
    info = {
        "drives": state.drives.copy(),
        "stimuli": st,
        "temperature": state.temperature.copy(),
        "mood_value": v,
        "mood_positive": is_positive(v, p.cfg.mood_eta),
        "secure": is_secure(state.drives) if out is None else out["secure"],
    }
    if out is not None:
        info["reward_internal"] = out["reward_internal"]
        info["reward_external"] = out["reward_external"]
    return info


def render_drives(drives: np.ndarray, mood: float) -> np.ndarray:
    """(240, W, 3) uint8: the six drives (0..1, red above the insecure 0.9) and, last, the mood value (-1..1 as 0..1)."""
    values = np.append(np.asarray(drives, dtype=float), (float(mood) + 1) / 2)
    colours = np.array([[200, 40, 40] if d >= 0.9 else [60, 110, 200] for d in drives] + [[60, 170, 60]])
    return bar_chart(values, threshold=0.9, colours=colours)


class HomeostaticEnv(gym.Env):
    """One homeostatic social robot. ``config`` is a :class:`HomeostaticConfig`, a mapping, or None."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, config: HomeostaticConfig | dict | None = None, render_mode: str | None = None, **overrides: Any):
        self.render_mode = check_render_mode(render_mode, "HomeostaticEnv")
        self._over: bool | None = None  # None: not reset yet
        self.config = make_config(config, **overrides)
        self.params = Params.from_config(self.config)
        self.observation_space = OBSERVATION_SPACE
        self.action_space = ACTION_SPACE
        self._state = RobotState.empty(1)
        self._state.key[:] = seed_to_key(int(np.random.SeedSequence().entropy % (1 << 63)))

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            seed = check_seed(seed, "HomeostaticEnv")
        super().reset(seed=seed)
        self._over = False
        if seed is not None:
            self._state.key[:] = seed_to_key(seed)
            self._state.counter[:] = 0
        reset_robots(self._state, np.ones(1, bool), self.params)
        info = {k: v[0] for k, v in robot_info(self._state, None, self.params).items()}
        return observation(self._state, self.params)[0], info

    def step(self, action):
        check_step(self._over, "HomeostaticEnv")
        a = validate_actions(action, 1)
        out = step_robots(self._state, a, self.params)
        info = {k: v[0] for k, v in robot_info(self._state, out, self.params).items()}
        self._over = bool(out["truncated"][0])
        return out["obs"][0], float(out["reward"][0]), False, self._over, info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        info = robot_info(self._state, None, self.params)
        return render_drives(info["drives"][0], info["mood_value"][0])


class HomeostaticVectorEnv(VectorEnv):
    """N robots stepped together (numpy), auto-resetting in the same step (``AutoresetMode.SAME_STEP``).

    On the step that truncates robot i, the returned observation is its new episode's first one and
    ``info["final_obs"][i]`` (with mask ``info["_final_obs"]``) the last one of the finished episode.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10, "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_envs: int = 1, config: HomeostaticConfig | dict | None = None, render_mode: str | None = None,
                 max_episode_steps: int | None = None, **overrides: Any):
        self.render_mode = check_render_mode(render_mode, "HomeostaticVectorEnv")
        if int(num_envs) < 1:
            raise ValueError(f"num_envs must be >= 1, got {num_envs}")
        self.num_envs = int(num_envs)
        self.config = make_config(config, **overrides)
        if max_episode_steps is not None:  # the registration's TimeLimit (gymnasium.make_vec passes it): the shorter wins
            self.config = replace(self.config, episode_steps=min(self.config.episode_steps, int(max_episode_steps)))
        self.params = Params.from_config(self.config)
        self.single_observation_space = OBSERVATION_SPACE
        self.single_action_space = ACTION_SPACE
        self.observation_space = batch_space(OBSERVATION_SPACE, self.num_envs)
        self.action_space = batch_space(ACTION_SPACE, self.num_envs)
        self.state = RobotState.empty(self.num_envs)
        base = int(np.random.SeedSequence().entropy % (1 << 62))
        self.state.key[:] = seed_to_key(np.arange(self.num_envs) + base)

    def reset(self, *, seed: int | list[int] | None = None, options: dict | None = None):
        if seed is not None:
            if not np.isscalar(seed) and np.shape(seed) != (self.num_envs,):
                raise ValueError(f"seed must be an int or {self.num_envs} ints, got {seed!r}")
            check_seed(seed if np.isscalar(seed) else list(seed), "HomeostaticVectorEnv", self.num_envs)
            seeds = np.arange(self.num_envs) + int(seed) if np.isscalar(seed) else np.asarray(seed)
            self.state.key[:] = seed_to_key(seeds)
            self.state.counter[:] = 0
        reset_robots(self.state, np.ones(self.num_envs, bool), self.params)
        return observation(self.state, self.params), with_masks(robot_info(self.state, None, self.params), self.num_envs)

    def step(self, actions):
        a = validate_actions(actions, self.num_envs)
        out = step_robots(self.state, a, self.params)
        info = robot_info(self.state, out, self.params)
        obs, truncated = out["obs"], out["truncated"]
        if truncated.any():
            info["final_obs"], info["_final_obs"] = obs.copy(), truncated.copy()
            reset_robots(self.state, truncated, self.params)
            obs = np.where(truncated[:, None], observation(self.state, self.params), obs)
        return obs, out["reward"], np.zeros(self.num_envs, bool), truncated, with_masks(info, self.num_envs)

    def render(self):
        """A tuple of each robot's drive bars (as ``SyncVectorEnv.render``), None without a render mode."""
        if self.render_mode != "rgb_array":
            return None
        info = robot_info(self.state, None, self.params)
        return tuple(render_drives(d, v) for d, v in zip(info["drives"], info["mood_value"]))
