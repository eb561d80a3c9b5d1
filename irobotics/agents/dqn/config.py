"""Hyper-parameters of the Dueling double DQN (torchrl) and of SB3's DQN baseline."""

from __future__ import annotations

from dataclasses import dataclass, field

from irobotics.errors import check, check_memory

# What a run of these agents holds in memory, estimated before anything is built (the bounds that follow from the
# machine, irobotics.errors.check_memory). For the homeostatic robot's 9 observations and 7 actions; a lower bound
# for other robots (larger observations).
OBS_DIM, N_ACTIONS = 9, 7
DDQN_TRANSITION_BYTES = 8 * OBS_DIM + 23  # torchrl storage: 2 float32 observations, int64 action and index, reward, 3 flags (95 B, measured)
SB3_TRANSITION_BYTES = 8 * OBS_DIM + 20  # SB3's ReplayBuffer: 2 float32 observations, int64 action, 3 float32 (92 B)
ENV_BYTES = 512  # one robot of the batched env: its state, its share of each step's tensordicts (260 B measured after reset)
TRAINED_COPIES = 5  # each weight: the network, the target network, its gradient, Adam's two moments
ACTIVATION_COPIES = 6  # each unit per sample of a batch: online forward (now, next), target forward, backward


def mlp_params(widths: list[int]) -> int:
    """Weights and biases of the fully connected layers ``widths[0] -> widths[1] -> ...``."""
    return sum((a + 1) * b for a, b in zip(widths, widths[1:]))


def dueling_params(hidden: list[int], head_hidden: int, obs_dim: int = OBS_DIM, n_actions: int = N_ACTIONS) -> int:
    """Parameters of :func:`irobotics.agents.dqn.policy.build_network`: the feature MLP, the value and advantage streams."""
    return mlp_params([obs_dim, *hidden]) + mlp_params([hidden[-1], head_hidden, 1]) + mlp_params([hidden[-1], head_hidden, n_actions])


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
        # settings under which the loop never makes a single update (and would exit 0 with an untrained network)
        check(self.batch_size <= self.buffer_size, "agent.batch_size",
              f"must be <= agent.buffer_size ({self.buffer_size}), got {self.batch_size}: a batch is drawn from the buffer, so no update would ever happen")
        check(self.learning_starts <= self.buffer_size, "agent.learning_starts",
              f"must be <= agent.buffer_size ({self.buffer_size}), got {self.learning_starts}: the buffer never holds that many "
              "transitions, so no update would ever happen")
        first = max(self.learning_starts, self.batch_size)
        check(self.updates_per_iter == 0 or self.total_frames >= first, "agent.total_frames",
              f"must reach the first update at {first} frames (the larger of learning_starts and batch_size), got {self.total_frames}: "
              "the run would end without a single update")
        widths = [*self.hidden, self.head_hidden]
        units = sum(widths) + self.head_hidden
        check_memory({
            "agent.buffer_size": (self.buffer_size * DDQN_TRANSITION_BYTES, f"the replay buffer, {DDQN_TRANSITION_BYTES} B a transition"),
            "agent.num_envs": (self.num_envs * ENV_BYTES, f"{self.num_envs} robots, about {ENV_BYTES} B each"),
            "agent.hidden": (dueling_params(self.hidden, self.head_hidden) * 4 * TRAINED_COPIES,
                             f"the network of {dueling_params(self.hidden, self.head_hidden)} weights, {TRAINED_COPIES} copies"),
            "agent.batch_size": (self.batch_size * (DDQN_TRANSITION_BYTES + 4 * ACTIVATION_COPIES * units), "each batch's samples and activations"),
        })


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
        check(self.learning_starts >= 0, "agent.learning_starts", f"must be >= 0, got {self.learning_starts}")
        check(len(self.net_arch) >= 1 and all(h >= 1 for h in self.net_arch), "agent.net_arch", f"needs positive widths, got {self.net_arch}")
        check(self.total_timesteps > self.learning_starts, "agent.total_timesteps",
              f"must exceed agent.learning_starts ({self.learning_starts}), got {self.total_timesteps}: the run would end without a single update")
        params = mlp_params([OBS_DIM, *self.net_arch, N_ACTIONS])
        check_memory({
            "agent.buffer_size": (self.buffer_size * SB3_TRANSITION_BYTES, f"the replay buffer, {SB3_TRANSITION_BYTES} B a transition"),
            "agent.net_arch": (params * 4 * TRAINED_COPIES, f"the Q-network of {params} weights, {TRAINED_COPIES} copies"),
            "agent.batch_size": (self.batch_size * (SB3_TRANSITION_BYTES + 4 * ACTIVATION_COPIES * sum(self.net_arch)),
                                 "each batch's samples and activations"),
        })
