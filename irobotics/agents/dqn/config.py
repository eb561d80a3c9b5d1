"""Hyper-parameters of the Dueling double DQN (torchrl) and of SB3's DQN baseline."""

from __future__ import annotations

from dataclasses import dataclass, field

from irobotics.errors import check


@dataclass
class DuelingDQNConfig:
    """Wang et al. 2016 dueling head, van Hasselt et al. 2016 double-Q targets, soft target updates."""

    name: str = "ddqn"
    total_frames: int = 500_000  # environment steps over all parallel robots
    num_envs: int = 32
    steps_per_iter: int = 2  # batched env steps between optimisation phases
    updates_per_iter: int = 1
    batch_size: int = 1024
    buffer_size: int = 200_000
    learning_starts: int = 10_000
    lr: float = 3e-4
    gamma: float = 0.99
    hidden: list[int] = field(default_factory=lambda: [128, 128])  # shared feature MLP
    head_hidden: int = 128  # hidden width of the value and advantage streams
    eps_start: float = 1.0
    eps_end: float = 0.02
    eps_fraction: float = 0.3  # share of total_frames over which epsilon anneals
    tau: float = 0.005  # soft target update rate
    loss_function: str = "smooth_l1"
    grad_clip: float = 10.0
    checkpoint_every: int = 50_000  # frames between resumable checkpoints
    dev_every: int = 25_000  # frames between greedy evaluations on the dev seeds (model selection)
    dev_episodes: int = 32
    dev_seed: int = 500_000  # dev seeds: dev_seed + i, disjoint from training (< 500000) and eval (>= 1e6)

    def __post_init__(self) -> None:
        for key in ("total_frames", "num_envs", "steps_per_iter", "batch_size", "buffer_size", "checkpoint_every",
                    "dev_every", "dev_episodes", "head_hidden"):
            check(getattr(self, key) >= 1, f"agent.{key}", f"must be >= 1, got {getattr(self, key)}")
        check(self.updates_per_iter >= 0, "agent.updates_per_iter", f"must be >= 0, got {self.updates_per_iter}")
        check(self.learning_starts >= 0, "agent.learning_starts", f"must be >= 0, got {self.learning_starts}")
        check(self.lr > 0, "agent.lr", f"must be > 0, got {self.lr}")
        check(0 < self.gamma < 1, "agent.gamma", f"must be in (0, 1), got {self.gamma}")
        check(0 <= self.eps_end <= self.eps_start <= 1, "agent.eps_start/eps_end",
              f"need 0 <= eps_end <= eps_start <= 1, got {self.eps_start}, {self.eps_end}")
        check(0 < self.eps_fraction <= 1, "agent.eps_fraction", f"must be in (0, 1], got {self.eps_fraction}")
        check(0 < self.tau <= 1, "agent.tau", f"must be in (0, 1], got {self.tau}")
        check(len(self.hidden) >= 1 and all(h >= 1 for h in self.hidden), "agent.hidden", f"needs positive widths, got {self.hidden}")
        check(self.loss_function in ("l2", "smooth_l1", "l1"), "agent.loss_function",
              f"must be l2, smooth_l1 or l1, got {self.loss_function!r}")
        check(self.grad_clip > 0, "agent.grad_clip", f"must be > 0, got {self.grad_clip}")


@dataclass
class SB3DQNConfig:
    """stable-baselines3 DQN (Mnih et al. 2015, no dueling, no double-Q) as a library baseline."""

    name: str = "sb3_dqn"
    total_timesteps: int = 200_000
    lr: float = 3e-4
    buffer_size: int = 100_000
    learning_starts: int = 5_000
    batch_size: int = 64
    gamma: float = 0.99
    train_freq: int = 4
    gradient_steps: int = 1
    target_update_interval: int = 2_000
    exploration_fraction: float = 0.3
    exploration_final_eps: float = 0.02
    net_arch: list[int] = field(default_factory=lambda: [128, 128])
    save_every: int = 50_000  # steps between resumable snapshots (model + replay buffer) in train_state/

    def __post_init__(self) -> None:
        for key in ("total_timesteps", "buffer_size", "batch_size", "train_freq", "gradient_steps",
                    "target_update_interval", "save_every"):
            check(getattr(self, key) >= 1, f"agent.{key}", f"must be >= 1, got {getattr(self, key)}")
        check(self.lr > 0, "agent.lr", f"must be > 0, got {self.lr}")
        check(0 < self.gamma < 1, "agent.gamma", f"must be in (0, 1), got {self.gamma}")
        check(0 < self.exploration_fraction <= 1, "agent.exploration_fraction", f"must be in (0, 1], got {self.exploration_fraction}")
