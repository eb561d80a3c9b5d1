"""Visual question generation task (Wu et al. 2019, Sections II-C, III-D, IV-C): experiments ``vqg``
(the Gumbel-softmax CVAE with D1 and D2), ``vqg_no_d2`` and ``vqg_no_latent`` (ablations).

``train`` generates the scene splits (:mod:`irobotics.datasets.scenes`), pretrains and freezes E_I on
the scene-graph attributes (or reuses the E_I of ``agent.encoder_init``), trains E_z / G / D1 / D2
(:mod:`irobotics.agents.vqg.train`), picks the decoding on the validation split, saves the checkpoint
and runs ``evaluate``. ``evaluate`` generates ``agent.n_samples`` questions per test image (the test
split of ``data.seed``, or a fresh one from ``data.test_seed``; noise seed ``eval.seed`` /
``eval.seed_base``) and writes ``metrics.json`` (``dm``, ``ri``, ``rs``, ``distinct_per_image``, BLEU,
generation time) and ``report.md`` with the paper's human-judged figures beside the measured ones,
the checkpoints of ``eval.baseline_checkpoints`` (the ablations) scored on the same scenes, and the
example figure (paper Fig. 10). The paper's figures and the targets are ``eval.paper`` / ``eval.targets``;
the decoding is chosen on the validation split against the same targets.
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np
import torch

from irobotics.agents.loading import load_checkpoint
from irobotics.agents.vqg.config import VQGConfig
from irobotics.agents.vqg.generator import QuestionGenerator
from irobotics.agents.vqg.metrics import frame_true, score_images
from irobotics.checkpoint import read_checkpoint, read_meta
from irobotics.config import RunConfig
from irobotics.datasets.config import VQGScenesConfig
from irobotics.errors import ConfigError
from irobotics.evaluation import checkpoint_path, score_targets, targets_met
from irobotics.report import figure, line_plot, markdown_table, save_figure, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)
ROOT = Path(__file__).resolve().parents[2]
QUALITY = ("dm", "ri", "rs", "distinct_per_image")
SCORED = (*QUALITY, "distinct_meanings_per_image", "parsed", "bleu", "oracle_bleu")  # what each ablation reports


def _check(cfg: RunConfig) -> tuple[VQGConfig, VQGScenesConfig]:
    if not isinstance(cfg.agent, VQGConfig):
        raise ConfigError("agent: the vqg task needs agent=vqg")
    if not isinstance(cfg.data, VQGScenesConfig):
        raise ConfigError("dataset: the vqg task needs dataset=vqg_scenes")
    return cfg.agent, cfg.data


def split(d: VQGScenesConfig, name: str) -> dict:
    from irobotics.datasets.vqg_splits import make_split, split_seed

    n = {"train": d.train_size, "val": d.val_size, "test": d.test_size}[name]
    seed = split_seed(name, d.seed, d.test_seed if name == "test" else None)
    out = make_split(n, seed, d.image_size, q_min=d.q_min, q_max=d.q_max)
    out["seed"] = seed
    return out


def quality_targets(targets) -> dict[str, float]:
    """The thresholds of the ``>=`` targets on DM / RI / RS / distinct (what the decoding is chosen against)."""
    out = {t.metric: float(t.value) for t in targets if t.metric in QUALITY and t.op == ">=" and t.value is not None}
    if not out:
        raise ConfigError("eval.targets: the vqg task needs >= targets on some of " + ", ".join(QUALITY))
    return out


# -- train -----------------------------------------------------------------------------------------
def init_encoder(model: QuestionGenerator, trainer, path: str) -> None:
    """Load E_I's conv blocks and fc1 (and, from a run's train state, the attribute head and its
    validation accuracy) from another run, instead of pretraining."""
    p = Path(path)
    if (p / "train_state" / "state.json").exists() and not (p / "checkpoint" / "meta.json").exists():
        # a run still training (or killed) after its E_I pretraining: take E_I from its train state
        st = Run(p, tensorboard=False).load_train_state()
        t = {f"encoder.{k}": v for k, v in st["modules"]["encoder"].items()}
        if "attribute_accuracy" not in st.get("info", {}):
            raise ConfigError(f"agent.encoder_init: {path} has not finished its E_I pretraining yet")
        trainer.head.load_state_dict(st["modules"]["head"])
        trainer.info["attribute_accuracy"] = dict(st["info"]["attribute_accuracy"])
        trainer.info["encoder_pretrain_seconds"] = float(st["elapsed"]["pretrain"])
    else:
        t = read_checkpoint(p).tensors  # a checkpoint folder or a run folder holding checkpoint/
    sd = {k[len("encoder."):]: v for k, v in t.items() if k.startswith("encoder.features.") or k.startswith("encoder.fc1.")}
    if not sd:
        raise ConfigError(f"agent.encoder_init: {path} holds no E_I weights (encoder.features.*, encoder.fc1.*)")
    missing = model.encoder.load_state_dict(sd, strict=False)
    if any(not k.startswith("fc.") for k in missing.missing_keys):
        raise ConfigError(f"agent.encoder_init: {path} does not fit agent.enc_blocks / agent.fc1: missing {missing.missing_keys}")


@torch.no_grad()
def fc1_of(model: QuestionGenerator, images: np.ndarray, batch: int = 500) -> torch.Tensor:
    return torch.cat([model.encoder.fc1_features(torch.from_numpy(images[i:i + batch])) for i in range(0, len(images), batch)])


def _score(model: QuestionGenerator, data: dict, n: int, seed: int, limit: int | None = None) -> dict:
    k = len(data["images"]) if limit is None else min(limit, len(data["images"]))
    gen = model.generate_batch(data["images"][:k], n, seed)
    return score_images(gen, data["graphs"][:k], data["questions"][:k])


def _select_decode(model: QuestionGenerator, val: dict, n: int, targets: dict[str, float], limit: int = 200) -> tuple[list, dict]:
    """Score each candidate decoding on validation images; keep the one meeting most targets, then the one
    with the largest smallest margin over the targets (each figure divided by its target), then the largest
    mean margin (so a setting that clears a target by a hair loses to one that clears it comfortably)."""
    c = model.cfg
    modes = [("greedy", 1.0), ("sample", 0.5), ("sample", 0.8)] if c.latent else [("sample", 0.5), ("sample", 0.8), ("sample", 1.0)]
    cands = [(mode, temp, lp) for mode, temp in modes for lp in (None, -0.5, -0.3, -0.2, -0.1)]
    rows, best, best_key = [], None, None
    for mode, temp, lp in cands:
        c.decode, c.temperature, c.min_logprob = mode, temp, lp
        s = _score(model, val, n, seed=12345, limit=limit)
        met = sum(bool(s[k] >= v) for k, v in targets.items())
        margins = [s[k] / v for k, v in targets.items()]
        key = (met, min(margins), float(np.mean(margins)))
        rows.append({"decode": mode, "temperature": temp, "min_logprob": lp,
                     **{k: s[k] for k in ("dm", "ri", "rs", "distinct_per_image", "bleu")}, "targets_met": met})
        if best_key is None or key > best_key:
            best, best_key = (mode, temp, lp), key
    c.decode, c.temperature, c.min_logprob = best
    return rows, {"decode": best[0], "temperature": best[1], "min_logprob": best[2]}


def _fit_attribute_head(model: QuestionGenerator, head, fc1: torch.Tensor, graphs, val: dict, seed: int, steps: int = 3000) -> dict:
    """Fit E_I's attribute head on frozen fc1 features (for the perception check); its validation accuracy."""
    from irobotics.agents.vqg.train import attribute_accuracy
    from irobotics.agents.vqg.verify import fit_head

    fit_head(head, fc1, graphs, steps=steps, seed=seed)
    return attribute_accuracy(model.encoder, head, val["images"], val["graphs"])


def start_trainer(model: QuestionGenerator, cfg: RunConfig, run: Run, device, head=None):
    """The :class:`~irobotics.agents.vqg.train.Trainer` of ``model`` (``head``: another dataset's pretraining head),
    resumed from the run's train state when there is one, and the ``save()`` that writes that state; then, with
    ``agent.encoder_init``, E_I taken from another run (once per run)."""
    from irobotics.agents.vqg.train import Trainer

    a = cfg.agent
    trainer = Trainer(model, cfg.seed, device=device, head=head)
    trainer.scalar, trainer.scalar_every = run.scalar, cfg.logger.log_every
    if a.verify:
        model.head = trainer.head  # the perception check reads E_I's attribute head (trained with E_I)
    state = run.load_train_state()
    if state is not None:
        trainer.load(state)
        log.info("resumed: pretraining step %d, VQG step %d", trainer.pre_step, trainer.step)

    def save() -> None:
        run.save_train_state(trainer.state())

    if a.encoder_init and "encoder_init" not in trainer.info:
        init_encoder(model, trainer, a.encoder_init)  # then agent.pretrain_epochs more epochs (0: none)
        trainer.info["encoder_init"] = a.encoder_init
        if a.pretrain_epochs > 0:
            trainer.info.pop("attribute_accuracy", None)  # measured again after the extra epochs
        elif "attribute_accuracy" not in trainer.info:
            trainer.info["attribute_accuracy"] = {}  # from a checkpoint: no attribute head to measure with
    return trainer, save


def train(cfg: RunConfig, run: Run) -> dict:
    from irobotics.agents.common.device import resolve_device
    from irobotics.agents.vqg.train import attribute_accuracy, encode_questions
    from irobotics.datasets.questions import vocabulary

    a, d = _check(cfg)
    device = resolve_device(cfg.device)
    t_start = time.time()
    tr_data, val = split(d, "train"), split(d, "val")
    log.info("data: %d train / %d val scenes generated in %.1f s", len(tr_data["images"]), len(val["images"]), time.time() - t_start)
    model = QuestionGenerator(a, vocabulary(), d.image_size)
    trainer, save = start_trainer(model, cfg, run, device)
    trainer.pretrain(tr_data["images"], tr_data["graphs"], save, progress=cfg.progress)
    if "attribute_accuracy" not in trainer.info:
        trainer.info["attribute_accuracy"] = attribute_accuracy(model.encoder, trainer.head, val["images"], val["graphs"])
        log.info("E_I attribute accuracy on val: %s", {k: round(v, 4) for k, v in trainer.info["attribute_accuracy"].items()})
    for p in list(model.encoder.features.parameters()) + list(model.encoder.fc1.parameters()):
        p.requires_grad_(False)
    fc1 = fc1_of(model, tr_data["images"])
    img, toks, lens, ez_toks, ez_lens = encode_questions(model.vocab, tr_data["questions"], a.max_len,
                                                         tr_data["frames"] if a.ez_canonical else None)
    monitor = (lambda: {k: v for k, v in _score(model, val, a.n_samples, 12345, a.monitor_images).items()
                        if k in ("dm", "ri", "rs", "distinct_per_image", "parsed")}) if a.monitor_images else None
    trainer.train_vqg(fc1, img, toks, lens, save, monitor, progress=cfg.progress, ez_toks=ez_toks, ez_lens=ez_lens)
    model.eval()
    if a.verify and not trainer.info.get("attribute_accuracy"):  # E_I came from a checkpoint without its head
        trainer.info["attribute_accuracy"] = _fit_attribute_head(model, trainer.head, fc1, tr_data["graphs"], val, cfg.seed)
    rows, chosen = _select_decode(model, val, a.n_samples, quality_targets(cfg.eval.targets))
    trainer.info["decode_selection"] = rows
    trainer.info["decode"] = chosen
    log.info("decode selection on val: %s -> %s", rows, chosen)
    info = {"pretrain_seconds": trainer.elapsed["pretrain"], "vqg_seconds": trainer.elapsed["vqg"],
            "train_wall_seconds_this_process": time.time() - t_start, "num_threads": cfg.num_threads,
            "steps": trainer.step, "pretrain_steps": trainer.pre_step, **trainer.info}
    model.save(run.checkpoint_dir, experiment=cfg.experiment, step=trainer.step, metrics={}, extra_meta={"training": info})
    vqg_rows = [h for h in trainer.history if h["phase"] == "vqg"]
    if vqg_rows:
        line_plot(run.dir / "training_loss.png", [h["step"] for h in vqg_rows],
                  {"reconstruction CE": [h.get("rec", np.nan) for h in vqg_rows], "KL(q || uniform)": [h.get("kl", np.nan) for h in vqg_rows]},
                  title=f"{cfg.experiment}: E_z / G losses", xlabel="step", ylabel="loss")
    run.write_metrics({"training": info, "history": trainer.history}, name="train_metrics.json")
    log.info("trained: pretraining %.0f s, VQG %.0f s; checkpoint %s", info["pretrain_seconds"], info["vqg_seconds"], run.checkpoint_dir)
    return evaluate(cfg, run, checkpoint=run.checkpoint_dir)


# -- evaluate --------------------------------------------------------------------------------------
def _timing(model: QuestionGenerator, images: np.ndarray, n: int, reps: int = 30) -> dict:
    torch_threads = torch.get_num_threads()
    model.generate(images[0], n)  # warm-up
    ts = []
    for i in range(min(reps, len(images))):
        t = time.perf_counter()
        model.generate(images[i], n)
        ts.append(time.perf_counter() - t)
    return {"gen_seconds_per_image_median": float(np.median(ts)), "gen_seconds_per_image_max": float(np.max(ts)),
            "images_timed": len(ts), "n": n, "torch_threads": torch_threads}


def evaluate(cfg: RunConfig, run: Run, checkpoint=None) -> dict:
    from irobotics.agents.common.device import resolve_device

    a, d = _check(cfg)
    device = resolve_device(cfg.device)
    path = checkpoint_path(cfg, checkpoint)
    model = load_checkpoint(path).to(device)
    n, seed = a.n_samples, cfg.eval.base_seed()
    test = split(d, "test")
    gen = model.generate_batch(test["images"], n, seed)
    m = score_images(gen, test["graphs"], test["questions"])
    gt = score_images(test["questions"], test["graphs"], test["questions"])
    m.update(_timing(model, test["images"], n))
    meta = read_meta(path)
    result = {"experiment": cfg.experiment, "checkpoint": str(path), "test_seed": test["seed"], "test_images": len(test["images"]),
              "noise_seed": seed, "n_samples": n, "decode": model.cfg.decode, "temperature": model.cfg.temperature,
              "min_logprob": model.cfg.min_logprob, "verify": model.cfg.verify,
              **{k: m[k] for k in ("dm", "ri", "rs", "distinct_per_image")}, "measured": m,
              "ground_truth_questions": {k: gt[k] for k in ("dm", "ri", "rs", "parsed", "distinct_per_image")},
              "paper_human_judged": dict(cfg.eval.paper), "training": meta.get("training", {})}
    target_rows = score_targets(result, cfg.eval.targets)
    result["targets"] = targets_met(target_rows)
    ablations = {}
    missing = {}
    for name, p in cfg.eval.baseline_checkpoints.items():
        if not Path(p).exists():
            missing[name] = str(p)
            log.warning("ablation %s: no checkpoint at %s (train it with: python train.py experiment=%s); skipped", name, p, name)
            continue
        other = load_checkpoint(p).to(device)
        s = score_images(other.generate_batch(test["images"], n, seed), test["graphs"], test["questions"])
        ablations[name] = {"checkpoint": str(p), "decode": other.cfg.decode, "temperature": other.cfg.temperature,
                           "min_logprob": other.cfg.min_logprob,
                           **{k: s[k] for k in SCORED},
                           "training": read_meta(p).get("training", {})}
    if model.cfg.verify:  # the same weights without the perception check, decoded as chosen without it
        plain = dict(result["training"].get("decode_without_verify") or {})
        saved = {k: getattr(model.cfg, k) for k in ("verify", "decode", "temperature", "min_logprob")}
        for k, v in {"verify": False, **plain}.items():
            setattr(model.cfg, k, v)
        s = score_images(model.generate_batch(test["images"], n, seed), test["graphs"], test["questions"])
        ablations["without_perception_check"] = {"checkpoint": str(path), **{k: getattr(model.cfg, k) for k in ("decode", "temperature", "min_logprob")},
                                                 **{k: s[k] for k in SCORED}}
        for k, v in saved.items():
            setattr(model.cfg, k, v)
    result["ablations"] = ablations
    result["ablations_missing"] = missing
    if d.real_images:
        from irobotics.datasets.scenes import load_vqg_folder

        real = load_vqg_folder(d.real_images, d.real_annotations, d.image_size)
        rg = model.generate_batch(real["images"], n, seed)
        from irobotics.agents.vqg.metrics import bleu_scores

        result["real_data"] = {"images": len(real["ids"]), "distinct_per_image": float(np.mean([len(q) for q in rg])),
                               **bleu_scores(rg, real["questions"])}
    k = min(d.examples, len(test["images"]))
    if k:
        _examples_figure(run.dir / "examples.png", test, gen, k)
    run.write_metrics(result)
    run.write_report(_report(cfg, result, k, target_rows))
    log.info("test (%d scenes, seed %d): DM %.3f, RI %.3f, RS %.3f, distinct %.1f, BLEU %.1f, %.1f ms per image", len(test["images"]),
             test["seed"], m["dm"], m["ri"], m["rs"], m["distinct_per_image"], m["bleu"], m["gen_seconds_per_image_median"] * 1000)
    for name, s in ablations.items():
        log.info("  %s: DM %.3f, RI %.3f, RS %.3f, distinct %.1f", name, s["dm"], s["ri"], s["rs"], s["distinct_per_image"])
    return result


def _examples_figure(path: Path, test: dict, gen, k: int) -> None:
    """Paper Fig. 10: test images with their generated questions (red: not true in the scene)."""

    from irobotics.datasets.questions import parse

    cols = 2
    rows = (k + cols - 1) // cols
    fig, axes = figure(rows, 2 * cols, figsize=(13, 3.3 * rows), dpi=100, gridspec_kw={"width_ratios": [1, 2.2] * cols}, squeeze=False)
    for i in range(rows * cols):
        r, c = divmod(i, cols)
        ax_img, ax_txt = axes[r, 2 * c], axes[r, 2 * c + 1]
        ax_img.axis("off")
        ax_txt.axis("off")
        if i >= k:
            continue
        g = test["graphs"][i]
        ax_img.imshow(test["images"][i], interpolation="nearest")
        ax_img.set_title(f"{g.scene}: " + ", ".join(f"{grp.count} {grp.colour} {grp.category}" for grp in g.groups), fontsize=6.5, loc="left")
        qs = gen[i][:18]
        for j, q in enumerate(qs):
            ok = frame_true(parse(q), g)
            ax_txt.text(0, 1 - j * 0.055, q, fontsize=7, color="black" if ok else "red", va="top", transform=ax_txt.transAxes)
        ax_txt.set_title(f"{len(gen[i])} distinct questions (first {len(qs)})", fontsize=7, loc="left")
    save_figure(fig, path)


def _report(cfg: RunConfig, r: dict, k: int, target_rows: list[dict]) -> str:
    m = r["measured"]
    paper, want = cfg.eval.paper, quality_targets(cfg.eval.targets)
    rows = [["paper (human-judged, 50 real images)", *[paper.get(q, "n/a") for q in QUALITY], "-", "-"],
            ["target", *[f">= {want[q]:g}" if q in want else "-" for q in QUALITY], "-", "-"],
            [f"{cfg.experiment} (measured, parser + scene graph)", m["dm"], m["ri"], m["rs"], m["distinct_per_image"], m["bleu"], m["oracle_bleu"]]]
    for name, s in r["ablations"].items():
        rows.append([f"{name} (ablation)", s["dm"], s["ri"], s["rs"], s["distinct_per_image"], s["bleu"], s["oracle_bleu"]])
    g = r["ground_truth_questions"]
    rows.append(["ground-truth questions (sanity)", g["dm"], g["ri"], g["rs"], g["distinct_per_image"], "-", "-"])
    tr = r.get("training", {})
    lines = [f"# {cfg.experiment}: visual question generation on generated scenes", "",
             f"Test split: {r['test_images']} scenes (split seed {r['test_seed']}), {r['n_samples']} noise samples per image "
             f"(noise seed {r['noise_seed']}), decoding `{r['decode']}`" + (f" at temperature {r['temperature']}" if r["decode"] == "sample" else "")
             + (f", questions with mean token log-prob < {r['min_logprob']} dropped" if r.get("min_logprob") is not None else "")
             + (", perception check on (one question per meaning, presuppositions checked against E_I's attribute predictions;"
                " not in the paper; row `without_perception_check`: the same weights without it)" if r.get("verify") else "") + ".",
             "DM / RI / RS are shares of all distinct generated questions (micro); an unparseable question counts as a failure.", "",
             markdown_table(["model", "DM", "RI", "RS", "distinct / image", "BLEU", "oracle BLEU"], rows), "",
             f"Per-image means (macro): DM {m['dm_per_image']:.4f}, RI {m['ri_per_image']:.4f}, RS {m['rs_per_image']:.4f}; "
             f"parseable {m['parsed']:.4f}; distinct meanings per image {m['distinct_meanings_per_image']:.1f}.", "",
             f"Generation of {m['n']} samples: median {m['gen_seconds_per_image_median'] * 1000:.1f} ms per image "
             f"(max {m['gen_seconds_per_image_max'] * 1000:.1f} ms, {m['torch_threads']} torch threads).", "",
             "## Targets", "", targets_table(target_rows), ""]
    if tr:
        acc = tr.get("attribute_accuracy", {})
        lines += ["## Training", "",
                  (f"E_I initialised from {tr['encoder_init']} (its pretraining: {tr.get('encoder_pretrain_seconds', 0):.0f} s), then "
                   if tr.get("encoder_init") else "")
                  + f"E_I pretraining {tr.get('pretrain_seconds', 0):.0f} s ({tr.get('pretrain_steps', 0)} steps)"
                  + f", VQG {tr.get('vqg_seconds', 0):.0f} s "
                  f"({tr.get('steps', 0)} steps), {tr.get('num_threads', '?')} torch thread(s).", "",
                  "E_I attribute accuracy on the validation split: " + ", ".join(f"{k2} {v:.3f}" for k2, v in acc.items()), ""]
        for key, title in (("decode_selection_verified", "with the perception check (the published setting)"),
                           ("decode_selection", ""), ("decode_selection_without_verify", "without the perception check")):
            if tr.get(key):
                lines += [f"Decoding chosen on 200 validation scenes{', ' + title if title else ''}:", "",
                          markdown_table(["decode", "temperature", "min log-prob", "DM", "RI", "RS", "distinct", "BLEU", "targets met"],
                                         [[x["decode"], x["temperature"], x.get("min_logprob"), x["dm"], x["ri"], x["rs"],
                                           x["distinct_per_image"], x["bleu"], x["targets_met"]]
                                          for x in tr[key]]), ""]
    if "real_data" in r:
        rd = r["real_data"]
        lines += ["## Real VQG-format data", "", f"{rd['images']} images: {rd['distinct_per_image']:.1f} distinct questions per image, "
                  f"BLEU {rd['bleu']:.2f}, oracle BLEU {rd['oracle_bleu']:.2f} (no scene graph: no DM / RI / RS).", ""]
    if k:
        lines += ["## Examples (paper Fig. 10)", "", "Questions in red are not true of the scene (RI = 0).", "", "![examples](examples.png)", ""]
    return "\n".join(lines)


# -- republish a checkpoint with the perception check ------------------------------------------------
def republish_with_perception_check(checkpoint: str, out: str, seed: int = 0, train_size: int = 20_000, head_steps: int = 3000,
                                    targets: dict[str, float] | None = None) -> Path:
    """Give a VQG checkpoint the perception check (:mod:`irobotics.agents.vqg.verify`): fit E_I's attribute head on
    the frozen fc1 features of the training scenes when it has none, turn ``verify`` on and choose the decoding
    again on the validation scenes (what ``train`` does for a run with ``agent.verify=true``) against ``targets``
    (default: those of ``configs/experiment/vqg.yaml``)."""
    from irobotics.agents.vqg.train import attribute_accuracy, attribute_head
    from irobotics.datasets.vqg_splits import make_split, split_seed

    t0 = time.time()
    model = load_checkpoint(checkpoint)
    meta = read_meta(checkpoint)
    val = make_split(2000, split_seed("val", seed), model.image_size)
    info = dict(meta.get("training", {}))
    if model.head is None:
        train = make_split(train_size, split_seed("train", seed), model.image_size, questions=False)
        model.head = attribute_head(model.cfg)
        info["attribute_accuracy"] = _fit_attribute_head(model, model.head, fc1_of(model, train["images"]), train["graphs"], val, seed, head_steps)
        info["attribute_head_refit"] = {"steps": head_steps, "train_scenes": train_size}
    else:
        info["attribute_accuracy"] = attribute_accuracy(model.encoder, model.head, val["images"], val["graphs"])
    model.cfg.verify = True
    if targets is None:
        from omegaconf import OmegaConf

        from irobotics.config import TargetConfig

        raw = OmegaConf.to_container(OmegaConf.load(ROOT / "configs" / "experiment" / "vqg.yaml").eval.targets)
        targets = quality_targets([TargetConfig(**t) for t in raw])
    rows, chosen = _select_decode(model, val, model.cfg.n_samples, targets)
    info.update(decode_selection_verified=rows, decode=chosen, verify_seconds=time.time() - t0,
                decode_selection_without_verify=info.get("decode_selection_without_verify", info.get("decode_selection")),
                decode_without_verify=info.get("decode_without_verify", info.get("decode")))
    info.pop("decode_selection", None)
    path = model.save(Path(out), experiment=meta["experiment"], step=int(meta.get("step", 0)), metrics=meta.get("metrics", {}),
                      extra_meta={"training": info})
    log.info("attribute accuracy (val): %s", {k: round(v, 4) for k, v in info["attribute_accuracy"].items()})
    log.info("decoding with the perception check: %s -> %s", chosen, path)
    return path


if __name__ == "__main__":  # python -m irobotics.tasks.vqg CHECKPOINT --out DIR
    import argparse

    ap = argparse.ArgumentParser(description="Republish a VQG checkpoint with the perception check (agent.verify).")
    ap.add_argument("checkpoint")
    ap.add_argument("--out", required=True, help="folder of the new checkpoint (may be the same)")
    ap.add_argument("--seed", type=int, default=0, help="data.seed of the train / val splits")
    ap.add_argument("--train-size", type=int, default=20_000)
    ap.add_argument("--head-steps", type=int, default=3000)
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    torch.set_num_threads(1)
    republish_with_perception_check(args.checkpoint, args.out, args.seed, args.train_size, args.head_steps)
