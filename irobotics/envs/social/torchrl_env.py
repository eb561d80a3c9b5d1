"""N social robots as a torchrl ``EnvBase`` (batch size ``[num_envs]``), for the Dueling DQN trainer: the same
keys as :class:`~irobotics.envs.homeostatic.torchrl_env.HomeostaticTorchEnv` with an 11-dim observation;
numerically the same robots as :class:`~irobotics.envs.social.env.SocialRobotVectorEnv` (no text kept)."""

from __future__ import annotations

import numpy as np
import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.envs import EnvBase

from irobotics.envs.homeostatic.env import validate_actions
from irobotics.envs.homeostatic.torchrl_env import robot_specs
from irobotics.envs.social.config import SocialRobotConfig
from irobotics.envs.social.env import ACTION_SPACE, OBS_DIM, SocialCore, make_config
from irobotics.envs.social.models import ModelCache, SocialModels


class SocialTorchEnv(EnvBase):
    def __init__(self, num_envs: int = 1, config: SocialRobotConfig | dict | None = None, models: SocialModels | None = None,
                 cache: ModelCache | None = None, utterances: list[str] | None = None):
        super().__init__(batch_size=torch.Size([int(num_envs)]), device="cpu")
        self.config = make_config(config)
        self.num_envs = int(num_envs)
        self.core = SocialCore(self.num_envs, self.config, models, cache, utterances)
        n = self.batch_size
        self.observation_spec, self.action_spec, self.reward_spec, self.done_spec = robot_specs(n, OBS_DIM, ACTION_SPACE.n)

    @property
    def state(self):
        return self.core.state

    def _set_seed(self, seed: int | None):
        if seed is not None:
            self.core.set_seeds(np.arange(self.num_envs) + int(seed))
        return seed

    def _td(self, obs, secure, mood, truncated) -> TensorDict:
        trunc = torch.from_numpy(np.asarray(truncated)).reshape(-1, 1)
        return TensorDict(observation=torch.from_numpy(obs), secure=torch.from_numpy(np.asarray(secure)).reshape(-1, 1),
                          mood_value=torch.from_numpy(np.asarray(mood, np.float32)).reshape(-1, 1), done=trunc.clone(),
                          terminated=torch.zeros_like(trunc), truncated=trunc, batch_size=self.batch_size)

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        mask = np.ones(self.num_envs, bool)
        if tensordict is not None and "_reset" in tensordict.keys():
            mask = tensordict.get("_reset").reshape(-1).cpu().numpy().astype(bool)
        self.core.reset(mask)
        info = self.core.info(None)
        return self._td(self.core.observation(), info["secure"], info["mood_value"], np.zeros(self.num_envs, bool))

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        action = validate_actions(tensordict.get("action").cpu().numpy(), self.num_envs)
        out, _ = self.core.step(action, want_text=False)
        td = self._td(out["obs"], out["secure"], out["mood_value"], out["truncated"])
        td.set("reward", torch.from_numpy(out["reward"].astype(np.float32)).reshape(-1, 1))
        return td
