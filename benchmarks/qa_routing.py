"""Routing accuracy of the QA bot's category detection (Wu et al. 2019, Section III-C: cue words, then the trained
classifier) on held-out typed requests.

    python benchmarks/qa_routing.py --split dev    # develop and tune on this one
    python benchmarks/qa_routing.py --split test   # measure only -> benchmarks/results/qa_routing_test.json

Each text of ``data/qa_eval/routing_SPLIT.jsonl`` goes through :meth:`irobotics.apps.qa.QABot.question` with the
published classifier (``checkpoints/dialogue_intent``); right when the category is the labelled function. Prints the
accuracy, per function, the share decided by the cue words, and the misses.
"""

from __future__ import annotations

import argparse
import logging
from pathlib import Path

from _common import write_result  # benchmarks/ is on sys.path when a script runs

log = logging.getLogger("qa_routing")


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--split", choices=["dev", "test"], default="dev")
    ap.add_argument("--intent", default="checkpoints/dialogue_intent")
    ap.add_argument("--out", default=None, help="default: benchmarks/results/qa_routing_SPLIT.json")
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    import irobotics
    from irobotics.apps.knowledge import KnowledgeBase
    from irobotics.apps.qa import QABot
    from irobotics.apps.qa_eval import load_split, routing_eval
    from irobotics.checkpoint import repo_path

    items = load_split("routing", a.split)
    bot = QABot(KnowledgeBase.load(), irobotics.load_checkpoint(repo_path(a.intent)))
    res = routing_eval(bot, items)
    res.update(split=a.split, file=f"data/qa_eval/routing_{a.split}.jsonl")
    out = Path(a.out or f"benchmarks/results/qa_routing_{a.split}.json")
    write_result(out, res)
    for r in res["items"]:
        if not r["right"]:
            log.info("miss %s: %r is %s, routed to %s (%s)", r["id"], r["text"], r["function"], r["category"], r["detector"])
    log.info("routing accuracy (%s, %d texts): %.3f; by function: %s; detectors: %s", a.split, res["n"], res["accuracy"],
             ", ".join(f"{k} {v['accuracy']:.2f}" for k, v in res["by_function"].items()), res["detector"])
    log.info("wrote %s", out)
    return res


if __name__ == "__main__":
    main()
