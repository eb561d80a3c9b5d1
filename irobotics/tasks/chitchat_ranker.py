"""Response ranker of the robot's chit-chat (:mod:`irobotics.agents.chitchat.ranker`): train the dual encoder on
the Chit-Chat Challenge training conversations, build the reply pool, and score response selection on the test
conversations: hits@1 among ``agent.candidates`` (the true reply and others drawn from other test conversations
with ``eval.seed``), for the trained ranker, its untrained start (plain MiniLM cosine) and a TF-IDF cosine
baseline. The targets are ``eval.targets`` of ``configs/experiment/chitchat_ranker.yaml``."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import torch

from irobotics.agents.chitchat.encoder import known_words
from irobotics.agents.chitchat.ranker import DualEncoder, RankerConfig, ResponseRanker, build_pool, draw_negatives, embed_examples, hits_at_1
from irobotics.agents.loading import load_checkpoint
from irobotics.config import RunConfig
from irobotics.datasets.chitchat_corpus import ChitChatCorpusConfig, pairs
from irobotics.errors import ConfigError
from irobotics.evaluation import checkpoint_path, score_targets, targets_met
from irobotics.report import line_plot, markdown_table, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)


def _check(cfg: RunConfig) -> None:
    if not isinstance(cfg.agent, RankerConfig):
        raise ConfigError(f"agent: the chitchat_ranker task needs agent=chitchat_ranker, got {type(cfg.agent).__name__}")
    if not isinstance(cfg.data, ChitChatCorpusConfig):
        raise ConfigError(f"data: the chitchat_ranker task needs dataset=chitchat_corpus, got {type(cfg.data).__name__}")


def _embedded(cfg: RunConfig, split: str, encoder):
    ex = pairs(split, cfg.data.context, cfg.data.max_words)
    log.info("%s: %d examples; embedding (cached in %s)", split, len(ex), cfg.data.cache_dir)
    return ex, embed_examples(ex, encoder, cfg.data.cache_dir, progress=cfg.progress)


def train(cfg: RunConfig, run: Run) -> dict:
    from irobotics.agents.chitchat.encoder import SentenceEncoder
    from irobotics.agents.chitchat.ranker_train import RankerTrainer
    from irobotics.agents.common.device import resolve_device

    _check(cfg)
    resolve_device(cfg.device)  # the ranker trains on the CPU: 384 x 384 matrices on precomputed embeddings
    encoder = SentenceEncoder.shared()
    train_ex, train_emb = _embedded(cfg, "train", encoder)
    _, dev_emb = _embedded(cfg, "dev", encoder)
    trainer = RankerTrainer(train_emb, dev_emb, cfg.agent, cfg.seed)
    if cfg.resume:
        trainer.load_state_dict(run.resume_state())
        log.info("resumed from %s at step %d", run.state_dir, trainer.step)
    texts, counts = build_pool(train_ex, cfg.agent.pool_size, known_words())
    index = {t: i for i, t in enumerate(train_emb.reply_text)}
    pool_raw = train_emb.reply[[index[t] for t in texts]]
    log.info("pool: %d replies of %d training replies", len(texts), len(train_ex))

    def save(tr: RankerTrainer) -> None:
        model = tr.best_model()
        with torch.no_grad():
            vectors = model.reply(torch.from_numpy(pool_raw)).numpy()
        ResponseRanker(model, texts, vectors, counts, cfg.agent, encoder).save(
            run.checkpoint_dir, cfg.experiment, tr.best_step, metrics={"dev_hits_at_1": tr.best_hits},
            extra_meta={"training": {"history": tr.history, "seconds": tr.seconds}})
        run.save_train_state(tr.state_dict())

    log.info("training on %d examples, %d dev examples; untrained dev hits@1 %.4f", len(train_emb.reply), len(dev_emb.reply),
             trainer.history[0]["dev_hits_at_1"])
    trainer.run(save=save, scalar=run.scalar, progress=cfg.progress)
    return evaluate(cfg, run, checkpoint=run.checkpoint_dir)


def tfidf_hits(last: list[str], replies: list[str], negatives: np.ndarray, rows: np.ndarray | None = None) -> float:
    """hits@1 of the TF-IDF cosine between the last turn and each candidate reply (fitted on the test replies); the
    true reply of example ``i`` is ``replies[rows[i]]`` (default ``i``)."""
    from sklearn.feature_extraction.text import TfidfVectorizer

    vec = TfidfVectorizer().fit(replies + last)
    q, r = vec.transform(last), vec.transform(replies)
    true = np.asarray(q.multiply(r[np.arange(len(last)) if rows is None else np.asarray(rows)]).sum(1)).ravel()
    neg = np.stack([np.asarray(q[i].dot(r[negatives[i]].T).todense()).ravel() for i in range(len(last))])
    return float((true[:, None] > neg).all(1).mean())


def evaluate(cfg: RunConfig, run: Run, checkpoint: Path | str | None = None) -> dict:
    from irobotics.checkpoint import read_meta

    _check(cfg)
    path = checkpoint_path(cfg, checkpoint)
    ranker: ResponseRanker = load_checkpoint(path)
    test_ex, test = _embedded(cfg, "test", ranker.encoder)
    neg = draw_negatives(test.conversation, cfg.agent.candidates, cfg.eval.base_seed())
    hits = {"ranker": hits_at_1(ranker.model, test.last, test.prev, test.reply, neg),
            "minilm_cosine": hits_at_1(DualEncoder().eval(), test.last, test.prev, test.reply, neg),
            "tfidf": tfidf_hits([e.context[-1] for e in test_ex], test.reply_text, neg),
            "chance": 1.0 / cfg.agent.candidates}
    metrics = {"experiment": cfg.experiment, "test_examples": len(test.reply), "candidates": cfg.agent.candidates,
               "pool_size": len(ranker.texts), "hits_at_1": hits, "eval_seed": cfg.eval.base_seed(), "paper": dict(cfg.eval.paper)}
    rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(rows)
    run.write_metrics(metrics)
    training = read_meta(path).get("training") or {}
    lines = [f"# {cfg.experiment}: the chit-chat's response ranker", "",
             f"Response selection on the {len(test.reply)} test examples of the Chit-Chat Challenge conversations (split by "
             f"conversation, irobotics/datasets/chitchat_corpus.py): the true reply among {cfg.agent.candidates} candidates "
             f"(the others from other test conversations, drawn with eval.seed {cfg.eval.base_seed()}).", "",
             markdown_table(["scorer", "hits@1"], [[k, v] for k, v in hits.items()]), "",
             f"Pool: {len(ranker.texts)} replies of the training conversations (irobotics/agents/chitchat/ranker.py:pool_filter).", "",
             "## Targets", "", targets_table(rows), ""]
    hist = training.get("history") or []
    if hist:
        line_plot(run.dir / "dev_curve.png", np.array([h["step"] for h in hist]), {"dev hits@1": [h["dev_hits_at_1"] for h in hist]},
                  title="ranker: dev hits@1 during training", xlabel="optimisation step", ylabel="hits@1")
        lines += ["## Training", "", "![dev curve](dev_curve.png)", ""]
    run.write_report("\n".join(lines))
    return metrics
