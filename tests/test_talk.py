"""The robot's talk with its trained parts: the published response ranker and emotion reader scored on fixed
held-out slices against random models of the same shapes (their trainers: tests/test_chitchat_ranker.py), and the
whole talk (memory, persona, follow-ups, style by edits) through :class:`irobotics.dialogue.system.Talk`."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from irobotics.agents.chitchat.emotion import EmotionReader, read_labelled, vader_labels
from irobotics.agents.chitchat.ranker import DualEncoder, draw_negatives, embed_examples, hits_at_1
from irobotics.agents.loading import load_checkpoint
from irobotics.checkpoint import read_meta, repo_path
from irobotics.datasets.chitchat_corpus import pairs
from irobotics.dialogue.chat import ChatSession
from irobotics.dialogue.system import Talk

SLICE = 300  # the first examples of the test conversations
SEED = 1000000  # eval.seed of configs/experiment/chitchat_ranker.yaml
RANKER_HITS = 0.50  # published: 0.5433 on this slice (0.546 on all 5,152 test examples); MiniLM cosine 0.44
EMOTION_WRITTEN = 0.87  # published: 0.905 on data/emotion/written_test.tsv (VADER 0.865)


@pytest.fixture(scope="module")
def talk():
    return Talk.load()


@pytest.fixture(scope="module")
def test_slice(talk):
    ex = pairs("test")[:SLICE]
    emb = embed_examples(ex, talk.chitchat.ranker.encoder, None)
    return emb, draw_negatives(emb.conversation, 20, SEED)


def random_like(model: DualEncoder, seed: int) -> DualEncoder:
    """The published shapes with random adapters of the published weights' scale."""
    g = torch.Generator().manual_seed(seed)
    sd = {k: (torch.randn(v.shape, generator=g) * v.std() if v.ndim == 2 else v.clone()) for k, v in model.state_dict().items()}
    m = DualEncoder()
    m.load_state_dict(sd)
    return m.eval()


# -- the published ranker ------------------------------------------------------------------------------
def test_published_ranker_beats_its_start_and_random_adapters_on_held_out_conversations(talk, test_slice):
    emb, neg = test_slice
    model = talk.chitchat.ranker.model
    hits = hits_at_1(model, emb.last, emb.prev, emb.reply, neg)
    start = hits_at_1(DualEncoder().eval(), emb.last, emb.prev, emb.reply, neg)
    assert hits >= RANKER_HITS, f"published ranker hits@1 {hits:.4f} < {RANKER_HITS}"
    assert hits > start + 0.05
    for seed in (0, 1):
        assert hits_at_1(random_like(model, seed), emb.last, emb.prev, emb.reply, neg) < RANKER_HITS


def test_published_ranker_meta_and_pool():
    r = load_checkpoint(repo_path("checkpoints/chitchat_ranker"))
    meta = read_meta(repo_path("checkpoints/chitchat_ranker"))
    assert meta["kind"] == "chitchat_ranker" and meta["metrics"]["dev_hits_at_1"] > 0.5
    assert len(r.texts) == len(r.vectors) == len(r.counts) >= 10000
    assert np.allclose(np.linalg.norm(r.vectors, axis=1), 1.0, atol=1e-4)  # the pool's vectors are the model's unit vectors
    idx, scores = r.rank("do you like pizza?")
    assert len(idx) == 20 and np.all(np.diff(scores) <= 1e-6)  # best first


# -- the published emotion reader ----------------------------------------------------------------------
def test_published_emotion_reader_beats_vader_and_a_random_reader_on_written_utterances(talk):
    texts, y = read_labelled(repo_path("data/emotion/written_test.tsv"))
    truth = _values(y)
    acc = float((np.asarray(talk.reader.read(texts)) == truth).mean())
    assert acc >= EMOTION_WRITTEN, f"published reader accuracy {acc:.3f} < {EMOTION_WRITTEN}"
    assert acc > float((_values(vader_labels(texts)) == truth).mean())
    torch.manual_seed(0)
    rand = EmotionReader(torch.nn.Linear(talk.reader.linear.in_features, 3), talk.reader.cfg, talk.reader.encoder)
    assert float((np.asarray(rand.read(texts)) == truth).mean()) < EMOTION_WRITTEN - 0.1


def _values(y: np.ndarray) -> np.ndarray:
    """Class indices (0 negative, 1 neutral, 2 positive) as the reader's values -1, 0, +1."""
    return np.asarray(y) - 1


@pytest.mark.parametrize("text, value", [("hello", 0), ("goodbye", 0), ("are you a robot?", 0), ("what time is it?", 0),
                                         ("i love this, it's wonderful!", 1), ("this is awful, i hate it", -1)])
def test_neutral_small_talk_reads_neutral_and_clear_feelings_read_as_such(talk, text, value):
    assert talk.emotion(text) == value


# -- the whole talk ------------------------------------------------------------------------------------
def say(talk, session, *texts, style=None):
    return [talk.turn(session, t, style) for t in texts]


def test_what_a_person_tells_is_remembered_and_used(talk):
    s = ChatSession(seed=1)
    out = say(talk, s, "hello", "my name is zanele", "i have a dog called rex", "i live in durban", "what is my name?",
              "what is my dog called?", "where do i live?")
    assert "Zanele" in out[4].text and "Rex" in out[5].text and "Durban" in out[6].text
    assert {t.raw.source for t in out[4:]} == {"memory"}
    assert "Zanele" not in say(talk, ChatSession(seed=1), "what is my name?")[0].text  # per session


def test_persona_answers_and_follow_ups(talk):
    s = ChatSession(seed=2)
    name, thanks = say(talk, s, "what's your name?", "thank you")
    assert "Iris" in name.text and name.raw.source == "persona"
    assert thanks.raw.intent == "thanks"
    joke, another = say(talk, s, "tell me a joke", "another one")
    assert another.text != joke.text and another.raw.source == "persona"


@pytest.mark.parametrize("style", ["positive", "negative"])
def test_the_mood_style_keeps_every_word_of_the_raw_reply(talk, style):
    s = ChatSession(seed=3)
    for t in say(talk, s, "what do you like to do?", "do you like music?", "i went to the beach today", style=style):
        raw = [w.strip(".,!?").lower() for w in t.raw.text.split()]
        heard = [w.strip(".,!?:)(").lower() for w in t.text.split()]
        it = iter(heard)
        assert all(any(w == h for h in it) for w in raw if w), (t.raw.text, t.text)  # the raw words, in order


@pytest.mark.parametrize("text", ["", "   ", "a" * 5000, "こんにちは、元気ですか", "<script>alert(1)</script>", "asdf qwer zxcv"])
def test_bad_input_gets_a_short_reply_without_markup(talk, text):
    t = talk.turn(ChatSession(seed=4), text, "positive")
    assert 0 < len(t.text) <= 200 and "<" not in t.text
