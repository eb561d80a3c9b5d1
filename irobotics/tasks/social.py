"""The social robot as one system (Wu et al. 2019, Section III): train the homeostatic Dueling DQN in
``irobotics/SocialRobot-v0`` on the cached outputs of the frozen VQG, chit-chat and style-transfer models, and
evaluate it on held-out users and scenes against greedy, random and the ``Homeostatic-v0`` policy transferred as
is; report what the robot asked and said, and write the storyboard of one episode. The targets are
``eval.targets`` of ``configs/experiment/social_robot_ddqn.yaml``."""

from __future__ import annotations

import logging
import shutil
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

from irobotics.agents.common.bleu import corpus_bleu
from irobotics.agents.common.device import resolve_device
from irobotics.agents.dqn.baselines import GreedyPolicy, RandomPolicy
from irobotics.agents.loading import load_checkpoint
from irobotics.agents.social.config import SocialDDQNConfig
from irobotics.agents.social.dqn import KIND, SocialDQNTrainer, TransferredPolicy
from irobotics.agents.social.models import build_cache, load_social_models, model_fingerprints
from irobotics.checkpoint import read_checkpoint, read_meta, repo_path, save_checkpoint
from irobotics.config import RunConfig
from irobotics.envs.homeostatic.config import ACTIONS
from irobotics.envs.social.config import SocialRobotConfig
from irobotics.envs.social.env import utterance_pool
from irobotics.envs.social.models import ModelCache
from irobotics.envs.social.rollout import social_rollout
from irobotics.envs.social.storyboard import write_storyboard
from irobotics.errors import CheckpointError, ConfigError
from irobotics.evaluation import baseline_policies, checkpoint_path, score_targets, targets_met
from irobotics.report import line_plot, markdown_table, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)
CACHE_FILE = "model_cache.json"
EVAL_UTTERANCES = "test"  # held-out users say the test prompts
ASKS_PER_SCENE = 100


def _check(cfg: RunConfig) -> None:
    if not isinstance(cfg.env, SocialRobotConfig):
        raise ConfigError("env: the social task needs env=social_robot")
    if not isinstance(cfg.agent, SocialDDQNConfig):
        raise ConfigError(f"agent: the social task trains agent=social_ddqn, got {type(cfg.agent).__name__}")


def eval_env_config(cfg: RunConfig) -> SocialRobotConfig:
    """The held-out world: scenes from the seeds ``eval.seed`` (or ``eval.seed_base``) + i, the test utterances."""
    base = cfg.eval.base_seed() % (2**62 - cfg.env.n_scenes)
    train = set(range(cfg.env.scene_seed, cfg.env.scene_seed + cfg.env.n_scenes))
    if train & set(range(base, base + cfg.env.n_scenes)):
        raise ConfigError(f"eval.seed: held-out scenes {base}..{base + cfg.env.n_scenes - 1} overlap the training scenes "
                          f"{cfg.env.scene_seed}..{cfg.env.scene_seed + cfg.env.n_scenes - 1} (env.scene_seed)")
    return replace(cfg.env, scene_seed=base, utterance_split=EVAL_UTTERANCES, cache=None)


def _checkpoint_config(cfg: RunConfig) -> dict:
    return {"experiment": cfg.experiment, "seed": cfg.seed, "env": asdict(cfg.env), "agent": asdict(cfg.agent)}


# -- train -------------------------------------------------------------------------------------
def train(cfg: RunConfig, run: Run) -> dict:
    _check(cfg)
    device = str(resolve_device(cfg.device))  # device=cuda without CUDA fails here, before the caches are built
    env_cfg = cfg.env
    utterances = utterance_pool(env_cfg.utterance_split)
    cache_path = run.dir / CACHE_FILE
    if cache_path.exists():  # a resumed run: the cache it trained on, if its models are still the same
        cache = ModelCache.load(cache_path)
        if cache.meta.get("models") != model_fingerprints(env_cfg):
            raise CheckpointError(f"resume: {cache_path} was made with other model checkpoints than env.*_checkpoint now name "
                                  f"({cache.meta.get('models')} vs {model_fingerprints(env_cfg)})")
    else:
        models = load_social_models(env_cfg)
        cache = build_cache(models, env_cfg, range(env_cfg.scene_seed, env_cfg.scene_seed + env_cfg.n_scenes), utterances, progress=cfg.progress)
        cache.save(cache_path)
    init = None
    if cfg.agent.init_from:
        init = read_checkpoint(repo_path(cfg.agent.init_from)).tensors
    trainer = SocialDQNTrainer(env_cfg, cfg.agent, cfg.seed, cache, utterances, init_from=init, device=device)
    if cfg.resume:
        trainer.load_state_dict(run.resume_state())
        log.info("resumed from %s at frame %d", run.state_dir, trainer.frames)

    def save(tr: SocialDQNTrainer) -> None:
        best = tr.best_state if tr.best_state is not None else tr.network.state_dict()
        save_checkpoint(run.checkpoint_dir, best, _checkpoint_config(cfg), kind=KIND, experiment=cfg.experiment, step=tr.frames,
                        metrics={"dev": tr.result.best_dev},
                        extra_meta={"training": {"episode_rewards": [float(r) for r in tr.result.episode_rewards],
                                                 "dev_history": list(tr.result.dev_history)}, "models": model_fingerprints(env_cfg)})
        shutil.copyfile(cache_path, run.checkpoint_dir / CACHE_FILE)  # the published folder carries its training cache
        run.save_train_state(tr.state_dict())

    import time

    t0 = time.time()
    result = trainer.run(log=run.scalar, on_checkpoint=save, progress=cfg.progress)
    log.info("trained %s: %d frames, %d episodes, %.0f s", cfg.experiment, result.frames, len(result.episode_rewards), time.time() - t0)
    return evaluate(cfg, run, checkpoint=run.checkpoint_dir)


# -- evaluate ----------------------------------------------------------------------------------
def _policies(cfg: RunConfig, path: Path) -> tuple[dict, list[str]]:
    """The evaluated policy first, then the baselines of ``eval.baselines``; plus notes on skipped ones."""
    def transferred():
        p = cfg.eval.baseline_checkpoints.get("transferred")
        if p and repo_path(p).exists():
            return TransferredPolicy(load_checkpoint(repo_path(p))).act
        return f"transferred skipped: no Homeostatic-v0 checkpoint at {p!r}"

    builders = {"greedy": lambda: GreedyPolicy(cfg.env).act, "random": lambda: RandomPolicy(cfg.seed).act,
                "transferred": transferred}
    main = load_checkpoint(path).act
    baselines, notes = baseline_policies(cfg.eval.baselines, builders)
    return {"ddqn": main, **baselines}, notes


def question_diversity(cache: ModelCache, env_cfg: SocialRobotConfig, seed: int, asks: int = ASKS_PER_SCENE) -> dict:
    """Per held-out scene, ``asks`` asks drawn as the env draws them: distinct questions asked (with the robot's
    memory of what it asked), distinct first questions of the draws (the VQG alone), and the relevant share."""
    from irobotics.envs.social.env import scene_graph
    from irobotics.envs.social.user import answer

    rng = np.random.default_rng(seed)
    with_memory, vqg_alone, relevant, total = [], [], 0, 0
    for s in range(env_cfg.scene_seed, env_cfg.scene_seed + env_cfg.n_scenes):
        g = scene_graph(s)
        asked: list[str] = []
        firsts = set()
        for _ in range(asks):
            qs = cache.questions(s, int(rng.integers(env_cfg.question_draws)))
            firsts.add(qs[0] if qs else "")
            q = next((x for x in qs if x not in asked), qs[0] if qs else "")
            if q not in asked:
                asked.append(q)
            relevant += answer(q, g) is not None
            total += 1
        with_memory.append(len(asked))
        vqg_alone.append(len(firsts))
    return {"distinct_per_100_asks": float(np.mean(with_memory)) * 100 / asks, "distinct_first_per_100_asks": float(np.mean(vqg_alone)) * 100 / asks,
            "min_distinct_per_100_asks": float(np.min(with_memory)) * 100 / asks, "relevant_share": relevant / max(total, 1)}


def style_accuracy_all(cache: ModelCache, utterances: list[str]) -> dict:
    """Over every held-out utterance and both styles: the share the judge reads as intended, and self-BLEU."""
    out = {}
    for st in ("positive", "negative"):
        out[f"judge_reads_{st}"] = float(np.mean([cache.utterances[u]["judged"][st] == st for u in utterances]))
        out[f"self_bleu_{st}"] = corpus_bleu([cache.utterances[u]["styled"][st] for u in utterances], [[cache.utterances[u]["raw"]] for u in utterances])
    return out


def evaluate(cfg: RunConfig, run: Run, checkpoint: Path | str | None = None) -> dict:
    _check(cfg)
    import time

    path = checkpoint_path(cfg, checkpoint)
    policies, notes = _policies(cfg, path)
    held = eval_env_config(cfg)
    utterances = utterance_pool(held.utterance_split)
    t0 = time.time()
    models = load_social_models(held)
    cache = build_cache(models, held, range(held.scene_seed, held.scene_seed + held.n_scenes), utterances, progress=cfg.progress)
    log.info("cached the held-out scenes and utterances in %.1f s", time.time() - t0)
    seeds = cfg.eval.episode_seeds()
    results = {}
    for name, act in policies.items():
        results[name] = social_rollout(act, held, seeds, cache=cache, utterances=utterances,
                                       trace_episode=cfg.eval.plot_episode if name == "ddqn" else None, text=name == "ddqn")
        log.info("%s: RSR %.5f, mean reward %.1f", name, results[name]["rsr"], results[name]["mean_reward"])
    main = results["ddqn"]
    asks, chats = main["asks"], main["chats"]
    div = question_diversity(cache, held, cfg.eval.base_seed())
    per_style = style_accuracy_all(cache, utterances)
    metrics = {
        "experiment": cfg.experiment, "episodes": len(seeds), "seeds": [seeds[0], seeds[-1]],
        "held_out_scenes": [held.scene_seed, held.scene_seed + held.n_scenes - 1], "held_out_utterances": len(utterances),
        "rsr": {k: r["rsr"] for k, r in results.items()},
        "reward": {k: r["mean_reward"] for k, r in results.items()},
        "min_episode_rsr": {k: float(r["episode_rsr"].min()) for k, r in results.items()},
        "action_freq": {k: r["action_freq"] for k, r in results.items()},
        "positive_mood_share": {k: r["positive_mood_share"] for k, r in results.items()},
        "asks": len(asks), "chats": len(chats),
        "question_relevant_share": float(np.mean([a["relevant"] for a in asks])) if asks else float("nan"),
        "distinct_questions_per_100_asks": div["distinct_per_100_asks"],
        "questions": div,
        "reply_style_accuracy": float(np.mean([c["judged_style"] == c["reply_style"] for c in chats])) if chats else float("nan"),
        "reply_self_bleu": corpus_bleu([c["reply"] for c in chats], [[c["raw_reply"]] for c in chats]) if chats else float("nan"),
        "positive_style_share": float(np.mean([c["reply_style"] == "positive" for c in chats])) if chats else float("nan"),
        "styles_all_utterances": per_style,
        "paper": dict(cfg.eval.paper),
    }
    rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(rows)
    sb = write_storyboard(run.dir / "storyboard", main["trace"], eta=held.mood_eta,
                          title=f"{cfg.experiment}: evaluation episode {cfg.eval.plot_episode} (seed {seeds[cfg.eval.plot_episode]})")
    metrics["storyboard"] = str(sb.relative_to(run.dir))
    run.write_metrics(metrics)
    run.write_report(_report(cfg, run, results, metrics, rows, read_meta(path).get("training"), notes))
    return metrics


def _report(cfg: RunConfig, run: Run, results: dict, metrics: dict, target_rows: list[dict], training: dict | None, notes: list[str]) -> str:
    lines = [f"# {cfg.experiment}: the social robot as one system (Wu et al. 2019, Section III)", "",
             f"{metrics['episodes']} evaluation episodes of {cfg.env.episode_steps} steps, user seeds {metrics['seeds'][0]}..{metrics['seeds'][1]}, "
             f"held-out scenes {metrics['held_out_scenes'][0]}..{metrics['held_out_scenes'][1]}, the {metrics['held_out_utterances']} test prompts "
             "of the dialogue corpus as the users' utterances (none used in training or model selection).", "",
             "## Robot Secure Rate (eq. 5) and reward", "",
             markdown_table(["policy", "RSR", "worst episode RSR", "mean episode reward", "positive mood share"],
                            [[k, f"{r['rsr']:.5f}", f"{r['episode_rsr'].min():.3f}", r["mean_reward"], r["positive_mood_share"]]
                             for k, r in results.items()]), "",
             "## Targets", "", targets_table(target_rows), "",
             "## Action frequencies", "",
             markdown_table(["policy", *ACTIONS], [[n, *[r["action_freq"][a] for a in ACTIONS]] for n, r in results.items()]), "",
             "## What the robot asked and said (ddqn)", "",
             markdown_table(["quantity", "value"], [
                 ["asks / chats in all episodes", f"{metrics['asks']} / {metrics['chats']}"],
                 ["asked questions relevant and answerable", metrics["question_relevant_share"]],
                 ["distinct questions per 100 asks about one scene (mean over scenes; with the robot's memory)", metrics["questions"]["distinct_per_100_asks"]],
                 ["... fewest over the scenes", metrics["questions"]["min_distinct_per_100_asks"]],
                 ["... the VQG alone (distinct first questions of 100 draws)", metrics["questions"]["distinct_first_per_100_asks"]],
                 ["relevant and answerable over those 100 asks per scene", metrics["questions"]["relevant_share"]],
                 ["replies in which the judge reads the intended style", metrics["reply_style_accuracy"]],
                 ["self-BLEU of the styled against the raw reply", metrics["reply_self_bleu"]],
                 ["share of replies in the positive style", metrics["positive_style_share"]],
                 ["all test utterances: judge reads positive when positive was asked", metrics["styles_all_utterances"]["judge_reads_positive"]],
                 ["all test utterances: judge reads negative when negative was asked", metrics["styles_all_utterances"]["judge_reads_negative"]],
             ]), "",
             f"The storyboard of evaluation episode {cfg.eval.plot_episode}: [{metrics['storyboard']}]({metrics['storyboard']}).", "",
             "![drives and mood](storyboard/drives_mood.png)", ""]
    if training and training.get("dev_history"):
        h = training["dev_history"]
        line_plot(run.dir / "dev_curve.png", [d["frames"] for d in h], {"dev mean episode reward": [d["mean_reward"] for d in h]},
                  title="social robot DDQN: dev reward during training", xlabel="frames", ylabel="reward")
        lines += ["## Training", "", markdown_table(["frames", "dev RSR", "dev mean reward"], [[d["frames"], d["rsr"], d["mean_reward"]] for d in h]), "",
                  "![dev curve](dev_curve.png)", ""]
    chats = results["ddqn"]["chats"][:10]
    if chats:
        rows = [[c["utterance"], c["raw_reply"], c["reply"], c["reply_style"], c["judged_style"]] for c in chats]
        lines += ["## First chat turns (ddqn)", "", markdown_table(["utterance", "raw reply", "styled reply", "style", "judge"], rows), ""]
    asks = results["ddqn"]["asks"][:10]
    if asks:
        lines += ["## First questions (ddqn)", "", markdown_table(["scene", "question", "answer"],
                                                             [[a["scene_seed"], a["question"], a["answer"] or "(irrelevant)"] for a in asks]), ""]
    if notes:
        lines += ["## Notes", "", *[f"- {n}" for n in notes], ""]
    return "\n".join(lines)
