"""VQG on easy-VQA (irobotics/tasks/vqg_easyvqa.py): the measures, the baselines, the published checkpoint."""

from pathlib import Path

import pytest

from irobotics.datasets.easy_vqa import load_split, parse, true_answer
from irobotics.tasks import vqg_easyvqa as task

ROOT = Path(__file__).resolve().parents[1]


class OracleAnswerer:
    """Answers from the image's true shape and colour (what a perfect answerer says)."""

    def __init__(self, data):
        self.lookup = {data["images"][i].tobytes(): (data["shape"][i], data["colour"][i]) for i in range(len(data["images"]))}

    def answer(self, images, questions):
        return [true_answer(q, *self.lookup[im.tobytes()]) or "yes" for im, q in zip(images, questions)]


@pytest.fixture(scope="module")
def test_data():
    d = load_split("test")
    return {k: v[:30] for k, v in d.items()}


def test_reference_questions_are_all_answerable_by_a_perfect_answerer(test_data):
    s = task.score(test_data["questions"], test_data, OracleAnswerer(test_data), seen=set())
    assert s["answerable"] == 1.0 and s["true_premise"] == 1.0 and s["novel"] == 1.0
    assert s["bleu"] == pytest.approx(100.0)  # each question is among its own references


def test_off_grammar_and_false_premise_questions_are_not_answerable(test_data):
    i = 0
    wrong_shape = next(s for s in ("circle", "rectangle", "triangle") if s != test_data["shape"][i])
    qs = [[f"what color is the {wrong_shape}?", "how many shapes are there?", "what shape is in the image?"]] + [[]] * 29
    s = task.score(qs, test_data, OracleAnswerer(test_data), seen={"what shape is in the image?"})
    assert s["_ok"][0] == [False, False, True]
    assert s["answerable"] == pytest.approx(1 / 3) and s["novel"] == pytest.approx(2 / 3)


def test_template_baseline_stays_in_the_grammar_and_is_seeded():
    a, b = task.template_baseline(5, seed=3), task.template_baseline(5, seed=3)
    assert a == b and a != task.template_baseline(5, seed=4)
    assert all(parse(q) is not None for qs in a for q in qs)


def test_copy_baseline_takes_the_nearest_training_images_questions(test_data):
    train = {k: v[:20] for k, v in load_split("train").items()}
    probe = {"images": train["images"][[7, 3]]}
    assert task.copy_baseline(train, probe) == [train["questions"][7], train["questions"][3]]


@pytest.mark.skipif(not (ROOT / "checkpoints/vqg_easyvqa/meta.json").exists(), reason="checkpoint not published")
def test_published_generator_asks_answerable_questions_and_an_untrained_one_does_not(test_data):
    import irobotics
    from irobotics.agents.vqg.generator import QuestionGenerator

    gen = irobotics.load_checkpoint(ROOT / "checkpoints/vqg_easyvqa")
    answerer = irobotics.load_checkpoint(ROOT / "checkpoints/vqa_answerer_easyvqa")
    data = {k: v[:20] for k, v in test_data.items()}
    s = task.score(gen.generate_batch(data["images"], 30, seed=0), data, answerer, seen=set())
    fresh = QuestionGenerator(gen.cfg, gen.vocab.word_list(), gen.image_size)
    r = task.score(fresh.generate_batch(data["images"], 30, seed=0), data, answerer, seen=set())
    # measured on these 20 images, 30 noise samples: answerable 0.963, 24.2 distinct; untrained: 0.000 (word salad)
    assert s["answerable"] >= 0.8 and r["answerable"] <= 0.2, (s["answerable"], r["answerable"])
    assert s["distinct_per_image"] >= 4


@pytest.mark.slow
def test_training_on_easy_vqa_learns_to_ask_answerable_questions(cli, tmp_path):
    """A short run of ``python train.py experiment=vqg_easyvqa`` (E_I pretraining, CVAE/GAN steps, decoding choice,
    evaluation) publishes a generator whose questions the judge can answer; untrained, none are (test above)."""
    import json

    cli("train.py", "experiment=vqg_easyvqa", f"paths.run_root={tmp_path}", "agent.pretrain_epochs=2", "agent.steps=300",
        "agent.n_samples=10", "data.val_images=50", "data.test_limit=20", "progress=false", timeout=900)
    metrics = json.loads(next(tmp_path.rglob("metrics.json")).read_text())
    # measured: answerable 0.9+ after 300 steps (the grammar is learned first; presence questions need no image)
    assert metrics["answerable"] >= 0.8 and metrics["distinct_per_image"] >= 3, {k: metrics[k] for k in task.SCORED}
    lines = (next(tmp_path.rglob("questions.jsonl"))).read_text().splitlines()
    assert len(lines) == 20 and json.loads(lines[3])["image"] == 3
