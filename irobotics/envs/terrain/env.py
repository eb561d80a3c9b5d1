"""``irobotics/TerrainPatrol-v0``: a mobile robot drives forward over a randomized course and reacts to
the laser-line pattern of the terrain ahead (Hwang and Hwang 2019, Section IV; patterns from
:mod:`irobotics.datasets.laser_patterns`).

* Observation: the 19x19 binary laser pattern of the segment ahead, ``Box(0, 1, (19, 19), float32)``.
* Actions (``Discrete(4)``): 0 continue, 1 slow down, 2 stop, 3 turn.
* The right response (:data:`RESPONSE`): clear -> continue, stairs -> slow down, obstacle -> stop,
  corner -> turn. Reward +1 for the right response, -1 for a wrong but safe one, and ``crash_penalty``
  (-5) with termination for driving on (continue) into an obstacle or a corner's wall.
* Episodes are truncated after ``course_length`` segments. ``info``: ``terrain`` (the segment the action
  answered), ``correct``, ``crash`` and ``terrain_ahead`` (the class of the new observation).
* An action must be an integer (a Python or numpy integer, or a 0-d integer array): ``1.7`` or ``True`` is a
  ``ValueError``, not rounded. Seeds, ``step()`` after the end, rendering: :mod:`irobotics.envs.conventions`.

:class:`ResponsePolicy` is the default policy: the FSS-CNN classifier plus the fixed response table.
:class:`ClassProbabilities` replaces the observation by the classifier's class probabilities (4,),
for an SB3 or torchrl agent to learn on top of them.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from irobotics.datasets.laser_patterns import CLASSES, SIZE, Deformation, random_scene, render
from irobotics.envs.conventions import check_render_mode, check_seed, check_step

ACTIONS = ("continue", "slow_down", "stop", "turn")
RESPONSE = {"corner": 3, "stairs": 1, "clear": 0, "obstacle": 2}


class TerrainPatrolEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, course_length: int = 50, clear_share: float = 0.4, crash_penalty: float = -5.0,
                 deformation: Deformation | None = None, render_mode: str | None = None):
        if course_length < 1:
            raise ValueError(f"course_length must be >= 1, got {course_length}")
        if not (0.0 <= clear_share <= 1.0):
            raise ValueError(f"clear_share must be in [0, 1], got {clear_share}")
        check_render_mode(render_mode, "TerrainPatrolEnv")
        self.course_length, self.clear_share, self.crash_penalty = int(course_length), float(clear_share), float(crash_penalty)
        self.deformation = deformation or Deformation()
        self.render_mode = render_mode
        self.observation_space = spaces.Box(0.0, 1.0, shape=(SIZE, SIZE), dtype=np.float32)
        self.action_space = spaces.Discrete(len(ACTIONS))
        self._kind = 2
        self._pattern = np.zeros((SIZE, SIZE), bool)
        self._t = 0
        self._over: bool | None = None  # None: not reset yet

    def _next_segment(self) -> None:
        rng = self.np_random
        if rng.random() < self.clear_share:
            kind = CLASSES.index("clear")
        else:
            kind = int(rng.choice([0, 1, 3]))
        d = self.deformation
        self._kind = kind
        self._pattern = render(random_scene(kind, rng), rng, shift=tuple(rng.integers(-d.max_shift, d.max_shift + 1, 2)),
                               scale=rng.uniform(*d.scale), drop=d.drop, spurious=int(rng.integers(0, d.spurious + 1)))

    def _obs(self) -> np.ndarray:
        return self._pattern.astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            seed = check_seed(seed, "TerrainPatrolEnv")
        super().reset(seed=seed)
        self._t, self._over = 0, False
        self._next_segment()
        return self._obs(), {"terrain_ahead": CLASSES[self._kind]}

    def step(self, action: Any):
        check_step(self._over, "TerrainPatrolEnv")
        integer = isinstance(action, (int, np.integer)) or (isinstance(action, np.ndarray) and action.shape == ()
                                                            and np.issubdtype(action.dtype, np.integer))
        if isinstance(action, (bool, np.bool_)) or not integer or not self.action_space.contains(int(action)):
            raise ValueError(f"action must be an integer in 0..{len(ACTIONS) - 1} = {ACTIONS}, got {action!r}")
        a = int(action)
        terrain = CLASSES[self._kind]
        right = RESPONSE[terrain]
        crash = a == 0 and terrain in ("obstacle", "corner")
        reward = 1.0 if a == right else (self.crash_penalty if crash else -1.0)
        self._t += 1
        info = {"terrain": terrain, "correct": a == right, "crash": crash}
        truncated = self._t >= self.course_length and not crash
        if not crash:
            self._next_segment()
        info["terrain_ahead"] = CLASSES[self._kind]
        self._over = bool(crash or truncated)
        return self._obs(), float(reward), bool(crash), bool(truncated), info

    def render(self):
        if self.render_mode == "rgb_array":
            img = (1 - self._pattern.astype(np.uint8)) * 255
            return np.repeat(np.kron(img, np.ones((8, 8), np.uint8))[..., None], 3, axis=2)
        return None


class ResponsePolicy:
    """The default policy: classify the pattern, answer with the fixed response table."""

    def __init__(self, classifier):
        self.classifier = classifier

    def act(self, obs: np.ndarray) -> int | np.ndarray:
        obs = np.asarray(obs)
        labels = self.classifier.predict(np.round(obs).astype(bool))
        table = np.array([RESPONSE[c] for c in CLASSES])
        labels = np.where(np.asarray(labels) < 0, CLASSES.index("clear"), labels)
        out = table[labels]
        return int(out) if np.ndim(out) == 0 else out


class ClassProbabilities(gym.ObservationWrapper):
    """Observation -> the classifier's C3-based class probabilities (4,), for a learning agent on top."""

    def __init__(self, env: gym.Env, classifier):
        super().__init__(env)
        self.classifier = classifier
        self.observation_space = spaces.Box(0.0, 1.0, shape=(len(CLASSES),), dtype=np.float32)

    def observation(self, observation):
        return self.classifier.predict_proba(np.round(observation).astype(bool)[None])[0].astype(np.float32)
