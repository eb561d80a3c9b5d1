"""easy-VQA: the loader (:func:`load_split`), the grammar (:func:`parse`) and its oracle (:func:`true_answer`), which
must give easy-VQA's own answer to every one of its 48,248 questions."""

from __future__ import annotations

import numpy as np
import pytest

from irobotics.datasets.easy_vqa import (
    ANSWERS,
    COLOURS,
    GRAMMAR,
    SHAPES,
    Frame,
    fitting_attributes,
    infer_attributes,
    load_split,
    parse,
    read_pixels,
    true_answer,
)
from irobotics.errors import DataError

easy_vqa = pytest.importorskip("easy_vqa")

SIZES = {"train": (4000, 38575), "test": (1000, 9673)}


@pytest.mark.parametrize("split", ["train", "test"])
def test_true_answer_reproduces_every_answer_of_easy_vqa(split):
    """The oracle: easy-VQA's own questions.json, read by easy-VQA's own functions, against the shape and colour the
    loader gives each image."""
    texts, answers, ids = easy_vqa.get_train_questions() if split == "train" else easy_vqa.get_test_questions()
    assert len(texts) == SIZES[split][1]
    d = load_split(split)
    wrong = [(q, a, i) for q, a, i in zip(texts, answers, ids) if true_answer(q, d["shape"][i], d["colour"][i]) != a]
    assert not wrong, f"{len(wrong)} answers differ, e.g. {wrong[:3]}"
    assert all(parse(q) is not None for q in texts)


@pytest.mark.parametrize("split", ["train", "test"])
def test_load_split_shapes_and_types(split):
    n, n_questions = SIZES[split]
    d = load_split(split)
    assert set(d) == {"images", "questions", "answers", "shape", "colour"}
    assert d["images"].shape == (n, 64, 64, 3) and d["images"].dtype == np.uint8
    assert len(d["questions"]) == len(d["answers"]) == len(d["shape"]) == len(d["colour"]) == n
    assert sum(map(len, d["questions"])) == n_questions
    assert all(len(q) == len(a) >= 1 for q, a in zip(d["questions"], d["answers"]))
    assert set(d["shape"]) == set(SHAPES) and set(d["colour"]) == set(COLOURS)
    assert {a for ans in d["answers"] for a in ans} == set(ANSWERS) == set(easy_vqa.get_answers())


def test_rows_are_image_ids_in_rgb():
    """Row i is easy-VQA's image i (its questions.json's questions about id i), in RGB: a red shape has pixels of
    (255, 0, 0)."""
    d = load_split("train")
    texts, answers, ids = easy_vqa.get_train_questions()
    assert d["questions"][7] == [q for q, i in zip(texts, ids) if i == 7]
    red = d["colour"].index("red")
    assert (d["images"][red] == (255, 0, 0)).all(-1).sum() > 0
    assert (d["images"][red] == (0, 0, 255)).all(-1).sum() == 0


def test_load_split_returns_copies_and_is_cached():
    a, b = load_split("test"), load_split("test")
    a["images"][0] = 0
    a["questions"][0].append("x")
    assert b["images"][0].any() and "x" not in load_split("test")["questions"][0]


def test_the_pixels_read_the_same_attributes_wherever_the_answers_fix_them():
    """The tie-break of the images whose answers leave several (shape, colour) pairs is checked on all the others."""
    checked = 0
    for split in ("train", "test"):
        d = load_split(split)
        for im, qs, ans in zip(d["images"], d["questions"], d["answers"]):
            fits = fitting_attributes(qs, ans)
            if len(fits) == 1:
                assert read_pixels(im) == fits[0]
                checked += 1
            else:
                assert read_pixels(im) in fits
    assert checked == 4466


def test_infer_attributes_refuses_contradictions_and_unbroken_ties():
    with pytest.raises(DataError, match="image 5: no"):
        infer_attributes(["is there a circle?", "what shape is present?"], ["yes", "triangle"], where="image 5")
    with pytest.raises(DataError, match="image 4: question 'how many shapes' is not of easy-VQA's grammar"):
        infer_attributes(["how many shapes"], ["yes"], where="image 4")
    with pytest.raises(DataError, match="image 6: 8 .*no image"):
        infer_attributes(["what shape is present?"], ["circle"], where="image 6")
    assert infer_attributes(["what shape is present?", "what color is the shape?"], ["circle", "teal"]) == ("circle", "teal")


def test_bad_split_is_one_line_naming_it():
    with pytest.raises(ValueError, match=r"^split: 'dev' is not one of \['train', 'test'\]$"):
        load_split("dev")


def test_the_grammar_is_the_24_patterns():
    # presence: 8 patterns x 8 colours + 8 x 3 shapes; colour: 2 x (3 shapes + "shape"); shape: 8 colours + 3
    assert len(GRAMMAR) == 64 + 24 + 8 + 11
    kinds = [f.kind for f in GRAMMAR.values()]
    assert (kinds.count("presence"), kinds.count("colour"), kinds.count("shape")) == (88, 8, 11)


def test_parse_worked_examples():
    assert parse("is there not a red shape?") == Frame("presence", None, "red", True)
    assert parse("does the image contain a triangle?") == Frame("presence", "triangle", None, False)
    assert parse("is no circle present?") == Frame("presence", "circle", None, True)
    assert parse("What color is the rectangle?") == Frame("colour", "rectangle", None, False)
    assert parse("what is the color of the shape?") == Frame("colour", None, None, False)
    assert parse("what is the teal shape?") == Frame("shape", None, "teal", False)
    assert parse("what shape is present?") == Frame("shape", None, None, False)
    # case, white space and the final "?" do not matter
    assert parse("  IS  there a   Blue shape in the image ") == parse("is there a blue shape in the image?") == Frame("presence", None, "blue", False)
    assert parse("what shape is present ?") == parse("what shape is present")
    for off in ["", "?", "is there a square?", "what colour is the shape?", "is there a grey shape?", "is there a red circle?",
                "what is the red circle?", "is there a circle in the picture?", "how many shapes are there?", "is there a red shape??",
                "what color is the shape? yes", "is there not no red shape?", "what shape is the image?", "is a triangle shape present?"]:
        assert parse(off) is None, off
    assert parse(None) is None


def test_true_answer_worked_examples():
    assert true_answer("is there a red shape?", "circle", "red") == "yes"
    assert true_answer("is there not a red shape?", "circle", "red") == "no"
    assert true_answer("is no blue shape present?", "circle", "red") == "yes"
    assert true_answer("does the image contain a triangle?", "circle", "red") == "no"
    assert true_answer("does the image not contain a triangle?", "circle", "red") == "yes"
    assert true_answer("what color is the circle?", "circle", "red") == "red"
    assert true_answer("what is the color of the shape?", "triangle", "gray") == "gray"
    assert true_answer("what is the gray shape?", "triangle", "gray") == "triangle"
    assert true_answer("what shape does the image contain?", "rectangle", "teal") == "rectangle"


def test_true_answer_is_none_off_grammar_or_on_a_false_premise():
    assert true_answer("what color is the triangle?", "circle", "red") is None
    assert true_answer("what is the color of the rectangle?", "circle", "red") is None
    assert true_answer("what is the red shape?", "circle", "blue") is None
    assert true_answer("how many shapes are there?", "circle", "blue") is None
    assert true_answer("is there a square?", "rectangle", "blue") is None


def test_true_answer_names_a_bad_shape_or_colour():
    with pytest.raises(ValueError, match=r"^shape: 'square' is not one of"):
        true_answer("is there a circle?", "square", "red")
    with pytest.raises(ValueError, match=r"^colour: 'grey' is not one of"):
        true_answer("is there a circle?", "circle", "grey")


def test_every_sentence_of_the_grammar_has_one_answer_per_image_kind():
    """Each of the 107 sentences: presence questions answer yes/no for every image, the others the asked attribute or
    None (a false premise), never anything else."""
    for q, frame in GRAMMAR.items():
        for s in SHAPES:
            for c in COLOURS:
                a = true_answer(q, s, c)
                if frame.kind == "presence":
                    assert a in ("yes", "no")
                else:
                    assert a in ((c if frame.kind == "colour" else s), None)
