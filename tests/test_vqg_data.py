"""VQG data: scene generation, question <-> frame round trip, the automatic metrics, the VQG-format loader."""

import json

import cv2
import numpy as np
import pytest

from irobotics.agents.vqg.metrics import bleu_scores, frame_on_topic, frame_true, image_scores, score_images
from irobotics.datasets.questions import (
    TEMPLATES,
    Frame,
    all_frames,
    normalise,
    parse,
    question_for,
    question_table,
    render_question,
    sample_questions,
    true_frames,
)
from irobotics.datasets.scenes import ALL_CATEGORIES, CATEGORIES, ObjectGroup, SceneGraph, generate_graph, load_vqg_folder, render
from irobotics.datasets.vqg_splits import make_split, split_seed
from irobotics.errors import DataError


def table_scene():
    """Hand-made: 2 red apples (slot 0), 3 white cups (slot 1), 1 yellow banana (slot 2) on a table."""
    return SceneGraph("table", [ObjectGroup("apple", "red", 2, "small", 0, [(2, 40, 10, 48), (12, 40, 20, 48)]),
                                ObjectGroup("cup", "white", 3, "small", 1, [(24, 40, 30, 48)] * 3),
                                ObjectGroup("banana", "yellow", 1, "large", 2, [(44, 30, 60, 50)])])


def test_split_is_deterministic_and_prefix_stable():
    a, b = make_split(12, 5), make_split(12, 5)
    assert np.array_equal(a["images"], b["images"]) and a["questions"] == b["questions"]
    small = make_split(5, 5)
    assert np.array_equal(small["images"], a["images"][:5]) and small["questions"] == a["questions"][:5]
    c = make_split(12, 6)
    assert not np.array_equal(c["images"], a["images"])
    assert a["images"].dtype == np.uint8 and a["images"].shape == (12, 64, 64, 3)
    assert all(3 <= len(q) <= 5 for q in a["questions"])
    assert len({split_seed(s) for s in ("train", "val", "test")}) == 3
    assert split_seed("test", 0, test_seed=3) != split_seed("test", 0)
    with pytest.raises(DataError, match="unknown split"):
        split_seed("dev")


def test_graph_invariants_and_rendering():
    rng = np.random.default_rng(0)
    for _ in range(50):
        g = generate_graph(rng)
        cats = g.categories()
        assert 2 <= len(cats) <= 4 and len(set(cats)) == len(cats)
        assert all(c in CATEGORIES[g.scene] for c in cats)
        assert sorted(grp.slot for grp in g.groups) == list(range(len(cats)))
        for grp in g.groups:
            assert len(grp.boxes) == grp.count and 1 <= grp.count <= 4
            assert all(0 <= x0 < x1 <= 64 and 0 <= y0 < y1 <= 64 for x0, y0, x1, y1 in grp.boxes)
        img = render(g)
        assert img.shape == (64, 64, 3) and img.dtype == np.uint8
        assert np.array_equal(img, render(g))
        assert SceneGraph.from_dict(g.to_dict()) == g
    # objects are drawn: removing one group changes the image
    g = table_scene()
    assert not np.array_equal(render(g), render(SceneGraph("table", g.groups[:2])))


def test_every_frame_round_trips_through_text():
    table = question_table()
    frames = all_frames()
    assert len(set(table.values())) == len(frames)  # every frame has a text, and texts are unambiguous
    for f in frames:
        for v in range(len(TEMPLATES[f.qtype])):
            for pl in (False, True):
                assert parse(render_question(f, plural_cat=pl, variant=v)) == f
    assert parse("How many  apples are there ?") == Frame("count", "apple")
    assert parse("how many apples are here") is None  # not a phrasing the templates have
    assert parse("") is None and parse("apple apple ?") is None
    assert normalise("What color is the cup?") == "what color is the cup ?"


def test_sampled_questions_are_true_distinct_and_parse():
    rng = np.random.default_rng(1)
    for _ in range(100):
        g = generate_graph(rng)
        qs = sample_questions(g, rng, 5)
        frames = [f for _, f in qs]
        assert len(set(frames)) == len(frames)
        for q, f in qs:
            assert parse(q) == f
            assert frame_true(f, g) and frame_on_topic(f, g)


def test_question_number_agreement():
    g = table_scene()
    assert question_for(Frame("colour", "apple"), g) == "what color are the apples?"
    assert question_for(Frame("colour", "banana"), g) == "what color is the banana?"
    assert question_for(Frame("exist", "apple"), g) == "is there an apple in the picture?"
    assert question_for(Frame("left_of", "banana", cat2="cup"), g) == "is the banana to the left of the cups?"


def test_frame_truth_on_a_hand_made_scene():
    g = table_scene()
    assert frame_true(Frame("count", "cup"), g)
    assert not frame_true(Frame("count", "pizza"), g)
    assert frame_true(Frame("exist_colour", "apple", "red"), g)
    assert not frame_true(Frame("exist_colour", "apple", "green"), g)
    assert frame_true(Frame("left_of", "apple", cat2="banana"), g)
    assert not frame_true(Frame("left_of", "banana", cat2="apple"), g)
    assert frame_true(Frame("why_many", "cup"), g) and not frame_true(Frame("why_many", "apple"), g)
    assert frame_true(Frame("next_to", "banana"), g)
    assert frame_true(Frame("on_table"), g) and frame_true(Frame("scene"), g)
    assert frame_true(Frame("scene_is", scene="table"), g) and not frame_true(Frame("scene_is", scene="street"), g)
    assert not frame_true(None, g)
    # on topic: pizza is typical of a table even when absent (the paper's example); a bus is not
    assert frame_on_topic(Frame("exist", "pizza"), g) and not frame_true(Frame("exist", "pizza"), g)
    assert not frame_on_topic(Frame("count", "bus"), g)
    assert not frame_on_topic(Frame("left_of", "apple", cat2="car"), g)
    assert not frame_on_topic(Frame("scene_is", scene="room"), g)
    assert set(true_frames(g)) >= {Frame("count", "apple"), Frame("on_table"), Frame("why_many", "cup")}


def test_metrics_on_hand_made_cases():
    g = table_scene()
    qs = ["how many apples are there?",        # dm 0 (paraphrase below), ri 1, rs 1
          "how many apples can you see?",      # dm 0, ri 1, rs 1
          "what color are the cups?",          # dm 1, ri 1, rs 1
          "is there a pizza in the picture?",  # dm 1, ri 0, rs 1
          "how many buses are there?",         # dm 1, ri 0, rs 0
          "apple the the ?",                   # unparseable: dm 0, ri 0, rs 0
          "what color are the cups?"]          # duplicate string: dropped
    s = image_scores(qs, g)
    assert s["dm"] == [0, 0, 1, 1, 1, 0]
    assert s["ri"] == [1, 1, 1, 0, 0, 0]
    assert s["rs"] == [1, 1, 1, 1, 0, 0]
    agg = score_images([qs, ["what kind of place is this?"]], [g, g])
    # micro over the 7 distinct sentences: dm 4/7 (3 + 1), ri 4/7, rs 5/7
    assert agg["dm"] == pytest.approx(4 / 7) and agg["ri"] == pytest.approx(4 / 7) and agg["rs"] == pytest.approx(5 / 7)
    assert agg["dm_per_image"] == pytest.approx((3 / 6 + 1) / 2)
    assert agg["distinct_per_image"] == pytest.approx(3.5) and agg["sentences"] == 7
    assert agg["distinct_meanings_per_image"] == pytest.approx((4 + 1) / 2)


def test_bleu_exact_match_and_oracle():
    b = bleu_scores([["how many apples are there ?"]], [["how many apples are there ?", "what color is the cup ?"]])
    assert b["bleu"] == pytest.approx(100.0) and b["oracle_bleu"] == pytest.approx(100.0)
    b2 = bleu_scores([["is this a street ?", "how many apples are there ?"]], [["how many apples are there ?"]])
    assert b2["oracle_bleu"] == pytest.approx(100.0) and b2["bleu"] < 100.0


def test_vqg_folder_loader_csv_and_json(tmp_path):
    imgs = tmp_path / "images"
    imgs.mkdir()
    rng = np.random.default_rng(0)
    for name in ("a1", "b2"):
        cv2.imwrite(str(imgs / f"{name}.jpg"), rng.integers(0, 255, (40, 30, 3), dtype=np.uint8))
    csv_path = tmp_path / "vqg.csv"
    csv_path.write_text("image_id,image_url,questions\na1,http://x,What is this?---Who made it?\nb2,http://y,Is it cold?\n")
    d = load_vqg_folder(imgs, csv_path, size=64)
    assert d["ids"] == ["a1", "b2"] and d["images"].shape == (2, 64, 64, 3) and d["images"].dtype == np.uint8
    assert d["questions"] == [["what is this?", "who made it?"], ["is it cold?"]]
    js = tmp_path / "vqg.json"
    js.write_text(json.dumps([{"image": "a1.jpg", "questions": ["Why?"]}, {"image": "b2", "question": "Where?"}]))
    d2 = load_vqg_folder(imgs, js, size=32)
    assert d2["questions"] == [["why?"], ["where?"]] and d2["images"].shape == (2, 32, 32, 3)
    bad = tmp_path / "bad.csv"
    bad.write_text("image_id,questions\nzz,What?\n")
    with pytest.raises(DataError, match="'zz' not found"):
        load_vqg_folder(imgs, bad)
    with pytest.raises(DataError, match="needs an image_id"):
        (tmp_path / "cols.csv").write_text("x,y\n1,2\n")
        load_vqg_folder(imgs, tmp_path / "cols.csv")
    with pytest.raises(DataError, match="not found"):
        load_vqg_folder(tmp_path / "nope", csv_path)


def test_all_categories_cover_scenes():
    assert set(ALL_CATEGORIES) == {c for s in CATEGORIES.values() for c in s}
    assert "person" in CATEGORIES["room"] and "person" in CATEGORIES["street"]
