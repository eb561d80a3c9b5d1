"""The social robot's Dueling DQN: the warm start from Homeostatic-v0, a tiny-budget learning test, resuming, and
the published checkpoint with its model cache."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest
import torch

import irobotics
from irobotics.agents.dqn.policy import DuelingDQNPolicy
from irobotics.agents.social.dqn import SocialDQNPolicy, SocialDQNTrainer, TransferredPolicy, widen_homeostatic
from irobotics.envs.social.config import SocialRobotConfig
from irobotics.envs.social.env import scene_graph
from irobotics.envs.social.models import ModelCache
from irobotics.envs.social.rollout import social_rollout

ROOT = Path(__file__).resolve().parents[1]
UTTS = ["hello", "how are you ?"]


def stub_cache(cfg: SocialRobotConfig) -> ModelCache:
    scenes = {s: [["what kind of place is this?", f"is this a {scene_graph(s).scene}?"]] * cfg.question_draws
              for s in range(cfg.scene_seed, cfg.scene_seed + cfg.n_scenes)}
    utts = {u: {"raw": "ok", "styled": {"positive": "great", "negative": "bad"}, "judged": {"positive": "positive", "negative": "negative"}}
            for u in UTTS}
    return ModelCache(scenes, utts)


def test_widened_homeostatic_network_is_the_transferred_policy(one_torch_thread):
    from irobotics.agents.dqn.policy import build_network
    from irobotics.envs.social.env import OBS_DIM

    torch.manual_seed(0)
    hom = build_network([32, 32], 16)
    soc = build_network([32, 32], 16, obs_dim=OBS_DIM)
    soc.load_state_dict(widen_homeostatic(hom.state_dict(), soc))
    obs = np.random.default_rng(0).random((256, OBS_DIM)).astype(np.float32)
    assert np.allclose(SocialDQNPolicy(soc).q_values(obs), DuelingDQNPolicy(hom).q_values(obs[:, :9]), atol=1e-6)
    assert np.array_equal(SocialDQNPolicy(soc).act(obs), TransferredPolicy(DuelingDQNPolicy(hom)).act(obs))


@pytest.mark.slow
def test_social_dqn_learns_and_resumes(one_torch_thread):
    from irobotics.agents.dqn.baselines import RandomPolicy
    from irobotics.agents.dqn.policy import build_network
    from irobotics.agents.social.config import SocialDDQNConfig
    from irobotics.envs.social.env import OBS_DIM

    env = SocialRobotConfig(episode_steps=200, n_scenes=4, cache=None)
    cache = stub_cache(env)
    agent = SocialDDQNConfig(total_frames=20_000, num_envs=16, batch_size=128, buffer_size=20_000, learning_starts=1000, lr=1e-3,
                             hidden=[64, 64], head_hidden=64, eps_fraction=0.5, dev_every=5000, checkpoint_every=10_000, dev_episodes=8,
                             init_from=None)
    seeds = [900_000 + i for i in range(16)]
    states = []
    trainer = SocialDQNTrainer(env, agent, 0, cache, UTTS)
    start = build_network(agent.hidden, agent.head_hidden, obs_dim=OBS_DIM)
    start.load_state_dict(trainer.network.state_dict())
    policy = trainer.run(progress=False, on_checkpoint=lambda t: states.append(copy.deepcopy(t.state_dict()))).policy

    def score(act):
        return social_rollout(act, env, seeds, cache=cache, utterances=UTTS, trace_episode=None, text=False)["rsr"]

    untrained, trained, random = score(SocialDQNPolicy(start).act), score(policy.act), score(RandomPolicy(0).act)
    assert trained >= 0.95 and trained > untrained + 0.3 and trained > random + 0.2, (untrained, random, trained)
    # resume from the state at 10k frames: the env, buffer and counters continue
    res = SocialDQNTrainer(env, agent, 0, cache, UTTS)
    res.load_state_dict(states[0])
    assert res.frames == states[0]["frames"] and np.array_equal(res.env.core.scene, states[0]["social"]["scene"].numpy())
    assert res.run(progress=False).frames >= agent.total_frames


PUBLISHED = ROOT / "checkpoints" / "social_robot_ddqn"


@pytest.mark.slow
def test_published_social_policy_beats_random_and_greedy_on_held_out_users(one_torch_thread):
    if not (PUBLISHED / "meta.json").exists():
        pytest.skip("checkpoints/social_robot_ddqn not published")
    from irobotics.agents.dqn.baselines import GreedyPolicy, RandomPolicy

    policy = irobotics.load_checkpoint(PUBLISHED)
    assert isinstance(policy, SocialDQNPolicy)
    cfg = SocialRobotConfig(episode_steps=1000)  # the published training cache (scenes of env.scene_seed, dev utterances)
    cache = ModelCache.load(PUBLISHED / "model_cache.json")
    seeds = [3_000_000 + i for i in range(8)]
    r = {k: social_rollout(a, cfg, seeds, cache=cache, trace_episode=None, text=False)
         for k, a in (("ddqn", policy.act), ("greedy", GreedyPolicy(cfg).act), ("random", RandomPolicy(0).act))}
    assert r["ddqn"]["rsr"] >= 0.99 > r["random"]["rsr"]
    assert r["ddqn"]["mean_reward"] > max(r["greedy"]["mean_reward"], r["random"]["mean_reward"])


def test_gym_make_uses_the_published_cache():
    if not (PUBLISHED / "model_cache.json").exists():
        pytest.skip("checkpoints/social_robot_ddqn not published")
    import gymnasium

    import irobotics.envs  # noqa: F401

    env = gymnasium.make("irobotics/SocialRobot-v0")
    obs, info = env.reset(seed=0)
    assert obs.shape == (11,) and info["mood"] in ("positive", "negative")
    seen = {}
    for _ in range(200):
        obs, r, term, trunc, info = env.step(4)
        seen.setdefault("question", info["question"])
        obs, r, term, trunc, info = env.step(5)
        seen.setdefault("reply", info["reply"])
    assert seen["question"] and seen["reply"] is not None


def test_held_out_scenes_must_not_overlap_the_training_scenes():
    from irobotics.config import EvalConfig, RunConfig
    from irobotics.errors import ConfigError
    from irobotics.tasks.social import eval_env_config

    env = SocialRobotConfig()
    cfg = RunConfig(experiment="social_robot_ddqn", task="social", env=env, eval=EvalConfig(seed_base=1_000_000))
    held = eval_env_config(cfg)
    assert held.scene_seed == 1_000_000 and held.utterance_split == "test" and held.cache is None
    assert held.episode_steps == env.episode_steps and held.chat_positive_if_positive == env.chat_positive_if_positive
    with pytest.raises(ConfigError, match="overlap the training scenes"):
        eval_env_config(RunConfig(experiment="social_robot_ddqn", task="social", env=env, eval=EvalConfig(seed=env.scene_seed + 3)))


def test_published_cache_matches_the_published_models(tmp_path):
    if not (PUBLISHED / "model_cache.json").exists():
        pytest.skip("checkpoints/social_robot_ddqn not published")
    cache = ModelCache.load(PUBLISHED / "model_cache.json")
    assert cache.stale_models() == []
    cache.meta["models"]["vqg_checkpoint"] = "0" * 64  # as if the VQG had been retrained since
    assert cache.stale_models() == ["vqg_checkpoint=checkpoints/vqg"]
