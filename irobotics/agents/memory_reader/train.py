"""Training of the memory reader (:mod:`irobotics.agents.memory_reader.model`).

    python -m irobotics.agents.memory_reader.train --out checkpoints/memory_reader

reads the recall checks of ``data/chat_eval/memory_dev.jsonl`` (``{"turns", "expected", "slot"}``: facts told, small
talk, then a recall question). The asker learns the last turn of each check as a question about its slot and every
other turn, the robot-directed examples of ``data/persona/persona.yaml`` ("where do you live?") and the dev prompts
of ``data/chat_eval/dev_single.jsonl`` as ``none``. The tagger learns, in the turns before the question, the words of
``expected`` (a stem matches its inflections: "sunflower" -> "sunflowers") as the slot's value and every other word as
``none``. Both are fitted by full-batch L-BFGS with an L2 penalty (``--l2``). ``--eval FILE`` scores the reader alone on
further checks (the asker's slot accuracy, and the share whose found value holds ``expected``); the figures go into
``meta.json`` and are printed as JSON. The recall share of the robot (the rules and this reader together) is measured
by ``python eval.py experiment=chitchat``.
"""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path

import numpy as np
import torch
import yaml

from irobotics.agents.memory_reader.model import ASK_DIM, LABELS, TAG_DIM, MemoryReader
from irobotics.checkpoint import repo_path
from irobotics.datasets.jsonl import read_jsonl
from irobotics.errors import DataError

log = logging.getLogger(__name__)
DATA_SLOT = {"name": "name", "pet_name": "pet", "home": "home", "likes": "likes", "job": "job"}


def read_checks(path: str | Path) -> list[dict]:
    """The recall checks of a jsonl file; a ``DataError`` names a bad line or check."""
    out = []
    for n, it in enumerate(read_jsonl(path, ("turns", "expected", "slot")), 1):
        if it["slot"] not in DATA_SLOT or not isinstance(it["turns"], list) or len(it["turns"]) < 2 \
                or not str(it["expected"]).strip():
            raise DataError(f"{path}: check {n} ({it.get('id', '?')}): expected {{'turns': [>= 2 texts], 'expected': text, "
                            f"'slot': one of {list(DATA_SLOT)}}}")
        out.append({**it, "slot": DATA_SLOT[it["slot"]]})
    return out


def is_value(word: str, expected: str) -> bool:
    """Is ``word`` a word of ``expected`` (or an inflection of a stem of it: "sunflowers" for "sunflower")?"""
    w = word.lower().removesuffix("'s")
    return any(w == e or (len(e) >= 3 and w.startswith(e) and len(w) - len(e) <= 3) for e in expected.lower().split())


def robot_questions(path: str | Path = "data/persona/persona.yaml") -> list[str]:
    doc = yaml.safe_load(repo_path(path).read_text(encoding="utf-8"))
    return [str(e) for intent in doc.get("intents", []) for e in intent.get("examples", [])]


def _logreg(x: np.ndarray, y: np.ndarray, l2: float, steps: int, balanced: bool = False) -> tuple[torch.Tensor, torch.Tensor]:
    """Multinomial logistic regression; ``balanced``: ``none`` weighs as much as the five slots together, and the
    slots equally."""
    xt, yt = torch.from_numpy(x), torch.from_numpy(y).long()
    counts = torch.bincount(yt, minlength=len(LABELS)).clamp(min=1).float()
    share = torch.tensor([0.5] + [0.5 / (len(LABELS) - 1)] * (len(LABELS) - 1))
    weight = (len(yt) * share / counts) if balanced else None
    w = torch.zeros(len(LABELS), x.shape[1], requires_grad=True)
    b = torch.zeros(len(LABELS), requires_grad=True)
    opt = torch.optim.LBFGS([w, b], lr=1.0, max_iter=steps, line_search_fn="strong_wolfe")

    def closure():
        opt.zero_grad()
        loss = torch.nn.functional.cross_entropy(xt @ w.T + b, yt, weight=weight) + l2 * (w * w).sum()
        loss.backward()
        return loss

    opt.step(closure)
    return w.detach(), b.detach()


def fit(checks: list[dict], negatives: list[str], l2: float = 1e-4, steps: int = 300, encoder=None) -> MemoryReader:
    reader = MemoryReader(torch.zeros(len(LABELS), ASK_DIM), torch.zeros(len(LABELS)), torch.zeros(len(LABELS), TAG_DIM),
                          torch.zeros(len(LABELS)), encoder=encoder)
    texts, labels = [], []
    for it in checks:
        texts.append(it["turns"][-1])
        labels.append(LABELS.index(it["slot"]))
        texts += it["turns"][:-1]
        labels += [0] * (len(it["turns"]) - 1)
    texts += negatives
    labels += [0] * len(negatives)
    ask_w, ask_b = _logreg(reader.ask_features(texts), np.array(labels), l2, steps, balanced=True)
    rows, tags = [], []
    utterances = [(it, u) for it in checks for u in it["turns"][:-1]]
    for (it, _), (words, x) in zip(utterances, reader.word_features([u for _, u in utterances])):
        rows.append(x)
        tags += [LABELS.index(it["slot"]) if is_value(w, it["expected"]) else 0 for w in words]
    tag_w, tag_b = _logreg(np.concatenate(rows), np.array(tags), l2, steps)
    return MemoryReader(ask_w, ask_b, tag_w, tag_b, {"l2": l2, "steps": steps, "train_checks": len(checks),
                                                     "train_negatives": len(negatives)}, encoder=reader._encoder)


def evaluate(reader: MemoryReader, checks: list[dict]) -> dict[str, float]:
    """The reader alone: the asker's slot accuracy and the share of checks whose found value holds ``expected``."""
    asked = reader.ask([it["turns"][-1] for it in checks]).argmax(-1)
    slot_ok, value_ok = [], []
    for it, a in zip(checks, asked):
        slot_ok.append(LABELS[a] == it["slot"])
        found = reader.find(it["turns"][:-1], it["slot"])
        value_ok.append(found is not None and (it["expected"].lower() in found[0].lower()
                                               or is_value(found[0].split()[0], it["expected"])))
    return {"checks": len(checks), "slot": float(np.mean(slot_ok)), "value": float(np.mean(value_ok)),
            "both": float(np.mean(np.array(slot_ok) & np.array(value_ok)))}


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", default="data/chat_eval/memory_dev.jsonl")
    ap.add_argument("--negatives", default="data/chat_eval/dev_single.jsonl")
    ap.add_argument("--eval", default=None, help="further recall checks to score the reader on")
    ap.add_argument("--out", default="checkpoints/memory_reader")
    ap.add_argument("--l2", type=float, default=1e-4)
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    torch.manual_seed(0)
    checks = read_checks(a.data)
    negatives = robot_questions() + [json.loads(x)["text"] for x in repo_path(a.negatives).read_text(encoding="utf-8").splitlines()
                                     if x.strip()]
    reader = fit(checks, negatives, l2=a.l2)
    metrics = {"train": evaluate(reader, checks)}
    if a.eval:
        metrics["eval"] = {"data": a.eval, **evaluate(reader, read_checks(a.eval))}
    reader.save(repo_path(a.out), metrics=metrics)
    log.info("metrics: %s", json.dumps(metrics, indent=2))
    return metrics


if __name__ == "__main__":
    main()
