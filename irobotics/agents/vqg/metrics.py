"""Automatic versions of the paper's human VQG metrics (Wu et al. 2019, Section IV-C, eqs. (6)-(8)),
computed from the scene graph through the question parser (:func:`irobotics.datasets.questions.parse`).

For the set ``S`` of distinct questions generated for one image (from ``n`` noise samples):

* ``dm(s) = 1`` iff ``s`` parses and no other question of ``S`` has the same frame (eq. (6)): two
  paraphrases of one meaning both score 0; an unparseable question scores 0.
* ``ri(s) = 1`` iff ``s`` parses and every object / attribute / relation its frame refers to is true
  in the graph (:func:`frame_true`, eq. (7)); "what color is the X?" needs an X, "is there a red X?"
  a red X, "is the X left of the Y?" both and the order, "is this a street?" a street, ...
* ``rs(s) = 1`` iff ``s`` parses and its frame is about the scene's type or about objects typical of
  it (:func:`frame_on_topic`, eq. (8) with ``rs``): "is there pizza on the table?" for a table scene
  without pizza is on topic (the paper's example), "how many buses are there?" is not.

:func:`score_images` pools the sentences of all images (the paper reports 785 sentences for 50
images, so its figures are shares of all sentences: micro averages) and also gives the per-image means.
BLEU (sacrebleu, :mod:`irobotics.agents.common.bleu`) scores the generated questions against the image's ground-truth questions: corpus
BLEU of every generated question with all ground-truth questions of its image as references, and the
oracle BLEU (per image, the best sentence BLEU of any generated question; averaged).
"""

from __future__ import annotations

from collections import Counter
from typing import Sequence

import numpy as np

from irobotics.agents.common.bleu import corpus_bleu, sentence_bleu
from irobotics.datasets.questions import Frame, parse
from irobotics.datasets.scenes import CATEGORIES, SceneGraph


def frame_true(frame: Frame | None, graph: SceneGraph) -> bool:
    """Eq. (7): the frame's referenced objects, attributes and relations hold in ``graph``."""
    if frame is None:
        return False
    q = frame.qtype
    if q == "scene":
        return True
    if q == "scene_is":
        return frame.scene == graph.scene
    if q == "on_table":
        return graph.scene == "table" and bool(graph.groups)
    g = graph.group(frame.cat) if frame.cat else None
    if g is None:
        return False
    if q in ("count", "colour", "exist", "where"):
        return True
    if q == "exist_colour":
        return g.colour == frame.colour
    if q == "why_many":
        return g.count >= 3
    if q == "next_to":
        return bool(graph.next_to(frame.cat))
    if q == "left_of":
        return graph.left_of(frame.cat, frame.cat2)
    return False


def frame_on_topic(frame: Frame | None, graph: SceneGraph) -> bool:
    """Eq. (8): the frame is about the scene type or only about categories typical of it."""
    if frame is None:
        return False
    if frame.qtype == "scene":
        return True
    if frame.qtype == "scene_is":
        return frame.scene == graph.scene
    if frame.qtype == "on_table":
        return graph.scene == "table"
    typical = CATEGORIES[graph.scene]
    cats = frame.categories()
    return bool(cats) and all(c in typical for c in cats)


def image_scores(questions: Sequence[str], graph: SceneGraph) -> dict:
    """dm / ri / rs per question (lists of 0/1) of one image's distinct questions."""
    qs = list(dict.fromkeys(questions))
    frames = [parse(q) for q in qs]
    counts = Counter(f for f in frames if f is not None)
    return {"questions": qs, "frames": frames,
            "dm": [int(f is not None and counts[f] == 1) for f in frames],
            "ri": [int(frame_true(f, graph)) for f in frames],
            "rs": [int(frame_on_topic(f, graph)) for f in frames],
            "parsed": [int(f is not None) for f in frames]}


def score_images(generated: Sequence[Sequence[str]], graphs: Sequence[SceneGraph],
                 references: Sequence[Sequence[str]] | None = None) -> dict:
    """DM, RI, RS (micro over all sentences; ``*_per_image``: macro), distinct per image, BLEU."""
    per = [image_scores(q, g) for q, g in zip(generated, graphs, strict=True)]
    out = {}
    for k in ("dm", "ri", "rs", "parsed"):
        allv = [v for p in per for v in p[k]]
        out[k] = float(np.mean(allv)) if allv else 0.0
        out[f"{k}_per_image"] = float(np.mean([np.mean(p[k]) if p[k] else 0.0 for p in per])) if per else 0.0
    out["distinct_per_image"] = float(np.mean([len(p["questions"]) for p in per])) if per else 0.0
    out["distinct_meanings_per_image"] = float(np.mean([len({f for f in p["frames"] if f is not None}) for p in per])) if per else 0.0
    out["sentences"] = int(sum(len(p["questions"]) for p in per))
    out["images"] = len(per)
    if references is not None:
        out.update(bleu_scores([p["questions"] for p in per], references))
    return out


def bleu_scores(generated: Sequence[Sequence[str]], references: Sequence[Sequence[str]]) -> dict:
    """Corpus BLEU (each generated question vs. all references of its image) and the oracle BLEU."""
    hyps, refs = [], []
    for gen, ref in zip(generated, references, strict=True):
        ref = list(ref) or [""]
        for h in gen:
            hyps.append(h)
            refs.append(ref)
    if not hyps:
        return {"bleu": 0.0, "oracle_bleu": 0.0}
    oracle = [max((sentence_bleu(h, ref) for h in gen), default=0.0) for gen, ref in zip(generated, references)]
    return {"bleu": corpus_bleu(hyps, refs), "oracle_bleu": float(np.mean(oracle))}
