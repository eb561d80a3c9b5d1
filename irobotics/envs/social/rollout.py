"""Batched evaluation rollouts of ``irobotics/SocialRobot-v0`` (Wu et al. 2019, Section III): one episode per
seed, RSR by eq. (5), and what the robot said: every asked question with the user's answer, every chat turn with
the utterance, the raw and the styled reply and the judge's reading; and for ``trace_episode`` the drives, mood
and text of every step (the storyboard's input)."""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from irobotics.envs.homeostatic.config import ACTIONS
from irobotics.envs.social.config import SocialRobotConfig
from irobotics.envs.social.env import SocialRobotVectorEnv
from irobotics.envs.social.models import ModelCache, SocialModels

ActFn = Callable[[np.ndarray], np.ndarray]


def social_rollout(act: ActFn, config: SocialRobotConfig, seeds: Sequence[int], *, models: SocialModels | None = None,
                   cache: ModelCache | None = None, utterances: list[str] | None = None, trace_episode: int | None = 0,
                   text: bool = True) -> dict:
    n = len(seeds)
    env = SocialRobotVectorEnv(n, config, models=models, cache=cache, utterances=utterances, text=text)
    obs, info = env.reset(seed=[int(s) for s in seeds])
    steps = config.episode_steps
    rewards, secure, positive = np.zeros(n), np.zeros(n), np.zeros(n)
    counts = np.zeros(len(ACTIONS), np.int64)
    asks: list[dict] = []
    chats: list[dict] = []
    trace = {"drives": [], "mood_value": [], "mood": [], "action": [], "reward": [], "emotion": [], "human": [], "text": [], "scene_seed": []}
    for t in range(steps):
        action = np.asarray(act(obs)).reshape(n).astype(np.int64)
        obs, reward, _, truncated, info = env.step(action)
        if truncated.any():
            obs = np.where(info["_final_obs"][:, None], info["final_obs"], obs)
        rewards += reward
        secure += info["secure"]
        positive += info["mood_positive"]
        counts += np.bincount(action, minlength=len(ACTIONS))
        if text:
            for i in np.flatnonzero(info.get("_question", np.zeros(n, bool))):
                asks.append({"episode": i, "t": t, "scene_seed": int(info["scene_seed"][i]), "question": info["question"][i],
                             "answer": info["answer"][i], "relevant": bool(info["question_relevant"][i])})
            for i in np.flatnonzero(info.get("_utterance", np.zeros(n, bool))):
                chats.append({"episode": i, "t": t, "utterance": info["utterance"][i], "raw_reply": info["raw_reply"][i],
                              "reply": info["reply"][i], "reply_style": info["reply_style"][i], "judged_style": info["judged_style"][i]})
        if trace_episode is not None:
            k = trace_episode
            trace["drives"].append(info["drives"][k].copy())
            trace["mood_value"].append(float(info["mood_value"][k]))
            trace["mood"].append(str(info["mood"][k]))
            trace["action"].append(int(action[k]))
            trace["reward"].append(float(reward[k]))
            trace["emotion"].append(float(info["emotion"][k]))
            trace["human"].append(bool(info["stimuli"][k, 1]))
            trace["scene_seed"].append(int(info["scene_seed"][k]))
            trace["text"].append({key: info[key][k] for key in ("question", "answer", "question_relevant", "utterance", "raw_reply",
                                                                "reply", "reply_style", "judged_style")
                                  if key in info and info["_" + key][k]})
    return {
        "episode_rewards": rewards,
        "episode_rsr": secure / steps,
        "rsr": float(secure.sum() / (n * steps)),
        "mean_reward": float(rewards.mean()),
        "action_freq": {name: float(c) / (n * steps) for name, c in zip(ACTIONS, counts)},
        "positive_mood_share": float(positive.sum() / (n * steps)),
        "asks": asks,
        "chats": chats,
        "trace": ({k: (np.asarray(v) if k not in ("text", "mood") else v) for k, v in trace.items()} if trace_episode is not None else None),
    }
