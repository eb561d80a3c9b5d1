"""Dev study: does training the QA bot's category classifier also on what the speech recognizer hears help routing
from speech (docs/web.md)?

    python benchmarks/stt_eval.py --data data/dialogue_intent/train.tsv --no-peer --out /tmp/stt_train.json \\
        --transcripts benchmarks/results/stt_transcripts_intent_train.jsonl    # the 312 training questions x 4 voices
    python benchmarks/stt_eval.py --split dev --no-peer --out /tmp/stt_dev.json \\
        --transcripts benchmarks/results/stt_transcripts_routing_dev.jsonl     # the 197 dev requests x 4 voices
    python studies/intent_spoken_transcripts.py   # -> benchmarks/results/study_intent_spoken_transcripts.json

The classifier (``irobotics.agents.dialogue_intent.train.fit``) is fitted on the typed training questions alone (the
published setting), on them plus the distinct transcripts that differ from the typed text, and on the typed
questions three times plus the transcripts, each at three L2 penalties; every fit is scored by the QA bot's routing
(cue words, then the classifier) of the dev transcripts and of the typed dev requests. Dev only: the routing test
split is not read.
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import write_result  # noqa: E402

from irobotics.agents.dialogue_intent.train import fit, read_tsv  # noqa: E402
from irobotics.apps.knowledge import KnowledgeBase  # noqa: E402
from irobotics.apps.qa import QABot  # noqa: E402
from irobotics.datasets.jsonl import read_jsonl  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
log = logging.getLogger("study_intent_spoken")


def spoken(path: Path) -> tuple[list[str], list[str]]:
    """The distinct (transcript, function) pairs whose transcript differs from the typed text."""
    seen = {}
    for r in read_jsonl(path, ("text", "heard", "function")):
        h = r["heard"].strip()
        if h and h != r["text"].strip():
            seen.setdefault((h, r["function"]), None)
    return [h for h, _ in seen], [f for _, f in seen]


def main() -> None:
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    torch.set_num_threads(1)
    tx, ty = read_tsv(ROOT / "data/dialogue_intent/train.tsv")
    sx, sy = spoken(RESULTS / "stt_transcripts_intent_train.jsonl")
    dev = read_jsonl(RESULTS / "stt_transcripts_routing_dev.jsonl", ("text", "heard", "function"))
    typed_dev = list({r["text"]: r for r in dev}.values())
    kb = KnowledgeBase.load()
    rows = []
    for l2 in (1e-3, 3e-3, 1e-2):
        for name, (x, y) in {"typed": (tx, ty), "typed + transcripts": (tx + sx, ty + sy),
                             "typed x3 + transcripts": (tx * 3 + sx, ty * 3 + sy)}.items():
            qa = QABot(kb, fit(x, y, l2=l2))
            heard = float(np.mean([bool(r["heard"].strip()) and qa.question(r["heard"]).category == r["function"] for r in dev]))
            typed = float(np.mean([qa.question(r["text"]).category == r["function"] for r in typed_dev]))
            rows.append({"l2": l2, "training": name, "questions": len(x), "dev_routed_from_speech": heard, "dev_routed_typed": typed})
            log.info("l2 %g, %-24s routed from speech %.4f, typed %.4f", l2, name, heard, typed)
    write_result(RESULTS / "study_intent_spoken_transcripts.json",
                 {"transcripts_train": len(sx), "dev_utterances": len(dev), "dev_requests": len(typed_dev), "rows": rows})


if __name__ == "__main__":
    main()
