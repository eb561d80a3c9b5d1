"""The person's emotion for eq. 4 of Wu et al. 2019 (``beta_emotion``): train the reader of
:mod:`irobotics.agents.chitchat.emotion` on the annotated Chit-Chat Challenge utterances and on annotated turns people
say to the robot (``data/emotion/``, ``corpus_train.tsv`` and ``robot_train.tsv``; model selection on
``corpus_dev.tsv`` and ``robot_dev.tsv``) and score it against VADER on the held-out sets:
``corpus_test.tsv`` (utterances of the test conversations) and ``written_test.tsv`` (utterances a person says to
the robot, written for this evaluation, neutral small talk among them). Targets: ``eval.targets`` of
``configs/experiment/person_emotion.yaml``."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from irobotics.agents.chitchat.emotion import LABELS, EmotionConfig, EmotionReader, features, read_labelled, train_reader, vader_labels
from irobotics.agents.loading import load_checkpoint
from irobotics.config import RunConfig
from irobotics.datasets.chitchat_corpus import ChitChatCorpusConfig
from irobotics.errors import ConfigError
from irobotics.evaluation import checkpoint_path, score_targets, targets_met
from irobotics.report import markdown_table, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)
TEST_SETS = ("corpus_test", "written_test")
TRAIN_SETS, DEV_SETS = ("corpus_train", "robot_train"), ("corpus_dev", "robot_dev")


def _read(d: Path, names) -> tuple[list[str], np.ndarray]:
    parts = [read_labelled(d / f"{n}.tsv") for n in names]
    return [t for p in parts for t in p[0]], np.concatenate([p[1] for p in parts])


def _check(cfg: RunConfig) -> None:
    if not isinstance(cfg.agent, EmotionConfig):
        raise ConfigError(f"agent: the person_emotion task needs agent=person_emotion, got {type(cfg.agent).__name__}")
    if not isinstance(cfg.data, ChitChatCorpusConfig):
        raise ConfigError(f"data: the person_emotion task needs dataset=chitchat_corpus, got {type(cfg.data).__name__}")


def train(cfg: RunConfig, run: Run) -> dict:
    from irobotics.agents.chitchat.encoder import SentenceEncoder
    from irobotics.agents.common.device import resolve_device

    _check(cfg)
    resolve_device(cfg.device)
    encoder = SentenceEncoder.shared()
    d = Path(cfg.data.emotion_dir)
    tx, ty = _read(d, TRAIN_SETS)
    dx, dy = _read(d, DEV_SETS)
    log.info("training on %d annotated utterances (%s), %d dev", len(tx), dict(zip(LABELS, np.bincount(ty, minlength=3).tolist())), len(dx))
    linear, history = train_reader(features(tx, encoder), ty, features(dx, encoder), dy, cfg.agent, cfg.seed, scalar=run.scalar)
    best = max(history, key=lambda h: h["dev_accuracy"])
    EmotionReader(linear, cfg.agent, encoder).save(run.checkpoint_dir, cfg.experiment, best["epoch"],
                                                   metrics={"dev_accuracy": best["dev_accuracy"]}, extra_meta={"training": {"history": history}})
    return evaluate(cfg, run, checkpoint=run.checkpoint_dir)


def confusion(y: np.ndarray, pred: np.ndarray) -> list[list[int]]:
    m = np.zeros((3, 3), int)
    for a, b in zip(y, pred):
        m[a, b] += 1
    return m.tolist()


def evaluate(cfg: RunConfig, run: Run, checkpoint: Path | str | None = None) -> dict:
    _check(cfg)
    reader: EmotionReader = load_checkpoint(checkpoint_path(cfg, checkpoint))
    d = Path(cfg.data.emotion_dir)
    sets = {name: read_labelled(d / f"{name}.tsv") for name in TEST_SETS}
    sets["all"] = (sets["corpus_test"][0] + sets["written_test"][0], np.concatenate([sets["corpus_test"][1], sets["written_test"][1]]))
    acc: dict[str, dict[str, float]] = {"reader": {}, "vader": {}, "majority": {}}
    neutral_ok: dict[str, float] = {}
    conf = {}
    for name, (texts, y) in sets.items():
        pred = reader.proba(texts).argmax(1)
        vad = vader_labels(texts)
        acc["reader"][name] = float((pred == y).mean())
        acc["vader"][name] = float((vad == y).mean())
        acc["majority"][name] = float((y == 1).mean())
        neutral = y == 1
        neutral_ok[name] = float((pred[neutral] == 1).mean()) if neutral.any() else float("nan")
        conf[name] = {"reader": confusion(y, pred), "vader": confusion(y, vad)}
    metrics = {"experiment": cfg.experiment, "accuracy": acc, "neutral_read_neutral": neutral_ok, "confusion": conf,
               "sizes": {k: len(v[1]) for k, v in sets.items()}, "paper": dict(cfg.eval.paper)}
    rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(rows)
    run.write_metrics(metrics)
    lines = [f"# {cfg.experiment}: the person's emotion (eq. 4's beta)", "",
             "Accuracy on three classes (negative / neutral / positive) of the held-out annotated utterances:", "",
             markdown_table(["reader", *sets], [[k, *[v[s] for s in sets]] for k, v in acc.items()]), "",
             "Neutral utterances read as neutral by the reader: " + ", ".join(f"{k} {v:.3f}" for k, v in neutral_ok.items()), "",
             "Confusion of the reader on all held-out utterances (rows: annotated, columns: read; negative, neutral, positive):", "",
             markdown_table(["annotated", *LABELS], [[LABELS[i], *row] for i, row in enumerate(conf["all"]["reader"])]), "",
             "## Targets", "", targets_table(rows), ""]
    run.write_report("\n".join(lines))
    return metrics
