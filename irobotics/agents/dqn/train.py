"""Dueling double DQN training with torchrl pieces, CleanRL-style in one readable loop.

torchrl supplies the network (``DuelingMlpDQNet``), the Q-value actor and epsilon-greedy module, the
replay buffer, ``DQNLoss(double_dqn=True)`` (van Hasselt et al. 2016: the online net picks the next
action, the target net scores it) and ``SoftUpdate`` target tracking. The loop collects from the
batched torchrl env, writes TensorBoard scalars, keeps the best greedy policy on dev seeds, and saves
everything ``resume=`` needs (weights, target, optimiser, buffer, env state, RNG) every
``checkpoint_every`` frames.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import torch
from tensordict.nn import TensorDictSequential
from torchrl.data import LazyTensorStorage, TensorDictReplayBuffer
from torchrl.modules import EGreedyModule, QValueActor
from torchrl.objectives import DQNLoss, SoftUpdate
from tqdm.auto import tqdm

from irobotics.agents.common.guard import check_finite_params, check_finite_values, check_grad_norm
from irobotics.agents.dqn.config import DuelingDQNConfig
from irobotics.agents.dqn.policy import DuelingDQNPolicy, build_network
from irobotics.envs.homeostatic.config import HomeostaticConfig
from irobotics.envs.homeostatic.rollout import rollout
from irobotics.envs.homeostatic.torchrl_env import HomeostaticTorchEnv

KEYS = ["observation", "action", ("next", "observation"), ("next", "reward"), ("next", "done"),
        ("next", "terminated"), ("next", "truncated")]


@dataclass
class TrainResult:
    policy: DuelingDQNPolicy  # the best policy on the dev seeds
    frames: int
    episode_rewards: list[float] = field(default_factory=list)
    episode_rsr: list[float] = field(default_factory=list)
    dev_history: list[dict] = field(default_factory=list)
    best_dev: dict = field(default_factory=dict)


def dev_score(result: dict) -> tuple[float, float]:
    """Model-selection key: RSR first, mean reward second."""
    return (round(result["rsr"], 6), result["mean_reward"])


class DuelingDQNTrainer:
    def __init__(self, env_cfg: HomeostaticConfig, cfg: DuelingDQNConfig, seed: int, device: str = "cpu"):
        self.env_cfg, self.cfg, self.seed = env_cfg, cfg, seed
        self.device = torch.device(device)  # the networks, the replay buffer and every batch; the env steps on the CPU
        torch.manual_seed(seed)
        self.env = self.make_env()
        self.env.set_seed(seed * 10_000)  # training seeds: robot i of run seed s uses s * 10000 + i
        self.build_learner(self.make_network())

    def make_env(self):
        """The batched torchrl env the trainer collects from (subclasses train in another env)."""
        return HomeostaticTorchEnv(self.cfg.num_envs, self.env_cfg)

    def make_network(self) -> torch.nn.Module:
        return build_network(self.cfg.hidden, self.cfg.head_hidden)

    def build_learner(self, network: torch.nn.Module) -> None:
        """The actor, exploration, double-DQN loss, target update, optimiser, replay buffer and counters on ``network``."""
        cfg = self.cfg
        self.network = network.to(self.device)
        self.actor = QValueActor(self.network, in_keys=["observation"], spec=self.env.action_spec_unbatched, action_space="categorical")
        anneal = max(1, int(cfg.eps_fraction * cfg.total_frames))
        self.explore = EGreedyModule(self.env.action_spec_unbatched, eps_init=cfg.eps_start, eps_end=cfg.eps_end, annealing_num_steps=anneal)
        self.policy = TensorDictSequential(self.actor, self.explore)
        self.loss = DQNLoss(self.actor, loss_function=cfg.loss_function, delay_value=True, double_dqn=True,
                            action_space=self.env.action_spec_unbatched)
        self.loss.make_value_estimator(gamma=cfg.gamma)
        self.target = SoftUpdate(self.loss, tau=cfg.tau)
        self.optim = torch.optim.Adam(self.loss.parameters(), lr=cfg.lr)
        self.buffer = TensorDictReplayBuffer(storage=LazyTensorStorage(cfg.buffer_size, device=self.device), batch_size=cfg.batch_size)
        self.frames = 0
        self.td = self.env.reset()
        self.ep_return = np.zeros(cfg.num_envs)
        self.ep_secure = np.zeros(cfg.num_envs)
        self.ep_len = np.zeros(cfg.num_envs)
        self.result = TrainResult(policy=None, frames=0)  # type: ignore[arg-type]
        self.best_state: dict[str, torch.Tensor] | None = None
        self.next_checkpoint = cfg.checkpoint_every
        self.next_dev = cfg.dev_every

    # -- the loop ------------------------------------------------------------------------------
    def collect(self) -> None:
        cfg = self.cfg
        for _ in range(cfg.steps_per_iter):
            with torch.no_grad():
                self.td = self.policy(self.td.to(self.device)).to("cpu")
            out, self.td = self.env.step_and_maybe_reset(self.td)
            self.buffer.extend(out.select(*KEYS))
            self.explore.step(cfg.num_envs)
            self.frames += cfg.num_envs
            nxt = out["next"]
            self.ep_return += nxt["reward"].squeeze(-1).numpy()
            self.ep_secure += nxt["secure"].squeeze(-1).numpy()
            self.ep_len += 1
            done = nxt["done"].squeeze(-1).numpy()
            for i in np.flatnonzero(done):
                self.result.episode_rewards.append(float(self.ep_return[i]))
                self.result.episode_rsr.append(float(self.ep_secure[i] / self.ep_len[i]))
            self.ep_return[done] = 0.0
            self.ep_secure[done] = 0.0
            self.ep_len[done] = 0

    def update(self) -> float:
        sample = self.buffer.sample()
        loss = self.loss(sample)["loss"]
        self.optim.zero_grad(set_to_none=True)
        value = float(loss.detach())
        check_finite_values({"loss": value}, "ddqn", self.frames)
        loss.backward()
        check_grad_norm(torch.nn.utils.clip_grad_norm_(self.loss.parameters(), self.cfg.grad_clip), "ddqn", self.frames)
        self.optim.step()
        self.target.step()
        return value

    def dev_rollout(self, seeds: list[int]) -> dict:
        """The greedy policy of the current network on the dev seeds (``rsr``, ``mean_reward``)."""
        return rollout(DuelingDQNPolicy(self.network).act, self.env_cfg, seeds, trace_episode=None)

    def evaluate_dev(self) -> dict:
        seeds = [self.cfg.dev_seed + i for i in range(self.cfg.dev_episodes)]
        res = self.dev_rollout(seeds)
        self.network.train()
        entry = {"frames": self.frames, "rsr": res["rsr"], "mean_reward": res["mean_reward"]}
        self.result.dev_history.append(entry)
        if not self.result.best_dev or dev_score(entry) > dev_score(self.result.best_dev):
            self.result.best_dev = entry
            self.best_state = {k: v.detach().cpu().clone() for k, v in self.network.state_dict().items()}
        return entry

    def run(self, log: Callable[[str, float, int], None] | None = None, on_checkpoint: Callable[["DuelingDQNTrainer"], None] | None = None,
            progress: bool = True, log_every: int = 1000) -> TrainResult:
        """Train to ``total_frames``; ``log(tag, value, frames)`` every ``log_every`` frames (``logger.log_every``)."""
        cfg = self.cfg
        bar = tqdm(total=cfg.total_frames, initial=self.frames, desc="ddqn", unit="frame", disable=not progress, mininterval=2)
        last_log = self.frames
        while self.frames < cfg.total_frames:
            before = self.frames
            self.collect()
            loss = float("nan")
            if len(self.buffer) >= max(cfg.learning_starts, cfg.batch_size):
                for _ in range(cfg.updates_per_iter):
                    loss = self.update()
            bar.update(self.frames - before)
            if log is not None and self.frames - last_log >= log_every:
                last_log = self.frames
                log("train/loss", loss, self.frames)
                log("train/epsilon", float(self.explore.eps), self.frames)
                if self.result.episode_rewards:
                    log("train/episode_reward", float(np.mean(self.result.episode_rewards[-30:])), self.frames)
                    log("train/episode_rsr", float(np.mean(self.result.episode_rsr[-30:])), self.frames)
            if self.frames >= self.next_dev or self.frames >= cfg.total_frames:
                self.next_dev += cfg.dev_every
                entry = self.evaluate_dev()
                bar.set_postfix(dev_rsr=f"{entry['rsr']:.4f}", dev_reward=f"{entry['mean_reward']:.0f}")
                if log is not None:
                    log("dev/rsr", entry["rsr"], self.frames)
                    log("dev/mean_reward", entry["mean_reward"], self.frames)
            if on_checkpoint is not None and (self.frames >= self.next_checkpoint or self.frames >= cfg.total_frames):
                self.next_checkpoint += cfg.checkpoint_every
                check_finite_params(self.loss, "ddqn", self.frames)  # nothing diverged is saved
                on_checkpoint(self)
        bar.close()
        return self.finish()

    def finish(self) -> TrainResult:
        net = build_network(self.cfg.hidden, self.cfg.head_hidden)
        net.load_state_dict(self.best_state if self.best_state is not None else self.network.state_dict())
        self.result.policy = DuelingDQNPolicy(net)
        self.result.frames = self.frames
        return self.result

    # -- resumable state -----------------------------------------------------------------------
    def state_dict(self) -> dict:
        s = self.env.state
        return {
            "frames": self.frames,
            "loss_module": self.loss.state_dict(),
            "optim": self.optim.state_dict(),
            "buffer": self.buffer.state_dict(),
            "explore": self.explore.state_dict(),
            "torch_rng": torch.get_rng_state(),
            "env": {k: torch.from_numpy(np.ascontiguousarray(getattr(s, k)).view(np.int64) if getattr(s, k).dtype == np.uint64
                                        else np.ascontiguousarray(getattr(s, k))) for k in vars(s)},
            "td": self.td.to_dict(),
            "ep": {"ret": torch.from_numpy(self.ep_return), "sec": torch.from_numpy(self.ep_secure), "len": torch.from_numpy(self.ep_len)},
            "episode_rewards": self.result.episode_rewards,
            "episode_rsr": self.result.episode_rsr,
            "dev_history": self.result.dev_history,
            "best_dev": self.result.best_dev,
            "best_state": self.best_state or {},
            "next_checkpoint": self.next_checkpoint,
            "next_dev": self.next_dev,
        }

    STATE_KEYS = ("frames", "loss_module", "optim", "buffer", "explore", "torch_rng", "env", "td", "ep", "episode_rewards",
                  "episode_rsr", "dev_history", "best_dev", "best_state", "next_checkpoint", "next_dev")

    def load_state_dict(self, st: dict) -> None:
        """Continue from :meth:`state_dict`'s output. A state that does not fit this trainer (missing or malformed
        entries, negative or misaligned counters, tensors of other shapes) is a one-line :class:`CheckpointError`."""
        from collections.abc import Mapping

        from irobotics.errors import CheckpointError, one_line

        where = "resume: the ddqn training state (train_state/state.json)"
        if not isinstance(st, Mapping):
            raise CheckpointError(f"{where} must be a mapping, got {type(st).__name__}")
        missing = [k for k in self.STATE_KEYS if k not in st]
        if missing:
            raise CheckpointError(f"{where} lacks {', '.join(missing)}")
        for key in ("frames", "next_checkpoint", "next_dev"):
            v = st[key]
            if not (isinstance(v, int) and not isinstance(v, bool) and v >= 0):
                raise CheckpointError(f"{where}: {key} must be a non-negative integer, got {v!r:.60}")
        if st["frames"] % self.cfg.num_envs:
            raise CheckpointError(f"{where}: frames ({st['frames']}) must be a multiple of agent.num_envs ({self.cfg.num_envs}): "
                                  "each step adds one frame per robot")
        # (torchrl's loss module would broadcast a tensor of another shape into its weights without a word)
        own, saved = self.loss.state_dict(), st["loss_module"]
        if not isinstance(saved, Mapping) or set(saved) != set(own):
            raise CheckpointError(f"{where}: loss_module does not hold the weights of this network (agent.hidden, agent.head_hidden)")
        for k, v in own.items():
            if not isinstance(saved[k], torch.Tensor) or tuple(saved[k].shape) != tuple(v.shape):
                raise CheckpointError(f"{where}: loss_module tensor {k!r} has shape {list(getattr(saved[k], 'shape', []))}, but "
                                      f"agent.hidden={self.cfg.hidden}, agent.head_hidden={self.cfg.head_hidden} need {list(v.shape)}")
        try:
            self._load_state(st)
        except CheckpointError:
            raise
        except (KeyError, TypeError, ValueError, RuntimeError, AttributeError, IndexError) as exc:
            raise CheckpointError(f"{where} does not fit this trainer (agent.num_envs, agent.hidden, agent.buffer_size...): "
                                  f"{type(exc).__name__}: {one_line(exc, 240)}") from None

    def _load_state(self, st: dict) -> None:
        from tensordict import TensorDict

        self.frames = int(st["frames"])
        self.loss.load_state_dict(st["loss_module"])
        self.optim.load_state_dict(st["optim"])
        self.buffer.load_state_dict(st["buffer"])
        self.explore.load_state_dict(st["explore"])
        torch.set_rng_state(st["torch_rng"])
        for k, v in st["env"].items():
            arr = v.numpy()
            ref = getattr(self.env.state, k)
            setattr(self.env.state, k, arr.view(np.uint64).copy() if ref.dtype == np.uint64 else arr.astype(ref.dtype).copy())
        self.td = TensorDict(st["td"], batch_size=self.env.batch_size)
        self.ep_return = st["ep"]["ret"].numpy().copy()
        self.ep_secure = st["ep"]["sec"].numpy().copy()
        self.ep_len = st["ep"]["len"].numpy().copy()
        self.result.episode_rewards = list(st["episode_rewards"])
        self.result.episode_rsr = list(st["episode_rsr"])
        self.result.dev_history = list(st["dev_history"])
        self.result.best_dev = dict(st["best_dev"])
        self.best_state = dict(st["best_state"]) or None
        self.next_checkpoint = int(st["next_checkpoint"])
        self.next_dev = int(st["next_dev"])
