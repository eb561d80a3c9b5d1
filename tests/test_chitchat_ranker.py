"""The chit-chat's response ranker and person-emotion reader on synthetic embeddings (no sentence encoder needed):
the untrained ranker is cosine similarity, training learns a relation cosine cannot see, a resumed run ends where
an uninterrupted one does, checkpoints round-trip; the pool keeps what a robot may say."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import torch

import irobotics
from irobotics.agents.chitchat.config import EmotionConfig, RankerConfig
from irobotics.agents.chitchat.encoder import DIM
from irobotics.agents.chitchat.ranker import DualEncoder, Embedded, ResponseRanker, build_pool, draw_negatives, hits_at_1, pool_filter
from irobotics.agents.chitchat.ranker_train import RankerTrainer
from irobotics.datasets.chitchat_corpus import Example

pytestmark = pytest.mark.usefixtures("one_torch_thread")


def unit(x: np.ndarray) -> np.ndarray:
    return (x / np.linalg.norm(x, axis=-1, keepdims=True)).astype(np.float32)


def synthetic(n: int, seed: int, rotation: np.ndarray) -> Embedded:
    """Contexts and replies related by a fixed rotation (cosine of a context to its own reply is ~0)."""
    rng = np.random.default_rng(seed)
    last = unit(rng.normal(size=(n, DIM)))
    reply = unit(last @ rotation + 0.05 * rng.normal(size=(n, DIM)))
    return Embedded(last, np.zeros_like(last), reply, [f"c{seed}-{i}" for i in range(n)], [f"r{seed}-{i}" for i in range(n)])


@pytest.fixture(scope="module")
def rotation():
    """A signed permutation: orthogonal, and a context's own reply is (nearly) orthogonal to it."""
    rng = np.random.default_rng(0)
    return (np.eye(DIM)[rng.permutation(DIM)] * rng.choice([-1.0, 1.0], DIM)).astype(np.float32)


def test_untrained_ranker_is_cosine_similarity():
    m = DualEncoder().eval()
    x = torch.from_numpy(unit(np.random.default_rng(1).normal(size=(4, DIM))))
    assert torch.allclose(m.context(x, torch.zeros_like(x)), x, atol=1e-6) and torch.allclose(m.reply(x), x, atol=1e-6)


def test_negatives_come_from_other_conversations():
    conv = ["a", "a", "b", "b", "c", "c", "d"]
    neg = draw_negatives(conv, 4, seed=3)
    assert neg.shape == (7, 3)
    assert all(conv[j] != conv[i] for i in range(7) for j in neg[i])
    assert np.array_equal(neg, draw_negatives(conv, 4, seed=3))


def test_training_learns_what_cosine_cannot_and_resumes_exactly(rotation):
    train, dev = synthetic(1024, 1, rotation), synthetic(200, 2, rotation)
    cfg = RankerConfig(batch_size=128, epochs=10, dev_every=40, lr=1e-2, weight_decay=0.0)
    tr = RankerTrainer(train, dev, cfg, seed=0)
    start = tr.best_hits
    states = []
    tr.run(save=lambda t: states.append(copy.deepcopy(t.state_dict())))
    assert start < 0.2 and tr.best_hits > 0.8, (start, tr.best_hits)
    res = RankerTrainer(train, dev, cfg, seed=0)
    res.load_state_dict(states[0])
    res.run()
    for k, v in tr.model.state_dict().items():
        assert torch.allclose(v, res.model.state_dict()[k]), k
    assert res.best_hits == tr.best_hits


def test_hits_counts_ties_against_the_true_reply():
    m = DualEncoder().eval()
    v = unit(np.ones((2, DIM), np.float32))
    assert hits_at_1(m, v, np.zeros_like(v), v, np.array([[1], [0]])) == 0.0


class FakeEncoder:
    def encode(self, texts):
        return unit(np.stack([np.random.default_rng(abs(hash(t)) % 2**32).normal(size=DIM) for t in texts]))


def test_ranker_checkpoint_round_trip(tmp_path):
    texts = ["hello there", "i like robots", "see you soon"]
    vec = FakeEncoder().encode(texts)
    r = ResponseRanker(DualEncoder(), texts, vec, np.array([3, 2, 1]), RankerConfig(), FakeEncoder())
    path = r.save(tmp_path / "ckpt", "test", step=1)
    back = irobotics.load_checkpoint(path)
    back._encoder = FakeEncoder()
    assert back.texts == texts and np.allclose(back.vectors.numpy(), vec, atol=1e-3)
    idx, _ = back.rank("i like robots")
    assert back.texts[int(idx[0])] == "i like robots"


@pytest.mark.parametrize("reply, ok", [("That sounds like a lot of fun!", True), ("i love that movie too", True), ("ok", False),
                                       ("my mom made pancakes", False), ("I'm a student at BYU", False), ("check www.x.com", False),
                                       ("I went to class today", False), ("haha yes", True)])
def test_pool_keeps_what_a_robot_may_say(reply, ok):
    assert pool_filter(reply) is ok


def test_pool_takes_the_most_frequent_replies_in_corpus_order():
    ex = [Example("c", i, ("hi",), r) for i, r in enumerate(["haha yes", "sounds fun", "haha yes", "ok", "nice one there"])]
    texts, counts = build_pool(ex, limit=2)
    assert texts == ["haha yes", "sounds fun"] and counts.tolist() == [2, 1]


def test_emotion_reader_trains_and_picks_its_best_dev_epoch():
    from irobotics.agents.chitchat.emotion import train_reader

    rng = np.random.default_rng(0)
    centres = rng.normal(size=(3, DIM + 4)) * 2
    y = rng.integers(0, 3, 600)
    x = (centres[y] + rng.normal(size=(600, DIM + 4))).astype(np.float32)
    lin, hist = train_reader(x[:500], y[:500], x[500:], y[500:], EmotionConfig(epochs=60, dev_every=10, lr=0.05), seed=0)
    acc = float((lin(torch.from_numpy(x[500:])).argmax(1).numpy() == y[500:]).mean())
    assert acc == max(h["dev_accuracy"] for h in hist) and acc > 0.9
