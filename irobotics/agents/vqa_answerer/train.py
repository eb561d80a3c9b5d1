"""Training and evaluation of the easy-VQA answerer (:mod:`irobotics.agents.vqa_answerer.model`).

    python -m irobotics.agents.vqa_answerer.train --out checkpoints/vqa_answerer_easyvqa

Why this protocol: the answerer must be scored on data it never saw, and its epoch must not be picked on the test
set. So it learns from easy-VQA's train split (:func:`irobotics.datasets.easy_vqa.load_split`) less its last
``--dev-images`` (400) images, whose questions are the dev split that picks the epoch (the best dev accuracy; training
stops after ``--patience`` (4) epochs without a better one, or after ``--epochs`` (15)), and the test split (1,000
images, 9,673 questions) is scored once, with the picked weights. The vocabulary is built from the training questions
alone.

A batch is ``--batch-images`` (8) training images with all their questions (each image goes through the CNN once for
its 2 to 21 questions), the images flipped left-right at random (a flip keeps every answer). Adam, cross-entropy over
the 13 answers. Seeded (``--seed``: the initial weights, the batch order and the flips), on the CPU with
``--threads`` (2) torch threads. The dev and test accuracies, the picked epoch and the training time go into the
checkpoint's ``meta.json`` ``metrics`` and are logged as JSON.
"""

from __future__ import annotations

import argparse
import copy
import json
import logging
import time
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from irobotics.agents.vqa_answerer.model import DEFAULT_AGENT, EXPERIMENT, VQAAnswerer, build_vocab, image_tensor
from irobotics.checkpoint import repo_path
from irobotics.datasets.easy_vqa import ANSWERS, load_split
from irobotics.errors import check

log = logging.getLogger(__name__)


def flatten(split: dict, images: range | None = None) -> tuple[np.ndarray, list[str], list[str]]:
    """(image index per question, questions, answers) of ``split``'s images ``images`` (all by default)."""
    idx, qs, ans = [], [], []
    for i in images if images is not None else range(len(split["images"])):
        idx += [i] * len(split["questions"][i])
        qs += split["questions"][i]
        ans += split["answers"][i]
    return np.asarray(idx, np.int64), qs, ans


def accuracy(model: VQAAnswerer, images: np.ndarray, idx: np.ndarray, questions: list[str], answers: list[str]) -> float:
    """Share of ``questions`` (about ``images[idx]``) that ``model`` answers as ``answers``."""
    got = model.answer(images[idx], questions)
    return float(np.mean([g == a for g, a in zip(got, answers)])) if answers else float("nan")


def fit(train: dict, *, dev_images: int = 400, epochs: int = 15, patience: int = 4, batch_images: int = 8, lr: float = 1e-3,
        weight_decay: float = 0.0, seed: int = 0, agent: dict | None = None) -> tuple[VQAAnswerer, dict]:
    """Train on ``train``'s images but the last ``dev_images``; the weights of the epoch with the best dev accuracy and
    the training record (dev accuracy per epoch, picked epoch, seconds)."""
    n = len(train["images"])
    check(0 < dev_images < n, "dev_images", f"must lie in [1, {n - 1}] (the split has {n} images), got {dev_images}")
    check(epochs >= 1, "epochs", f"must be at least 1, got {epochs}")
    check(patience >= 1, "patience", f"must be at least 1, got {patience}")
    check(batch_images >= 1, "batch_images", f"must be at least 1, got {batch_images}")
    check(lr > 0, "lr", f"must be positive, got {lr}")
    torch.manual_seed(seed)
    gen = torch.Generator().manual_seed(seed)
    fit_ids, dev_ids = range(0, n - dev_images), range(n - dev_images, n)
    tr_idx, tr_q, tr_a = flatten(train, fit_ids)
    dev_idx, dev_q, dev_a = flatten(train, dev_ids)
    model = VQAAnswerer(build_vocab(tr_q), ANSWERS, agent or DEFAULT_AGENT,
                        {"train": {"seed": seed, "epochs": epochs, "patience": patience, "batch_images": batch_images, "lr": lr,
                                   "weight_decay": weight_decay, "train_images": len(fit_ids), "train_questions": len(tr_q),
                                   "dev_images": dev_images, "dev_questions": len(dev_q)}})
    net = model.net
    labels = torch.tensor([model.answers.index(a) for a in tr_a])
    bags = model.bags(tr_q)
    rows = [np.nonzero(tr_idx == i)[0] for i in fit_ids]  # the questions of each training image
    x_all = image_tensor(train["images"][: len(fit_ids)])
    opt = torch.optim.Adam(net.parameters(), lr=lr, weight_decay=weight_decay)
    best, best_state, best_epoch, history, since = -1.0, None, 0, [], 0
    start = time.perf_counter()
    for epoch in range(1, epochs + 1):
        net.train()
        order = torch.randperm(len(fit_ids), generator=gen).numpy()
        total, seen = 0.0, 0
        for lo in range(0, len(order), batch_images):
            batch = order[lo:lo + batch_images]
            x = x_all[torch.from_numpy(batch)]
            flip = torch.rand(len(batch), generator=gen) < 0.5
            x = torch.where(flip[:, None, None, None], x.flip(3), x)
            q_rows = np.concatenate([rows[i] for i in batch])
            which = torch.from_numpy(np.concatenate([np.full(len(rows[i]), k) for k, i in enumerate(batch)]))
            feats = net.image_features(x)
            logits = net.fuse(feats[which], bags[torch.from_numpy(q_rows)])
            loss = F.cross_entropy(logits, labels[torch.from_numpy(q_rows)])
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += float(loss.detach()) * len(q_rows)
            seen += len(q_rows)
        dev = accuracy(model, train["images"], dev_idx, dev_q, dev_a)
        history.append({"epoch": epoch, "loss": total / seen, "dev": dev})
        log.info("epoch %d: train loss %.4f, dev accuracy %.4f (%.0f s)", epoch, total / seen, dev, time.perf_counter() - start)
        if dev > best:
            best, best_state, best_epoch, since = dev, copy.deepcopy(net.state_dict()), epoch, 0
        else:
            since += 1
            if since >= patience:
                log.info("no better dev accuracy for %d epochs: stopping", patience)
                break
    net.load_state_dict(best_state)
    model.eval()
    record = {"dev": best, "epoch": best_epoch, "epochs_run": len(history), "train_seconds": time.perf_counter() - start, "history": history}
    return model, record


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=f"checkpoints/{EXPERIMENT}")
    ap.add_argument("--dev-images", type=int, default=400, help="the last images of the train split held out as the dev split")
    ap.add_argument("--epochs", type=int, default=15)
    ap.add_argument("--patience", type=int, default=4, help="epochs without a better dev accuracy before stopping")
    ap.add_argument("--batch-images", type=int, default=8)
    ap.add_argument("--lr", type=float, default=1e-3)
    ap.add_argument("--weight-decay", type=float, default=0.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    check(a.threads >= 1, "threads", f"must be at least 1, got {a.threads}")
    torch.set_num_threads(a.threads)
    train, test = load_split("train"), load_split("test")
    model, record = fit(train, dev_images=a.dev_images, epochs=a.epochs, patience=a.patience, batch_images=a.batch_images, lr=a.lr,
                        weight_decay=a.weight_decay, seed=a.seed)
    te_idx, te_q, te_a = flatten(test)
    metrics = {"dev": record["dev"], "test": accuracy(model, test["images"], te_idx, te_q, te_a), "test_questions": len(te_q),
               "dev_questions": model.config["train"]["dev_questions"], "epoch": record["epoch"], "epochs_run": record["epochs_run"],
               "train_seconds": round(record["train_seconds"], 1), "threads": a.threads}
    model.save(repo_path(a.out), step=record["epoch"], metrics=metrics, extra_meta={"history": record["history"]})
    log.info("metrics: %s", json.dumps(metrics, indent=2))
    log.info("checkpoint: %s", Path(repo_path(a.out)))
    return metrics


if __name__ == "__main__":
    main()
