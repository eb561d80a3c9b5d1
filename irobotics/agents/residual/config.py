"""Hyper-parameters of the SB3 SAC residual (and of the RL-alone policy trained with the same budget)."""

from __future__ import annotations

from dataclasses import dataclass, field

from irobotics.agents.dqn.config import ACTIVATION_COPIES, TRAINED_COPIES, mlp_params
from irobotics.errors import check, check_memory

# What a run of this agent holds in memory, estimated before anything is built (the bounds that follow from the
# machine, irobotics.errors.check_memory, as for the DQN agents). For the smallest of the robots it drives: the arm's
# 20 observations (the omni robot has 22 or 25) and 3 actions; a lower bound for the others.
OBS_DIM, ACT_DIM = 20, 3
SAC_TRANSITION_BYTES = 8 * OBS_DIM + 4 * ACT_DIM + 12  # SB3's ReplayBuffer: 2 float32 observations, float32 actions, reward, done, timeout (184 B)
ENV_BYTES = 1024  # one robot of the batched env (about 1.3 kB measured for the omni robot after a step; an arm, with its own MjModel / MjData, more)


@dataclass
class SACResidualConfig:
    name: str = "sac_residual"
    total_timesteps: int = 160_000  # transitions over all robots, per policy (residual and rl_only alike)
    num_envs: int = 32  # robots stepped as one numpy batch
    lr: float = 3e-4
    buffer_size: int = 300_000
    learning_starts: int = 10_000
    batch_size: int = 256
    gamma: float = 0.98
    tau: float = 0.01
    train_freq: int = 1  # vector steps between updates
    gradient_steps: int = 4  # updates per vector step
    ent_coef: str = "auto"
    target_entropy: float = -3.0
    net_arch: list[int] = field(default_factory=lambda: [128, 128])
    train_rl_only: bool = True  # also train the RL policy alone (env.base=none) with the same budget
    time_limit_min: float = 14.0  # wall-clock cap per policy (minutes); training stops early if reached
    save_every: int = 40_000  # transitions between resumable snapshots (model + replay buffer) in train_state/
    # omni: non-empty = the residual is an ensemble of len(...) SAC members (same seed), member k trained with
    # env.reward_relative = ensemble_reward_relative[k] and ensemble_timesteps[k] transitions; its action is the mean
    # of the members' (irobotics/agents/residual/policy.py); empty = one policy of total_timesteps
    ensemble_reward_relative: list[float] = field(default_factory=list)
    ensemble_timesteps: list[int] = field(default_factory=list)

    def __post_init__(self) -> None:
        for k in ("total_timesteps", "num_envs", "buffer_size", "batch_size", "train_freq", "gradient_steps"):
            check(getattr(self, k) >= 1, f"agent.{k}", f"must be >= 1, got {getattr(self, k)}")
        check(self.learning_starts >= 0, "agent.learning_starts", f"must be >= 0, got {self.learning_starts}")
        check(self.lr > 0, "agent.lr", f"must be > 0, got {self.lr}")
        check(0 < self.gamma < 1, "agent.gamma", f"must be in (0, 1), got {self.gamma}")
        check(0 < self.tau <= 1, "agent.tau", f"must be in (0, 1], got {self.tau}")
        check(self.ent_coef == "auto" or self.ent_coef.startswith("auto_") or _is_float(self.ent_coef), "agent.ent_coef",
              f"must be auto, auto_<init> or a number, got {self.ent_coef!r}")
        check(len(self.net_arch) >= 1 and all(h >= 1 for h in self.net_arch), "agent.net_arch", f"needs positive widths, got {self.net_arch}")
        check(self.time_limit_min > 0, "agent.time_limit_min", f"must be > 0, got {self.time_limit_min}")
        check(self.save_every >= 1, "agent.save_every", f"must be >= 1, got {self.save_every}")
        check(len(self.ensemble_timesteps) == len(self.ensemble_reward_relative), "agent.ensemble_timesteps",
              f"needs one entry per member of agent.ensemble_reward_relative ({len(self.ensemble_reward_relative)}), "
              f"got {len(self.ensemble_timesteps)}")
        check(all(t >= 1 for t in self.ensemble_timesteps), "agent.ensemble_timesteps", f"must be >= 1, got {self.ensemble_timesteps}")
        check(all(r >= 0 for r in self.ensemble_reward_relative), "agent.ensemble_reward_relative",
              f"must be >= 0 (0: the absolute reward), got {self.ensemble_reward_relative}")
        # one policy trains at a time (ensemble members and rl_only one after another): one buffer, one set of networks
        actor = mlp_params([OBS_DIM, *self.net_arch]) + 2 * (self.net_arch[-1] + 1) * ACT_DIM  # mean and log std heads
        critic = 2 * mlp_params([OBS_DIM + ACT_DIM, *self.net_arch, 1])  # the twin Q-networks
        units = 3 * sum(self.net_arch)  # the actor's and both critics' hidden units per sample
        check_memory({
            "agent.buffer_size": (self.buffer_size * SAC_TRANSITION_BYTES, f"the replay buffer, {SAC_TRANSITION_BYTES} B a transition"),
            "agent.num_envs": (self.num_envs * ENV_BYTES, f"{self.num_envs} robots, about {ENV_BYTES} B each"),
            "agent.net_arch": ((actor + critic) * 4 * TRAINED_COPIES,
                               f"the actor and twin critics of {actor + critic} weights, {TRAINED_COPIES} copies"),
            "agent.batch_size": (self.batch_size * (SAC_TRANSITION_BYTES + 4 * ACTIVATION_COPIES * units), "each batch's samples and activations"),
        })


def _is_float(s: str) -> bool:
    try:
        float(s)
        return True
    except ValueError:
        return False
