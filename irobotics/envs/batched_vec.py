"""One stable-baselines3 ``VecEnv`` for the simulators that step N robots in one process: the omni robot's closed
loop (``irobotics/envs/omni/envs.py:make_vec_env``) and the RA605 arms' batch (``irobotics/envs/arm/batch.py:make_vec_env``).

Every robot of such a batch ends its episode on the same step (a fixed length), so the episode returns, SB3's
``episode`` / ``terminal_observation`` infos, the auto-reset and SB3's attribute calls are the same for all of them
and live here. A subclass gives :meth:`BatchedVecEnv.reset_batch` and :meth:`BatchedVecEnv.step_batch` and sets
``steps_per_episode``. Imported only by those factories (SB3 is imported with this module).
"""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from irobotics.envs.conventions import check_seed


class BatchedVecEnv(VecEnv):
    """N robots in one batch; actions are clipped to [-1, 1]; ``rng`` (``default_rng(seed)``) draws the conditions."""

    steps_per_episode: int

    def __init__(self, num_envs: int, observation_space, action_space, seed: int):
        self.render_mode = None
        super().__init__(num_envs, observation_space, action_space)
        self.rng = np.random.default_rng(seed)
        self._actions: np.ndarray | None = None
        self._returns = np.zeros(num_envs)

    def reset_batch(self) -> np.ndarray:
        """Start a new episode for every robot; the (N, obs) observations."""
        raise NotImplementedError

    def step_batch(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, bool]:
        """One step of every robot: (observations, rewards, whether the episode ended)."""
        raise NotImplementedError

    def reset(self):
        self._returns[:] = 0.0
        return self.reset_batch()

    def step_async(self, actions):
        self._actions = np.clip(np.asarray(actions, dtype=float), -1.0, 1.0)

    def step_wait(self):
        obs, rew, done = self.step_batch(self._actions)
        self._returns += rew
        infos = [{} for _ in range(self.num_envs)]
        if done:
            for i in range(self.num_envs):
                infos[i] = {"terminal_observation": obs[i], "TimeLimit.truncated": True,
                            "episode": {"r": float(self._returns[i]), "l": self.steps_per_episode}}
            obs = self.reset()
        return obs, rew.astype(np.float32), np.full(self.num_envs, done), infos

    def close(self):
        pass

    def seed(self, seed=None):
        if seed is not None:
            check_seed(seed, type(self).__name__)
            self.rng = np.random.default_rng(seed)
        return [seed] * self.num_envs

    def get_attr(self, attr_name, indices=None):
        return [getattr(self, attr_name)] * len(self._indices(indices))

    def set_attr(self, attr_name, value, indices=None):
        setattr(self, attr_name, value)

    def env_method(self, method_name, *args, indices=None, **kwargs):
        return [getattr(self, method_name)(*args, **kwargs)] * len(self._indices(indices))

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False] * len(self._indices(indices))

    def _indices(self, indices):
        if indices is None:
            return range(self.num_envs)
        return [indices] if isinstance(indices, int) else indices
