"""The simulated user of the social robot (Wu et al. 2019, Section III-B/C): answers the robot's questions from
the scene graph, and reacts to the style of the robot's replies.

:func:`answer` is the user's reading of a question about the scene in front of both: the question must parse to
a meaning (:func:`irobotics.datasets.questions.parse`), be *relevant* (every object it names is in the scene;
"why are there so many" needs three or more; "what is next to" needs a neighbour; "what is on the table" a table
scene) and is then answered from the graph. ``None`` means irrelevant or unanswerable: the robot's curiosity is
not satisfied by such a question. The rules are written here from the scene graph alone (independent of the
VQG's own metrics and perception check).
"""

from __future__ import annotations

from irobotics.datasets.questions import parse
from irobotics.datasets.scenes import SCENE_NAMES, SceneGraph, plural

NUMBERS = ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")


def _where(graph: SceneGraph, cat: str) -> str:
    g = graph.group(cat)
    n = len(graph.groups)
    pos = "on the left" if g.slot == 0 and n > 1 else "on the right" if g.slot == n - 1 and n > 1 else "in the middle"
    return f"{'they are' if g.count > 1 else 'it is'} {pos}"


def _name(graph: SceneGraph, cat: str) -> str:
    g = graph.group(cat)
    return f"{NUMBERS[g.count]} {plural(cat) if g.count > 1 else cat}"


def answer(question: str, graph: SceneGraph) -> str | None:
    """The user's answer to ``question`` about ``graph``, or ``None`` when it is irrelevant / unanswerable."""
    f = parse(question) if isinstance(question, str) else None
    if f is None:
        return None
    present = all(graph.group(c) is not None for c in f.categories())
    if not present:
        return None
    q = f.qtype
    if q == "count":
        return NUMBERS[graph.group(f.cat).count]
    if q == "colour":
        return graph.group(f.cat).colour
    if q == "exist":
        return "yes"
    if q == "exist_colour":
        g = graph.group(f.cat)
        return "yes" if g.colour == f.colour else f"no, {'they are' if g.count > 1 else 'it is'} {g.colour}"
    if q == "where":
        return _where(graph, f.cat)
    if q == "left_of":
        return "yes" if graph.left_of(f.cat, f.cat2) else "no"
    if q == "next_to":
        near = graph.next_to(f.cat)
        return " and ".join(_name(graph, c) for c in near) if near else None
    if q == "on_table":
        return " and ".join(_name(graph, c) for c in graph.categories()) if graph.scene == "table" else None
    if q == "why_many":
        return "maybe they belong together" if graph.group(f.cat).count >= 3 else None
    if q == "scene":
        return f"a {SCENE_NAMES[graph.scene]}"
    if q == "scene_is":
        return "yes" if f.scene == graph.scene else f"no, it is a {SCENE_NAMES[graph.scene]}"
    return None  # pragma: no cover - every question type is handled above
