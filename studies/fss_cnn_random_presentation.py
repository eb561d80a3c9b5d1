"""Dev study: can a setting of the FSS-CNN reach 0.99 after 30 *random* terrain patterns (docs/fss_cnn.md)?

    python studies/fss_cnn_random_presentation.py            # -> benchmarks/results/study_fss_cnn_random_presentation.json

Dev only: held-out patterns from seed 777 (1,000), training streams from seeds 100-109, never ``eval.seed_base``.
Each variant starts from the published terrain settings (``configs/experiment/fss_cnn_terrain.yaml``) and changes one
thing: the agent's switches, the C-cell pooling window, extra deformed variants (rotations, anisotropic stretches) in
the training phase, or the top stage's decision rule (the mean of a class's k best S3 matches instead of the best;
logistic regression on the C1 features of the presented patterns). Accuracy after 20 and 30 patterns, mean and
worst over the 10 streams.
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path
from unittest import mock

import cv2
import numpy as np
import torch.nn.functional as F

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import write_result  # noqa: E402

from irobotics.agents.fss_cnn import cnn  # noqa: E402
from irobotics.agents.fss_cnn import online as online_mod  # noqa: E402
from irobotics.agents.fss_cnn.config import FSSCNNConfig  # noqa: E402
from irobotics.agents.fss_cnn.online import FSSCNNClassifier  # noqa: E402
from irobotics.datasets.laser_patterns import CLASSES, Deformation, generate  # noqa: E402

log = logging.getLogger("study_fss_cnn_random")
DEFORM = Deformation(max_shift=1, scale=(0.92, 1.08), drop=0.03, spurious=1)
BASE = dict(center=True, theta1=0.3, vigilance=[0.6, 0.4, 0.98], augment_shift=1, augment_scales=[0.93, 1.07])
SEEDS, DEV_SEED, BUDGETS = range(100, 110), 777, (20, 30)
AGENT_VARIANTS = {
    "published settings": {}, "augment_shift 2": {"augment_shift": 2}, "4 scales 0.9-1.1": {"augment_scales": [0.9, 0.95, 1.05, 1.1]},
    "V3 0.97": {"vigilance": [0.6, 0.4, 0.97]}, "V3 0.99": {"vigilance": [0.6, 0.4, 0.99]}, "theta1 0.2": {"theta1": 0.2},
    "theta1 0.4": {"theta1": 0.4}, "seed cell 3": {"seed_cell": 3}, "seed cell 7": {"seed_cell": 7}, "C2 part 0.3": {"c2_weight": 0.3},
    "whole-retina part 0.3": {"global_weight": 0.3}, "V1 0.5": {"vigilance": [0.5, 0.4, 0.98]}, "V1 0.7": {"vigilance": [0.7, 0.4, 0.98]},
    "stages 1-2 always plastic": {"plastic_patterns": -1}, "no deformed variants": {"augment_shift": 0, "augment_scales": []},
}


def warp(x: np.ndarray, angle: float, sx: float, sy: float) -> np.ndarray:
    c = (cnn.SIZE - 1) / 2
    t = np.deg2rad(angle)
    a = np.array([[np.cos(t) * sx, -np.sin(t) * sx], [np.sin(t) * sy, np.cos(t) * sy]])
    m = np.hstack([a, (np.array([c, c]) - a @ np.array([c, c]))[:, None]]).astype(np.float32)
    return cv2.warpAffine(np.asarray(x, np.uint8), m, (cnn.SIZE, cnn.SIZE), flags=cv2.INTER_NEAREST).astype(bool)


def with_extra_variants(extra):
    orig = cnn.deformed_variants

    def variants(x, max_shift=1, scales=()):
        return np.concatenate([orig(x, max_shift, scales)] + [warp(x, *e)[None] for e in extra])

    return mock.patch.object(online_mod, "deformed_variants", variants)


def curve(cfg: FSSCNNConfig, hx, hy, rules=None) -> dict[str, dict[int, list[float]]]:
    out: dict[str, dict[int, list[float]]] = {}
    for s in SEEDS:
        x, y = generate(max(BUDGETS), s, DEFORM)
        clf = FSSCNNClassifier(CLASSES, cfg, seed=s)
        for i in range(max(BUDGETS)):
            clf.learn(x[i], int(y[i]))
            if i + 1 in BUDGETS:
                for name, rule in (rules or {"max": lambda c, *_: c.predict(hx)}).items():
                    out.setdefault(name, {b: [] for b in BUDGETS})[i + 1].append(float((rule(clf, x[: i + 1], y[: i + 1]) == hy).mean()))
    return out


def top_k_rule(k: int, hx):
    def rule(clf, *_):
        f = clf.net.features(cnn.center_patterns(hx))
        w, lab = clf.stage3.weights[clf.stage3.active], clf.stage3.labels[clf.stage3.active]
        fc = f - f.mean(1, keepdims=True)
        wc = w - w.mean(1, keepdims=True)
        p = (fc / (np.linalg.norm(fc, axis=1, keepdims=True) + 1e-12)) @ (wc / (np.linalg.norm(wc, axis=1, keepdims=True) + 1e-12)).T
        return np.stack([np.sort(p[:, lab == c], 1)[:, -k:].mean(1) for c in range(len(CLASSES))], 1).argmax(1)
    return rule


def logreg_rule(hx):
    from sklearn.linear_model import LogisticRegression
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    def rule(clf, x, y):
        if len(np.unique(y)) < 2:
            return np.full(len(hx), int(y[0]))
        lr = make_pipeline(StandardScaler(), LogisticRegression(C=1.0, max_iter=3000)).fit(clf.net.features(cnn.center_patterns(x)), y)
        return lr.predict(clf.net.features(cnn.center_patterns(hx)))
    return rule


def summary(c: dict[int, list[float]]) -> dict:
    return {f"at_{b}": {"mean": float(np.mean(v)), "min": float(np.min(v))} for b, v in c.items()}


def main() -> None:
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    hx, hy = generate(1000, DEV_SEED, DEFORM)
    rows = {}

    def add(name, c):
        rows[name] = summary(c)
        log.info("%-40s after 20: %.4f (worst %.3f)  after 30: %.4f (worst %.3f)", name, rows[name]["at_20"]["mean"], rows[name]["at_20"]["min"],
                 rows[name]["at_30"]["mean"], rows[name]["at_30"]["min"])

    for name, over in AGENT_VARIANTS.items():
        add(name, curve(FSSCNNConfig(**{**BASE, **over}), hx, hy)["max"])
    base = FSSCNNConfig(**BASE)
    with mock.patch.object(cnn, "c_cells", lambda s: F.max_pool2d(s, 5, 2, 2)):
        add("C-cells pool 5x5", curve(base, hx, hy)["max"])
    for name, extra in {"+ rotations +-4 deg": [(4, 1, 1), (-4, 1, 1)], "+ rotations +-8 deg": [(8, 1, 1), (-8, 1, 1)],
                        "+ stretches 0.9 / 1.1 per axis": [(0, 1, 0.9), (0, 1, 1.1), (0, 0.9, 1), (0, 1.1, 1)]}.items():
        with with_extra_variants(extra):
            add(name, curve(base, hx, hy)["max"])
    rules = {f"class score: mean of the {k} best S3 matches": top_k_rule(k, hx) for k in (2, 3, 5)}
    rules["logistic regression on the C1 features"] = logreg_rule(hx)
    for name, c in curve(base, hx, hy, rules).items():
        add(name, c)
    out = Path(__file__).resolve().parents[1] / "benchmarks" / "results" / "study_fss_cnn_random_presentation.json"
    write_result(out, {"dev_seed": DEV_SEED, "training_seeds": list(SEEDS), "variants": rows})


if __name__ == "__main__":
    main()
