"""Questions about a scene graph, each with its canonical meaning (a semantic :class:`Frame`), and the
parser from question text back to the frame (Wu et al. 2019, Section IV-C: the meaning of a question
decides DM, RI and RS; "how many people are there?" and "how many people are here?" mean the same).

* Question types in the style of the VQG/VQA data: ``count`` (how many), ``colour`` (what colour),
  ``exist`` / ``exist_colour`` (is there), ``where``, ``next_to`` / ``on_table`` (what is ...),
  ``left_of`` (a relation), ``why_many`` (why-like), ``scene`` / ``scene_is`` (about the place).
* Every type has a main phrasing and one or two paraphrases (:data:`TEMPLATES`); the paraphrases are
  drawn with probability :data:`PARAPHRASE_RATE` in the ground truth, so two different strings can
  carry the same frame, which is exactly what DM must not count as two meanings.
* :func:`sample_questions` draws 3-5 questions of distinct frames about true facts of the graph;
  :func:`parse` maps a question string back to its frame (``None`` when it does not parse) by exact
  lookup in the table of every question the templates can produce (:func:`question_table`), after
  normalising case, spacing and the question mark; the round trip ``parse(render(f)) == f`` holds for
  every frame (tested).
"""

from __future__ import annotations

import functools
import re
from typing import NamedTuple, Optional

import numpy as np

from irobotics.datasets.scenes import ALL_CATEGORIES, COLOUR_NAMES, SCENE_NAMES, SCENES, SceneGraph, plural

PARAPHRASE_RATE = 0.1


class Frame(NamedTuple):
    """Canonical meaning: question type + the category / colour / second category / scene it is about."""

    qtype: str
    cat: Optional[str] = None
    colour: Optional[str] = None
    cat2: Optional[str] = None
    scene: Optional[str] = None

    def categories(self) -> list[str]:
        return [c for c in (self.cat, self.cat2) if c is not None]


# qtype -> variants; each variant is (singular form, plural form), chosen by the count of ``cat``.
TEMPLATES: dict[str, list[tuple[str, str]]] = {
    "count": [("how many {cats} are there?",) * 2, ("how many {cats} are in the picture?",) * 2,
              ("how many {cats} can you see?",) * 2],
    "colour": [("what color is the {cat}?", "what color are the {cats}?"),
               ("what is the color of the {cat}?", "what is the color of the {cats}?")],
    "exist": [("is there {a_cat} in the picture?",) * 2, ("is there {a_cat} here?",) * 2],
    "exist_colour": [("is there {a_colour_cat}?",) * 2, ("do you see {a_colour_cat}?",) * 2],
    "where": [("where is the {cat}?", "where are the {cats}?"),
              ("where is the {cat} in the picture?", "where are the {cats} in the picture?")],
    "left_of": [("is the {cat} to the left of {the_cat2}?", "are the {cats} to the left of {the_cat2}?"),
                ("is the {cat} left of {the_cat2}?", "are the {cats} left of {the_cat2}?")],
    "next_to": [("what is next to the {cat}?", "what is next to the {cats}?"),
                ("what is beside the {cat}?", "what is beside the {cats}?")],
    "on_table": [("what is on the table?",) * 2, ("what food is on the table?",) * 2],
    "why_many": [("why are there so many {cats}?",) * 2, ("why are there many {cats}?",) * 2],
    "scene": [("what kind of place is this?",) * 2, ("where was this picture taken?",) * 2],
    "scene_is": [("is this a {scene_name}?",) * 2, ("is this a picture of a {scene_name}?",) * 2],
}
# relative frequency of each question type among the ground-truth questions (per candidate frame)
TYPE_WEIGHTS = {"count": 1.0, "colour": 1.0, "exist": 0.5, "exist_colour": 0.6, "where": 0.6, "left_of": 0.25,
                "next_to": 0.6, "on_table": 1.0, "why_many": 1.0, "scene": 0.8, "scene_is": 0.8}
QTYPES = tuple(TEMPLATES)


def _article(word: str) -> str:
    return ("an " if word[0] in "aeiou" else "a ") + word


def render_question(frame: Frame, *, plural_cat: bool = False, plural_cat2: bool = False, variant: int = 0) -> str:
    """The question text of ``frame`` in phrasing ``variant`` (singular or plural nouns)."""
    forms = TEMPLATES[frame.qtype][variant]
    text = forms[1 if plural_cat else 0]
    c, c2 = frame.cat or "", frame.cat2 or ""
    return text.format(
        cat=c, cats=plural(c) if c else "", a_cat=_article(c) if c else "",
        a_colour_cat=_article(f"{frame.colour} {c}") if frame.colour else "",
        the_cat2=("the " + (plural(c2) if plural_cat2 else c2)) if c2 else "",
        scene_name=SCENE_NAMES.get(frame.scene or "", ""))


def question_for(frame: Frame, graph: SceneGraph | None, variant: int = 0) -> str:
    """Render ``frame`` with nouns in the number the graph gives them (singular when unknown)."""
    def many(cat):
        g = graph.group(cat) if (graph is not None and cat) else None
        return g is not None and g.count > 1
    return render_question(frame, plural_cat=many(frame.cat), plural_cat2=many(frame.cat2), variant=variant)


def true_frames(graph: SceneGraph) -> list[Frame]:
    """Every frame whose question is about true facts of ``graph`` (the ground-truth candidates)."""
    out = []
    for g in graph.groups:
        c = g.category
        out += [Frame("count", c), Frame("colour", c), Frame("exist", c), Frame("exist_colour", c, g.colour), Frame("where", c)]
        if graph.next_to(c):
            out.append(Frame("next_to", c))
        if g.count >= 3:
            out.append(Frame("why_many", c))
        for h in graph.groups:
            if graph.left_of(c, h.category):
                out.append(Frame("left_of", c, cat2=h.category))
    if graph.scene == "table":
        out.append(Frame("on_table"))
    out += [Frame("scene"), Frame("scene_is", scene=graph.scene)]
    return out


def sample_questions(graph: SceneGraph, rng: np.random.Generator, k: int) -> list[tuple[str, Frame]]:
    """``k`` questions of distinct frames about ``graph`` (main phrasing, paraphrase at :data:`PARAPHRASE_RATE`)."""
    frames = true_frames(graph)
    w = np.array([TYPE_WEIGHTS[f.qtype] for f in frames], float)
    idx = rng.choice(len(frames), size=min(k, len(frames)), replace=False, p=w / w.sum())
    out = []
    for i in idx:
        f = frames[int(i)]
        n_var = len(TEMPLATES[f.qtype])
        variant = 0 if rng.random() >= PARAPHRASE_RATE else int(rng.integers(1, n_var))
        out.append((question_for(f, graph, variant), f))
    return out


# -- parsing ---------------------------------------------------------------------------------------
def normalise(text: str) -> str:
    t = text.lower().strip()
    t = re.sub(r"\s*\?\s*$", "", t)
    t = re.sub(r"\s+", " ", t).strip()
    return t + " ?"


def tokenize(text: str) -> list[str]:
    """Words and a final ``?`` token (the model's tokens)."""
    return normalise(text).split()


def all_frames() -> list[Frame]:
    """Every frame the templates know (over all categories, colours and scenes)."""
    out = []
    for c in ALL_CATEGORIES:
        out += [Frame("count", c), Frame("colour", c), Frame("exist", c), Frame("where", c), Frame("next_to", c), Frame("why_many", c)]
        out += [Frame("exist_colour", c, col) for col in COLOUR_NAMES]
        out += [Frame("left_of", c, cat2=c2) for c2 in ALL_CATEGORIES if c2 != c]
    out += [Frame("on_table"), Frame("scene")] + [Frame("scene_is", scene=s) for s in SCENES]
    return out


@functools.lru_cache(maxsize=1)
def question_table() -> dict[str, Frame]:
    """Normalised question text -> frame, for every phrasing and number of every frame."""
    table: dict[str, Frame] = {}
    for f in all_frames():
        for v in range(len(TEMPLATES[f.qtype])):
            for pc in (False, True):
                for pc2 in ((False, True) if f.cat2 else (False,)):
                    key = normalise(render_question(f, plural_cat=pc, plural_cat2=pc2, variant=v))
                    prev = table.setdefault(key, f)
                    if prev != f:  # pragma: no cover - guarded by a test
                        raise AssertionError(f"ambiguous template text {key!r}: {prev} vs {f}")
    return table


def parse(text: str) -> Frame | None:
    """The frame of a question, or ``None`` when the text is not a question the templates can say."""
    return question_table().get(normalise(text))


def vocabulary() -> list[str]:
    """Every token of every question (sorted), the model's word list without the special tokens."""
    return sorted({w for q in question_table() for w in q.split()})
