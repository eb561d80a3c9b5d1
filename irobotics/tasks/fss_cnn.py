"""FSS-CNN task (Hwang and Hwang 2019): experiments ``fss_cnn_terrain`` and ``fss_cnn_digits``.

``train`` presents patterns online to a fresh classifier and publishes its checkpoint (then runs
``evaluate``); ``evaluate`` writes ``metrics.json`` and ``report.md`` with the figures:

* terrain: Simulation 1 (clustered features after 4, 8, 12 paper patterns, Fig. 4; C3 responses to
  the four test patterns, Fig. 5), the learning curve on ``data.held_out`` randomized patterns
  generated from ``eval.seed_base`` after each budget, ``data.seeds`` training seeds;
  ``metrics["terrain"]["acc_at_N"]`` (means over seeds; patterns presented in random order) and
  ``metrics["terrain_active"]["acc_at_N"]`` (the robot asks for the labels of the patterns it is least
  sure of among ``data.active_pool`` unlabelled ones, :mod:`irobotics.agents.fss_cnn.active`).
* digits: the online learning curve over ``data.budgets`` for ``data.seeds`` presentation
  orders of the vendored training pool, against 1-NN, the Hamming/MAXNET clusterer and a small CNN
  given the same patterns; ``metrics["digits"][MODEL]["acc_at_N"]`` (means over seeds).
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
from tqdm import tqdm

from irobotics.agents.common.device import resolve_device
from irobotics.agents.fss_cnn.active import present_actively
from irobotics.agents.fss_cnn.baselines import HammingClusterer, NearestNeighbour, ScatteringLogReg, predict_small_cnn, train_small_cnn
from irobotics.agents.fss_cnn.config import FSSCNNConfig
from irobotics.agents.fss_cnn.online import FSSCNNClassifier
from irobotics.agents.loading import load_checkpoint
from irobotics.config import RunConfig
from irobotics.datasets.config import DigitsDataConfig, TerrainDataConfig
from irobotics.errors import ConfigError
from irobotics.evaluation import checkpoint_path, score_targets, targets_met
from irobotics.report import figure, markdown_table, save_figure, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)
DIGITS = [str(i) for i in range(10)]
BASELINES = ("nearest_neighbour", "hamming_maxnet", "small_cnn", "scattering_logreg")
TERRAIN_BASELINES = ("nearest_neighbour", "small_cnn", "scattering_logreg")


def _check(cfg: RunConfig):
    if not isinstance(cfg.agent, FSSCNNConfig):
        raise ConfigError("agent: the fss_cnn task needs agent=fss_cnn")
    if not isinstance(cfg.data, (DigitsDataConfig, TerrainDataConfig)):
        raise ConfigError("dataset: the fss_cnn task needs dataset=digits or dataset=terrain")
    return cfg.data


def _eval_seed(cfg: RunConfig) -> int:
    """The held-out seed: ``eval.seed`` if the run config has one, else ``eval.seed_base``."""
    return cfg.eval.base_seed()


def _deformation(d: TerrainDataConfig):
    from irobotics.datasets.laser_patterns import Deformation

    return Deformation(max_shift=d.max_shift, scale=(d.scale_min, d.scale_max), drop=d.drop, spurious=d.spurious)


# -- data ------------------------------------------------------------------------------------------
def digits_data(cfg: RunConfig) -> dict[str, np.ndarray]:
    from irobotics.datasets.mnist import load_test_pair, load_vendored

    d: DigitsDataConfig = cfg.data
    data = load_vendored(threshold=d.threshold)
    images, labels = d.test_images, d.test_labels
    if images:
        data["test_x"], data["test_y"] = load_test_pair(images, labels, d.threshold)
        data["test_source"] = f"{images} + {labels}"
    else:
        data["test_source"] = "vendored held-out split (data/mnist images 6000..7999)"
    return data


def terrain_train_patterns(cfg: RunConfig, seed: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    from irobotics.datasets.laser_patterns import generate

    return generate(n, seed, _deformation(cfg.data))


def terrain_held_out(cfg: RunConfig) -> tuple[np.ndarray, np.ndarray]:
    from irobotics.datasets.laser_patterns import generate

    return generate(cfg.data.held_out, _eval_seed(cfg), _deformation(cfg.data))


# -- train -----------------------------------------------------------------------------------------
def train(cfg: RunConfig, run: Run) -> dict:
    d = _check(cfg)
    device = resolve_device(cfg.device)
    if isinstance(d, DigitsDataConfig):
        data = digits_data(cfg)
        order = np.random.default_rng(cfg.seed).permutation(len(data["train_x"]))[: d.train_patterns]
        clf = FSSCNNClassifier(DIGITS, cfg.agent, seed=cfg.seed).to(device)
        clf.fit_online(data["train_x"][order], data["train_y"][order])
        acc = float((clf.predict(data["test_x"]) == data["test_y"]).mean())
        info = {"presented": d.train_patterns, "test_source": data["test_source"], "test_accuracy": acc}
    else:
        from irobotics.datasets.laser_patterns import CLASSES, paper_set

        px, py = paper_set()
        rx, ry = terrain_train_patterns(cfg, cfg.seed, d.train_patterns - len(px))
        clf = FSSCNNClassifier(CLASSES, cfg.agent, seed=cfg.seed).to(device)
        clf.fit_online(np.concatenate([px, rx]), np.concatenate([py, ry]))
        hx, hy = terrain_held_out(cfg)
        acc = float((clf.predict(hx) == hy).mean())
        info = {"presented": d.train_patterns, "held_out_seed": _eval_seed(cfg), "held_out_accuracy": acc}
    info["clusters"] = list(clf.n_clusters)
    clf.save(run.checkpoint_dir, experiment=cfg.experiment, metrics={"accuracy": acc}, extra_meta={"training": info})
    log.info("trained on %d patterns: accuracy %.4f, clusters %s", d.train_patterns, acc, clf.n_clusters)
    return evaluate(cfg, run, checkpoint=run.checkpoint_dir)


# -- evaluate --------------------------------------------------------------------------------------
def evaluate(cfg: RunConfig, run: Run, checkpoint=None) -> dict:
    d = _check(cfg)
    device = resolve_device(cfg.device)
    path = checkpoint_path(cfg, checkpoint)
    clf = load_checkpoint(path)
    clf = clf.to(device) if clf is not None else None
    if isinstance(d, DigitsDataConfig):
        return _evaluate_digits(cfg, run, clf, path, device)
    return _evaluate_terrain(cfg, run, clf, path, device)


def _summ(curves: dict[int, list[float]]) -> dict:
    out = {}
    for b, accs in curves.items():
        out[f"acc_at_{b}"] = float(np.mean(accs))
        out[f"std_at_{b}"] = float(np.std(accs))
    return out


def _curve_plot(path: Path, budgets, series: dict[str, tuple[np.ndarray, np.ndarray]], title: str, hlines=None):

    fig, ax = figure(figsize=(7, 3.8), dpi=110)
    for name, (m, s) in series.items():
        ax.errorbar(budgets, m, yerr=s, marker="o", capsize=3, label=name, linewidth=1.3)
    for label, y in (hlines or {}).items():
        ax.axhline(y, linestyle="--", color="grey", linewidth=1)
        ax.text(budgets[0], y, f" {label}", va="bottom", fontsize=8, color="grey")
    ax.set_xscale("log")
    ax.set_xlabel("presented patterns")
    ax.set_ylabel("held-out accuracy")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, path)


def _evaluate_digits(cfg: RunConfig, run: Run, clf, path: Path, device) -> dict:
    d: DigitsDataConfig = cfg.data
    data = digits_data(cfg)
    tx, ty = data["test_x"], data["test_y"]
    models = ("fss_cnn",) + BASELINES
    curves = {m: {b: [] for b in d.budgets} for m in models}
    clusters = {b: [] for b in d.budgets}
    for s in range(d.seeds):
        order = np.random.default_rng(cfg.seed + s).permutation(len(data["train_x"]))[: d.budgets[-1]]
        x, y = data["train_x"][order], data["train_y"][order]
        fss = FSSCNNClassifier(DIGITS, cfg.agent, seed=cfg.seed + s).to(device)
        ham = HammingClusterer(10, cfg.agent.vigilance[2], seed=cfg.seed + s, maxnet_eta_scale=cfg.agent.maxnet_eta_scale,
                               prune_eta=cfg.agent.prune_eta, prune_min=cfg.agent.prune_min)
        done = 0
        for b in d.budgets:
            for i in range(done, b):
                fss.learn(x[i], int(y[i]))
                ham.learn(x[i], int(y[i]))
            done = b
            curves["fss_cnn"][b].append(float((fss.predict(tx) == ty).mean()))
            curves["hamming_maxnet"][b].append(float((ham.predict(tx) == ty).mean()))
            curves["nearest_neighbour"][b].append(float((NearestNeighbour(x[:b], y[:b]).predict(tx, device=device) == ty).mean()))
            net = train_small_cnn(x[:b], y[:b], 10, seed=cfg.seed + s, steps=d.cnn_steps, device=device)
            curves["small_cnn"][b].append(float((predict_small_cnn(net, tx) == ty).mean()))
            curves["scattering_logreg"][b].append(float((ScatteringLogReg().fit(x[:b], y[:b]).predict(tx) == ty).mean()))
            clusters[b].append(list(fss.n_clusters))
        log.info("seed %d: %s", s, ", ".join(f"{m} {curves[m][d.budgets[-1]][-1]:.3f}" for m in models))
    summary = {m: _summ(curves[m]) for m in models}
    ckpt_acc = float((clf.predict(tx) == ty).mean()) if clf is not None else None
    margins = {b: summary["fss_cnn"][f"acc_at_{b}"] - max(summary[m][f"acc_at_{b}"] for m in BASELINES) for b in d.budgets}
    metrics = {
        "experiment": cfg.experiment, "test_source": data["test_source"], "test_patterns": int(len(tx)),
        "seeds": d.seeds, "budgets": list(d.budgets), "digits": summary,
        "margin_over_best_baseline": {f"at_{b}": float(v) for b, v in margins.items()},
        "fss_cnn_clusters_mean": {f"at_{b}": np.mean(clusters[b], 0).tolist() for b in d.budgets},
        "checkpoint": {"path": str(path), "accuracy": ckpt_acc},
        "min_margin_over_best_baseline": float(min(margins.values())),
        "paper": dict(cfg.eval.paper),
    }
    target_rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(target_rows)
    _curve_plot(run.dir / "digits_learning_curve.png", d.budgets,
                {m: (np.array([summary[m][f"acc_at_{b}"] for b in d.budgets]), np.array([summary[m][f"std_at_{b}"] for b in d.budgets]))
                 for m in models}, "Digits: online learning curve (mean +- std over seeds)", {"paper: 0.95 after 20, 0.99 after 30": 0.95})
    run.write_metrics(metrics)
    run.write_report(_digits_report(cfg, metrics, models, target_rows))
    return metrics


def _digits_report(cfg: RunConfig, m: dict, models, target_rows: list[dict]) -> str:
    d = cfg.data
    rows = [[name] + [f"{m['digits'][name][f'acc_at_{b}']:.4f} +- {m['digits'][name][f'std_at_{b}']:.4f}" for b in d.budgets] for name in models]
    margin = [["FSS-CNN minus best baseline"] + [f"{m['margin_over_best_baseline'][f'at_{b}']:+.4f}" for b in d.budgets]]
    fss20, fss30 = m["digits"]["fss_cnn"].get("acc_at_20"), m["digits"]["fss_cnn"].get("acc_at_30")
    lines = [f"# {cfg.experiment}: FSS-CNN on handwritten digits (Simulation 2)", "",
             f"Test set: {m['test_source']} ({m['test_patterns']} patterns, 19x19 binary). Training patterns: the "
             f"vendored pool (images 0..5999), {d.seeds} random presentation orders (seeds {cfg.seed}..{cfg.seed + d.seeds - 1}); "
             "every baseline sees exactly the patterns the FSS-CNN was shown.", "",
             "## Accuracy after N presented patterns (mean +- std over seeds)", "",
             markdown_table(["model"] + [f"N={b}" for b in d.budgets], rows + margin), "",
             "![learning curve](digits_learning_curve.png)", "",
             "## The paper's claim", ""]
    if fss20 is not None and fss30 is not None:
        lines += [f"The paper reports > 95 % after 20 and > 99 % after 30 patterns. Here FSS-CNN reaches "
                  f"{fss20:.1%} after 20 and {fss30:.1%} after 30: the claim is **{'reproduced' if fss20 > 0.95 and fss30 > 0.99 else 'not reproduced'}** "
                  "on real MNIST digits. The paper gives no test set, no digit source and no protocol; with 2-3 examples "
                  "per class no model here (including 1-NN and a CNN) gets near 95 %.", ""]
    lines += ["## Targets", "", targets_table(target_rows), ""]
    short = {b: v for b, v in m["margin_over_best_baseline"].items() if v <= 0}
    if short:
        lines += ["FSS-CNN falls short of the best baseline at: " + ", ".join(f"{k.replace('at_', 'N=')} by {-v:.4f}" for k, v in short.items()) + ".", ""]
    ck = m["checkpoint"]
    if ck["accuracy"] is not None:
        lines += [f"Published checkpoint `{ck['path']}`: accuracy {ck['accuracy']:.4f} on this test set.", ""]
    lines += ["Mean clustered features per SOS stage (stage 1, 2, 3) after N patterns: "
              + ", ".join(f"N={k[3:]}: {[round(x, 1) for x in v]}" for k, v in m["fss_cnn_clusters_mean"].items()), ""]
    return "\n".join(lines)


# -- terrain ---------------------------------------------------------------------------------------
def _evaluate_terrain(cfg: RunConfig, run: Run, clf, path: Path, device) -> dict:
    from irobotics.datasets.laser_patterns import CLASSES, paper_set, test_set

    d: TerrainDataConfig = cfg.data
    hx, hy = terrain_held_out(cfg)
    curves = {b: [] for b in d.budgets}
    base_curves = {m: {b: [] for b in d.budgets} for m in TERRAIN_BASELINES}
    active_curves = {b: [] for b in d.budgets}
    for s in tqdm(range(d.seeds), desc="terrain learning curves", unit="seed", mininterval=5):
        x, y = terrain_train_patterns(cfg, cfg.seed + s, d.budgets[-1])
        fss = FSSCNNClassifier(CLASSES, cfg.agent, seed=cfg.seed + s).to(device)
        done = 0
        for b in d.budgets:
            for i in range(done, b):
                fss.learn(x[i], int(y[i]))
            done = b
            curves[b].append(float((fss.predict(hx) == hy).mean()))
            base_curves["nearest_neighbour"][b].append(float((NearestNeighbour(x[:b], y[:b]).predict(hx, device=device) == hy).mean()))
            net = train_small_cnn(x[:b], y[:b], len(CLASSES), seed=cfg.seed + s, steps=d.cnn_steps, device=device)
            base_curves["small_cnn"][b].append(float((predict_small_cnn(net, hx) == hy).mean()))
            base_curves["scattering_logreg"][b].append(float((ScatteringLogReg().fit(x[:b], y[:b]).predict(hx) == hy).mean()))
        if d.active_pool:
            pool_x, pool_y = terrain_train_patterns(cfg, cfg.seed + s, d.active_pool)
            act = FSSCNNClassifier(CLASSES, cfg.agent, seed=cfg.seed + s).to(device)
            for n, _, _ in present_actively(act, pool_x, pool_y, d.budgets[-1]):
                if n in active_curves:
                    active_curves[n].append(float((act.predict(hx) == hy).mean()))
    summary = _summ(curves)
    base_summary = {m: _summ(c) for m, c in base_curves.items()}
    active_summary = _summ(active_curves) if d.active_pool else None
    # Simulation 1 on the paper set
    px, py = paper_set()
    sim = FSSCNNClassifier(CLASSES, cfg.agent, seed=cfg.seed).to(device)
    snaps = []
    for i in range(12):
        sim.learn(px[i], int(py[i]))
        if i + 1 in (4, 8, 12):
            top = sim.bank[sim.stage3.active[sim.assign]].copy() if len(sim.assign) else None
            snaps.append((i + 1, sim.stage1.active_weights().copy(), sim.n_clusters, top))
    tx, ty = test_set(_eval_seed(cfg))
    responses = sim.scores(tx)
    _sim1_figures(run.dir, px, py, snaps, tx, ty, responses, CLASSES, cfg.agent.seed_cell)
    ckpt_acc = float((clf.predict(hx) == hy).mean()) if clf is not None else None

    def best30(summ):
        return max((summ[f"acc_at_{b}"] for b in d.budgets if b <= 30), default=0.0)

    metrics = {
        "experiment": cfg.experiment, "held_out": d.held_out, "held_out_seed": _eval_seed(cfg), "seeds": d.seeds,
        "budgets": list(d.budgets), "terrain": summary,
        **{f"terrain_{m}": v for m, v in base_summary.items()},
        **({"terrain_active": active_summary, "active_pool": d.active_pool} if active_summary is not None else {}),
        "simulation1": {"clusters_after": {str(n): list(c) for n, _, c, _ in snaps},
                        "test_responses": {CLASSES[int(k)]: responses[i].tolist() for i, k in enumerate(ty)},
                        "test_predictions": [CLASSES[int(p)] for p in sim.predict(tx)]},
        "checkpoint": {"path": str(path), "accuracy": ckpt_acc},
        "best_within_30": {"terrain": best30(summary), **({"terrain_active": best30(active_summary)} if active_summary else {})},
        "paper": dict(cfg.eval.paper),
    }
    target_rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(target_rows)
    series = {"fss_cnn": summary, **base_summary}
    if active_summary is not None:
        series["fss_cnn, active presentation"] = active_summary
    _curve_plot(run.dir / "terrain_learning_curve.png", d.budgets,
                {name: (np.array([v[f"acc_at_{b}"] for b in d.budgets]), np.array([v[f"std_at_{b}"] for b in d.budgets]))
                 for name, v in series.items()},
                f"Terrain: {d.held_out} held-out randomized patterns", {f"paper: {cfg.eval.paper['acc_after_30']} after 30": cfg.eval.paper["acc_after_30"]})
    run.write_metrics(metrics)
    run.write_report(_terrain_report(cfg, metrics, target_rows))
    return metrics


def _sim1_figures(out: Path, px, py, snaps, tx, ty, responses, classes, k) -> None:

    fig, axes = figure(1, 12, figsize=(14, 1.6), dpi=100)
    for i, ax in enumerate(axes):
        ax.imshow(px[i], cmap="gray_r")
        ax.set_title(f"{i + 1} {classes[py[i]]}", fontsize=7)
        ax.axis("off")
    save_figure(fig, out / "sim1_paper_patterns.png")
    width = max(len(w) for _, w, _, _ in snaps)
    fig, axes = figure(len(snaps), max(width, 1), figsize=(max(width, 1) * 0.7 + 1, 1.0 * len(snaps) + 0.6), dpi=100, squeeze=False)
    for r, (n, w, c, _) in enumerate(snaps):
        for j in range(axes.shape[1]):
            ax = axes[r, j]
            ax.axis("off")
            if j < len(w):
                ax.imshow(w[j].reshape(k, k), cmap="gray_r", vmin=0, vmax=1)
        axes[r, 0].set_title(f"after {n} patterns: clusters {c}", fontsize=8, loc="left")
    save_figure(fig, out / "sim1_features.png")
    fig, axes = figure(2, len(tx), figsize=(2.6 * len(tx), 4.2), dpi=100)
    for i in range(len(tx)):
        axes[0, i].imshow(tx[i], cmap="gray_r")
        axes[0, i].set_title(f"test: {classes[ty[i]]}", fontsize=9)
        axes[0, i].axis("off")
        axes[1, i].bar(range(len(classes)), responses[i])
        axes[1, i].set_xticks(range(len(classes)), classes, fontsize=7, rotation=30)
        axes[1, i].set_ylim(0, 1)
    axes[1, 0].set_ylabel("C3 response")
    save_figure(fig, out / "sim1_responses.png")


def _terrain_report(cfg: RunConfig, m: dict, target_rows: list[dict]) -> str:
    d = cfg.data
    names = {"terrain": "FSS-CNN (random presentation)", "terrain_nearest_neighbour": "1-NN on pixels (same patterns)",
             "terrain_small_cnn": "small CNN from scratch (same patterns)",
             "terrain_scattering_logreg": "wavelet scattering + logistic regression (same patterns)",
             "terrain_active": f"FSS-CNN (active presentation, pool of {m.get('active_pool')})"}
    rows = [[label] + [f"{m[key][f'acc_at_{b}']:.4f} +- {m[key][f'std_at_{b}']:.4f}" for b in d.budgets]
            for key, label in names.items() if key in m]
    s1 = m["simulation1"]
    lines = [f"# {cfg.experiment}: FSS-CNN terrain detection", "",
             f"Held-out set: {m['held_out']} randomized, deformed laser-line patterns generated from seed {m['held_out_seed']} "
             f"(eval.seed / eval.seed_base); training patterns from seeds {cfg.seed}..{cfg.seed + d.seeds - 1}.", "",
             "## Learning curve (mean +- std over seeds)", "",
             markdown_table(["model"] + [f"N={b}" for b in d.budgets], rows), "",
             "Random presentation: the first N patterns of the seed's randomized stream. Active presentation: one labelled "
             "pattern of each class, then the robot asks for the label of the unlabelled pool pattern whose two best C3 "
             "responses are closest (margin sampling); N counts the labelled presentations in both.", "",
             "![terrain learning curve](terrain_learning_curve.png)", "",
             "## Simulation 1", "",
             "The twelve paper patterns (1-5 corner, 6-9 stairs, 10 clear space, 11-12 obstacle):", "",
             "![paper set](sim1_paper_patterns.png)", "",
             "Stage-1 clustered features after 4, 8 and 12 patterns (Fig. 4); clusters per stage: "
             + ", ".join(f"after {k}: {v}" for k, v in s1["clusters_after"].items()), "",
             "![features](sim1_features.png)", "",
             "C3 responses of the network trained on the twelve patterns to the four test patterns (Fig. 5); predicted: "
             + ", ".join(s1["test_predictions"]), "",
             "![responses](sim1_responses.png)", "",
             "## Targets", "", targets_table(target_rows), ""]
    ck = m["checkpoint"]
    if ck["accuracy"] is not None:
        lines += [f"Published checkpoint `{ck['path']}`: accuracy {ck['accuracy']:.4f} on the held-out set.", ""]
    return "\n".join(lines)
