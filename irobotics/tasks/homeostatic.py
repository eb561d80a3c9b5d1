"""Homeostatic robot task (Wu et al., iRobotics 2(3), 2019): train the Dueling DQN (or SB3's DQN), evaluate
it against the baselines by the Robot Secure Rate (Wu et al. eq. (5)). The paper's figures and the targets
are ``eval.paper`` / ``eval.targets`` of the experiment YAML."""

from __future__ import annotations

import logging
from dataclasses import asdict
from pathlib import Path

import numpy as np

from irobotics.agents.common.device import resolve_device
from irobotics.agents.dqn.baselines import GreedyPolicy, RandomPolicy, train_sb3_dqn
from irobotics.agents.dqn.config import DuelingDQNConfig, SB3DQNConfig
from irobotics.agents.loading import load_checkpoint
from irobotics.checkpoint import read_meta, save_checkpoint
from irobotics.config import RunConfig
from irobotics.envs.homeostatic.config import ACTIONS, DRIVES, HomeostaticConfig
from irobotics.envs.homeostatic.rollout import rollout
from irobotics.errors import ConfigError
from irobotics.evaluation import baseline_policies, checkpoint_path, score_targets, targets_met
from irobotics.report import line_plot, markdown_table, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)


def _checkpoint_config(cfg: RunConfig) -> dict:
    return {"experiment": cfg.experiment, "seed": cfg.seed, "env": asdict(cfg.env), "agent": asdict(cfg.agent)}


# -- train -------------------------------------------------------------------------------------
def train(cfg: RunConfig, run: Run) -> dict:
    if not isinstance(cfg.env, HomeostaticConfig):
        raise ConfigError("env: the homeostatic task needs env=homeostatic (or another personality of it)")
    if isinstance(cfg.agent, DuelingDQNConfig):
        training = _train_ddqn(cfg, run)
    elif isinstance(cfg.agent, SB3DQNConfig):
        training = _train_sb3(cfg, run)
    else:
        raise ConfigError(f"agent: the homeostatic task trains ddqn or sb3_dqn, got {type(cfg.agent).__name__}")
    log.info("trained %s: %d training episodes", cfg.experiment, len(training["episode_rewards"]))
    return evaluate(cfg, run, checkpoint=run.checkpoint_dir)


def _train_ddqn(cfg: RunConfig, run: Run) -> dict:
    from irobotics.agents.dqn.train import DuelingDQNTrainer

    trainer = DuelingDQNTrainer(cfg.env, cfg.agent, cfg.seed, device=str(resolve_device(cfg.device)))
    if cfg.resume:
        trainer.load_state_dict(run.resume_state())
        log.info("resumed from %s at frame %d", run.state_dir, trainer.frames)

    def save(tr: DuelingDQNTrainer) -> None:
        # checkpoint/ first (the best-so-far policy), then train_state/: a kill between the two
        # resumes from the previous state and simply redoes the work.
        best = tr.best_state if tr.best_state is not None else {k: v.cpu() for k, v in tr.network.state_dict().items()}
        save_checkpoint(run.checkpoint_dir, best, _checkpoint_config(cfg), kind="homeostatic_ddqn",
                        experiment=cfg.experiment, step=tr.frames, metrics={"dev": tr.result.best_dev},
                        extra_meta={"training": _training_summary(tr.result.episode_rewards, tr.result.episode_rsr, tr.result.dev_history)})
        run.save_train_state(tr.state_dict())

    result = trainer.run(log=run.scalar, on_checkpoint=save, progress=cfg.progress, log_every=cfg.logger.log_every)
    return _training_summary(result.episode_rewards, result.episode_rsr, result.dev_history)


def _train_sb3(cfg: RunConfig, run: Run) -> dict:
    state = run.state_dir / "sb3_dqn"
    if cfg.resume:
        run.require_resumable(state)
    policy, rewards = train_sb3_dqn(cfg.env, cfg.agent, cfg.seed, progress=cfg.progress, state_dir=state,
                                    tb_dir=str(run.dir / "tb") if cfg.logger.enabled and cfg.logger.name == "tensorboard" else None,
                                    device=str(resolve_device(cfg.device)), log_every=cfg.logger.log_every)
    dev = rollout(policy.act, cfg.env, [500_000 + i for i in range(16)], trace_episode=None)
    summary = _training_summary(rewards, [], [{"frames": cfg.agent.total_timesteps, "rsr": dev["rsr"], "mean_reward": dev["mean_reward"]}])
    save_checkpoint(run.checkpoint_dir, policy.q_net.state_dict(), _checkpoint_config(cfg), kind="homeostatic_sb3_dqn",
                    experiment=cfg.experiment, step=cfg.agent.total_timesteps, metrics={"dev": summary["dev_history"][-1]},
                    extra_meta={"training": summary})
    return summary


def _training_summary(rewards, rsr, dev_history) -> dict:
    return {"episode_rewards": [float(r) for r in rewards], "episode_rsr": [float(r) for r in rsr], "dev_history": list(dev_history)}


# -- evaluate ----------------------------------------------------------------------------------
def _policies(cfg: RunConfig, path: Path) -> tuple[dict, list[str]]:
    """The evaluated policy first, then the baselines of ``eval.baselines``; plus notes on skipped ones."""
    main = load_checkpoint(path)
    name = "ddqn" if main.__class__.__name__ == "DuelingDQNPolicy" else "sb3_dqn"

    def sb3_dqn():
        p = cfg.eval.baseline_checkpoints.get("sb3_dqn")
        if p and Path(p).exists():
            return load_checkpoint(p).act
        return f"sb3_dqn skipped: no checkpoint at {p!r} (train it: python train.py experiment=homeostatic_sb3_dqn)"

    builders = {"greedy": lambda: GreedyPolicy(cfg.env).act, "random": lambda: RandomPolicy(cfg.seed).act, "sb3_dqn": sb3_dqn}
    baselines, notes = baseline_policies([b for b in cfg.eval.baselines if b != name], builders)
    return {name: main.act, **baselines}, notes


def evaluate(cfg: RunConfig, run: Run, checkpoint: Path | str | None = None) -> dict:
    path = checkpoint_path(cfg, checkpoint)
    policies, notes = _policies(cfg, path)
    seeds = cfg.eval.episode_seeds()
    results = {name: rollout(act, cfg.env, seeds, trace_episode=cfg.eval.plot_episode) for name, act in policies.items()}
    training = read_meta(path).get("training")
    metrics = {
        "experiment": cfg.experiment,
        "episodes": len(seeds),
        "seeds": [seeds[0], seeds[-1]],
        "rsr": {k: r["rsr"] for k, r in results.items()},
        "mean_reward": {k: r["mean_reward"] for k, r in results.items()},
        "min_episode_rsr": {k: float(r["episode_rsr"].min()) for k, r in results.items()},
        "action_freq": {k: r["action_freq"] for k, r in results.items()},
        "positive_mood_share": {k: r["positive_mood_share"] for k, r in results.items()},
        "paper": dict(cfg.eval.paper),
    }
    rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(rows)
    run.write_metrics(metrics)
    run.write_report(_report(cfg, run, results, metrics, rows, training, notes))
    return metrics


def _report(cfg: RunConfig, run: Run, results: dict, metrics: dict, target_rows: list[dict], training: dict | None,
            notes: list[str]) -> str:
    main = next(iter(results))
    paper = cfg.eval.paper
    lines = [f"# {cfg.experiment}: homeostatic social robot", "",
             f"{metrics['episodes']} evaluation episodes of {cfg.env.episode_steps} steps, seeds "
             f"{metrics['seeds'][0]}..{metrics['seeds'][1]} (never used in training or model selection).", ""]
    rows = [[name, f"{r['rsr']:.5f}", f"{r['episode_rsr'].min():.3f}", r["mean_reward"], r["positive_mood_share"]]
            for name, r in results.items()]
    rows += [["paper: Wu et al. (DDQN)", f"{paper['rsr']:.4f}", "n/a", paper["test_reward"], "n/a"],
             ["paper: Yang et al. [17]", f"{paper['rsr_yang']:.2f}", "n/a", "n/a", "n/a"],
             ["paper: Lin et al. [16]", f"{paper['rsr_lin']:.2f}", "n/a", "n/a", "n/a"]]
    lines += ["## Robot Secure Rate (eq. 5) and reward", "",
              markdown_table(["policy", "RSR", "worst episode RSR", "mean episode reward", "positive mood share"], rows), "",
              f"Rewards are not directly comparable with the paper's {paper['test_reward']}: the paper gives neither its drive dynamics "
              "nor its episode length, kappa, lambda or nu, and the reward scale depends on all of them (here "
              f"kappa={cfg.env.kappa}, lambda={cfg.env.lam}, nu={cfg.env.nu}, {cfg.env.episode_steps} steps). "
              "RSR is comparable in definition (share of steps with every drive < 0.9), not in environment.", ""]
    lines += ["## Targets", "", targets_table(target_rows), ""]
    lines += ["## Action frequencies", "",
              markdown_table(["policy", *ACTIONS], [[n, *[r["action_freq"][a] for a in ACTIONS]] for n, r in results.items()]), ""]
    if training and training.get("episode_rewards"):
        rewards = np.asarray(training["episode_rewards"])
        k = 30
        n = len(rewards) // k
        if n >= 1:
            avg = rewards[: n * k].reshape(n, k).mean(1)
            line_plot(run.dir / "training_reward.png", np.arange(1, n + 1) * k, {"episode reward (mean of 30)": avg},
                      title="Training reward, averaged every 30 episodes (cf. paper Fig. 8)", xlabel="episode", ylabel="reward")
            lines += ["## Training", "", f"{len(rewards)} training episodes (all robots, exploration on).", "",
                      "![training reward](training_reward.png)", ""]
        if training.get("dev_history"):
            lines += [markdown_table(["frames", "dev RSR", "dev mean reward"],
                                     [[d["frames"], d["rsr"], d["mean_reward"]] for d in training["dev_history"]]), ""]
    tr = results[main]["trace"]
    if tr is not None:
        t = np.arange(1, len(tr["mood_value"]) + 1)
        line_plot(run.dir / "episode_drives.png", t, {d: tr["drives"][:, i] for i, d in enumerate(DRIVES)},
                  title=f"{main}: drives in evaluation episode {cfg.eval.plot_episode}", xlabel="step", ylabel="drive",
                  hlines={"insecure (0.9)": 0.9})
        line_plot(run.dir / "episode_mood.png", t, {"mood value v (eq. 4)": tr["mood_value"]},
                  title=f"{main}: mood in evaluation episode {cfg.eval.plot_episode} (cf. paper Fig. 9)", xlabel="step",
                  ylabel="v", hlines={f"eta = {cfg.env.mood_eta}": cfg.env.mood_eta})
        lines += ["## One evaluation episode (cf. paper Fig. 9)", "", "![drives](episode_drives.png)", "", "![mood](episode_mood.png)", ""]
    if notes:
        lines += ["## Notes", "", *[f"- {n}" for n in notes], ""]
    return "\n".join(lines)
