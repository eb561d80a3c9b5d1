"""Batched evaluation rollouts of the homeostatic robot (Wu et al., iRobotics 2(3), 2019): every episode is one
robot of a vector env seeded with its own seed; RSR by Wu et al. eq. (5)."""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from irobotics.envs.homeostatic.config import ACTIONS, HomeostaticConfig
from irobotics.envs.homeostatic.env import HomeostaticVectorEnv

ActFn = Callable[[np.ndarray], np.ndarray]


def rollout(act: ActFn, config: HomeostaticConfig, seeds: Sequence[int], trace_episode: int | None = 0) -> dict:
    """Run one full episode per seed (in parallel) under ``act`` (N, 9) -> (N,).

    Returns per-episode rewards and RSR (eq. 5), the overall RSR, action frequencies, the share of
    positive-mood steps, and for ``trace_episode`` the drives / motivations / mood / actions over time.
    """
    n = len(seeds)
    env = HomeostaticVectorEnv(n, config)
    obs, info = env.reset(seed=[int(s) for s in seeds])
    steps = config.episode_steps
    rewards = np.zeros(n)
    secure = np.zeros(n)
    positive = np.zeros(n)
    counts = np.zeros(len(ACTIONS), np.int64)
    trace = {"drives": [], "motivations": [], "mood_value": [], "action": [], "secure": []}
    for _ in range(steps):
        action = np.asarray(act(obs)).reshape(n)
        obs, reward, _, truncated, info = env.step(action)
        if truncated.any():  # the step that ends the episode: keep the finished episode's observation
            obs = np.where(info["_final_obs"][:, None], info["final_obs"], obs)
        rewards += reward
        secure += info["secure"]
        positive += info["mood_positive"]
        counts += np.bincount(action, minlength=len(ACTIONS))
        if trace_episode is not None:
            k = trace_episode
            trace["drives"].append(info["drives"][k].copy())
            trace["motivations"].append(obs[k, :6].copy())
            trace["mood_value"].append(float(info["mood_value"][k]))
            trace["action"].append(int(action[k]))
            trace["secure"].append(bool(info["secure"][k]))
    rsr_per_episode = secure / steps
    return {
        "episode_rewards": rewards,
        "episode_rsr": rsr_per_episode,
        "rsr": float(secure.sum() / (n * steps)),
        "mean_reward": float(rewards.mean()),
        "action_freq": {name: float(c) / (n * steps) for name, c in zip(ACTIONS, counts)},
        "positive_mood_share": float(positive.sum() / (n * steps)),
        "trace": {k: np.asarray(v) for k, v in trace.items()} if trace_episode is not None else None,
    }
