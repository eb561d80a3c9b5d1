"""The Dueling double DQN of the homeostatic robot (Wu et al. 2019, Section III-B) trained in
``irobotics/SocialRobot-v0`` (11-dim observation: the homeostatic nine, the user's emotion, the mood).

* :class:`SocialDQNTrainer`: the homeostatic trainer (:class:`~irobotics.agents.dqn.train.DuelingDQNTrainer`:
  torchrl network, replay buffer, double-DQN loss, soft target updates, dev-seed model selection, resumable
  state) on the batched social env in fast (cached) mode. With ``init_from`` the network starts from the policy
  trained in ``Homeostatic-v0``: its weights on the nine shared inputs are copied, those on the two new inputs
  start at zero, so training starts from the transferred policy.
* :class:`SocialDQNPolicy`: the greedy policy of a ``social_robot_ddqn`` checkpoint.
* :class:`TransferredPolicy`: a ``Homeostatic-v0`` policy run as is in the social env (it sees the first nine inputs).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from irobotics.agents.dqn.config import DuelingDQNConfig
from irobotics.agents.dqn.policy import DuelingDQNPolicy, as_batch, build_network
from irobotics.agents.dqn.train import DuelingDQNTrainer, TrainResult
from irobotics.checkpoint import Checkpoint
from irobotics.envs.social.config import SocialRobotConfig
from irobotics.envs.social.env import OBS_DIM
from irobotics.envs.social.models import ModelCache
from irobotics.envs.social.rollout import social_rollout
from irobotics.envs.social.torchrl_env import SocialTorchEnv
from irobotics.errors import CheckpointError

KIND = "social_robot_ddqn"
HOMEOSTATIC_OBS = 9


class SocialDQNPolicy(DuelingDQNPolicy):
    """Greedy policy of a Dueling DQN over the social robot's 11-dim observation."""

    obs_dim = OBS_DIM

    @torch.no_grad()
    def q_values(self, obs: Any) -> np.ndarray:
        x, single = as_batch(obs, self.obs_dim)
        q = self.network(x.to(next(self.network.parameters()).device)).cpu().numpy()
        return q[0] if single else q

    @classmethod
    def from_checkpoint(cls, ckpt: Checkpoint) -> "SocialDQNPolicy":
        agent = ckpt.config.get("agent") or {}
        if "hidden" not in agent or "head_hidden" not in agent:
            raise CheckpointError(f"{ckpt.path}/config.yaml lacks agent.hidden / agent.head_hidden")
        net = build_network(list(agent["hidden"]), int(agent["head_hidden"]), obs_dim=OBS_DIM)
        net.load_state_dict(ckpt.tensors, strict=True)
        return cls(net, ckpt.config, ckpt.meta)


class TransferredPolicy:
    """A ``Homeostatic-v0`` policy (``act`` over 9 inputs) acting in the social env on the first nine inputs."""

    def __init__(self, policy):
        self.policy = policy

    def act(self, obs: Any):
        return self.policy.act(np.asarray(obs, dtype=np.float32)[..., :HOMEOSTATIC_OBS])


def widen_homeostatic(state: dict[str, torch.Tensor], network: torch.nn.Module) -> dict[str, torch.Tensor]:
    """A homeostatic network's weights for the 11-input network: the first layer's two extra columns are zero."""
    target = network.state_dict()
    out = {}
    for k, v in target.items():
        src = state[k]
        if src.shape == v.shape:
            out[k] = src.clone()
        elif src.ndim == 2 and src.shape[0] == v.shape[0] and src.shape[1] == HOMEOSTATIC_OBS and v.shape[1] == OBS_DIM:
            w = torch.zeros_like(v)
            w[:, :HOMEOSTATIC_OBS] = src
            out[k] = w
        else:
            raise CheckpointError(f"init_from: weight {k} has shape {tuple(src.shape)}, the social network needs {tuple(v.shape)}")
    return out


class SocialDQNTrainer(DuelingDQNTrainer):
    def __init__(self, env_cfg: SocialRobotConfig, cfg: DuelingDQNConfig, seed: int, cache: ModelCache, utterances: list[str],
                 init_from: dict[str, torch.Tensor] | None = None, dev_cache: ModelCache | None = None, dev_utterances: list[str] | None = None,
                 device: str = "cpu"):
        self.cache, self.utterances, self.init_from = cache, utterances, init_from
        self.dev_cache = dev_cache or cache
        self.dev_utterances = dev_utterances or utterances
        super().__init__(env_cfg, cfg, seed, device)

    def make_env(self):
        return SocialTorchEnv(self.cfg.num_envs, self.env_cfg, cache=self.cache, utterances=self.utterances)

    def make_network(self) -> torch.nn.Module:
        network = build_network(self.cfg.hidden, self.cfg.head_hidden, obs_dim=OBS_DIM)
        if self.init_from is not None:
            network.load_state_dict(widen_homeostatic(self.init_from, network))
        return network

    def dev_rollout(self, seeds: list[int]) -> dict:
        return social_rollout(SocialDQNPolicy(self.network).act, self.env_cfg, seeds, cache=self.dev_cache, utterances=self.dev_utterances,
                              trace_episode=None, text=False)

    def finish(self) -> TrainResult:
        net = build_network(self.cfg.hidden, self.cfg.head_hidden, obs_dim=OBS_DIM)
        net.load_state_dict(self.best_state if self.best_state is not None else {k: v.cpu() for k, v in self.network.state_dict().items()})
        self.result.policy = SocialDQNPolicy(net)
        self.result.frames = self.frames
        return self.result

    def state_dict(self) -> dict:
        st = super().state_dict()
        core = self.env.core
        st["social"] = {"scene": torch.from_numpy(core.scene.copy()), "n_asked": torch.from_numpy(core.n_asked.copy()),
                        "asked": [[str(q) for q in core.asked[i, :core.n_asked[i]]] for i in range(core.n)]}
        return st

    def load_state_dict(self, st: dict) -> None:
        super().load_state_dict(st)
        core = self.env.core
        core.scene[:] = st["social"]["scene"].numpy()
        core.n_asked[:] = st["social"]["n_asked"].numpy()
        core.asked[:] = None
        for i, qs in enumerate(st["social"]["asked"]):
            for j, q in enumerate(qs):
                core.asked[i, j] = q
