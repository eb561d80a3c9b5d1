"""Factual accuracy of the QA bot (Wu et al. 2019, Section III-C) on held-out questions.

    python benchmarks/qa_factual.py --split dev    # develop and tune on this one
    python benchmarks/qa_factual.py --split test   # measure only -> benchmarks/results/qa_factual_test.json

Each question of ``data/qa_eval/factual_SPLIT.jsonl`` goes through the whole QA bot as a typed question (the
published category classifier ``checkpoints/dialogue_intent``, the keyword query, the category's provider: GeoNames,
WordNet, the persona, the project's articles), scored by :func:`irobotics.apps.qa_eval.factual_correct` (one of the
expected strings in the reply; a population within 35 %). Offline: a question routed to a web function gets that
function's offline reply, and counts as wrong. Prints the accuracy, per kind, and the misses.
"""

from __future__ import annotations

import argparse
import datetime as dt
import logging
import time
from pathlib import Path

from _common import write_result  # benchmarks/ is on sys.path when a script runs

log = logging.getLogger("qa_factual")


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--split", choices=["dev", "test"], default="dev")
    ap.add_argument("--intent", default="checkpoints/dialogue_intent")
    ap.add_argument("--out", default=None, help="default: benchmarks/results/qa_factual_SPLIT.json")
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    import irobotics
    from irobotics.apps.knowledge import KnowledgeBase
    from irobotics.apps.qa import QABot, QAContext
    from irobotics.apps.qa_eval import factual_eval, load_split
    from irobotics.checkpoint import repo_path

    items = load_split("factual", a.split)
    t0 = time.perf_counter()
    bot = QABot(KnowledgeBase.load(), irobotics.load_checkpoint(repo_path(a.intent)))
    bot.answer("what is the capital of kenya")  # loads the gazetteer and WordNet
    t1 = time.perf_counter()
    fixed = dt.datetime(2019, 6, 3, 14, 5, tzinfo=dt.timezone.utc)
    res = factual_eval(bot, items, lambda: QAContext(now=lambda: fixed))
    t2 = time.perf_counter()
    res.update(split=a.split, file=f"data/qa_eval/factual_{a.split}.jsonl", load_s=round(t1 - t0, 2),
               ms_per_question=round(1000 * (t2 - t1) / max(1, len(items)), 2))
    out = Path(a.out or f"benchmarks/results/qa_factual_{a.split}.json")
    write_result(out, res)
    for r in res["items"]:
        if not r["right"]:
            log.info("miss %s [%s -> %s] %s -> %s", r["id"], r["kind"], r["category"], r["question"], r["reply"][:160])
    log.info("factual accuracy (%s, %d questions): %.3f; by kind: %s", a.split, res["n"], res["accuracy"],
             ", ".join(f"{k} {v['accuracy']:.2f} ({v['n']})" for k, v in res["by_kind"].items()))
    log.info("wrote %s", out)
    return res


if __name__ == "__main__":
    main()
