"""Training and evaluation of the QA-bot category classifier (:mod:`irobotics.agents.dialogue_intent.model`).

    python -m irobotics.agents.dialogue_intent.train --out checkpoints/dialogue_intent

reads ``data/dialogue_intent/train.tsv`` (``category<TAB>question``; 312 hand-written questions and requests), fits
the logistic regression on their sentence vectors with full-batch L-BFGS (L2 penalty ``--l2``; the routing dev split
``data/qa_eval/routing_dev.jsonl`` scores the same from 3e-5 to 3e-3), and
scores on ``data/dialogue_intent/test.tsv`` (80 further hand-written questions, 10 per category, none in the
training file) three detectors: the cue words alone (:func:`~irobotics.agents.dialogue_intent.keywords.keyword_category`,
no match counted wrong), the classifier alone, and the QA bot's combination (cue words first, the
classifier when no cue matches). The accuracies go into the checkpoint's ``meta.json`` ``metrics`` and are
printed as JSON.
"""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path

import numpy as np
import torch

from irobotics.agents.chitchat.encoder import DIM
from irobotics.agents.dialogue_intent.keywords import CATEGORIES, keyword_category
from irobotics.agents.dialogue_intent.model import IntentClassifier
from irobotics.checkpoint import repo_path
from irobotics.datasets.checksums import verify_sha256sums
from irobotics.errors import DataError

log = logging.getLogger(__name__)
DATA = "data/dialogue_intent"


def read_tsv(path: str | Path) -> tuple[list[str], list[str]]:
    """(questions, categories) of a ``category<TAB>question`` file; a ``DataError`` names a bad line."""
    path = repo_path(path)
    texts, labels = [], []
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if not line.strip():
            continue
        parts = line.split("\t")
        if len(parts) != 2 or parts[0] not in CATEGORIES or not parts[1].strip():
            raise DataError(f"{path}:{n}: expected 'category<TAB>question' with a category in {list(CATEGORIES)}")
        labels.append(parts[0])
        texts.append(parts[1].strip())
    return texts, labels


def fit(texts: list[str], labels: list[str], l2: float = 1e-3, steps: int = 200, seed: int = 0,
        encoder=None) -> IntentClassifier:
    """Multinomial logistic regression on the sentence vectors by full-batch L-BFGS on the training questions."""
    torch.manual_seed(seed)
    clf = IntentClassifier(torch.zeros(len(CATEGORIES), DIM), torch.zeros(len(CATEGORIES)),
                           config={"l2": l2, "steps": steps, "seed": seed, "train_questions": len(texts)}, encoder=encoder)
    x = torch.from_numpy(clf.matrix(texts))
    y = torch.tensor([CATEGORIES.index(c) for c in labels])
    w = torch.zeros(len(CATEGORIES), DIM, requires_grad=True)
    b = torch.zeros(len(CATEGORIES), requires_grad=True)
    opt = torch.optim.LBFGS([w, b], lr=1.0, max_iter=steps, line_search_fn="strong_wolfe")

    def closure():
        opt.zero_grad()
        loss = torch.nn.functional.cross_entropy(x @ w.T + b, y) + l2 * (w * w).sum()
        loss.backward()
        return loss

    opt.step(closure)
    clf.weight, clf.bias = w.detach().numpy().copy(), b.detach().numpy().copy()
    return clf


def evaluate(clf: IntentClassifier | None, texts: list[str], labels: list[str]) -> dict[str, float]:
    """Accuracy of the cue words, the classifier and the combination on ``texts``."""
    kw = [keyword_category(t) for t in texts]
    out = {"keywords": float(np.mean([k == y for k, y in zip(kw, labels)])),
           "keywords_coverage": float(np.mean([k is not None for k in kw]))}
    if clf is not None:
        pred = clf.predict(texts)
        comb = [k if k is not None else p for k, p in zip(kw, pred)]
        out["classifier"] = float(np.mean([p == y for p, y in zip(pred, labels)]))
        out["combined"] = float(np.mean([c == y for c, y in zip(comb, labels)]))
    return out


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", default=DATA)
    ap.add_argument("--out", default="checkpoints/dialogue_intent")
    ap.add_argument("--l2", type=float, default=1e-3)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    torch.set_num_threads(1)
    verify_sha256sums(repo_path(a.data), "dialogue-intent data")
    tr_x, tr_y = read_tsv(Path(a.data) / "train.tsv")
    te_x, te_y = read_tsv(Path(a.data) / "test.tsv")
    clf = fit(tr_x, tr_y, l2=a.l2, seed=a.seed)
    metrics = {"train": evaluate(clf, tr_x, tr_y), "test": evaluate(clf, te_x, te_y)}
    clf.save(repo_path(a.out), metrics=metrics)
    log.info("metrics: %s", json.dumps(metrics, indent=2))
    return metrics


if __name__ == "__main__":
    main()
