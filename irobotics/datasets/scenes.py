"""Generated everyday-like scenes with scene graphs, for visual question generation (Wu et al. 2019,
Sections III-D and IV-C).

No VQG/VQA image can be downloaded here, so scenes are drawn with OpenCV and every image comes with
its ground truth: a :class:`SceneGraph` with the scene type, the object groups (category, colour,
count, size, positions) and the relations between groups (``left of``, ``next to``, ``on`` the table).
The paper's human metrics (DM, RI, RS; eqs. (6)-(8)) can then be computed automatically from the graph
(:mod:`irobotics.agents.vqg.metrics`).

* Three scene types (:data:`SCENES`): ``table`` (a dining table with food), ``room`` (a living room
  with people figures and furniture) and ``street`` (a street with vehicles). Each has its own
  categories (:data:`CATEGORIES`; ``person`` is typical of both the room and the street) and its own
  background (wall + table top, wall + floor, sky + road).
* Every category has its own silhouette (:func:`_draw_object`), drawn in one of a few colours allowed
  for it (:data:`ALLOWED_COLOURS`), in two sizes. A scene holds 2-4 groups of distinct categories in
  left-to-right slots, 1-4 instances per group, all instances of a group the same colour and size.
* :func:`generate_graph` draws a graph from a ``numpy`` generator; :func:`render` draws it
  (RGB ``uint8``, ``size`` x ``size``, 64 by default). :func:`irobotics.datasets.vqg_splits.make_split` makes a split deterministically
  from a seed; :func:`split_seed` gives the seeds of the fixed splits (train 20,000 / val 2,000 /
  test 500 by default), and ``data.test_seed=K`` makes a fresh test split from another seed.
* :func:`load_vqg_folder` reads real VQG-format data: an image folder and a CSV (the Microsoft VQG
  layout: ``image_id``, ``questions`` joined with ``---``; or one ``question`` per row) or a JSON list
  of ``{"image": ..., "questions": [...]}``.
"""

from __future__ import annotations

import csv
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Sequence

import cv2
import numpy as np

from irobotics.errors import DataError

SCENES: tuple[str, ...] = ("table", "room", "street")
SCENE_NAMES = {"table": "dining table", "room": "living room", "street": "street"}
CATEGORIES: dict[str, tuple[str, ...]] = {
    "table": ("apple", "banana", "cake", "cup", "bottle", "pizza"),
    "room": ("person", "chair", "sofa", "lamp", "tv", "cat"),
    "street": ("car", "bus", "bicycle", "tree", "person", "truck"),
}
ALL_CATEGORIES: tuple[str, ...] = tuple(dict.fromkeys(c for s in SCENES for c in CATEGORIES[s]))
PLURALS = {"bus": "buses", "person": "people", "bicycle": "bicycles", "tv": "tvs"}
COLOURS: dict[str, tuple[int, int, int]] = {  # RGB
    "red": (220, 30, 30), "green": (30, 170, 40), "blue": (30, 70, 230), "yellow": (245, 215, 20),
    "white": (250, 250, 250), "black": (15, 15, 15), "orange": (255, 130, 0), "purple": (150, 40, 180),
}
COLOUR_NAMES: tuple[str, ...] = tuple(COLOURS)
ALLOWED_COLOURS: dict[str, tuple[str, ...]] = {
    "apple": ("red", "green", "yellow"), "banana": ("yellow", "green"), "cake": ("white", "purple", "yellow"),
    "cup": ("white", "blue", "red", "black"), "bottle": ("green", "blue", "white"), "pizza": ("orange", "yellow"),
    "person": ("red", "blue", "green", "black", "purple"), "chair": ("red", "blue", "black", "green"),
    "sofa": ("red", "blue", "green", "purple"), "lamp": ("yellow", "white", "black"), "tv": ("black", "white"),
    "cat": ("black", "white", "orange"), "car": ("red", "blue", "white", "black", "yellow"),
    "bus": ("yellow", "red", "blue"), "bicycle": ("red", "blue", "black", "green"), "tree": ("green",),
    "truck": ("white", "red", "blue", "orange"),
}
SIZES = ("small", "large")
MAX_GROUPS, MAX_COUNT = 4, 4
SPLIT_SIZES = {"train": 20_000, "val": 2_000, "test": 500}


def plural(cat: str) -> str:
    return PLURALS.get(cat, cat + "s")


@dataclass
class ObjectGroup:
    """Instances of one category in one slot: same colour and size, ``count`` of them."""

    category: str
    colour: str
    count: int
    size: str
    slot: int  # left-to-right position index among the scene's groups
    boxes: list[tuple[int, int, int, int]] = field(default_factory=list)  # (x0, y0, x1, y1) per instance

    @property
    def cx(self) -> float:
        return float(np.mean([(b[0] + b[2]) / 2 for b in self.boxes])) if self.boxes else float(self.slot)


@dataclass
class SceneGraph:
    scene: str
    groups: list[ObjectGroup]

    def group(self, category: str) -> ObjectGroup | None:
        for g in self.groups:
            if g.category == category:
                return g
        return None

    def categories(self) -> list[str]:
        return [g.category for g in self.groups]

    def left_of(self, a: str, b: str) -> bool:
        ga, gb = self.group(a), self.group(b)
        return ga is not None and gb is not None and ga is not gb and ga.slot < gb.slot

    def next_to(self, a: str) -> list[str]:
        """Categories in the neighbouring slots of ``a``'s group."""
        ga = self.group(a)
        if ga is None:
            return []
        return [g.category for g in self.groups if abs(g.slot - ga.slot) == 1]

    def relations(self) -> list[tuple[str, str, str]]:
        """(subject, relation, object) triples: ``left of`` and ``next to`` between groups, ``on`` table."""
        out = []
        for a in self.groups:
            for b in self.groups:
                if a is not b and a.slot < b.slot:
                    out.append((a.category, "left of", b.category))
                if a is not b and abs(a.slot - b.slot) == 1:
                    out.append((a.category, "next to", b.category))
            if self.scene == "table":
                out.append((a.category, "on", "table"))
        return out

    def to_dict(self) -> dict:
        return {"scene": self.scene, "groups": [asdict(g) for g in self.groups]}

    @classmethod
    def from_dict(cls, d: dict) -> "SceneGraph":
        return cls(d["scene"], [ObjectGroup(**{**g, "boxes": [tuple(b) for b in g.get("boxes", [])]}) for g in d["groups"]])


# -- generation ------------------------------------------------------------------------------------
def generate_graph(rng: np.random.Generator, size: int = 64) -> SceneGraph:
    """A random scene graph with boxes laid out for a ``size`` x ``size`` image."""
    scene = SCENES[int(rng.integers(len(SCENES)))]
    n_groups = int(rng.integers(2, MAX_GROUPS + 1))
    cats = [CATEGORIES[scene][i] for i in rng.choice(len(CATEGORIES[scene]), n_groups, replace=False)]
    groups = []
    for slot, cat in enumerate(cats):
        allowed = ALLOWED_COLOURS[cat]
        groups.append(ObjectGroup(cat, allowed[int(rng.integers(len(allowed)))], int(rng.integers(1, MAX_COUNT + 1)),
                                  SIZES[int(rng.integers(2))], slot))
    _layout(groups, scene, size, rng)
    return SceneGraph(scene, groups)


def _layout(groups: list[ObjectGroup], scene: str, size: int, rng: np.random.Generator) -> None:
    """Give each instance a box inside its group's column, on the ground band of the scene."""
    n = len(groups)
    col = size / n
    top, bottom = _ground_band(scene, size)
    for g in groups:
        base = (0.30 if g.size == "large" else 0.22) * size
        s = int(round(min(base, col * 0.9)))
        x0c, x1c = g.slot * col, (g.slot + 1) * col
        g.boxes = []
        # up to 2 per row inside the column, rows stacked upward from the bottom of the band
        per_row = 2 if g.count > 1 else 1
        w = max(5, int(min(s, (x1c - x0c) / per_row - 1)))
        h = max(5, int(min(s, (bottom - top) / ((g.count + 1) // 2) - 1)))
        for i in range(g.count):
            r, c = divmod(i, per_row)
            slack_x = max(0.0, (x1c - x0c) - per_row * (w + 1))
            x0 = int(x0c + slack_x / 2 + c * (w + 1) + rng.integers(-1, 2))
            y1 = int(bottom - r * (h + 1) - rng.integers(0, 3))
            x0 = int(np.clip(x0, 0, size - w))
            y1 = int(np.clip(y1, h, size - 1))
            g.boxes.append((x0, y1 - h, x0 + w, y1))


def _ground_band(scene: str, size: int) -> tuple[float, float]:
    if scene == "table":
        return 0.30 * size, 0.92 * size
    if scene == "room":
        return 0.15 * size, 0.95 * size
    return 0.20 * size, 0.97 * size


# -- rendering -------------------------------------------------------------------------------------
def render(graph: SceneGraph, size: int = 64) -> np.ndarray:
    """Draw ``graph`` as an RGB ``uint8`` image of shape (size, size, 3). Deterministic."""
    img = np.zeros((size, size, 3), np.uint8)
    s = size
    if graph.scene == "table":
        img[:] = (200, 190, 160)  # wall
        cv2.rectangle(img, (0, int(0.45 * s)), (s - 1, s - 1), (140, 90, 45), -1)  # table top
        cv2.line(img, (0, int(0.45 * s)), (s - 1, int(0.45 * s)), (90, 55, 25), 1)
    elif graph.scene == "room":
        img[:] = (225, 215, 190)  # wall
        cv2.rectangle(img, (0, int(0.7 * s)), (s - 1, s - 1), (170, 130, 100), -1)  # floor
        cv2.rectangle(img, (int(0.05 * s), int(0.08 * s)), (int(0.2 * s), int(0.25 * s)), (150, 200, 235), -1)  # window
    else:
        img[:] = (140, 195, 240)  # sky
        cv2.rectangle(img, (0, int(0.55 * s)), (s - 1, s - 1), (110, 110, 110), -1)  # road
        for x in range(0, s, max(4, s // 8)):
            cv2.line(img, (x, int(0.8 * s)), (x + max(2, s // 16), int(0.8 * s)), (235, 235, 235), 1)
    for g in graph.groups:
        for box in g.boxes:
            _draw_object(img, g.category, COLOURS[g.colour], box)
    return img


def _draw_object(img: np.ndarray, cat: str, col: tuple[int, int, int], box: tuple[int, int, int, int]) -> None:
    x0, y0, x1, y1 = box
    w, h = x1 - x0, y1 - y0
    cx, cy = (x0 + x1) // 2, (y0 + y1) // 2
    dark = tuple(int(c * 0.45) for c in col)
    outline = (60, 60, 60) if sum(col) > 600 else dark
    if cat == "apple":
        cv2.circle(img, (cx, cy + h // 8), max(2, min(w, h) // 2 - 1), col, -1)
        cv2.line(img, (cx, y0), (cx, y0 + h // 4), (90, 50, 20), 1)
    elif cat == "banana":
        cv2.ellipse(img, (cx, y0 + h // 3), (max(2, w // 2), max(2, h // 2)), 0, 20, 160, col, max(2, h // 4))
    elif cat == "cake":
        cv2.rectangle(img, (x0, y0 + h // 3), (x1, y1), col, -1)
        cv2.rectangle(img, (x0, y0 + h // 3), (x1, y0 + h // 2), (255, 200, 220), -1)
        cv2.line(img, (cx, y0), (cx, y0 + h // 3), (255, 60, 60), 1)
    elif cat == "cup":
        pts = np.array([[x0, y0 + h // 4], [x1 - w // 4, y0 + h // 4], [x1 - w // 3, y1], [x0 + w // 8, y1]], np.int32)
        cv2.fillPoly(img, [pts], col)
        cv2.circle(img, (x1 - w // 5, cy + h // 8), max(1, w // 6), outline, 1)
    elif cat == "bottle":
        cv2.rectangle(img, (cx - w // 4, y0 + h // 3), (cx + w // 4, y1), col, -1)
        cv2.rectangle(img, (cx - max(1, w // 10), y0), (cx + max(1, w // 10), y0 + h // 3), col, -1)
    elif cat == "pizza":
        cv2.circle(img, (cx, cy), max(2, min(w, h) // 2), (230, 190, 110), -1)
        cv2.circle(img, (cx, cy), max(1, min(w, h) // 2 - 2), col, -1)
        for dx, dy in ((-w // 5, -h // 6), (w // 6, h // 8), (0, -h // 4 + 1)):
            cv2.circle(img, (cx + dx, cy + dy), 1, (170, 20, 20), -1)
    elif cat == "person":
        r = max(2, w // 5)
        cv2.circle(img, (cx, y0 + r), r, (240, 200, 170), -1)
        cv2.rectangle(img, (cx - w // 4, y0 + 2 * r), (cx + w // 4, y0 + 2 * r + (h - 2 * r) * 3 // 5), col, -1)
        cv2.line(img, (cx - w // 8, y0 + 2 * r + (h - 2 * r) * 3 // 5), (cx - w // 8, y1), dark, 1)
        cv2.line(img, (cx + w // 8, y0 + 2 * r + (h - 2 * r) * 3 // 5), (cx + w // 8, y1), dark, 1)
    elif cat == "chair":
        cv2.rectangle(img, (x0 + w // 6, y0), (x0 + w // 3, y1), col, -1)  # back
        cv2.rectangle(img, (x0 + w // 6, cy), (x1 - w // 6, cy + max(1, h // 8)), col, -1)  # seat
        cv2.line(img, (x1 - w // 5, cy), (x1 - w // 5, y1), col, 1)
    elif cat == "sofa":
        cv2.rectangle(img, (x0, y0 + h // 3), (x1, y1 - h // 6), col, -1)
        cv2.rectangle(img, (x0, y0 + h // 6), (x0 + w // 6, y1 - h // 6), dark, -1)
        cv2.rectangle(img, (x1 - w // 6, y0 + h // 6), (x1, y1 - h // 6), dark, -1)
    elif cat == "lamp":
        pts = np.array([[cx - w // 3, y0 + h // 3], [cx + w // 3, y0 + h // 3], [cx + w // 6, y0], [cx - w // 6, y0]], np.int32)
        cv2.fillPoly(img, [pts], col)
        cv2.line(img, (cx, y0 + h // 3), (cx, y1), (80, 80, 80), 1)
        cv2.line(img, (cx - w // 4, y1), (cx + w // 4, y1), (80, 80, 80), 1)
    elif cat == "tv":
        cv2.rectangle(img, (x0, y0 + h // 6), (x1, y1 - h // 4), col, -1)
        cv2.rectangle(img, (x0 + 1, y0 + h // 6 + 1), (x1 - 1, y1 - h // 4 - 1), (90, 140, 200), 1)
        cv2.line(img, (cx, y1 - h // 4), (cx, y1), (60, 60, 60), 1)
    elif cat == "cat":
        cv2.ellipse(img, (cx, cy + h // 6), (max(2, w // 2 - 1), max(2, h // 4)), 0, 0, 360, col, -1)
        r = max(2, w // 5)
        hx, hy = x0 + r, cy - h // 8
        cv2.circle(img, (hx, hy), r, col, -1)
        pts = np.array([[hx - r, hy - r // 2], [hx - r // 2, hy - 2 * r], [hx, hy - r]], np.int32)
        cv2.fillPoly(img, [pts], col)
        cv2.line(img, (x1 - 1, cy + h // 6), (x1, y0 + h // 4), col, 1)
    elif cat == "car":
        cv2.rectangle(img, (x0, cy), (x1, y1 - h // 6), col, -1)
        cv2.rectangle(img, (x0 + w // 4, cy - h // 4), (x1 - w // 4, cy), col, -1)
        for wx in (x0 + w // 4, x1 - w // 4):
            cv2.circle(img, (wx, y1 - h // 6), max(1, w // 8), (20, 20, 20), -1)
    elif cat == "bus":
        cv2.rectangle(img, (x0, y0 + h // 6), (x1, y1 - h // 6), col, -1)
        for k in range(3):
            wx = x0 + 1 + k * max(2, w // 3)
            cv2.rectangle(img, (wx, y0 + h // 4), (wx + max(1, w // 6), y0 + h // 4 + max(1, h // 6)), (200, 230, 255), -1)
        for wx in (x0 + w // 5, x1 - w // 5):
            cv2.circle(img, (wx, y1 - h // 6), max(1, w // 8), (20, 20, 20), -1)
    elif cat == "bicycle":
        r = max(2, w // 4)
        cv2.circle(img, (x0 + r, y1 - r), r, col, 1)
        cv2.circle(img, (x1 - r, y1 - r), r, col, 1)
        cv2.line(img, (x0 + r, y1 - r), (cx, y1 - 2 * r), col, 1)
        cv2.line(img, (cx, y1 - 2 * r), (x1 - r, y1 - r), col, 1)
    elif cat == "tree":
        cv2.rectangle(img, (cx - max(1, w // 10), cy), (cx + max(1, w // 10), y1), (110, 70, 30), -1)
        cv2.circle(img, (cx, y0 + h // 3), max(2, w // 2 - 1), col, -1)
    elif cat == "truck":
        cv2.rectangle(img, (x0, y0 + h // 4), (x0 + w * 2 // 3, y1 - h // 6), col, -1)  # cargo box
        cv2.rectangle(img, (x0 + w * 2 // 3 + 1, cy), (x1, y1 - h // 6), dark, -1)  # cab
        for wx in (x0 + w // 5, x1 - w // 6):
            cv2.circle(img, (wx, y1 - h // 6), max(1, w // 8), (20, 20, 20), -1)
    else:  # pragma: no cover - every category is drawn above
        raise ValueError(f"no drawing for category {cat!r}")


# -- real VQG-format data --------------------------------------------------------------------------
def _read_image(path: Path, size: int | None) -> np.ndarray:
    img = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if img is None:
        raise DataError(f"cannot read image {path}")
    img = cv2.cvtColor(img, cv2.COLOR_BGR2RGB)
    if size is not None and img.shape[:2] != (size, size):
        img = cv2.resize(img, (size, size), interpolation=cv2.INTER_AREA)
    return img


def load_vqg_folder(images_dir: str | Path, annotations: str | Path, size: int | None = 64,
                    extensions: Sequence[str] = (".jpg", ".jpeg", ".png")) -> dict:
    """Real VQG-format data: ``{"ids": [...], "images": (n, size, size, 3) uint8, "questions": [[str]]}``.

    ``annotations`` is a CSV with an ``image_id`` (or ``image``) column and either ``questions``
    (several joined with ``---``, as in Microsoft's VQG CSVs) or one ``question`` per row (rows of the
    same image are merged); or a JSON list of ``{"image": ID, "questions": [...]}`` (or ``question``).
    An image is found as ``images_dir/ID`` or ``images_dir/ID<ext>``. Errors name the file and row.
    """
    images_dir, annotations = Path(images_dir), Path(annotations)
    if not images_dir.is_dir():
        raise DataError(f"VQG image folder not found: {images_dir}")
    if not annotations.is_file():
        raise DataError(f"VQG annotation file not found: {annotations}")
    merged: dict[str, list[str]] = {}
    if annotations.suffix.lower() == ".json":
        try:
            rows = json.loads(annotations.read_text())
        except json.JSONDecodeError as exc:
            raise DataError(f"{annotations} is not valid JSON: {exc}") from exc
        if not isinstance(rows, list):
            raise DataError(f"{annotations}: expected a JSON list of {{'image', 'questions'}} objects")
        for i, r in enumerate(rows):
            key = r.get("image", r.get("image_id")) if isinstance(r, dict) else None
            qs = r.get("questions", r.get("question")) if isinstance(r, dict) else None
            if key is None or qs is None:
                raise DataError(f"{annotations} item {i}: needs 'image' and 'questions'")
            merged.setdefault(str(key), []).extend([qs] if isinstance(qs, str) else list(qs))
    else:
        with open(annotations, newline="") as f:
            reader = csv.DictReader(f)
            cols = reader.fieldnames or []
            id_col = "image_id" if "image_id" in cols else "image" if "image" in cols else None
            q_col = "questions" if "questions" in cols else "question" if "question" in cols else None
            if id_col is None or q_col is None:
                raise DataError(f"{annotations}: needs an image_id (or image) column and a questions (or question) column; has {cols}")
            for i, r in enumerate(reader):
                text = (r.get(q_col) or "").strip()
                if not text:
                    raise DataError(f"{annotations} row {i + 2}: empty {q_col}")
                merged.setdefault(str(r[id_col]).strip(), []).extend(q.strip() for q in text.split("---") if q.strip())
    ids, images, questions = [], [], []
    for key, qs in merged.items():
        cand = [images_dir / key] + [images_dir / f"{key}{e}" for e in extensions]
        path = next((p for p in cand if p.is_file()), None)
        if path is None:
            raise DataError(f"{annotations}: image {key!r} not found in {images_dir}")
        ids.append(key)
        images.append(_read_image(path, size))
        questions.append([q.lower() for q in qs])
    if not ids:
        raise DataError(f"{annotations}: no questions")
    arr = np.stack(images) if size is not None else images
    return {"ids": ids, "images": arr, "questions": questions}
