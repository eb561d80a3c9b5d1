"""The easy-VQA answerer (:mod:`irobotics.agents.vqa_answerer`): the published checkpoint answers held-out test
questions, a random network of the same architecture does not, its checkpoint round-trips and is refused for any
other kind, and its training is seeded."""

from __future__ import annotations

import numpy as np
import pytest
import torch

import irobotics
from irobotics.agents.vqa_answerer.model import KIND, UNK, VQAAnswerer, build_vocab, words
from irobotics.agents.vqa_answerer.train import fit, flatten
from irobotics.checkpoint import read_checkpoint, save_checkpoint
from irobotics.errors import CheckpointError, ConfigError

from .conftest import ROOT

pytest.importorskip("easy_vqa")

PUBLISHED = ROOT / "checkpoints" / "vqa_answerer_easyvqa"


def _test_sample(n: int = 1000, seed: int = 0) -> tuple[np.ndarray, list[str], list[str]]:
    """``n`` questions of easy-VQA's test split drawn at random (fixed seed), with their images and answers."""
    from irobotics.datasets.easy_vqa import load_split

    d = load_split("test")
    idx, qs, ans = flatten(d)
    pick = np.random.default_rng(seed).choice(len(qs), n, replace=False)
    return d["images"][idx[pick]], [qs[k] for k in pick], [ans[k] for k in pick]


def _accuracy(model, images, questions, answers) -> float:
    return float(np.mean([g == a for g, a in zip(model.answer(images, questions), answers)]))


def test_published_answerer_meets_its_figures_and_a_random_one_does_not():
    model = irobotics.load_checkpoint(PUBLISHED)
    assert isinstance(model, VQAAnswerer)
    images, questions, answers = _test_sample()
    acc = _accuracy(model, images, questions, answers)
    assert acc >= 0.97, acc
    torch.manual_seed(123)
    fresh = VQAAnswerer(model.vocab, model.answers, model.agent)
    chance = max(answers.count(a) for a in set(answers)) / len(answers)  # always the most common answer
    fresh_acc = _accuracy(fresh, images, questions, answers)
    assert fresh_acc <= chance + 0.05 and fresh_acc < 0.5, (fresh_acc, chance)


def test_published_checkpoint_is_small_and_records_its_scores():
    size = sum(p.stat().st_size for p in PUBLISHED.iterdir())
    assert size < 5 * 2**20, size
    meta = read_checkpoint(PUBLISHED).meta
    assert meta["kind"] == KIND and meta["experiment"] == "vqa_answerer_easyvqa"
    m = meta["metrics"]
    assert m["test"] >= 0.97 and m["dev"] >= 0.97 and m["test_questions"] == 9673 and m["dev_questions"] > 3000


def test_save_and_load_give_identical_answers(tmp_path):
    model = irobotics.load_checkpoint(PUBLISHED)
    images, questions, _ = _test_sample(300, seed=1)
    model.save(tmp_path / "ckpt", metrics={"note": 1.0})
    again = irobotics.load_checkpoint(tmp_path / "ckpt")
    assert again.answer(images, questions) == model.answer(images, questions)
    np.testing.assert_array_equal(again.proba(images, questions), model.proba(images, questions))
    assert again.vocab == model.vocab and again.answers == model.answers and read_checkpoint(tmp_path / "ckpt").meta["metrics"] == {"note": 1.0}


def test_a_checkpoint_of_another_kind_is_refused():
    other = ROOT / "checkpoints" / "dialogue_intent"
    with pytest.raises(CheckpointError, match=r"a 'dialogue_intent' checkpoint, not a 'vqa_answerer' one"):
        VQAAnswerer.load(other)
    with pytest.raises(CheckpointError, match=r"not a 'vqa_answerer' one"):
        VQAAnswerer.from_checkpoint(read_checkpoint(other))


def test_weights_that_do_not_fit_the_config_are_refused(tmp_path):
    model = irobotics.load_checkpoint(PUBLISHED)
    config = read_checkpoint(PUBLISHED).config
    tensors = dict(model.net.state_dict())
    save_checkpoint(tmp_path / "wide", tensors, {**config, "agent": {**config["agent"], "dim": 256}}, kind=KIND, experiment="x", step=0)
    with pytest.raises(CheckpointError, match=r"tensor 'image_fc.weight' has shape"):
        irobotics.load_checkpoint(tmp_path / "wide")
    save_checkpoint(tmp_path / "novocab", tensors, {k: v for k, v in config.items() if k != "vocab"}, kind=KIND, experiment="x", step=0)
    with pytest.raises(CheckpointError, match=r"config.yaml: vocab must be a list"):
        irobotics.load_checkpoint(tmp_path / "novocab")


def test_inputs_are_checked_and_unknown_words_are_unk():
    model = irobotics.load_checkpoint(PUBLISHED)
    images, questions, _ = _test_sample(4, seed=2)
    with pytest.raises(ValueError, match=r"^images: expected a \(N, 64, 64, 3\) uint8"):
        model.answer(images.astype(np.float32), questions)
    with pytest.raises(ValueError, match=r"^images: 3 images for 4 questions"):
        model.answer(images[:3], questions)
    with pytest.raises(TypeError, match="^questions: pass a list"):
        model.answer(images[:1], questions[0])
    assert model.answer(images[:0], []) == []
    bag = model.bags(["is there a purple hexagon?"])[0]
    assert bag[model.vocab.index(UNK)] == 2 and bag.sum() == 5
    assert all(a in model.answers for a in model.answer(images, ["is there a purple hexagon?"] * 4))


def test_the_vocabulary_is_built_in_order_with_unk_first():
    assert words("What color is the SHAPE?") == ["what", "color", "is", "the", "shape"]
    assert build_vocab(["is there a red shape?", "what is the red shape?"]) == [UNK, "is", "there", "a", "red", "shape", "what", "the"]


def _small_split(n: int = 120) -> dict:
    from irobotics.datasets.easy_vqa import load_split

    d = load_split("train")
    return {"images": d["images"][:n], **{k: d[k][:n] for k in ("questions", "answers", "shape", "colour")}}


def test_training_is_seeded_and_keeps_the_best_dev_epoch(one_torch_thread):
    small = _small_split()
    a, rec_a = fit(small, dev_images=20, epochs=2, patience=1, batch_images=8, seed=3)
    b, rec_b = fit(small, dev_images=20, epochs=2, patience=1, batch_images=8, seed=3)
    for k, v in a.net.state_dict().items():
        assert torch.equal(v, b.net.state_dict()[k]), k
    assert rec_a["history"] == rec_b["history"] and rec_a["dev"] == max(h["dev"] for h in rec_a["history"])
    assert a.config["train"]["train_images"] == 100 and a.config["train"]["dev_images"] == 20
    assert set(a.vocab) == {UNK} | {w for qs in small["questions"][:100] for q in qs for w in words(q)}  # train questions only
    with pytest.raises(ConfigError, match=r"^dev_images: must lie in \[1, 119\]"):
        fit(small, dev_images=120)


@pytest.mark.slow
def test_training_from_scratch_reaches_the_published_accuracy(tmp_path):
    """The entry point's whole protocol (several minutes on 2 cores)."""
    from irobotics.agents.vqa_answerer.train import main

    metrics = main(["--out", str(tmp_path / "ckpt")])
    assert metrics["dev"] >= 0.97 and metrics["test"] >= 0.97
    assert isinstance(irobotics.load_checkpoint(tmp_path / "ckpt"), VQAAnswerer)
