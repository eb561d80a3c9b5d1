"""The memory reader (irobotics.agents.memory_reader): the published checkpoint on the held-out recall checks, the
trainer, the checkpoint round trip, and the session memory that asks it where its rules find nothing."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

import irobotics
from irobotics.agents.memory_reader.model import ASK_DIM, LABELS, TAG_DIM, MemoryReader
from irobotics.agents.memory_reader.train import evaluate, fit, is_value, read_checks, robot_questions
from irobotics.dialogue.memory import SessionMemory
from irobotics.errors import CheckpointError, DataError

from .conftest import ROOT

pytestmark = pytest.mark.xdist_group("minilm")


@pytest.fixture(scope="module")
def reader():
    return irobotics.load_checkpoint(ROOT / "checkpoints/memory_reader")


def _random_reader(seed: int = 0) -> MemoryReader:
    g = torch.Generator().manual_seed(seed)
    return MemoryReader(torch.randn(len(LABELS), ASK_DIM, generator=g), torch.zeros(len(LABELS)),
                        torch.randn(len(LABELS), TAG_DIM, generator=g), torch.zeros(len(LABELS)))


@pytest.mark.slow
def test_published_reader_recalls_held_out_checks_and_a_random_one_does_not(reader):
    checks = read_checks("data/chat_eval/memory_test.jsonl")
    m = evaluate(reader, checks)
    assert m["slot"] >= 0.9 and m["value"] >= 0.8 and m["both"] >= 0.8
    meta = json.loads((ROOT / "checkpoints/memory_reader/meta.json").read_text())
    assert meta["kind"] == "memory_reader" and meta["metrics"]["eval"]["both"] == pytest.approx(m["both"])
    assert evaluate(_random_reader(), checks)["both"] < 0.3


def test_trainer_learns_from_part_of_dev_what_it_has_not_seen():
    checks = read_checks("data/chat_eval/memory_dev.jsonl")
    rng = np.random.default_rng(0)
    order = rng.permutation(len(checks))
    train, held = [checks[i] for i in order[:60]], [checks[i] for i in order[60:100]]
    r = fit(train, robot_questions()[:150], steps=60)
    m = evaluate(r, held)
    assert m["both"] >= 0.6 and m["slot"] >= 0.8, m
    assert evaluate(_random_reader(1), held)["both"] < m["both"] - 0.3


def test_round_trip_and_bad_checkpoints(reader, tmp_path):
    reader.save(tmp_path / "r")
    again = irobotics.load_checkpoint(tmp_path / "r")
    qs = ["what's my name?", "where do you live?", ""]
    np.testing.assert_array_equal(again.ask(qs), reader.ask(qs))
    assert again.find(["i live in Porto", "nice day"], "home") == reader.find(["i live in Porto", "nice day"], "home")
    with pytest.raises(CheckpointError, match="tag_weight"):
        MemoryReader(torch.zeros(6, ASK_DIM), torch.zeros(6), torch.zeros(6, 10), torch.zeros(6))
    with pytest.raises(ValueError, match="slot 'age'"):
        reader.find(["i'm 30"], "age")
    with pytest.raises(TypeError):
        reader.ask("a string")


def test_reader_finds_values_in_new_phrasings(reader):
    value, prob, j = reader.find(["yo", "hello from Krakow! its snowing"], "home")
    assert value == "Krakow" and j == 1 and 0 < prob <= 1
    assert reader.find(["i work nights as a paramedic", "so tired"], "job")[0] == "paramedic"
    p = reader.ask(["which city am i writing from?", "tell me a joke", "what do i do for a living?"])
    assert p[0].argmax() == LABELS.index("home") and p[1].argmax() == 0 and p[2].argmax() == LABELS.index("job")
    assert reader.find([], "name") is None


def test_memory_asks_the_reader_where_its_rules_find_nothing(reader):
    turns = ["hello from Krakow!", "its snowing here", "which city am i writing from"]
    rules, both = SessionMemory(), SessionMemory()
    for t in turns:
        rules.observe(t)
        both.observe(t)
    assert "Krakow" not in rules.recall(turns[-1])[0]  # the rules alone do not find it
    answer, fact = both.recall(turns[-1], reader)
    assert "Krakow" in answer and fact.slot == "home" and fact.value == "Krakow"
    m = SessionMemory()
    for t in ["my name is Ana", "what's your name?"]:
        m.observe(t)
    assert m.recall("what's your name?", reader) is None  # a question to the robot is no recall
    m.observe("should i cook what i like tonight?")
    assert m.recall("should i cook what i like tonight?", reader) is None
    m.observe("what's my name?")
    assert m.recall("what's my name?", reader)[0] == "Your name is Ana."  # the rules' fact comes first


def test_checks_file_errors_name_the_line(tmp_path):
    bad = tmp_path / "m.jsonl"
    bad.write_text('{"turns": ["hi", "what is my name"], "expected": "Bo", "slot": "name"}\n{"turns": ["x"], "slot": "age"}\n')
    with pytest.raises(DataError, match="m.jsonl:2"):
        read_checks(bad)
    bad.write_text('{"id": "q1", "turns": ["i am 30", "how old am i"], "expected": "30", "slot": "age"}\n')
    with pytest.raises(DataError, match=r"check 1 \(q1\)"):
        read_checks(bad)
    assert is_value("sunflowers", "sunflower") and is_value("Rocky's", "Rocky") and not is_value("sun", "sunflower")
