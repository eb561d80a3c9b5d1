"""The dialogue manager, QA bot and their parts (irobotics.apps; Wu et al. 2019, Section III-C), on stub models
where the trained ones are not the subject."""

from __future__ import annotations

import datetime as dt
import io
import json
import math
import shutil
import wave
from pathlib import Path

import numpy as np
import pytest

import irobotics
from irobotics.agents.dialogue_intent.keywords import CATEGORIES, keyword_category
from irobotics.agents.dialogue_intent.model import IntentClassifier
from irobotics.agents.dialogue_intent.train import evaluate, read_tsv
from irobotics.apps import nlp, speech
from irobotics.apps.body import CHATTING, Body, Camera, describe_graph
from irobotics.apps.knowledge import Article, KnowledgeBase, words
from irobotics.apps.qa import FUNCTIONS as FUNCTIONS_ALL
from irobotics.apps.qa import QABot, QAContext, TimeProvider, build_provider
from irobotics.apps.robot import Models, Robot, RobotConfig, check_text
from irobotics.datasets.scenes import ObjectGroup, SceneGraph
from irobotics.envs.homeostatic.config import HomeostaticConfig
from irobotics.errors import ConfigError, DataError

ROOT = Path(__file__).resolve().parent.parent


# -- stubs ------------------------------------------------------------------------------------------
class EchoChat:
    def reply(self, texts):
        return [f"you said {t}" for t in texts]


def tag_styler(sentences, style):
    return [f"{style}: {s}" for s in sentences]


class AlwaysAsk:
    """A policy that always chooses 'asking question' (action 4)."""

    def act(self, obs):
        assert np.shape(obs) == (9,)
        return 4


class StubVQG:
    head = None

    def generate(self, image, n=20, seed=0):
        return [f"question {seed % 7}?", "is there a cat?"]


@pytest.fixture(scope="module")
def kb():
    return KnowledgeBase.load()


@pytest.fixture(scope="module")
def classifier():
    return irobotics.load_checkpoint(ROOT / "checkpoints/dialogue_intent")


def stub_models(kb, classifier=None, policy=None, vqg=None, sentiment=None):
    return Models(EchoChat(), tag_styler, sentiment, policy, vqg, classifier, kb, None, "echo")


# -- tokens, tags, entities, keyword query -------------------------------------------------------------
def test_tokenize_splits_clitics_and_keeps_clock_times():
    assert nlp.tokenize("What's the time? It's 3:30, isn't it!") == ["what", "'s", "the", "time", "it", "'s", "3:30", "is", "n't", "it"]
    assert len(nlp.tokenize("word " * 500)) == nlp.MAX_TOKENS


def test_pos_tags_of_a_question():
    tags = dict(nlp.pos_tag("Where is the nearest hospital in Tokyo?"))
    assert tags["where"] == "WRB" and tags["is"] == "VBZ" and tags["the"] == "DT"
    assert tags["nearest"] == "JJ" and tags["hospital"] == "NN" and tags["in"] == "IN" and tags["tokyo"] == "NNP"
    assert dict(nlp.pos_tag("play two happy songs quickly")) == {"play": "VB", "two": "CD", "happy": "JJ", "songs": "NNS", "quickly": "RB"}


def test_entities_gazetteers_and_names():
    ents = nlp.entities("Will it rain in New York tomorrow at 7:45? Ask Alan Turing.", topics=["rain"])
    assert ents == [("rain", "TOPIC"), ("new york", "GPE"), ("tomorrow", "DATE"), ("7:45", "TIME"), ("alan turing", "NAME")]
    assert nlp.entities("Will it rain?") == []


def test_keyword_query_follows_fig4():
    """Entities first, then the words without an entity label whose POS is useful; cue words left out."""
    a = nlp.keyword_query("What is the weather like in Paris on Monday?", topics=["weather"], stop={"weather"})
    assert a.keywords == ["paris", "monday"]
    a = nlp.keyword_query("tell me about reinforcement learning and big robots", topics=["reinforcement learning"])
    assert a.keywords == ["reinforcement learning", "big", "robots"]
    assert a.entity("TOPIC") == "reinforcement learning" and a.entity("GPE") is None


# -- category detection ----------------------------------------------------------------------------------
@pytest.mark.parametrize("text,cat", [
    ("what is the weather in taipei", "weather"), ("what time is it", "time"), ("read me the headlines", "news"),
    ("topics related to robots", "related_topics"), ("how do i get to the station", "map"), ("play a song", "music"),
    ("take a photo", "photo"), ("what is a robot", "information_retrieval")])
def test_keyword_category(text, cat):
    assert keyword_category(text) == cat


def test_keyword_category_none_without_a_cue():
    assert keyword_category("banana banana banana") is None


def test_published_classifier_meets_its_figures_and_a_random_one_does_not(classifier):
    texts, labels = read_tsv("data/dialogue_intent/test.tsv")
    m = evaluate(classifier, texts, labels)
    assert m["classifier"] >= 0.85 and m["combined"] >= 0.9 and m["combined"] > m["keywords"]
    meta = json.loads((ROOT / "checkpoints/dialogue_intent/meta.json").read_text())
    assert meta["kind"] == "dialogue_intent" and meta["metrics"]["test"]["classifier"] == pytest.approx(m["classifier"])
    import torch

    g = torch.Generator().manual_seed(0)
    rand = IntentClassifier(torch.randn(len(CATEGORIES), classifier.weight.shape[1], generator=g), torch.zeros(len(CATEGORIES)))
    assert evaluate(rand, texts, labels)["classifier"] < 0.5


def test_classifier_round_trip_and_prior_on_empty(classifier, tmp_path):
    classifier.save(tmp_path / "c")
    again = irobotics.load_checkpoint(tmp_path / "c")
    qs = ["play jazz", "what is the news", ""]
    np.testing.assert_array_equal(again.proba(qs), classifier.proba(qs))
    p = classifier.proba([""])[0]
    e = np.exp(classifier.bias - classifier.bias.max())
    np.testing.assert_allclose(p, e / e.sum(), rtol=1e-6)
    with pytest.raises(TypeError):
        classifier.proba("a string")


def test_intent_data_rejects_a_bad_line(tmp_path):
    f = tmp_path / "bad.tsv"
    f.write_text("weather\twill it rain\nnot_a_category\thello\n")
    with pytest.raises(DataError, match="bad.tsv:2"):
        read_tsv(f)


@pytest.mark.slow
def test_classifier_training_is_deterministic_and_learns():
    from irobotics.agents.dialogue_intent.train import fit

    texts, labels = read_tsv("data/dialogue_intent/train.tsv")
    te_x, te_y = read_tsv("data/dialogue_intent/test.tsv")
    a, b = fit(texts, labels, steps=50), fit(texts, labels, steps=50)
    np.testing.assert_array_equal(a.weight, b.weight)
    assert evaluate(a, te_x, te_y)["classifier"] > 0.8


# -- knowledge base ------------------------------------------------------------------------------------------
def test_bm25_matches_the_formula():
    kb = KnowledgeBase([Article("alpha", "robot robot arm"), Article("beta", "robot wheel"), Article("gamma", "cake")])
    docs = [words("alpha") * 3 + words("robot robot arm"), words("beta") * 3 + words("robot wheel"), words("gamma") * 3 + words("cake")]
    avg = sum(map(len, docs)) / 3
    idf = math.log(1 + (3 - 2 + 0.5) / (2 + 0.5))
    expect = [idf * f * 2.5 / (f + 1.5 * (0.25 + 0.75 * len(d) / avg)) if f else 0.0 for d in docs for f in [d.count("robot")]]
    np.testing.assert_allclose(kb.scores("robots"), expect)
    assert [a.title for a, _ in kb.search("robot")] == ["alpha", "beta"]


def test_knowledge_base_search_and_related(kb):
    assert kb.search(["reinforcement", "learning"])[0][0].title == "reinforcement learning"
    assert kb.search("zzzz qqqq") == []
    rel = kb.related("mood")
    assert rel[:3] == ["drive", "emotion", "encouragement"] and all(t.lower() in kb.by_title for t in rel)
    assert kb.related("no such topic") == []


def test_knowledge_base_checksum(tmp_path):
    d = tmp_path / "kb"
    shutil.copytree(ROOT / "data/knowledge_base", d)
    KnowledgeBase.load(d)
    (d / "articles.json").write_text("[]")
    with pytest.raises(DataError, match="does not match its SHA-256"):
        KnowledgeBase.load(d)


# -- QA functions -----------------------------------------------------------------------------------------
FIXED = dt.datetime(2019, 6, 3, 14, 5, tzinfo=dt.timezone.utc)


def qa_answer(kb, text, classifier=None, **ctx):
    return QABot(kb, classifier).answer(text, QAContext(**ctx))


def test_time_answer_and_time_zone(kb):
    q, a = qa_answer(kb, "what time is it?", now=lambda: FIXED)
    assert q.category == "time" and a.text == "It is 2:05 PM on Monday, 3 June 2019."
    _, a = qa_answer(kb, "what time is it in Tokyo?", now=lambda: FIXED)
    assert a.text == "It is 11:05 PM in Tokyo (Asia/Tokyo, UTC+09:00) on Monday, 3 June 2019."


def test_information_retrieval_and_related_topics_follow_the_last_topic(kb):
    bot, ctx = QABot(kb), QAContext()
    _, a = bot.answer("tell me about the battery", ctx)
    assert a.data["topic"] == "battery" and a.text == kb.by_title["battery"].text + " (the robot's knowledge base)"
    _, a = bot.answer("any related topics?", ctx)
    assert a.category == "related_topics" and a.data["topic"] == "battery" and a.data["topics"] == kb.related("battery")
    _, a = bot.answer("what is a flux capacitor", ctx)
    assert a.text.startswith("I don't know about flux capacitor yet.")


@pytest.mark.parametrize("text,function", [("what's the weather in Taipei", "weather"), ("any news today?", "news"),
                                           ("directions to the museum", "map")])
def test_web_functions_answer_offline(kb, monkeypatch, text, function):
    from irobotics.apps import services

    def no_network(url, params=None, timeout=None):
        raise services.ServiceError("no network in the tests")

    monkeypatch.setattr(services, "fetch", no_network)
    q, a = qa_answer(kb, text)
    label = {"map": "map"}.get(function, function)
    assert q.category == function and a.offline and a.text == f"I can't reach the {label} service right now."
    assert "--provider" not in a.text


def test_photo_and_music(kb):
    cam = Camera(None, seed=3)
    _, a = qa_answer(kb, "take a photo", camera=cam)
    assert a.category == "photo" and a.data["image"].startswith("data:image/png;base64,") and "no perception model" in a.text
    _, a = qa_answer(kb, "play a sad song", mood="positive")
    with wave.open(io.BytesIO(a.data["wav"])) as w:
        assert w.getframerate() == speech.RATE and w.getnframes() == 8 * int(speech.RATE * 0.25)
    assert a.data["tune"] == "sad"
    _, a = qa_answer(kb, "play music", mood="negative")
    assert a.data["tune"] == "sad"


def test_classifier_decides_when_no_cue_word_matches(kb, classifier):
    q, _ = qa_answer(kb, "do i need sunglasses tomorrow", classifier)
    assert q.detector == "classifier" and q.category == "weather" and 0 < q.confidence <= 1
    q, _ = qa_answer(kb, "zzz")
    assert q.detector == "default" and q.category == "information_retrieval"


class FixedWeather:
    def answer(self, question, context):
        from irobotics.apps.qa import Answer

        return Answer(f"sunny in {question.analysis.entity('GPE')}", question.category)


def test_providers_are_replaceable(kb):
    bot = QABot(kb, providers={"weather": FixedWeather(), "time": "irobotics.apps.qa:TimeProvider"})
    assert bot.answer("weather in paris")[1].text == "sunny in paris"
    assert isinstance(bot.providers["time"], TimeProvider)
    assert isinstance(build_provider("tests.test_apps:FixedWeather"), FixedWeather)
    with pytest.raises(ConfigError, match="provider: cannot build"):
        QABot(kb, providers={"news": "no.such.module:Thing"})
    with pytest.raises(ConfigError, match="unknown QA function 'horoscope'"):
        QABot(kb, providers={"horoscope": FixedWeather()})


# -- speech -------------------------------------------------------------------------------------------------
def test_melody_scales_and_tonic():
    happy, sad = speech.melody(1, True), speech.melody(1, False)
    assert happy[-1] == 440.0 and sad[-1] == 220.0
    steps = {round(12 * math.log2(f / 440.0)) for f in happy}
    assert steps <= set(speech.MAJOR) and {round(12 * math.log2(f / 220.0)) for f in sad} <= set(speech.MINOR)
    assert speech.tune(5) == speech.tune(5) != speech.tune(6)


@pytest.mark.skipif(shutil.which("espeak-ng") is None, reason="espeak-ng is not installed")
def test_tts_speaks_a_wav():
    wav = speech.synthesize("hello, I am the robot")
    with wave.open(io.BytesIO(wav)) as w:
        assert w.getnframes() / w.getframerate() > 0.5


def test_tts_absent_is_silent(monkeypatch):
    monkeypatch.setattr(speech.shutil, "which", lambda name: None)
    assert not speech.tts_available() and speech.synthesize("hello") is None


# -- the robot's body and camera ----------------------------------------------------------------------------------
def test_chat_turn_satisfies_social_interaction_and_mood_follows_eq4():
    a, b = Body(seed=4), Body(seed=4)
    a.chat_turn(0, False)
    b.step(6)  # standing by, same random stream
    assert a.state.drives[0, 4] < b.state.drives[0, 4] and a.last_action == CHATTING
    c = HomeostaticConfig()
    d = a.state.drives[0].astype(float)
    v0 = float(np.dot(c.mood_weights, d))
    assert a.mood_value() == pytest.approx(v0, abs=1e-5)
    a.chat_turn(1, True)
    d = a.state.drives[0].astype(float)
    assert a.mood_value() == pytest.approx(np.dot(c.mood_weights, d) - c.mood_mu + c.mood_epsilon, abs=1e-5)
    assert a.mood == ("positive" if a.mood_value() <= c.mood_eta else "negative")
    with pytest.raises(ValueError, match="emotion"):
        a.chat_turn(2, False)
    with pytest.raises(ValueError, match="action"):
        a.step(7)


def test_social_observation():
    b = Body(seed=2)
    b.chat_turn(-1, False)
    obs = b.observation(11)
    np.testing.assert_array_equal(obs[:9], b.observation())
    assert obs[9] == 0.0 and obs[10] == float(b.mood == "positive") and obs.dtype == np.float32
    with pytest.raises(ValueError, match="dim"):
        b.observation(10)


def test_describe_graph():
    g = SceneGraph("table", [ObjectGroup("cup", "blue", 1, "small", 1), ObjectGroup("apple", "red", 3, "large", 0)])
    assert describe_graph(g) == "I see a dining table with three red apples and a blue cup."
    assert describe_graph(SceneGraph("street", [])) == "I see a street, but nothing I can name."


def test_camera_frames_are_seeded():
    a, b = Camera(None, seed=9), Camera(None, seed=9)
    np.testing.assert_array_equal(a.frame.image, b.frame.image)
    a.look_elsewhere()
    assert a.frame.index == 1 and not np.array_equal(a.frame.image, b.frame.image)


# -- the robot: dialogue manager --------------------------------------------------------------------------------
def test_chitchat_turn_is_styled_in_the_mood(kb):
    r = Robot(stub_models(kb, sentiment=lambda t: np.array([0.9])), seed=1)
    t = r.say("  nice weather  ", mode="chitchat")
    assert t.raw_reply == "you said nice weather" and t.reply == f"{t.style.capitalize()}: you said nice weather"
    assert t.style == t.mood == r.body.mood and t.emotion == 1 and t.drives == r.body.snapshot()["drives"]
    assert t.category is None and t.to_dict()["mode"] == "chitchat"


def test_a_sad_person_is_cheered_up_whatever_the_mood(kb):
    """Wu et al. III-C: "if the human has negative emotion, the robot can speak in a more positive way"."""
    for p, emotion in ((0.05, -1), (0.5, 0)):
        r = Robot(stub_models(kb, sentiment=lambda t, p=p: np.array([p])), seed=1)
        r.body.state.drives[:] = 0.95  # a needy robot: negative mood
        t = r.say("the sky is grey")
        assert t.mood == "negative" and t.emotion == emotion
        assert t.style == ("positive" if emotion < 0 else "negative") and t.reply.startswith(t.style.capitalize())
    r = Robot(stub_models(kb, sentiment=lambda t: np.array([0.05])), RobotConfig(cheer_up=False), seed=1)
    r.body.state.drives[:] = 0.95
    assert r.say("the sky is grey").style == "negative"


def test_a_rewrite_without_words_is_not_said(kb):
    m = stub_models(kb)
    m.styler = lambda sentences, style: ["!" for _ in sentences]
    t = Robot(m, seed=1).say("hi")
    assert t.reply == "You said hi" and t.style_applied is False
    assert Robot(stub_models(kb), seed=1).say("hi").style_applied is True


def test_praise_and_sentiment_move_the_mood(kb):
    calm = Robot(stub_models(kb, sentiment=lambda t: np.array([0.5])), seed=2)
    praised = Robot(stub_models(kb, sentiment=lambda t: np.array([0.5])), seed=2)
    v_calm = calm.say("the sky is grey").mood_value
    t = praised.say("well done, good robot")
    assert t.encouraged and t.emotion == 0
    assert t.mood_value == pytest.approx(v_calm - HomeostaticConfig().mood_mu, abs=1e-4)


def test_qa_turn_and_bad_input(kb):
    r = Robot(stub_models(kb), seed=0, clock=lambda: FIXED)
    t = r.say("what time is it", mode="qa")
    assert t.category == "time" and t.style is None and t.reply.startswith("It is 2:05 PM")
    for bad, msg in [("", "text: empty"), ("   ", "text: empty"), ("x" * 10_000, "10000 characters"), (3, "expected a string")]:
        with pytest.raises(ConfigError, match=msg):
            r.say(bad)
    with pytest.raises(ConfigError, match="mode: unknown mode 'joke'"):
        r.say("hi", mode="joke")
    assert len(r.history) == 1  # bad input changed nothing
    assert check_text("a\x00b") == "ab"


def test_policy_acts_between_turns_and_asks_its_question(kb):
    r = Robot(stub_models(kb, policy=AlwaysAsk(), vqg=StubVQG()), RobotConfig(steps_per_turn=2), seed=0)
    t = r.say("hello")
    assert t.actions == [] and t.question is None and r.body.steps == 1  # the policy is off: the robot keeps still
    r.set_policy(True)
    t = r.say("hello again")
    assert t.actions == ["asking_question", "asking_question"] and t.question and r.body.steps == 4
    assert r.state()["question"] == t.question
    still = Robot(stub_models(kb), seed=0)
    with pytest.raises(ConfigError, match="no policy checkpoint"):
        still.set_policy(True)


def test_sessions_are_separate(kb):
    m = stub_models(kb)
    a, b = Robot(m, seed=5), Robot(m, seed=5)
    before = b.state()
    for _ in range(3):
        a.say("hi")
    assert b.state() == before and len(a.history) == 3 and not b.history


def test_pretty_writes_model_tokens_as_a_person_would():
    from irobotics.apps.robot import pretty

    assert pretty("i do n't know , i 'm a robot .") == "I don't know, I'm a robot."
    assert pretty("hello ! how are you ?") == "Hello! How are you?"
    assert pretty("Robots rule.") == "Robots rule."


def test_robot_config_validation():
    from irobotics.apps.robot import robot_config

    with pytest.raises(ConfigError, match="robot.steps_per_turn"):
        RobotConfig(steps_per_turn=-1)
    with pytest.raises(ConfigError, match="robot.providers.horoscope"):
        RobotConfig(providers={"horoscope": "x:y"})
    with pytest.raises(ConfigError, match=r"unknown option\(s\) \['colour'\]"):
        robot_config({"colour": "red"})


def test_photo_description_comes_from_the_vqg_perception():
    """Against the generated scenes' ground truth: the scene type always, most object categories."""
    from irobotics.datasets.scenes import SCENE_NAMES, plural

    vqg = irobotics.load_checkpoint(ROOT / "checkpoints/vqg")
    cam = Camera(vqg, seed=11)
    named, total = 0, 0
    for _ in range(20):
        text, truth = cam.describe(), cam.frame.graph
        assert text.startswith(f"I see a {SCENE_NAMES[truth.scene]}"), (text, truth)
        for g in truth.groups:
            total += 1
            named += f" {g.category}" in text or f" {plural(g.category)}" in text
        cam.look_elsewhere()
    assert named / total >= 0.8
    q = cam.question()
    assert q.endswith("?") and cam.question() != q  # the next ask of the same frame asks something else


@pytest.mark.slow
def test_robot_with_the_published_models():
    """Robot.create loads the published checkpoints; a chit-chat turn is the talk's reply (memory, persona, ranker)
    with the mood's style added by edits that keep every word of it; the policy's actions are the DDQN's greedy
    actions."""
    import torch

    torch.set_num_threads(1)
    r = Robot.create(RobotConfig(steps_per_turn=4), seed=3)
    m = r.models
    assert m.talk is not None and m.policy is not None and m.vqg is not None and m.classifier is not None
    t = r.say("i love talking to you, you are a great robot", mode="chitchat")
    assert t.encouraged and t.emotion == 1 and t.source in {"persona", "ranker", "memory", "reflection", "opinion", "fallback"}
    assert t.style in {"positive", "negative"} and t.raw_reply and t.reply
    heard = iter(w.strip(".,!?:)(").lower() for w in t.reply.split())
    assert all(any(w == h for h in heard) for w in (x.strip(".,!?").lower() for x in t.raw_reply.split()) if w)
    assert r.say("my name is zanele", mode="chitchat").reply and "Zanele" in r.say("what is my name?", mode="chitchat").reply
    r.set_policy(True)
    twin = Body(m.env_config, seed=3)
    twin.chat_turn(t.emotion, True)
    t2 = r.say("what is a robot?", mode="qa")
    expect = []
    for _ in range(4):
        a = int(m.policy.act(twin.observation(11)))
        expect.append(a)
        twin.step(a)
    from irobotics.envs.homeostatic.config import ACTIONS

    assert t2.actions == [ACTIONS[a] for a in expect] and t2.category == "information_retrieval"


@pytest.mark.parametrize("text,praise", [("i love talking to you", True), ("you are a great robot", True), ("good job!", True),
                                         ("thank you", True), ("you are late", False), ("the job is good", False)])
def test_praise_words(text, praise):
    from irobotics.apps.robot import PRAISE

    assert bool(PRAISE.search(text)) is praise


def test_fallback_chitchat_is_the_retrieval_baseline_over_the_corpus(tmp_path):
    from irobotics.apps.fallback import NAME, fallback_chitchat
    from irobotics.datasets.dialogue import read_pairs, tokenize

    bot = fallback_chitchat()
    p = next(p for p in read_pairs() if p.prompt.lower().startswith("what is thermodynamics"))
    assert bot.reply([p.prompt]) == [" ".join(tokenize(p.reply))]
    m = Models.load(RobotConfig(chitchat=str(tmp_path / "none"), ranker=None, emotion=None, style_transfer=None, policy=None, vqg=None, intent=None))
    assert m.chitchat_name == NAME and m.styler is None and m.policy is None
    t = Robot(m, seed=0).say(p.prompt)
    assert t.raw_reply == bot.reply([p.prompt])[0] and t.style_applied is True


def test_any_text_gets_an_answer(kb, classifier):
    """Random unicode (emoji, other scripts, control characters, markup) never breaks a turn in either mode."""
    rng = np.random.default_rng(0)
    alphabet = list("abc XYZ 123 ?!.,'\"<>/&;:-_()[]{}\t\n") + ["é", "ß", "日本", "語", "🤖", "\u202e", "\x01", "ﬁ", "\u0301"]
    r = Robot(stub_models(kb, classifier), seed=0)
    for i in range(200):
        text = "".join(rng.choice(alphabet, size=int(rng.integers(1, 60))))
        if not text.replace("\x00", "").strip():
            continue
        t = r.say(text, mode="qa" if i % 2 else "chitchat")
        assert isinstance(t.reply, str) and t.reply and (t.category in FUNCTIONS_ALL if t.mode == "qa" else t.category is None)


def test_qa_bot_detects_categories_as_evaluated(kb, classifier):
    """The QA bot's own path (cue words, then the classifier) gives the published combined test accuracy."""
    texts, labels = read_tsv("data/dialogue_intent/test.tsv")
    bot = QABot(kb, classifier)
    acc = np.mean([bot.question(t).category == y for t, y in zip(texts, labels)])
    meta = json.loads((ROOT / "checkpoints/dialogue_intent/meta.json").read_text())
    assert acc == pytest.approx(meta["metrics"]["test"]["combined"]) and acc >= 0.9
