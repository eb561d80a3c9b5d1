"""Chit-chat task (Wu et al. 2019, Section III-C): train the seq2seq-with-attention chit-chat on the
chatterbot-corpus English pairs and score it against the retrieval baseline on the test pairs (BLEU,
distinct-1/2, the acceptability proxy of :mod:`irobotics.agents.chitchat.metrics`). The targets are
``eval.targets`` of ``configs/experiment/chitchat.yaml``."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from irobotics.agents.chitchat.config import ChitChatConfig
from irobotics.agents.chitchat.metrics import score_replies
from irobotics.agents.chitchat.retrieval import RetrievalBot
from irobotics.agents.loading import load_checkpoint
from irobotics.config import RunConfig
from irobotics.datasets.dialogue import DialogueDataConfig, grouped, load_pairs
from irobotics.errors import ConfigError
from irobotics.evaluation import checkpoint_path, score_targets, targets_met
from irobotics.report import line_plot, markdown_table, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)


def _check(cfg: RunConfig) -> None:
    if not isinstance(cfg.agent, ChitChatConfig):
        raise ConfigError(f"agent: the chitchat task needs agent=chitchat, got {type(cfg.agent).__name__}")
    if not isinstance(cfg.data, DialogueDataConfig):
        raise ConfigError(f"data: the chitchat task needs dataset=dialogue, got {type(cfg.data).__name__}")


def train(cfg: RunConfig, run: Run) -> dict:
    from irobotics.agents.chitchat.train import ChitChatTrainer
    from irobotics.agents.common.device import resolve_device

    _check(cfg)
    device = resolve_device(cfg.device)
    data = load_pairs(cfg.data.directory, cfg.data.max_tokens)
    trainer = ChitChatTrainer(data["train"], data["dev"], cfg.agent, cfg.seed, min_count=cfg.data.min_count, max_tokens=cfg.data.max_tokens,
                              device=device)
    if cfg.resume:
        trainer.load_state_dict(run.resume_state())
        log.info("resumed from %s at step %d", run.state_dir, trainer.step)

    def save(tr: ChitChatTrainer) -> None:
        # checkpoint/ (best on dev so far) first, then train_state/: a kill between the two redoes a little work
        tr.best_bot().save(run.checkpoint_dir, cfg.experiment, tr.best_step,
                           metrics={"dev_bleu": tr.best_bleu}, extra_meta={"training": {"history": tr.history, "seconds": tr.seconds}})
        run.save_train_state(tr.state_dict())

    log.info("training on %d pairs (vocabulary %d), %d dev pairs", len(data["train"]), len(trainer.vocab), len(data["dev"]))
    trainer.run(scalar=run.scalar, save=save, progress=cfg.progress)
    return evaluate(cfg, run, checkpoint=run.checkpoint_dir)


def evaluate(cfg: RunConfig, run: Run, checkpoint: Path | str | None = None) -> dict:
    from irobotics.agents.common.device import resolve_device
    from irobotics.checkpoint import read_meta

    _check(cfg)
    device = resolve_device(cfg.device)
    path = checkpoint_path(cfg, checkpoint)
    bot = load_checkpoint(path).to(device)
    data = load_pairs(cfg.data.directory, cfg.data.max_tokens)
    prompts, refs = grouped(data["test"])
    retrieval = RetrievalBot([p.prompt for p in data["train"]], [p.reply for p in data["train"]], cfg.data.max_tokens)
    replies = {"seq2seq": bot.reply(prompts), "retrieval": retrieval.reply(prompts)}
    scores = {k: score_replies(v, refs) for k, v in replies.items()}
    metrics = {"experiment": cfg.experiment, "test_prompts": len(prompts), "test_pairs": len(data["test"]),
               "train_pairs": len(data["train"]), "dev_pairs": len(data["dev"]),
               **{m: {k: s[m] for k, s in scores.items()} for m in ("bleu", "distinct_1", "distinct_2", "accept_share", "well_formed_share")},
               "paper": dict(cfg.eval.paper)}
    rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(rows)
    run.write_metrics(metrics)
    run.write_report(_report(cfg, run, metrics, rows, prompts, refs, replies, read_meta(path).get("training")))
    return metrics


def _report(cfg, run, metrics, rows, prompts, refs, replies, training) -> str:
    lines = [f"# {cfg.experiment}: seq2seq chit-chat with attention (Wu et al. 2019, Section III-C)", "",
             f"chatterbot-corpus English: {metrics['train_pairs']} training, {metrics['dev_pairs']} dev and "
             f"{metrics['test_pairs']} test pairs ({metrics['test_prompts']} distinct test prompts; every reply of a test "
             "prompt is one of its references). Split by the hash of the prompt (irobotics/datasets/dialogue.py).", "",
             markdown_table(["system", "BLEU", "distinct-1", "distinct-2", "accepted (proxy)", "well formed"],
                            [[k, metrics["bleu"][k], metrics["distinct_1"][k], metrics["distinct_2"][k], metrics["accept_share"][k],
                              metrics["well_formed_share"][k]] for k in replies]), "",
             "Accepted (proxy): well formed and a content-word unigram F1 >= 0.3 against a reference reply "
             "(irobotics/agents/chitchat/metrics.py); a lower bound on what a reader would accept.", "",
             "## Targets", "", targets_table(rows), "",
             "## Test replies (first 15 prompts)", "",
             markdown_table(["prompt", "seq2seq", "retrieval", "a reference"],
                            [[p, replies["seq2seq"][i], replies["retrieval"][i], refs[i][0]] for i, p in enumerate(prompts[:15])]), ""]
    hist = (training or {}).get("history") or []
    if hist:
        steps = np.array([h["step"] for h in hist])
        line_plot(run.dir / "dev_curve.png", steps, {"dev BLEU": [h["bleu"] for h in hist],
                                                     "dev accepted x 100": [100 * h["accept_share"] for h in hist]},
                  title="chit-chat: dev scores during training", xlabel="optimisation step", ylabel="score")
        lines += ["## Training", "", "![dev curve](dev_curve.png)", ""]
    return "\n".join(lines)
