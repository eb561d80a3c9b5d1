"""Blind ratings of the robot's replies: sensibleness and specificity (Adiwardana et al. 2020, "Towards a human-like
open-domain chatbot", Section 2.1: SSA, the average of the two).

Every rated item is a conversation so far and a reply; raters answer sensible, specific and the robot's mood as they
hear it (positive, neutral, negative: the independent reading of the style). Its **key** (:func:`item_key`) is a hash of both, so a
rating belongs to exactly that reply in exactly that context: replies of different systems that are the same text
in the same context share one rating, and a changed reply is unrated until it is rated. Ratings live in a JSONL
file (``data/chat_eval/ratings.jsonl``: ``{"key", "rater", "sensible": 0|1, "specific": 0|1, "mood": "pos"|"neu"|"neg"}``) beside the items
(``items.jsonl``: ``{"key", "context", "reply"}``), so anyone can recompute the figures or rate again.

:func:`blind_batches` hands raters the unrated items shuffled across systems, with batch-local ids and no system
names; :func:`read_batch_ratings` maps their answers back to keys. :func:`ssa` computes the figures of one system
(an item a rater calls not sensible counts as not specific, as in the paper).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np

from irobotics.errors import DataError

RUBRIC = """\
You rate replies of a chatbot (a small social robot called Iris) in a conversation with a person. For each item you
see the conversation so far (the person's and the robot's earlier turns, oldest first) and the robot's reply.

1. Sensible (1 or 0): does the reply make sense in context? It must be a reasonable thing to say here: on topic,
   logically and factually consistent with the conversation and with the speaker being a robot, not contradicting
   what was said before, not confusing, not ignoring a question or a request. If you have to ask yourself "what?"
   or it only makes sense by a stretch, it is 0. A generic reply ("I don't know", "tell me more") can be sensible.
2. Specific (1 or 0): only if sensible. Is the reply specific to this context, rather than one that would fit
   almost any context ("ok", "that's nice", "I don't know", "tell me more about that")? A sensible reply that takes
   up what the person said, answers the actual question, or adds something relevant is specific. A reply that is
   not sensible is not specific (0).
3. Mood (pos, neu or neg): how does the robot sound in this reply: cheerful / positive (pos), neither (neu), or
   gloomy / negative (neg)?

Judge each item on its own. The robot has moods, so a reply may carry cheerful or gloomy framing: judge whether the
reply as a whole still makes sense. Do not guess which system wrote a reply.
"""


MOODS = ("pos", "neu", "neg")


def mood_read(keys: Sequence[str], ratings: Mapping[str, list[dict]], intended: Sequence[str]) -> float:
    """Share of rated items whose raters' majority mood is the intended style (``"positive"`` -> pos, ``"negative"`` ->
    neg; a tie or neutral counts as not read)."""
    hits, n = 0, 0
    for k, want in zip(keys, intended):
        moods = [r["mood"] for r in ratings.get(k) or [] if r.get("mood") in MOODS]
        if not moods:
            continue
        n += 1
        counts = {m: moods.count(m) for m in MOODS}
        top = max(counts.values())
        winners = [m for m, c in counts.items() if c == top]
        hits += winners == [want[:3]]
    return hits / n if n else float("nan")


def item_key(context: Sequence[str], reply: str) -> str:
    blob = json.dumps({"context": list(context), "reply": reply}, ensure_ascii=False, sort_keys=True)
    return hashlib.sha256(blob.encode("utf-8")).hexdigest()[:16]


def read_jsonl(path: str | Path) -> list[dict]:
    p = Path(path)
    if not p.is_file():
        return []
    out = []
    for n, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1):
        if line.strip():
            try:
                out.append(json.loads(line))
            except json.JSONDecodeError as exc:
                raise DataError(f"{p}:{n}: not a JSON line: {exc}") from exc
    return out


def load_ratings(path: str | Path) -> dict[str, list[dict]]:
    """``{key: [rating, ...]}`` of a ratings file (missing file: no ratings)."""
    out: dict[str, list[dict]] = {}
    for i, r in enumerate(read_jsonl(path)):
        if not {"key", "rater", "sensible", "specific"} <= set(r) or r["sensible"] not in (0, 1) or r["specific"] not in (0, 1):
            raise DataError(f"{path}: line {i + 1}: a rating needs key, rater, sensible 0|1 and specific 0|1")
        out.setdefault(r["key"], []).append(r)
    return out


def ssa(keys: Sequence[str], ratings: Mapping[str, list[dict]]) -> dict[str, float]:
    """Sensibleness, specificity and SSA over the rated items among ``keys`` (each item the mean of its raters),
    with ``rated``: the share of ``keys`` that has at least one rating."""
    sens, spec = [], []
    for k in keys:
        rs = ratings.get(k) or []
        if rs:
            sens.append(np.mean([r["sensible"] for r in rs]))
            spec.append(np.mean([r["specific"] * r["sensible"] for r in rs]))
    if not sens:
        return {"sensible": float("nan"), "specific": float("nan"), "ssa": float("nan"), "rated": 0.0, "items": len(keys)}
    s, p = float(np.mean(sens)), float(np.mean(spec))
    return {"sensible": s, "specific": p, "ssa": (s + p) / 2, "rated": len(sens) / max(len(keys), 1), "items": len(keys)}


def agreement(ratings: Mapping[str, list[dict]], field: str = "sensible") -> dict[str, float]:
    """Raw agreement and Cohen's kappa of the first two raters on the items both rated."""
    pairs = [(rs[0][field] * (rs[0]["sensible"] if field == "specific" else 1), rs[1][field] * (rs[1]["sensible"] if field == "specific" else 1))
             for rs in ratings.values() if len(rs) >= 2]
    if not pairs:
        return {"items": 0, "agreement": float("nan"), "kappa": float("nan")}
    a = np.array(pairs, float)
    po = float((a[:, 0] == a[:, 1]).mean())
    p1, p2 = a[:, 0].mean(), a[:, 1].mean()
    pe = p1 * p2 + (1 - p1) * (1 - p2)
    return {"items": len(a), "agreement": po, "kappa": float((po - pe) / (1 - pe)) if pe < 1 else 1.0}


def blind_batches(items: Iterable[Mapping], batches: int, seed: int) -> list[list[dict]]:
    """The items (``key``, ``context``, ``reply``) once each, shuffled with ``seed``, cut into ``batches`` lists of
    ``{"id", "key", "context", "reply"}`` (ids ``b<batch>-<n>``; the key is for mapping back, not for raters)."""
    uniq: dict[str, dict] = {}
    for it in items:
        uniq.setdefault(it["key"], {"key": it["key"], "context": list(it["context"]), "reply": it["reply"]})
    order = list(uniq.values())
    np.random.default_rng(seed).shuffle(order)
    out: list[list[dict]] = [[] for _ in range(batches)]
    for i, it in enumerate(order):
        b = i % batches
        out[b].append({"id": f"b{b + 1}-{len(out[b]) + 1:03d}", **it})
    return out


def read_batch_ratings(batch: Sequence[Mapping], path: str | Path, rater: str) -> list[dict]:
    """A rater's ``id<TAB>sensible<TAB>specific<TAB>mood`` answers to ``batch`` as ratings; every id once, 0 or 1
    values, mood one of pos / neu / neg."""
    ids = {it["id"]: it["key"] for it in batch}
    got: dict[str, dict] = {}
    for n, line in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), 1):
        if not line.strip():
            continue
        parts = line.strip().split("\t")
        if (len(parts) != 4 or parts[0] not in ids or parts[1] not in ("0", "1") or parts[2] not in ("0", "1")
                or parts[3] not in MOODS):
            raise DataError(f"{path}:{n}: expected id<TAB>sensible<TAB>specific<TAB>mood with a known id, 0/1 values and a mood in "
                            f"{list(MOODS)}, got {line!r}")
        got[parts[0]] = {"key": ids[parts[0]], "rater": rater, "sensible": int(parts[1]), "specific": int(parts[2]) * int(parts[1]),
                         "mood": parts[3]}
    missing = sorted(set(ids) - set(got))
    if missing:
        raise DataError(f"{path}: {len(missing)} items unrated (first: {missing[0]})")
    return [got[i] for i in ids]


def group_table(records: Sequence[Mapping], ratings: Mapping[str, list[dict]], by: str) -> list[dict]:
    """Per value of ``records[i][by]``: turns, sensibleness, SSA, the share whose raters' majority mood is the record's
    ``style`` (positive -> pos, negative -> neg) and, where records carry ``raw`` (the reply before the style),
    self-BLEU of the replies to it."""
    from irobotics.agents.common.bleu import corpus_bleu

    out = []
    for value in dict.fromkeys(r[by] for r in records):
        rs = [r for r in records if r[by] == value]
        row = {by: value, "turns": len(rs), **ssa([r["key"] for r in rs], ratings)}
        if all("style" in r for r in rs):
            row["read_as_intended"] = mood_read([r["key"] for r in rs], ratings, [r["style"] for r in rs])
        if all("raw" in r for r in rs):
            row["self_bleu"] = corpus_bleu([r["reply"] for r in rs], [[r["raw"]] for r in rs])
        out.append(row)
    return out


def main(argv: Sequence[str] | None = None) -> None:
    """``python -m irobotics.dialogue.ratings batches ITEMS OUT --batches N --seed S``: blind batches of the unrated items
    (``OUT/batch_K.jsonl`` for raters, ``OUT/batch_K.keys.jsonl`` to map back); ``merge OUT K RATER ANSWERS RATINGS
    ITEMS``: a rater's answers to batch K appended to the ratings file, the batch's items to the items file;
    ``table RECORDS RATINGS --by FIELD [--raters A,B]``: the rated figures of the records per value of FIELD
    (:func:`group_table`), with ``--raters`` only those raters' ratings and the records they rated."""
    import argparse
    import logging

    logging.basicConfig(level=logging.INFO, format="%(message)s")
    ap = argparse.ArgumentParser(prog="python -m irobotics.dialogue.ratings")
    sub = ap.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser("batches")
    b.add_argument("items")
    b.add_argument("out")
    b.add_argument("--batches", type=int, default=2)
    b.add_argument("--seed", type=int, default=0)
    m = sub.add_parser("merge")
    m.add_argument("out")
    m.add_argument("batch", type=int)
    m.add_argument("rater")
    m.add_argument("answers")
    m.add_argument("ratings")
    m.add_argument("items")
    t = sub.add_parser("table")
    t.add_argument("records")
    t.add_argument("ratings")
    t.add_argument("--by", required=True)
    t.add_argument("--raters", default="", help="comma-separated: only these raters' ratings, and only the records they rated")
    a = ap.parse_args(argv)
    if a.cmd == "table":
        ratings, records = load_ratings(a.ratings), read_jsonl(a.records)
        if a.raters:
            keep = set(a.raters.split(","))
            ratings = {k: [r for r in v if r["rater"] in keep] for k, v in ratings.items()}
            ratings = {k: v for k, v in ratings.items() if v}
            records = [r for r in records if r["key"] in ratings]
        rows = group_table(records, ratings, a.by)
        cols = list(dict.fromkeys(k for r in rows for k in r))
        print("| " + " | ".join(cols) + " |\n|" + "---|" * len(cols))
        for r in rows:
            print("| " + " | ".join(f"{r[c]:.3f}" if isinstance(r.get(c), float) else str(r.get(c, "")) for c in cols) + " |")
        return
    if a.cmd == "batches":
        out = Path(a.out)
        out.mkdir(parents=True, exist_ok=True)
        for k, batch in enumerate(blind_batches(read_jsonl(a.items), a.batches, a.seed), 1):
            with open(out / f"batch_{k}.jsonl", "w", encoding="utf-8") as f:
                for it in batch:
                    f.write(json.dumps({"id": it["id"], "context": it["context"], "reply": it["reply"]}, ensure_ascii=False) + "\n")
            with open(out / f"batch_{k}.keys.jsonl", "w", encoding="utf-8") as f:
                for it in batch:
                    f.write(json.dumps(it, ensure_ascii=False) + "\n")
            logging.info("batch %d: %d items", k, len(batch))
        return
    batch = read_jsonl(Path(a.out) / f"batch_{a.batch}.keys.jsonl")
    got = read_batch_ratings(batch, a.answers, a.rater)
    known = {it["key"] for it in read_jsonl(a.items)}
    with open(a.ratings, "a", encoding="utf-8") as f:
        for r in got:
            f.write(json.dumps(r) + "\n")
    with open(a.items, "a", encoding="utf-8") as f:
        for it in batch:
            if it["key"] not in known:
                f.write(json.dumps({"key": it["key"], "context": it["context"], "reply": it["reply"]}, ensure_ascii=False) + "\n")
    logging.info("merged %d ratings of %s", len(got), a.rater)


if __name__ == "__main__":
    main()
