"""The batched homeostatic robot as a torchrl ``EnvBase`` (batch size ``[num_envs]``).

Keys: ``observation`` (N, 9) float32, ``action`` (N,) int64 (categorical), ``reward`` (N, 1),
``done`` / ``terminated`` / ``truncated`` (N, 1); ``secure`` (N, 1) and ``mood_value`` (N, 1) ride
along in every step. Resets honour torchrl's ``_reset`` mask, so ``step_and_maybe_reset`` works.
"""

from __future__ import annotations

import numpy as np
import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from irobotics.envs.homeostatic.config import ACTIONS, HomeostaticConfig
from irobotics.envs.homeostatic.drives import Params, RobotState, observation, reset_robots, step_robots
from irobotics.envs.homeostatic.env import make_config, robot_info, validate_actions
from irobotics.rng import seed_to_key


def robot_specs(n: torch.Size, obs_dim: int, n_actions: int) -> tuple[Composite, Categorical, Unbounded, Composite]:
    """The specs the robot environments share (batch ``n``): observation (``obs_dim`` in [0, 1]), the secure flag
    and the mood value; a discrete action of ``n_actions``; the reward; done, terminated, truncated."""
    flag = {"shape": (*n, 1), "dtype": torch.bool}
    observation = Composite(observation=Bounded(0.0, 1.0, shape=(*n, obs_dim), dtype=torch.float32), secure=Categorical(2, **flag),
                            mood_value=Unbounded(shape=(*n, 1), dtype=torch.float32), shape=n)
    done = Composite(done=Categorical(2, **flag), terminated=Categorical(2, **flag), truncated=Categorical(2, **flag), shape=n)
    return observation, Categorical(n_actions, shape=n, dtype=torch.int64), Unbounded(shape=(*n, 1), dtype=torch.float32), done

class HomeostaticTorchEnv(EnvBase):
    """N homeostatic robots for torchrl; numerically the same robots as :class:`HomeostaticVectorEnv`."""

    def __init__(self, num_envs: int = 1, config: HomeostaticConfig | dict | None = None, **overrides):
        super().__init__(batch_size=torch.Size([int(num_envs)]), device="cpu")
        self.config = make_config(config, **overrides)
        self.params = Params.from_config(self.config)
        self.num_envs = int(num_envs)
        self.state = RobotState.empty(self.num_envs)
        n = self.batch_size
        self.observation_spec, self.action_spec, self.reward_spec, self.done_spec = robot_specs(n, 9, len(ACTIONS))
        self._set_seed(int(np.random.SeedSequence().entropy % (1 << 62)))

    def _set_seed(self, seed: int | None):
        if seed is not None:
            self.state.key[:] = seed_to_key(np.arange(self.num_envs) + int(seed))
            self.state.counter[:] = 0
        return seed

    def _td(self, obs: np.ndarray, secure: np.ndarray, mood: np.ndarray, truncated: np.ndarray) -> TensorDict:
        trunc = torch.from_numpy(truncated).reshape(-1, 1)
        return TensorDict(
            observation=torch.from_numpy(obs),
            secure=torch.from_numpy(secure).reshape(-1, 1),
            mood_value=torch.from_numpy(mood.astype(np.float32)).reshape(-1, 1),
            done=trunc.clone(),
            terminated=torch.zeros_like(trunc),
            truncated=trunc,
            batch_size=self.batch_size,
        )

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        mask = np.ones(self.num_envs, bool)
        if tensordict is not None and "_reset" in tensordict.keys():
            mask = tensordict.get("_reset").reshape(-1).cpu().numpy().astype(bool)
        reset_robots(self.state, mask, self.params)
        info = robot_info(self.state, None, self.params)
        none = np.zeros(self.num_envs, bool)
        return self._td(observation(self.state, self.params), info["secure"], info["mood_value"], none)

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        action = validate_actions(tensordict.get("action").cpu().numpy(), self.num_envs)
        out = step_robots(self.state, action, self.params)
        td = self._td(out["obs"], out["secure"], out["mood_value"], out["truncated"])
        td.set("reward", torch.from_numpy(out["reward"].astype(np.float32)).reshape(-1, 1))
        return td
