"""VQG trained and judged on easy-VQA (Wu et al. 2019, Section III-D; data: easy-VQA 1.0, MIT): experiment ``vqg_easyvqa``
and its ablations ``vqg_easyvqa_no_d2``, ``vqg_easyvqa_no_latent``.

``train`` fits the paper's VQG (:mod:`irobotics.agents.vqg`: E_I, Gumbel-softmax CVAE E_z / G, D1, D2) on easy-VQA's
train images and questions: no ImageNet weights are reachable, so E_I's conv blocks and fc1 are pretrained here on
what each train image's own answers say about it (its shape, 3-way, and its colour, 8-way;
:func:`irobotics.agents.vqg.attributes.single_object_targets`), then frozen; the question model trains as on the
generated scenes. The last ``data.val_images`` train images are held apart for choosing the decoding.

``evaluate`` scores a published checkpoint on easy-VQA's test images by measures the generator never saw:

* **answerable**: the share of the generated (distinct) questions that an independent VQA answerer, trained only on
  easy-VQA train (``data.answerer``, :mod:`irobotics.agents.vqa_answerer`), answers with the image's true answer; the
  true answer comes from easy-VQA's question grammar and the image's shape and colour
  (:func:`irobotics.datasets.easy_vqa.true_answer`), so a question outside the grammar, or one whose premise is false
  ("what color is the triangle?" beside a circle), is not answerable;
* **true premise**: the share in easy-VQA's grammar with a true premise (whatever the answerer says);
* BLEU-4 (sacrebleu) of each generated question against all of its image's reference questions, and the oracle BLEU;
* distinct questions per image, and the share of distinct questions never seen in training (``novel``).

Next to it in the same table: the ablations' published checkpoints, a **copy** baseline (the questions of the training
image nearest in pixels) and a **template** baseline (10 questions drawn from easy-VQA's templates with random shapes
and colours, the image unseen). ``questions.jsonl`` in the run folder holds one line per test image:
``{"image": <index in easy-VQA's test split>, "questions": [...]}``.
"""

from __future__ import annotations

import json
import logging
import time
from pathlib import Path

import numpy as np
import torch

from irobotics.agents.loading import load_checkpoint
from irobotics.agents.vqg.config import VQGConfig
from irobotics.agents.vqg.generator import QuestionGenerator
from irobotics.agents.vqg.metrics import bleu_scores
from irobotics.checkpoint import read_meta
from irobotics.config import RunConfig
from irobotics.datasets.config import EasyVQAConfig
from irobotics.errors import ConfigError
from irobotics.evaluation import checkpoint_path, score_targets, targets_met
from irobotics.report import figure, markdown_table, save_figure, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)
TEMPLATES = (  # easy-VQA's question templates (irobotics.datasets.easy_vqa's grammar): S a shape, C a colour
    "does the image contain a {C} shape?", "does the image contain a {S}?", "does the image not contain a {C} shape?",
    "does the image not contain a {S}?", "is a {C} shape present?", "is a {S} present?", "is no {C} shape present?",
    "is no {S} present?", "is there a {C} shape in the image?", "is there a {C} shape?", "is there a {S} in the image?",
    "is there a {S}?", "is there not a {C} shape in the image?", "is there not a {C} shape?", "is there not a {S} in the image?",
    "is there not a {S}?", "what color is the {S}?", "what color is the shape?", "what is the color of the {S}?",
    "what is the color of the shape?", "what is the {C} shape?", "what shape does the image contain?", "what shape is in the image?",
    "what shape is present?")
SCORED = ("answerable", "true_premise", "bleu", "oracle_bleu", "distinct_per_image", "novel", "share_presence", "share_naming",
          "answerable_naming")


def _check(cfg: RunConfig) -> tuple[VQGConfig, EasyVQAConfig]:
    if not isinstance(cfg.agent, VQGConfig):
        raise ConfigError("agent: the vqg_easyvqa task needs agent=vqg")
    if not isinstance(cfg.data, EasyVQAConfig):
        raise ConfigError("dataset: the vqg_easyvqa task needs dataset=easy_vqa")
    if cfg.agent.verify:
        raise ConfigError("agent.verify: the perception check reads the generated scenes' attributes; on easy-VQA it must be false")
    return cfg.agent, cfg.data


def splits(d: EasyVQAConfig) -> tuple[dict, dict]:
    """easy-VQA train without its last ``val_images`` images, and those images (for choosing the decoding)."""
    from irobotics.datasets.easy_vqa import load_split

    full = load_split("train")
    n = len(full["images"]) - d.val_images
    return ({k: v[:n] for k, v in full.items()}, {k: v[n:] for k, v in full.items()})


def vocabulary_of(questions) -> list[str]:
    from irobotics.datasets.questions import tokenize

    return sorted({w for qs in questions for q in qs for w in tokenize(q)})


# -- scoring ---------------------------------------------------------------------------------------
def score(generated, data: dict, answerer, seen: set[str]) -> dict:
    """The measures of the module docstring for ``generated`` (one list of questions per image of ``data``)."""
    from irobotics.datasets.easy_vqa import KINDS, parse, true_answer

    qs = [list(dict.fromkeys(q for q in g if q)) for g in generated]
    flat_img = np.array([i for i, g in enumerate(qs) for _ in g], np.int64)
    flat_q = [q for g in qs for q in g]
    truth = [true_answer(q, data["shape"][i], data["colour"][i]) for q, i in zip(flat_q, flat_img)]
    said = answerer.answer(data["images"][flat_img], flat_q) if flat_q else []
    ok = np.array([t is not None and s == t for s, t in zip(said, truth)], bool)
    valid = np.array([t is not None for t in truth], bool)
    out = {"answerable": float(ok.mean()) if len(ok) else 0.0, "true_premise": float(valid.mean()) if len(valid) else 0.0,
           "distinct_per_image": float(np.mean([len(g) for g in qs])) if qs else 0.0,
           "novel": float(np.mean([q not in seen for q in flat_q])) if flat_q else 0.0,
           "answerable_per_image": float(np.mean([ok[flat_img == i].mean() if len(g) else 0.0 for i, g in enumerate(qs)])) if qs else 0.0,
           "sentences": len(flat_q), "images": len(qs)}
    # by what is asked: presence questions are answerable whatever the image ("is there a red shape?" -> no); a colour
    # or shape question that names a shape or colour ("what color is the triangle?") is answerable only if it is there
    frames = [parse(q) for q in flat_q]
    for kind in KINDS:
        sel = np.array([f is not None and f.kind == kind for f in frames], bool)
        out[f"share_{kind}"] = float(sel.mean()) if len(sel) else 0.0
        out[f"answerable_{kind}"] = float(ok[sel].mean()) if sel.any() else 0.0
    named = np.array([f is not None and f.kind != "presence" and (f.shape or f.colour) is not None for f in frames], bool)
    out["share_naming"] = float(named.mean()) if len(named) else 0.0
    out["answerable_naming"] = float(ok[named].mean()) if named.any() else 0.0
    out.update(bleu_scores(qs, data["questions"]))
    out["_ok"] = [ok[flat_img == i].tolist() for i in range(len(qs))]
    return out


def copy_baseline(train: dict, test: dict) -> list[list[str]]:
    """The questions of the training image nearest in pixels (L2 on the 64x64x3 image)."""
    tr = torch.from_numpy(train["images"].reshape(len(train["images"]), -1).astype(np.float32))
    out = []
    for i in range(0, len(test["images"]), 250):
        q = torch.from_numpy(test["images"][i:i + 250].reshape(-1, tr.shape[1]).astype(np.float32))
        nearest = torch.cdist(q, tr).argmin(1).tolist()
        out += [list(train["questions"][j]) for j in nearest]
    return out


def template_baseline(n_images: int, seed: int, k: int = 10) -> list[list[str]]:
    """``k`` questions per image from easy-VQA's templates, filled with random shapes and colours (the image unseen)."""
    from irobotics.datasets.easy_vqa import COLOURS, SHAPES

    rng = np.random.default_rng([seed, 7])
    return [[TEMPLATES[rng.integers(len(TEMPLATES))].format(S=SHAPES[rng.integers(len(SHAPES))], C=COLOURS[rng.integers(len(COLOURS))])
             for _ in range(k)] for _ in range(n_images)]


def _select_decode(model: QuestionGenerator, val: dict, answerer, seen: set[str], n: int, targets: dict[str, float],
                   limit: int = 200) -> tuple[list, dict]:
    """Each candidate decoding scored on validation images (held apart from training); the one meeting most of the
    answerable / distinct targets, then the largest smallest margin (figure / target), then the largest mean margin."""
    c = model.cfg
    modes = [("greedy", 1.0), ("sample", 0.5), ("sample", 0.8)] if c.latent else [("sample", 0.5), ("sample", 0.8), ("sample", 1.0)]
    cands = [(mode, temp, lp) for mode, temp in modes for lp in (None, -0.3, -0.1)]
    sub = {k: v[:limit] for k, v in val.items()}
    rows, best, best_key = [], None, None
    for mode, temp, lp in cands:
        c.decode, c.temperature, c.min_logprob = mode, temp, lp
        s = score(model.generate_batch(sub["images"], n, 12345), sub, answerer, seen)
        margins = [s[k] / v for k, v in targets.items()]
        key = (sum(m >= 1 for m in margins), min(margins), float(np.mean(margins)))
        rows.append({"decode": mode, "temperature": temp, "min_logprob": lp, **{k: s[k] for k in SCORED}, "targets_met": key[0]})
        if best_key is None or key > best_key:
            best, best_key = (mode, temp, lp), key
    c.decode, c.temperature, c.min_logprob = best
    return rows, {"decode": best[0], "temperature": best[1], "min_logprob": best[2]}


def _targets(cfg: RunConfig) -> dict[str, float]:
    out = {t.metric: float(t.value) for t in cfg.eval.targets if t.metric in ("answerable", "distinct_per_image") and t.op == ">="}
    if not out:
        raise ConfigError("eval.targets: the vqg_easyvqa task needs >= targets on answerable and/or distinct_per_image")
    return out


# -- train -----------------------------------------------------------------------------------------
@torch.no_grad()
def _attribute_accuracy(model: QuestionGenerator, head, val: dict) -> dict[str, float]:
    from irobotics.datasets.easy_vqa import COLOURS, SHAPES

    head.eval()
    _, p, col, _, _ = head(model.encoder.fc1_features(torch.from_numpy(val["images"])))
    shape = p.argmax(1)
    colour = col[torch.arange(len(shape)), shape].argmax(-1)
    return {"shape": float(np.mean([SHAPES[int(s)] == t for s, t in zip(shape, val["shape"])])),
            "colour": float(np.mean([COLOURS[int(c)] == t for c, t in zip(colour, val["colour"])]))}


def train(cfg: RunConfig, run: Run) -> dict:
    from irobotics.agents.common.device import resolve_device
    from irobotics.agents.vqg.attributes import single_object_head, single_object_targets
    from irobotics.agents.vqg.train import encode_questions
    from irobotics.datasets.easy_vqa import COLOURS, SHAPES
    from irobotics.tasks.vqg import fc1_of, start_trainer

    a, d = _check(cfg)
    device = resolve_device(cfg.device)
    t_start = time.time()
    tr, val = splits(d)
    log.info("easy-VQA: %d train / %d val images, %d train questions", len(tr["images"]), len(val["images"]),
             sum(len(q) for q in tr["questions"]))
    model = QuestionGenerator(a, vocabulary_of(tr["questions"]), int(tr["images"].shape[1]))
    trainer, save = start_trainer(model, cfg, run, device, head=single_object_head(a, len(SHAPES), len(COLOURS)))
    targets = single_object_targets(tr["shape"], tr["colour"], SHAPES, COLOURS)
    trainer.pretrain(tr["images"], None, save, progress=cfg.progress, targets=targets)
    if not trainer.info.get("attribute_accuracy") and (a.pretrain_epochs > 0 or not a.encoder_init):
        trainer.info["attribute_accuracy"] = _attribute_accuracy(model, trainer.head, val)
        log.info("E_I on the val images: %s", trainer.info["attribute_accuracy"])
    for p in list(model.encoder.features.parameters()) + list(model.encoder.fc1.parameters()):
        p.requires_grad_(False)
    fc1 = fc1_of(model, tr["images"])
    img, toks, lens, _, _ = encode_questions(model.vocab, tr["questions"], a.max_len, None)
    trainer.train_vqg(fc1, img, toks, lens, save, None, progress=cfg.progress)
    model.eval()
    answerer = load_checkpoint(d.answerer)
    seen = {q for qs in tr["questions"] for q in qs}
    rows, chosen = _select_decode(model, val, answerer, seen, a.n_samples, _targets(cfg))
    trainer.info.update(decode_selection=rows, decode=chosen)
    log.info("decode chosen on the val images: %s", chosen)
    info = {"pretrain_seconds": trainer.elapsed["pretrain"], "vqg_seconds": trainer.elapsed["vqg"],
            "train_wall_seconds_this_process": time.time() - t_start, "num_threads": cfg.num_threads,
            "steps": trainer.step, "pretrain_steps": trainer.pre_step, "train_images": len(tr["images"]),
            "val_images": len(val["images"]), **trainer.info}
    model.save(run.checkpoint_dir, experiment=cfg.experiment, step=trainer.step, metrics={}, extra_meta={"training": info})
    run.write_metrics({"training": info, "history": trainer.history}, name="train_metrics.json")
    return evaluate(cfg, run, checkpoint=run.checkpoint_dir)


# -- evaluate --------------------------------------------------------------------------------------
def evaluate(cfg: RunConfig, run: Run, checkpoint=None) -> dict:
    from irobotics.agents.common.device import resolve_device
    from irobotics.datasets.easy_vqa import load_split

    a, d = _check(cfg)
    device = resolve_device(cfg.device)
    path = checkpoint_path(cfg, checkpoint)
    model = load_checkpoint(path).to(device)
    if not isinstance(model, QuestionGenerator):
        raise ConfigError(f"{path}: not a VQG checkpoint")
    answerer = load_checkpoint(d.answerer)
    tr, _ = splits(d)
    seen = {q for qs in tr["questions"] for q in qs}
    test = load_split("test")
    if d.test_limit:
        test = {k: v[: d.test_limit] for k, v in test.items()}
    n, seed = a.n_samples, cfg.eval.base_seed()
    t0 = time.perf_counter()
    gen = model.generate_batch(test["images"], n, seed)
    gen_s = (time.perf_counter() - t0) / max(len(gen), 1)
    m = score(gen, test, answerer, seen)
    ok = m.pop("_ok")
    rows = {cfg.experiment: {k: m[k] for k in SCORED}}
    for name, p in cfg.eval.baseline_checkpoints.items():
        if name == cfg.experiment:  # an ablation's own run
            continue
        if not Path(p).exists():
            log.warning("ablation %s: no checkpoint at %s (python train.py experiment=%s); skipped", name, p, name)
            continue
        other = load_checkpoint(p).to(device)
        s = score(other.generate_batch(test["images"], n, seed), test, answerer, seen)
        rows[name] = {k: s[k] for k in SCORED}
    for name, qs in (("copy_nearest_training_image", copy_baseline(tr, test)), ("template_random_fill", template_baseline(len(test["images"]), seed)),
                     ("reference_questions", [list(q) for q in test["questions"]])):
        s = score(qs, test, answerer, seen)
        rows[name] = {k: s[k] for k in SCORED}
    with open(run.dir / "questions.jsonl", "w", encoding="utf-8") as f:
        for i, qs in enumerate(gen):
            f.write(json.dumps({"image": i, "questions": list(dict.fromkeys(q for q in qs if q))}) + "\n")
    meta = read_meta(path)
    result = {"experiment": cfg.experiment, "checkpoint": str(path), "test_images": len(test["images"]), "noise_seed": seed,
              "n_samples": n, "decode": model.cfg.decode, "temperature": model.cfg.temperature, "min_logprob": model.cfg.min_logprob,
              **{k: m[k] for k in SCORED}, "measured": {**m, "gen_seconds_per_image": gen_s}, "table": rows,
              "answerer": {"checkpoint": d.answerer, "metrics": read_meta(d.answerer).get("metrics", {})},
              "training": meta.get("training", {})}
    target_rows = score_targets(result, cfg.eval.targets)
    result["targets"] = targets_met(target_rows)
    k = min(d.examples, len(test["images"]))
    if k:
        _examples_figure(run.dir / "examples.png", test, gen, ok, k)
    run.write_metrics(result)
    run.write_report(_report(cfg, result, test, gen, ok, k, target_rows))
    log.info("easy-VQA test (%d images): answerable %.3f, true premise %.3f, BLEU-4 %.1f, distinct %.1f, novel %.3f", len(gen),
             m["answerable"], m["true_premise"], m["bleu"], m["distinct_per_image"], m["novel"])
    for name, s in rows.items():
        log.info("  %s: %s", name, ", ".join(f"{k} {v:.3f}" for k, v in s.items()))
    return result


def _examples_figure(path: Path, test: dict, gen, ok, k: int, rows: int = 8) -> None:
    """Test images with their first generated questions (red: not answerable)."""
    fig, axes = figure(1, k, figsize=(3.0 * k, 3.0 + 0.32 * rows), dpi=100)
    for j, ax in enumerate(np.atleast_1d(axes)):
        ax.imshow(test["images"][j])
        ax.axis("off")
        ax.set_title(f"test image {j}: {test['colour'][j]} {test['shape'][j]}", fontsize=8)
        for r, q in enumerate(list(dict.fromkeys(q for q in gen[j] if q))[:rows]):
            ax.text(0.0, -0.06 - 0.1 * r, q, transform=ax.transAxes, fontsize=7, color="black" if ok[j][r] else "red", va="top")
    fig.subplots_adjust(bottom=0.42, top=0.92, wspace=0.15)
    save_figure(fig, path)


def _report(cfg: RunConfig, r: dict, test: dict, gen, ok, k: int, target_rows: list[dict]) -> str:
    head = ["questions from", "answerable", "true premise", "BLEU-4", "oracle BLEU", "distinct / image", "novel", "presence share",
            "naming share", "answerable when naming"]
    body = [[name] + [f"{s['answerable']:.3f}", f"{s['true_premise']:.3f}", f"{s['bleu']:.1f}", f"{s['oracle_bleu']:.1f}",
                      f"{s['distinct_per_image']:.1f}", f"{s['novel']:.3f}", f"{s['share_presence']:.3f}", f"{s['share_naming']:.3f}",
                      f"{s['answerable_naming']:.3f}"] for name, s in r["table"].items()]
    good, bad = [], []
    for i, (qs, oks) in enumerate(zip(gen, ok)):
        for q, o in zip(list(dict.fromkeys(q for q in qs if q)), oks):
            (good if o else bad).append(f"- image {i} ({test['colour'][i]} {test['shape'][i]}): \"{q}\"")
    ans = r["answerer"]["metrics"]
    lines = [f"# {cfg.experiment}: visual question generation on easy-VQA", "",
             f"Test: the first {r['test_images']} images of easy-VQA's test split, {r['n_samples']} noise samples each (seed {r['noise_seed']}), "
             f"decoding {r['decode']} (temperature {r['temperature']}, min log-prob {r['min_logprob']}). Answerable: the independent "
             f"answerer (`{r['answerer']['checkpoint']}`, test accuracy {ans.get('test', float('nan')):.4f} on easy-VQA's own "
             "questions) gives the image's true answer.", "",
             markdown_table(head, body), "",
             "Presence share: questions about whether a shape or colour is there (answerable whatever the image). Naming: colour or "
             "shape questions that name a shape or colour (\"what color is the triangle?\", \"what is the red shape?\"): answerable "
             "only when the generator saw what is in the image.", "", "![examples](examples.png)", "",
             "## Targets", "", targets_table(target_rows), "",
             "## Examples", "", "Answerable:", "", *good[:6], "", "Not answerable (outside the grammar, false premise, or answered wrongly):", "",
             *(bad[:8] or ["- none"]), ""]
    return "\n".join(lines)
