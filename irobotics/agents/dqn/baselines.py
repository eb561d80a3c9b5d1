"""Baselines for the homeostatic robot: greedy dominant motivation, random, and SB3's DQN.

Greedy (Lin et al. 2012 / Yang et al. 2014 as described by Wu et al.): the dominant motivation is
the one that exceeds the upper bound of its desired range the most; act on it, otherwise stand by.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from irobotics.checkpoint import Checkpoint
from irobotics.envs.homeostatic.config import ACTION_TARGET, STAND_BY, HomeostaticConfig

# motivation index -> the action that serves it
ACTION_FOR_MOTIVATION = np.array([ACTION_TARGET.index(i) for i in range(6)])


class GreedyPolicy:
    """Act on the motivation that exceeds its desired upper bound the most; stand by otherwise."""

    def __init__(self, config: HomeostaticConfig):
        self.upper = np.asarray(config.desired_upper, dtype=np.float32)

    def act(self, obs: Any):
        o = np.asarray(obs, dtype=np.float32)
        excess = o[..., :6] - self.upper
        a = np.where(excess.max(-1) > 0, ACTION_FOR_MOTIVATION[excess.argmax(-1)], STAND_BY)
        return int(a) if a.ndim == 0 else a.astype(np.int64)


class RandomPolicy:
    """Uniformly random actions from a seeded generator."""

    def __init__(self, seed: int = 0, n_actions: int = 7):
        self.rng = np.random.default_rng(seed)
        self.n_actions = n_actions

    def act(self, obs: Any):
        o = np.asarray(obs)
        if o.ndim == 1:
            return int(self.rng.integers(self.n_actions))
        return self.rng.integers(self.n_actions, size=o.shape[0]).astype(np.int64)


class SB3DQNPolicy:
    """An SB3 DQN Q-network rebuilt from safetensors weights (no SB3 zip, so nothing is unpickled)."""

    def __init__(self, q_net, config: dict | None = None, meta: dict | None = None):
        self.q_net = q_net.eval()
        self.config = config or {}
        self.meta = meta or {}

    @staticmethod
    def build_q_net(net_arch: list[int]):
        import torch
        from stable_baselines3.dqn.policies import DQNPolicy

        from irobotics.envs.homeostatic.env import ACTION_SPACE, OBSERVATION_SPACE

        policy = DQNPolicy(OBSERVATION_SPACE, ACTION_SPACE, lr_schedule=lambda _: 0.0, net_arch=list(net_arch))
        return policy.q_net.to(torch.device("cpu"))

    def act(self, obs: Any):
        import torch

        from irobotics.agents.dqn.policy import OBS_DIM, as_batch

        x, single = as_batch(obs, OBS_DIM)
        with torch.no_grad():
            a = self.q_net(x).argmax(-1).numpy().astype(np.int64)
        return int(a[0]) if single else a

    @staticmethod
    def q_net_shapes(net_arch: list[int]) -> dict[str, tuple[int, ...]]:
        """The state dict shapes of :meth:`build_q_net` (``q_net.0``, ``q_net.2``...: Linear layers between ReLUs)."""
        from irobotics.agents.dqn.policy import N_ACTIONS, OBS_DIM

        dims = [OBS_DIM, *net_arch, N_ACTIONS]
        out: dict[str, tuple[int, ...]] = {}
        for i, (a, b) in enumerate(zip(dims, dims[1:])):
            out[f"q_net.{2 * i}.weight"], out[f"q_net.{2 * i}.bias"] = (b, a), (b,)
        return out

    @classmethod
    def from_checkpoint(cls, ckpt: Checkpoint) -> "SB3DQNPolicy":
        from irobotics.agents.loading import check_shapes, config_widths

        net_arch = config_widths(ckpt, "net_arch", many=True)
        check_shapes(ckpt, cls.q_net_shapes(net_arch), f"config.yaml (agent.net_arch={net_arch})")
        q_net = cls.build_q_net(net_arch)
        q_net.load_state_dict(ckpt.tensors, strict=True)
        return cls(q_net, ckpt.config, ckpt.meta)


def _monitored_env(env_config: HomeostaticConfig, seed: int):
    from stable_baselines3.common.monitor import Monitor

    from irobotics.envs.homeostatic.env import HomeostaticEnv

    env = Monitor(HomeostaticEnv(env_config))
    env.reset(seed=seed)
    return env


def make_sb3_dqn(env_config: HomeostaticConfig, agent, seed: int, env=None, device: str = "cpu"):
    """A fresh SB3 DQN of ``agent``'s settings on the single-robot env (``env``: a Monitor-wrapped one, else new)."""
    from stable_baselines3 import DQN

    return DQN(
        "MlpPolicy", env if env is not None else _monitored_env(env_config, seed), learning_rate=agent.lr,
        buffer_size=agent.buffer_size, learning_starts=agent.learning_starts, batch_size=agent.batch_size, gamma=agent.gamma,
        train_freq=agent.train_freq, gradient_steps=agent.gradient_steps, target_update_interval=agent.target_update_interval,
        exploration_fraction=agent.exploration_fraction, exploration_final_eps=agent.exploration_final_eps,
        policy_kwargs={"net_arch": list(agent.net_arch)}, seed=seed, verbose=0, device=device,
    )


def train_sb3_dqn(env_config: HomeostaticConfig, agent, seed: int, progress: bool = True, tb_dir: str | None = None,
                  state_dir=None, device: str = "cpu", log_every: int = 1000):
    """Train SB3's DQN on the single-robot env; return ``(SB3DQNPolicy, episode rewards)``. With a
    ``state_dir`` the run snapshots every ``agent.save_every`` steps and resumes from there
    (:func:`irobotics.agents.common.sb3.learn_resumable`, nothing unpickled). SB3's scalars go to TensorBoard in
    ``tb_dir`` every ``log_every`` steps; the model trains on ``device``."""
    from irobotics.agents.common.sb3 import learn_resumable, progress_callback

    env = _monitored_env(env_config, seed)
    earlier: list[float] = []  # episode rewards of the runs before a resume

    def rewards() -> list[float]:
        return earlier + [float(r) for r in env.get_episode_rewards()]

    model, _ = learn_resumable(lambda: make_sb3_dqn(env_config, agent, seed, env, device), agent.total_timesteps, state_dir,
                               callback=progress_callback(agent.total_timesteps, "sb3_dqn", progress, log_every=log_every),
                               save_every=agent.save_every, extra_state=lambda: {"episode_rewards": rewards()},
                               on_resume=lambda extra: earlier.extend(extra.get("episode_rewards", [])),
                               tb_dir=str(tb_dir) + "/sb3_dqn" if tb_dir else None)
    return SB3DQNPolicy(model.q_net.to("cpu")), rewards()
