"""The chit-chat of the social robot: the dialogue data (checksums, fixed split), the metrics, the retrieval
baseline, the seq2seq trainer and the published checkpoint."""

from __future__ import annotations

import copy
import shutil
from pathlib import Path

import pytest
import torch

import irobotics
from irobotics.agents.chitchat.bot import ChitChat
from irobotics.agents.chitchat.config import ChitChatConfig
from irobotics.agents.chitchat.metrics import acceptable, distinct_n, score_replies, unigram_f1, well_formed
from irobotics.agents.chitchat.retrieval import RetrievalBot
from irobotics.agents.chitchat.train import ChitChatTrainer
from irobotics.datasets.dialogue import DATA_DIR, Pair, grouped, load_pairs, normalise, read_pairs, split_of, tokenize
from irobotics.errors import ConfigError, DataError

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def pairs():
    return load_pairs()


# -- data --------------------------------------------------------------------------------------
def test_tokenize():
    assert tokenize("Hello, how ARE you?") == ["hello", ",", "how", "are", "you", "?"]
    assert tokenize("I don\u2019t know.") == ["i", "don't", "know", "."]
    assert tokenize("   ") == []
    assert tokenize("a b c d", 2) == ["a", "b"]
    with pytest.raises(TypeError):
        tokenize(3)


def test_split_is_fixed_and_by_prompt(pairs):
    assert {len(pairs["train"]), len(pairs["dev"]), len(pairs["test"])} == {858, 108, 88}
    prompts = {s: {normalise(p.prompt) for p in v} for s, v in pairs.items()}
    assert not prompts["train"] & prompts["test"] and not prompts["train"] & prompts["dev"] and not prompts["dev"] & prompts["test"]
    for s, v in pairs.items():
        assert all(split_of(p.prompt) == s for p in v)
    # the rule: sha256 of the normalised prompt, first 8 hex digits, modulo 10
    import hashlib

    p = pairs["test"][0].prompt
    assert int(hashlib.sha256(normalise(p).encode()).hexdigest()[:8], 16) % 10 == 0
    assert split_of(p.upper() + "  ") == "test"  # normalisation: case and spacing do not move a prompt
    # no multi-line (code) utterances, no duplicates
    allp = [q for v in pairs.values() for q in v]
    assert all("\n" not in q.prompt and "\n" not in q.reply for q in allp)
    assert len({(normalise(q.prompt), normalise(q.reply)) for q in allp}) == len(allp)


def test_grouped_collects_every_reply():
    ps = [Pair("Hi", "Hello", "t"), Pair("hi", "Hey there", "t"), Pair("Bye", "See you", "t")]
    prompts, refs = grouped(ps)
    assert prompts == ["Hi", "Bye"] and refs == [["Hello", "Hey there"], ["See you"]]


def test_altered_or_missing_corpus_file_is_named(tmp_path):
    d = tmp_path / "dialogue"
    shutil.copytree(DATA_DIR, d)
    (d / "english" / "greetings.yml").write_text((d / "english" / "greetings.yml").read_text() + "\n- - extra\n  - line\n")
    with pytest.raises(DataError, match="greetings.yml"):
        read_pairs(d)
    (d / "english" / "greetings.yml").unlink()
    with pytest.raises(DataError, match="greetings.yml"):
        read_pairs(d)


def test_data_config_errors_name_the_field():
    from irobotics.datasets.dialogue import DialogueDataConfig

    with pytest.raises(ConfigError, match="data.max_tokens"):
        DialogueDataConfig(max_tokens=1)
    with pytest.raises(ConfigError, match="data.min_count"):
        DialogueDataConfig(min_count=0)
    with pytest.raises(ConfigError, match="agent.hidden"):
        ChitChatConfig(hidden=33)


# -- metrics -----------------------------------------------------------------------------------
def test_distinct_n_hand_computed():
    # unigrams: a b a c -> 3 distinct of 4; bigrams: (a b) (b a) (a c) -> 3 of 3
    assert distinct_n(["a b", "a c"], 1) == pytest.approx(3 / 4)
    assert distinct_n(["a b a c"], 2) == pytest.approx(1.0)
    assert distinct_n(["a b", "a b"], 2) == pytest.approx(0.5)
    assert distinct_n([], 1) == 0.0


def test_acceptability_proxy():
    assert unigram_f1(["a", "b"], ["a", "c"]) == pytest.approx(0.5)
    assert well_formed("i like cats .") and not well_formed("") and not well_formed("i i i like") and not well_formed("a <unk>")
    assert not well_formed("i like you i like you")  # a repeated bigram
    assert acceptable("i love science fiction .", ["I like science fiction books."])
    assert not acceptable("i am a .", ["I am fine, thank you."])  # function words only: generic, not on topic
    assert not acceptable("pizza", ["I like science fiction."])


def test_score_replies_perfect_and_empty():
    refs = [["i am fine ."], ["blue is my favourite colour ."]]
    s = score_replies(["i am fine .", "blue is my favourite colour ."], refs)
    assert s["bleu"] == pytest.approx(100.0) and s["accept_share"] == 1.0 and s["well_formed_share"] == 1.0
    s = score_replies(["", ""], refs)
    assert s["accept_share"] == 0.0 and s["well_formed_share"] == 0.0


# -- retrieval ---------------------------------------------------------------------------------
def test_retrieval_returns_the_reply_of_a_training_prompt(pairs):
    tr = pairs["train"]
    bot = RetrievalBot([p.prompt for p in tr], [p.reply for p in tr])
    first = {}
    for p in tr:
        first.setdefault(normalise(p.prompt), p.reply)
    for p in tr[:50]:
        assert bot.reply([p.prompt])[0] == normalise(first[normalise(p.prompt)])
    assert len(bot.reply(["", "zzzz qqqq"])) == 2
    with pytest.raises(TypeError):
        bot.reply("hello")


# -- seq2seq -----------------------------------------------------------------------------------
TINY = [Pair("hello", "hi there", "t"), Pair("how are you ?", "i am fine , thanks", "t"), Pair("what is your name ?", "my name is robot", "t"),
        Pair("do you like music ?", "yes , i love jazz", "t"), Pair("goodbye", "see you later", "t")]


@pytest.mark.slow
def test_trainer_learns_and_resumes_exactly(one_torch_thread, tmp_path):
    cfg = ChitChatConfig(embed=32, hidden=64, dropout=0.0, steps=120, batch_size=5, dev_every=60, save_every=60, label_smoothing=0.0, lr=5e-3)
    untrained = ChitChatTrainer(TINY, TINY, cfg, seed=3)
    before = untrained.bot.reply([p.prompt for p in TINY])
    tr = ChitChatTrainer(TINY, TINY, cfg, seed=3)
    states = []
    tr.run(progress=False, save=lambda t: states.append(copy.deepcopy(t.state_dict())))
    after = tr.best_bot().reply([p.prompt for p in TINY])
    assert after == [normalise(p.reply) for p in TINY]  # the trained model says its training replies
    assert before != after
    # resume from the mid-run state: the same final weights as the uninterrupted run
    res = ChitChatTrainer(TINY, TINY, cfg, seed=3)
    res.load_state_dict(states[0])
    res.run(progress=False)
    for k, v in tr.bot.model.state_dict().items():
        assert torch.allclose(v, res.bot.model.state_dict()[k]), k
    # checkpoint round trip through irobotics.load_checkpoint
    path = tr.best_bot().save(tmp_path / "ckpt", "chitchat_test", step=120)
    loaded = irobotics.load_checkpoint(path)
    assert isinstance(loaded, ChitChat) and loaded.reply([p.prompt for p in TINY]) == after


def test_reply_input_handling(one_torch_thread):
    bot = ChitChatTrainer(TINY, TINY, ChitChatConfig(embed=16, hidden=32, steps=1), seed=0).bot
    out = bot.reply(["", "   ", "qqq zzz unknownword", "word " * 500])
    assert len(out) == 4 and all(isinstance(r, str) for r in out)
    assert bot.reply([]) == []
    with pytest.raises(TypeError, match="utterances"):
        bot.reply("hello")
    with pytest.raises(TypeError, match=r"utterances\[1\]"):
        bot.reply(["hi", 3])
    prompt, reply, att = bot.attention("hello there")
    assert att.shape == (len(reply), len(prompt)) and torch.allclose(att.sum(-1), torch.ones(len(reply)))


# -- the published checkpoints -----------------------------------------------------------------
# checkpoints/chitchat: the paper's seq2seq on the Chit-Chat Challenge conversations (experiment=chitchat);
# checkpoints/chitchat_chatterbot: the same model on chatterbot-corpus, which SocialRobot-v0's published model cache
# and Dueling DQN were made with.
@pytest.fixture(scope="module", params=["chitchat", "chitchat_chatterbot"])
def published(request):
    path = ROOT / "checkpoints" / request.param
    if not (path / "meta.json").exists():
        pytest.skip(f"checkpoints/{request.param} not published")
    return request.param, irobotics.load_checkpoint(path)


GUARD = {"chitchat_chatterbot": (0.9, 1.0), "chitchat": (0.5, 0.2)}  # (well-formed share at least, BLEU margin)


def _held_out(name: str, pairs) -> tuple[list[str], list[list[str]]]:
    """Prompts and their references that the checkpoint never trained on: the chatterbot dev pairs, or the first
    200 examples of the Chit-Chat Challenge dev conversations (the last turn as the prompt)."""
    if name == "chitchat_chatterbot":
        return grouped(pairs["dev"])
    from irobotics.datasets.chitchat_corpus import pairs as corpus_pairs

    ex = corpus_pairs("dev")[:200]
    return [e.context[-1] for e in ex], [[e.reply] for e in ex]


def test_published_checkpoint_replies(published, one_torch_thread):
    _, bot = published
    r = bot.reply(["hello"])
    assert len(r) == 1 and r[0].strip() and "<unk>" not in r[0]
    assert bot.reply(["hello", "how are you?"]) == bot.reply(["hello", "how are you?"])  # deterministic


@pytest.mark.slow
def test_published_checkpoint_beats_its_untrained_start(published, pairs, one_torch_thread):
    name, bot = published
    prompts, refs = _held_out(name, pairs)
    trained = score_replies(bot.reply(prompts), refs)
    torch.manual_seed(0)
    rand = ChitChat(bot.vocab, bot.cfg, max_tokens=bot.max_tokens)
    untrained = score_replies(rand.reply(prompts), refs)
    # bands below the published figures on these slices: chatterbot well formed 0.99, the Chit-Chat Challenge model
    # 0.595 and BLEU 0.31 (its untrained starts: about 0.2 well formed, BLEU 0.008)
    well, margin = GUARD[name]
    assert trained["well_formed_share"] >= well > untrained["well_formed_share"]
    assert trained["bleu"] > untrained["bleu"] + margin
