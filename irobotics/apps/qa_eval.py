"""Scoring the QA bot (Wu et al. 2019, Section III-C) on held-out questions: factual accuracy of its answers and
routing accuracy of its category detection, on the files of ``data/qa_eval/`` (see its README).

* Factual (``factual_*.jsonl``: ``{"id", "question", "answers", "kind", "value"?}``): the question goes through the
  whole QA bot (:meth:`irobotics.apps.qa.QABot.answer`: category, keyword query, provider), as a person would ask it;
  the reply is right when it contains one of ``answers`` (case-insensitive), or, for a population (``value``), when
  a number in it (``"51,393,010"``, ``"4.4 million"``) is within 35 % of the value.
* Routing (``routing_*.jsonl``: ``{"id", "text", "function"}``): the share of texts whose category
  (:meth:`irobotics.apps.qa.QABot.question`) is the labelled function, overall and per function.

``benchmarks/qa_factual.py`` and ``benchmarks/qa_routing.py`` run these on a split and write JSON to
``benchmarks/results/``.
"""

from __future__ import annotations

import re
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

from irobotics.datasets.jsonl import read_jsonl
from irobotics.errors import DataError

DATA = "data/qa_eval"
POPULATION_TOLERANCE = 0.35
_NUMBER = re.compile(r"(\d[\d,]*(?:\.\d+)?)(?:\s*(thousand|million|billion))?", re.I)
_SCALE = {None: 1, "thousand": 1e3, "million": 1e6, "billion": 1e9}


def numbers(text: str) -> list[float]:
    """The numbers written in ``text``: ``"51,393,010"`` -> 51393010, ``"4.4 million"`` -> 4.4e6."""
    out = []
    for num, scale in _NUMBER.findall(text):
        try:
            out.append(float(num.replace(",", "")) * _SCALE[scale.lower() or None])
        except ValueError:
            continue
    return out


def factual_correct(item: dict, reply: str) -> bool:
    """Whether ``reply`` answers ``item`` (see the module docstring)."""
    low = reply.lower()
    if any(str(a).lower() in low for a in item.get("answers") or ()):
        return True
    value = item.get("value")
    if value:
        return any(abs(x - float(value)) <= POPULATION_TOLERANCE * float(value) for x in numbers(reply))
    return False


def factual_eval(bot, items: list[dict], context_factory=None) -> dict[str, Any]:
    """Accuracy of ``bot.answer`` on factual ``items``, overall and per ``kind``, with each item's reply."""
    from irobotics.apps.qa import QAContext

    rows = []
    for it in items:
        ctx = context_factory() if context_factory else QAContext()
        q, a = bot.answer(it["question"], ctx)
        rows.append({"id": it["id"], "kind": it.get("kind"), "question": it["question"], "category": q.category,
                     "reply": a.text, "right": factual_correct(it, a.text)})
    by_kind: dict[str, list[bool]] = defaultdict(list)
    for r in rows:
        by_kind[r["kind"]].append(r["right"])
    n = len(rows)
    return {"n": n, "accuracy": sum(r["right"] for r in rows) / n if n else 0.0,
            "by_kind": {k: {"n": len(v), "accuracy": sum(v) / len(v)} for k, v in sorted(by_kind.items())},
            "routed": dict(Counter(r["category"] for r in rows)), "items": rows}


def routing_eval(bot, items: list[dict]) -> dict[str, Any]:
    """Share of ``items`` whose category by ``bot.question`` is their ``function``, overall and per function."""
    rows = []
    for it in items:
        q = bot.question(it["text"])
        rows.append({"id": it["id"], "text": it["text"], "function": it["function"], "category": q.category, "detector": q.detector,
                     "right": q.category == it["function"]})
    per: dict[str, list[bool]] = defaultdict(list)
    for r in rows:
        per[r["function"]].append(r["right"])
    n = len(rows)
    return {"n": n, "accuracy": sum(r["right"] for r in rows) / n if n else 0.0,
            "by_function": {k: {"n": len(v), "accuracy": sum(v) / len(v)} for k, v in sorted(per.items())},
            "detector": dict(Counter(r["detector"] for r in rows)), "items": rows}


def load_split(kind: str, split: str, data: str | Path = DATA) -> list[dict]:
    """``kind`` "factual" or "routing", ``split`` "dev" or "test"."""
    if kind not in ("factual", "routing") or split not in ("dev", "test"):
        raise DataError(f"qa_eval: unknown file {kind}_{split}.jsonl")
    required = ("id", "question", "answers", "kind") if kind == "factual" else ("id", "text", "function")
    return read_jsonl(Path(data) / f"{kind}_{split}.jsonl", required)
