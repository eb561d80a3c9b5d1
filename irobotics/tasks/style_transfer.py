"""Mood-conditioned text style transfer on Yelp (Wu et al. 2019, Sections II-B, III-C, IV-B).

Experiments (``configs/experiment/``):

* ``style_evaluators``: trains the TextCNN judge (transfer accuracy) and the LSTM language model
  (perplexity) once; published under ``checkpoints/style_evaluators/judge/`` and ``checkpoints/style_evaluators/lm/``.
* ``style_transfer_paper``: the paper's cross-aligned model with style auto-encoder, N+1 discriminator and
  cycle loss (agent ``cross_aligned``); ``style_transfer_shen`` / ``style_transfer_no_style_ae``: the Table IV
  ablations (config switches of the same agent).
* ``style_transfer``: the stronger mask-and-infill model (agent ``mask_infill``).

``evaluate`` scores the checkpoint (and every ``eval.baseline_checkpoints`` entry) on ``data.test_files``
(default: the vendored dev split): transfer accuracy by the judge, self-BLEU against the sources, BLEU
against ``data.reference_file`` when given, perplexity by the LM, speed, and Table V-style examples;
``report.md`` puts the paper's Table IV (``eval.paper.table_iv``) next to the measured figures.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np

from irobotics.agents.common.bleu import corpus_bleu
from irobotics.agents.style_transfer.config import CrossAlignedConfig, MaskInfillConfig, StyleEvaluatorsConfig
from irobotics.checkpoint import repo_path
from irobotics.config import RunConfig
from irobotics.datasets.config import YelpDataConfig
from irobotics.errors import CheckpointError, ConfigError
from irobotics.evaluation import checkpoint_path, score_targets, targets_met
from irobotics.report import markdown_table, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)


def _check(cfg: RunConfig) -> YelpDataConfig:
    if not isinstance(cfg.data, YelpDataConfig):
        raise ConfigError("dataset: the style_transfer task needs dataset=yelp")
    if not isinstance(cfg.agent, (StyleEvaluatorsConfig, CrossAlignedConfig, MaskInfillConfig)):
        raise ConfigError("agent: the style_transfer task needs agent=style_evaluators, cross_aligned or mask_infill")
    return cfg.data


def load_data(d: YelpDataConfig):
    from irobotics.datasets.yelp import load_vendored

    return load_vendored(max_len=d.max_len)


def build_vocab(d: YelpDataConfig, train):
    from irobotics.agents.style_transfer.vocab import Vocab

    return Vocab.build(train.sentences, min_count=d.min_count, max_len=d.max_len)


def _load_or_none(path: Path, device):
    from irobotics.agents.loading import load_checkpoint

    return load_checkpoint(path).to(device) if (path / "meta.json").exists() else None


# -- train -----------------------------------------------------------------------------------------
def train(cfg: RunConfig, run: Run) -> dict:
    from irobotics.agents.common.device import resolve_device

    d = _check(cfg)
    device = resolve_device(cfg.device)
    if isinstance(cfg.agent, StyleEvaluatorsConfig):
        return _train_evaluators(cfg, run, device)
    data = load_data(d)
    vocab = build_vocab(d, data["train"])
    t0 = time.time()
    if isinstance(cfg.agent, CrossAlignedConfig):
        from irobotics.agents.style_transfer.cross_aligned import train_cross_aligned

        translator, info = train_cross_aligned(vocab, data, cfg.agent, d, seed=cfg.seed, run=run, progress=cfg.progress, device=device)
    else:
        from irobotics.agents.style_transfer.infill import train_mask_infill

        translator, info = train_mask_infill(vocab, data, cfg.agent, d, seed=cfg.seed, run=run, progress=cfg.progress, device=device)
    info["wall_clock_s_this_process"] = time.time() - t0
    info["num_threads"] = cfg.num_threads
    translator.save(run.checkpoint_dir, experiment=cfg.experiment, extra_meta={"training": info})
    log.info("trained %s: %.0f s of training", cfg.experiment, info.get("seconds_total", 0))
    return evaluate(cfg, run, checkpoint=run.checkpoint_dir)


def _train_evaluators(cfg: RunConfig, run: Run, device) -> dict:
    from irobotics.agents.style_transfer.lm import train_lm
    from irobotics.agents.style_transfer.textcnn import train_judge

    d, a = cfg.data, cfg.agent
    data = load_data(d)
    train_c, dev = data["train"], data["dev"]
    vocab = build_vocab(d, train_c)
    log.info("vocabulary: %d types (min count %d); train %d dev %d", len(vocab), d.min_count, len(train_c), len(dev))
    info = {}
    judge = _load_or_none(run.dir / "judge", device)
    if judge is None:
        judge, info["judge"] = train_judge(vocab, train_c.sentences, train_c.labels, a.judge, seed=cfg.seed, run=run,
                                           progress=cfg.progress, save_every=a.save_every, max_len=d.max_len, device=device)
        info["judge"]["dev_accuracy"] = judge.accuracy(dev.sentences, dev.labels)
        judge.save(run.dir / "judge", experiment=cfg.experiment, metrics={"dev_accuracy": info["judge"]["dev_accuracy"]},
                   extra_meta={"training": info["judge"]})
    else:
        info["judge"] = {"dev_accuracy": judge.accuracy(dev.sentences, dev.labels), "resumed": True}
    log.info("judge dev accuracy %.4f", info["judge"]["dev_accuracy"])
    lm = _load_or_none(run.dir / "lm", device)
    if lm is None:
        lm, info["lm"] = train_lm(vocab, train_c.sentences, a.lm, seed=cfg.seed + 1, run=run, progress=cfg.progress,
                                  save_every=a.save_every, max_len=d.max_len, device=device)
        info["lm"]["dev_perplexity"] = lm.perplexity(dev.sentences)
        lm.save(run.dir / "lm", experiment=cfg.experiment, metrics={"dev_perplexity": info["lm"]["dev_perplexity"]},
                extra_meta={"training": info["lm"]})
    else:
        info["lm"] = {"dev_perplexity": lm.perplexity(dev.sentences), "resumed": True}
    log.info("LM dev perplexity %.2f", info["lm"]["dev_perplexity"])
    metrics = {"experiment": cfg.experiment, "vocab_size": len(vocab), "train_sentences": len(train_c),
               "judge_dev_accuracy": info["judge"]["dev_accuracy"], "paper_judge_accuracy": cfg.eval.paper["judge_accuracy"] / 100,
               "lm_dev_perplexity": info["lm"]["dev_perplexity"], "training": info}
    run.write_metrics(metrics)
    run.write_report("\n".join([
        f"# {cfg.experiment}: the evaluators of text style transfer", "",
        f"Vocabulary {len(vocab)} types (training words seen >= {d.min_count} times; training sentences <= {d.max_len} tokens).", "",
        markdown_table(["evaluator", "dev figure", "paper", "training s"], [
            ["TextCNN judge (accuracy)", info["judge"]["dev_accuracy"], cfg.eval.paper["judge_accuracy"] / 100, info["judge"].get("seconds", float("nan"))],
            ["LSTM LM (perplexity)", info["lm"]["dev_perplexity"], "n/a", info["lm"].get("seconds", float("nan"))]]),
        "", f"Checkpoints: `{run.dir / 'judge'}` and `{run.dir / 'lm'}` (publish them to `{d.judge_checkpoint}` / `{d.lm_checkpoint}`).", ""]))
    return metrics


# -- evaluate --------------------------------------------------------------------------------------
VARIANT_OF_ROW = {"Shen et al. (2017): cross-aligned auto-encoder": "style_transfer_shen",
                  "Ours (W/O style auto-encoder)": "style_transfer_no_style_ae",
                  "Ours (W/ style auto-encoder)": "style_transfer_paper"}
TABLE_V = [("pretty good , how about you ?", "positive"), ("no , i feel very sad today .", "negative"),
           ("it is very delicious !", "positive"), ("it is gross .", "negative")]


def test_corpus(d: YelpDataConfig):
    from irobotics.datasets.yelp import load_test_files

    corpus = load_test_files(d.test_files) if d.test_files else load_data(d)["dev"]
    if d.max_test:
        keep = [i for s in (0, 1) for i in [j for j, y in enumerate(corpus.labels) if y == s][: d.max_test]]
        corpus.sentences = [corpus.sentences[i] for i in keep]
        corpus.labels = [corpus.labels[i] for i in keep]
    return corpus


def _evaluator(path: str, what: str):
    p = repo_path(path)
    if not (p / "meta.json").exists():
        raise CheckpointError(f"data.{what}: {p} not found; train it with `python train.py experiment=style_evaluators` "
                              "and publish runs/style_evaluators/<date>/{judge,lm}")
    from irobotics.agents.loading import load_checkpoint

    return load_checkpoint(p)


def score_outputs(sources: list[str], labels: list[int], outputs: list[str], judge, lm, references: dict | None) -> dict:
    targets = np.array([1 - y for y in labels])
    pred = judge.predict(outputs)
    labels_arr = np.asarray(labels)
    out = {"accuracy": float((pred == targets).mean()),
           "accuracy_to_positive": float((pred[labels_arr == 0] == 1).mean()) if (labels_arr == 0).any() else float("nan"),
           "accuracy_to_negative": float((pred[labels_arr == 1] == 0).mean()) if (labels_arr == 1).any() else float("nan"),
           "self_bleu": corpus_bleu(outputs, [[s] for s in sources]),
           "perplexity": lm.perplexity(outputs),
           "unchanged_fraction": float(np.mean([o == " ".join(s.split()) for o, s in zip(outputs, sources)]))}
    if references is not None:
        pairs = [(o, references[" ".join(s.split())]) for o, s in zip(outputs, sources) if " ".join(s.split()) in references]
        out["bleu"] = corpus_bleu([o for o, _ in pairs], [r for _, r in pairs]) if pairs else float("nan")
        out["bleu_sentences"] = len(pairs)
    return out


def transfer_corpus(translator, corpus, batch_size: int) -> tuple[list[str], float]:
    """Every sentence to the other style; returns (outputs in corpus order, sentences per second)."""
    translator.batch_size = batch_size
    outputs = [""] * len(corpus)
    t0 = time.perf_counter()
    for s, target in ((0, "positive"), (1, "negative")):
        idx = [i for i, y in enumerate(corpus.labels) if y == s]
        res = translator.transfer([corpus.sentences[i] for i in idx], target)
        for i, r in zip(idx, res):
            outputs[i] = r
    return outputs, len(corpus) / max(time.perf_counter() - t0, 1e-9)


def _meta(path: Path) -> dict:
    import json

    try:
        return json.loads((path / "meta.json").read_text())
    except (OSError, ValueError):
        return {}


def evaluate(cfg: RunConfig, run: Run, checkpoint=None) -> dict:
    import torch

    from irobotics.agents.common.device import resolve_device
    from irobotics.agents.loading import load_checkpoint
    from irobotics.datasets.yelp import read_references

    d = _check(cfg)
    device = resolve_device(cfg.device)
    if isinstance(cfg.agent, StyleEvaluatorsConfig):
        raise ConfigError(f"experiment {cfg.experiment}: the evaluators' figures come from training (python train.py "
                          f"experiment={cfg.experiment}); evaluate a style transfer experiment instead")
    main = checkpoint_path(cfg, checkpoint)
    torch.manual_seed(cfg.eval.base_seed())
    corpus = test_corpus(d)
    judge = _evaluator(d.judge_checkpoint, "judge_checkpoint").to(device)
    lm = _evaluator(d.lm_checkpoint, "lm_checkpoint").to(device)
    references = read_references(d.reference_file) if d.reference_file else None
    paths = {cfg.experiment: main}
    for name, p in cfg.eval.baseline_checkpoints.items():
        if name != cfg.experiment:
            paths[name] = repo_path(p)
    models, outputs, missing = {}, {}, []
    for name, p in paths.items():
        if not (p / "meta.json").exists():
            missing.append(name)
            continue
        tr = load_checkpoint(p).to(device)
        outs, speed = transfer_corpus(tr, corpus, d.batch_size)
        m = score_outputs(corpus.sentences, corpus.labels, outs, judge, lm, references)
        meta = _meta(p)
        train_info = (meta.get("extra") or meta).get("training", {}) if isinstance(meta, dict) else {}
        m.update(model=tr.name, checkpoint=str(p), sentences_per_s=speed, num_threads=torch.get_num_threads(),
                 training_seconds=train_info.get("seconds_total"), training_threads=train_info.get("num_threads"))
        models[name], outputs[name] = m, outs
        table_v = {st: tr.transfer([s for s, _ in TABLE_V], st) for st in ("negative", "positive")}
        m["table_v"] = [{"source": s, "to_negative": n, "to_positive": q} for (s, _), n, q in zip(TABLE_V, table_v["negative"], table_v["positive"])]
        log.info("%s: accuracy %.4f self-BLEU %.2f perplexity %.1f %.0f sentences/s%s", name, m["accuracy"], m["self_bleu"],
                 m["perplexity"], speed, f" BLEU {m['bleu']:.2f}" if "bleu" in m else "")
    copy = score_outputs(corpus.sentences, corpus.labels, [" ".join(s.split()) for s in corpus.sentences], judge, lm, references)
    first = models[cfg.experiment]
    metrics = {"experiment": cfg.experiment, "test_source": corpus.source, "sentences": len(corpus),
               "judge_accuracy_on_sources": judge.accuracy(corpus.sentences, corpus.labels),
               "source_perplexity": lm.perplexity(corpus.sentences),
               "accuracy": first["accuracy"], "self_bleu": first["self_bleu"], "perplexity": first["perplexity"],
               **({"bleu": first["bleu"]} if "bleu" in first else {}),
               "models": models, "copy_input_baseline": copy, "not_trained": missing,
               "paper_table_iv": dict(cfg.eval.paper["table_iv"]), "paper_judge_accuracy": cfg.eval.paper["judge_accuracy"] / 100}
    target_rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(target_rows)
    run.write_metrics(metrics)
    run.write_report(_report(cfg, metrics, corpus, outputs, target_rows))
    return metrics


def _report(cfg: RunConfig, m: dict, corpus, outputs: dict, target_rows: list[dict]) -> str:
    d = cfg.data
    models = m["models"]
    def f(v, scale=1.0):
        return "n/a" if v is None or (isinstance(v, float) and np.isnan(v)) else f"{v * scale:.2f}"

    lines = [f"# {cfg.experiment}: mood-conditioned text style transfer on Yelp", "",
             f"Test data: {m['sentences']} sentences from {m['test_source']}; every sentence is transferred to the other style. "
             f"Judge: TextCNN `{d.judge_checkpoint}` (accuracy on the untransferred test sentences: {m['judge_accuracy_on_sources']:.2%}; "
             f"the paper's judge: {cfg.eval.paper['judge_accuracy']} % on its test split). Perplexity: LSTM LM `{d.lm_checkpoint}` "
             f"(test sources: {m['source_perplexity']:.1f}). Self-BLEU: sacrebleu corpus BLEU of the outputs against their sources"
             + ("; BLEU: against the references of `" + str(d.reference_file) + "`." if d.reference_file else "."), "",
             "## Table IV of the paper next to the measured figures", ""]
    rows = []
    for row, paper in cfg.eval.paper["table_iv"].items():
        v = VARIANT_OF_ROW.get(row)
        meas = models.get(v, {}).get("accuracy") if v else None
        rows.append([row, f"{paper:.2f}", f(meas, 100) if meas is not None else ("not trained" if v is None or v not in models else "n/a"),
                     f(models[v]["self_bleu"]) if v in models else "", f(models[v]["perplexity"]) if v in models else "", v or "-"])
    for name, mm in models.items():
        if name not in VARIANT_OF_ROW.values():
            rows.append([f"{name} ({mm['model']})", "-", f(mm["accuracy"], 100), f(mm["self_bleu"]), f(mm["perplexity"]), name])
    c = m["copy_input_baseline"]
    rows.append(["copy the input (reference point)", "-", f(c["accuracy"], 100), f(c["self_bleu"]), f(c["perplexity"]), "-"])
    lines += [markdown_table(["method", "paper accuracy %", "measured accuracy %", "self-BLEU", "perplexity", "experiment"], rows), ""]
    if m["not_trained"]:
        lines += ["Listed but not found (not trained here): " + ", ".join(m["not_trained"]) + ".", ""]
    hdr = ["model", "accuracy %", "to positive %", "to negative %", "self-BLEU"] + (["BLEU (refs)"] if d.reference_file else []) + \
          ["perplexity", "unchanged %", "sentences/s", "training s"]
    rows = [[n, f(x["accuracy"], 100), f(x["accuracy_to_positive"], 100), f(x["accuracy_to_negative"], 100), f(x["self_bleu"])]
            + ([f(x.get("bleu"))] if d.reference_file else [])
            + [f(x["perplexity"]), f(x["unchanged_fraction"], 100), f"{x['sentences_per_s']:.0f}", f(x["training_seconds"])] for n, x in models.items()]
    lines += ["## All measured figures", "", markdown_table(hdr, rows), "",
              f"Speed: both directions of the whole test set, batch {d.batch_size}, {list(models.values())[0]['num_threads']} torch thread(s), CPU.", ""]
    lines += ["## Targets", "", targets_table(target_rows), ""]
    lines += ["## Examples (like the paper's Table V)", ""]
    for name, mm in models.items():
        lines += [f"### {name}", "", "The paper's Table V chit-chat sentences:", "",
                  markdown_table(["sentence", "to negative", "to positive"], [[e["source"], e["to_negative"], e["to_positive"]] for e in mm["table_v"]]), "",
                  "Test sentences:", ""]
        rows = []
        for s, direction in ((0, "negative -> positive"), (1, "positive -> negative")):
            idx = [i for i, y in enumerate(corpus.labels) if y == s][: d.examples]
            rows += [[direction, corpus.sentences[i], outputs[name][i]] for i in idx]
        lines += [markdown_table(["direction", "source", "output"], rows), ""]
    return "\n".join(lines)
