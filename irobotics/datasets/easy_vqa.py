"""easy-VQA (the PyPI package ``easy-vqa`` 1.0, MIT): 64x64 RGB images of exactly one coloured shape, with questions
about it, and the closed grammar those questions are written in.

Why: a visual question answering set small enough to train and score on 2 CPU cores, whose questions follow a fixed
grammar, so that a question's true answer follows from the image's shape and colour alone (the oracle of an
answerer, and of any question generated in the same grammar).

* :func:`load_split` reads ``"train"`` (4,000 images, 38,575 questions) or ``"test"`` (1,000 images, 9,673 questions)
  from the installed package's ``data/<split>/`` (PNGs read with OpenCV, converted BGR -> RGB; row ``i`` of
  ``images`` is easy-VQA image id ``i``). easy-VQA does not store an image's shape and colour: they are inferred
  from the image's own question/answer pairs, as the one (shape, colour) with which :func:`true_answer` gives every
  one of its answers (:func:`infer_attributes`; a :class:`~irobotics.errors.DataError` naming the image when none
  does). The answers leave several pairs for 422 of the 4,000 train and 112 of the 1,000 test images (e.g. only
  "what shape is present?" and "is there a red shape?" -> no); there the pixels choose among the pairs that fit
  (:func:`read_pixels`: easy-VQA fills its shapes with 8 exact RGB values, and the shapes differ in how much of their
  bounding box they fill), and a reading that fits none of them is a ``DataError`` too. On every image whose answers
  fix both, the pixels read the same pair (a test checks it). A split is read once per process (about 5,000 PNGs);
  each call returns fresh copies.
* :data:`SHAPES` and :data:`COLOURS` list the 3 shapes and 8 colours in the order they first appear in easy-VQA's
  ``answers.txt`` (whose full order, with ``yes``/``no``, is :data:`ANSWERS`).
* :func:`parse` maps a question of the grammar to a :class:`Frame` (what it asks, about which shape or colour,
  negated or not), None for any other text. The grammar is the 24 patterns easy-VQA's questions are written in
  (S: a shape, C: a colour); 16 ask presence (answer ``yes``/``no``), 4 the colour, 4 the shape::

      does the image [not] contain a C shape? / a S?       is [no|a] C shape present? / is [no|a] S present?
      is there [not] a C shape [in the image]? / is there [not] a S [in the image]?
      what color is the S|shape?  what is the color of the S|shape?
      what is the C shape?  what shape does the image contain?  what shape is in the image?  what shape is present?

  Matching ignores case and runs of white space, and the final ``?`` is optional; nothing else is accepted
  (``colour``, ``grey``, ``squares`` or an extra word are not the grammar).
* :func:`true_answer` is the ground truth of a question for an image of a given shape and colour: None when the
  question is not of the grammar or its premise is false for that image ("what color is the triangle?" on a circle,
  "what is the red shape?" on a blue one), questions easy-VQA never asks.
"""

from __future__ import annotations

import functools
import logging
from typing import NamedTuple

import numpy as np

from irobotics.errors import DataError

log = logging.getLogger(__name__)

SHAPES: tuple[str, ...] = ("circle", "rectangle", "triangle")
COLOURS: tuple[str, ...] = ("green", "red", "gray", "teal", "black", "yellow", "brown", "blue")
ANSWERS: tuple[str, ...] = ("circle", "green", "red", "gray", "yes", "teal", "black", "rectangle", "yellow", "triangle",
                            "brown", "blue", "no")  # easy-VQA's answers.txt, in its order
SPLITS: tuple[str, ...] = ("train", "test")
IMAGE_SIZE = 64
KINDS: tuple[str, ...] = ("presence", "colour", "shape")


class Frame(NamedTuple):
    """What a question of the grammar asks: ``kind`` ``"presence"`` (about ``shape`` or ``colour``, ``negated`` for
    "not"/"no"), ``"colour"`` (of ``shape``, or of the shape when None) or ``"shape"`` (of the ``colour`` one, or of
    the shape when None)."""

    kind: str
    shape: str | None
    colour: str | None
    negated: bool


def _grammar() -> dict[str, Frame]:
    """Every sentence of the grammar (normalised, without the ``?``) -> its frame."""
    out: dict[str, Frame] = {}
    presence_colour = ["does the image {n}contain a {x} shape", "is {a} {x} shape present", "is there {n}a {x} shape in the image",
                       "is there {n}a {x} shape"]
    presence_shape = ["does the image {n}contain a {x}", "is {a} {x} present", "is there {n}a {x} in the image", "is there {n}a {x}"]
    for negated in (False, True):
        words = {"n": "not " if negated else "", "a": "no" if negated else "a"}
        for c in COLOURS:
            out.update({t.format(x=c, **words): Frame("presence", None, c, negated) for t in presence_colour})
        for s in SHAPES:
            out.update({t.format(x=s, **words): Frame("presence", s, None, negated) for t in presence_shape})
    for s in (*SHAPES, None):
        for t in ("what color is the {x}", "what is the color of the {x}"):
            out[t.format(x=s or "shape")] = Frame("colour", s, None, False)
    for c in COLOURS:
        out[f"what is the {c} shape"] = Frame("shape", None, c, False)
    for t in ("what shape does the image contain", "what shape is in the image", "what shape is present"):
        out[t] = Frame("shape", None, None, False)
    return out


GRAMMAR: dict[str, Frame] = _grammar()


def normalise(question: str) -> str:
    """Lower case, single spaces, no final ``?`` (and no space before it)."""
    text = " ".join(question.lower().split())
    return text[:-1].rstrip() if text.endswith("?") else text


def parse(question: str) -> Frame | None:
    """The :class:`Frame` of a question of the grammar (see the module docstring); None for any other text."""
    if not isinstance(question, str):
        return None
    return GRAMMAR.get(normalise(question))


def true_answer(question: str, shape: str, colour: str) -> str | None:
    """The answer to ``question`` about an image of one ``shape`` of ``colour``; None when the question is not of the
    grammar or its premise is false for that image. A ``shape`` not in :data:`SHAPES` or a ``colour`` not in
    :data:`COLOURS` is a ``ValueError`` naming it."""
    if shape not in SHAPES:
        raise ValueError(f"shape: {shape!r} is not one of {list(SHAPES)}")
    if colour not in COLOURS:
        raise ValueError(f"colour: {colour!r} is not one of {list(COLOURS)}")
    frame = parse(question)
    return None if frame is None else _answer(frame, shape, colour)


def _answer(frame: Frame, shape: str, colour: str) -> str | None:
    if frame.kind == "presence":
        present = frame.shape == shape if frame.shape is not None else frame.colour == colour
        return "yes" if present != frame.negated else "no"
    if frame.kind == "colour":
        return colour if frame.shape in (None, shape) else None
    return shape if frame.colour in (None, colour) else None


# The RGB of each colour as easy-VQA draws it (its shapes are filled with these exact values; their edges are blended
# into the background), and the fill ratio (shape pixels / bounding-box pixels) that separates the shapes: on the
# 4,466 images whose answers fix both shape and colour, triangles fill 0.50-0.66 of their box, circles 0.74-0.91, rectangles 0.96-1.
PALETTE: dict[str, tuple[int, int, int]] = {"green": (0, 255, 0), "red": (255, 0, 0), "gray": (128, 128, 128), "teal": (0, 128, 128),
                                            "black": (0, 0, 0), "yellow": (255, 255, 0), "brown": (165, 42, 42), "blue": (0, 0, 255)}
FILL_TRIANGLE_BELOW, FILL_RECTANGLE_ABOVE = 0.70, 0.93
_PALETTE_CODES = np.array([(r << 16) | (g << 8) | b for r, g, b in PALETTE.values()], np.int32)


def read_pixels(image: np.ndarray) -> tuple[str, str]:
    """(shape, colour) of a (64, 64, 3) uint8 RGB easy-VQA image read from its pixels: the colour of :data:`PALETTE` with
    the most pixels of exactly its value; the shape from the fill ratio of the pixels nearer that colour than the
    background (the median of the border). Only breaks the ties that an image's answers leave (see :func:`infer_attributes`)."""
    im = np.asarray(image).astype(np.int32)
    if im.shape != (IMAGE_SIZE, IMAGE_SIZE, 3):
        raise ValueError(f"image: expected shape ({IMAGE_SIZE}, {IMAGE_SIZE}, 3), got {im.shape}")
    codes = (im[..., 0] << 16) | (im[..., 1] << 8) | im[..., 2]
    counts = (codes.reshape(-1, 1) == _PALETTE_CODES).sum(0)
    colour = tuple(PALETTE)[int(counts.argmax())]
    border = np.concatenate([im[0], im[-1], im[:, 0], im[:, -1]])
    background = np.median(border, axis=0)
    mask = ((im - np.array(PALETTE[colour])) ** 2).sum(-1) < ((im - background) ** 2).sum(-1)
    ys, xs = np.nonzero(mask)
    if not len(ys):
        return "rectangle", colour  # nothing but background: no evidence of a shape (easy-VQA has no such image)
    fill = mask.sum() / ((ys.max() - ys.min() + 1) * (xs.max() - xs.min() + 1))
    shape = "triangle" if fill < FILL_TRIANGLE_BELOW else "rectangle" if fill > FILL_RECTANGLE_ABOVE else "circle"
    return shape, colour


def fitting_attributes(questions: list[str], answers: list[str]) -> list[tuple[str, str]]:
    """Every (shape, colour) with which :func:`true_answer` gives all of ``answers``."""
    frames = [parse(q) for q in questions]
    if any(f is None for f in frames):
        return []
    return [(s, c) for s in SHAPES for c in COLOURS if all(_answer(f, s, c) == a for f, a in zip(frames, answers))]


def infer_attributes(questions: list[str], answers: list[str], image: np.ndarray | None = None, where: str = "image") -> tuple[str, str]:
    """The (shape, colour) of an image from its question/answer pairs: the one pair that fits them all. Where they
    leave several (about 10 % of easy-VQA's images are asked only about, say, their shape and a colour they are not),
    ``image``'s pixels (:func:`read_pixels`) pick the shape and colour among those that fit. A :class:`DataError`
    naming ``where`` when no pair fits, or several fit and there is no image or the pixels read a pair that does not."""
    off = next((q for q in questions if parse(q) is None), None)
    if off is not None:
        raise DataError(f"{where}: question {off!r:.80} is not of easy-VQA's grammar")
    fits = fitting_attributes(questions, answers)
    if len(fits) == 1:
        return fits[0]
    if not fits:
        raise DataError(f"{where}: no (shape, colour) fits all of its {len(questions)} question/answer pairs")
    if image is None:
        raise DataError(f"{where}: {len(fits)} (shape, colour) pairs fit all of its {len(questions)} question/answer pairs "
                        f"({fits[:3]}...) and no image is given to choose")
    seen = read_pixels(image)
    if seen not in fits:
        raise DataError(f"{where}: its pixels read {seen}, which does not fit its answers (they allow {fits[:6]})")
    return seen


def _package():
    try:
        import easy_vqa
    except ImportError:
        raise DataError("easy-VQA is not installed: pip install easy-vqa==1.0 (MIT; its images and questions are the data set)") from None
    return easy_vqa


@functools.lru_cache(maxsize=None)
def _load(split: str) -> tuple[np.ndarray, tuple[tuple[str, ...], ...], tuple[tuple[str, ...], ...], tuple[str, ...], tuple[str, ...]]:
    import cv2

    ev = _package()
    texts, answers, ids = ev.get_train_questions() if split == "train" else ev.get_test_questions()
    paths = ev.get_train_image_paths() if split == "train" else ev.get_test_image_paths()
    n = len(paths)
    if sorted(paths) != list(range(n)):
        raise DataError(f"easy-VQA {split}: image ids must be 0..{n - 1}, got {n} ids from {min(paths, default=None)} to {max(paths, default=None)}")
    images = np.empty((n, IMAGE_SIZE, IMAGE_SIZE, 3), np.uint8)
    for i in range(n):
        bgr = cv2.imread(str(paths[i]), cv2.IMREAD_COLOR)
        if bgr is None:
            raise DataError(f"{paths[i]}: cannot be read as an image")
        if bgr.shape != (IMAGE_SIZE, IMAGE_SIZE, 3):
            raise DataError(f"{paths[i]}: expected a {IMAGE_SIZE}x{IMAGE_SIZE} RGB image, got shape {bgr.shape}")
        images[i] = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
    qs: list[list[str]] = [[] for _ in range(n)]
    ans: list[list[str]] = [[] for _ in range(n)]
    for k, (q, a, i) in enumerate(zip(texts, answers, ids)):
        if not isinstance(i, int) or not 0 <= i < n:
            raise DataError(f"easy-VQA {split} questions.json entry {k}: image id {i!r} is not one of its {n} images")
        if a not in ANSWERS:
            raise DataError(f"easy-VQA {split} questions.json entry {k}: answer {a!r} is not one of {list(ANSWERS)}")
        qs[i].append(q)
        ans[i].append(a)
    shapes, colours = [], []
    for i in range(n):
        s, c = infer_attributes(qs[i], ans[i], images[i], where=f"easy-VQA {split} image {i} ({paths[i]})")
        shapes.append(s)
        colours.append(c)
    images.setflags(write=False)
    log.info("easy-VQA %s: %d images, %d questions", split, n, len(texts))
    return images, tuple(map(tuple, qs)), tuple(map(tuple, ans)), tuple(shapes), tuple(colours)


def load_split(split: str) -> dict:
    """One easy-VQA split (``"train"`` or ``"test"``): ``{"images": (N, 64, 64, 3) uint8 RGB (row = image id),
    "questions": N lists of str, "answers": N lists of str, "shape": N str, "colour": N str}`` (see the module
    docstring). Read once per process; every call returns copies the caller may change."""
    if split not in SPLITS:
        raise ValueError(f"split: {split!r} is not one of {list(SPLITS)}")
    images, qs, ans, shapes, colours = _load(split)
    return {"images": images.copy(), "questions": [list(q) for q in qs], "answers": [list(a) for a in ans],
            "shape": list(shapes), "colour": list(colours)}
