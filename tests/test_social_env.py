"""irobotics/SocialRobot-v0: equal to Homeostatic-v0 where the models change nothing, the models called with the right
inputs, seeding, batching, env checkers, the user's answers, the mood's style, the cache and the storyboard."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from irobotics.datasets.scenes import ObjectGroup, SceneGraph, render
from irobotics.envs.homeostatic.env import HomeostaticEnv
from irobotics.envs.social.config import SocialRobotConfig
from irobotics.envs.social.env import SocialRobotEnv, SocialRobotVectorEnv, scene_graph
from irobotics.envs.social.models import ModelCache, SocialModels, draw_seed
from irobotics.envs.social.rollout import social_rollout
from irobotics.envs.social.speech import intended_style, style_reply
from irobotics.envs.social.storyboard import write_storyboard
from irobotics.envs.social.user import answer
from irobotics.errors import ConfigError, DataError

UTTS = ["hello", "how are you ?", "what is your name ?"]


class StubVQG:
    def __init__(self, questions):
        self.questions, self.calls = list(questions), []

    def generate(self, image, n=10, seed=None):
        self.calls.append((image.copy(), n, seed))
        return list(self.questions)


class StubChat:
    def __init__(self):
        self.calls = []

    def reply(self, utts):
        self.calls.append(list(utts))
        return [f"reply to {u}" for u in utts]


class StubTranslator:
    def __init__(self):
        self.calls = []

    def transfer(self, sents, style):
        self.calls.append((list(sents), style))
        return [f"{s} ({style})" for s in sents]


class StubJudge:
    def __init__(self, flip=False):
        self.calls, self.flip = [], flip

    def style_of(self, sents):
        self.calls.append(list(sents))
        out = ["positive" if s.endswith("(positive))") or s.endswith("(positive)") else "negative" for s in sents]
        return [("negative" if o == "positive" else "positive") for o in out] if self.flip else out


def stub_models(questions=("what kind of place is this?",), cfg=None):
    cfg = cfg or SocialRobotConfig()
    return SocialModels(StubVQG(questions), StubChat(), StubTranslator(), StubJudge(), cfg.vqg_samples, cfg.question_draws)


def neutral_config(**kw) -> SocialRobotConfig:
    """Chat feedback that ignores the style and equals Homeostatic-v0's; no emotion response."""
    base = SocialRobotConfig(cache=None, n_scenes=4, episode_steps=300)
    p, n = base.user_positive[5], base.user_negative[5]
    return replace(base, chat_positive_if_positive=p, chat_negative_if_positive=n, chat_positive_if_negative=p, chat_negative_if_negative=n,
                   cheer_up_prob=0.0, hurt_prob=0.0, **kw)


def homeostatic_fields(cfg: SocialRobotConfig) -> dict:
    from dataclasses import fields

    from irobotics.envs.homeostatic.config import HomeostaticConfig

    return {f.name: getattr(cfg, f.name) for f in fields(HomeostaticConfig) if f.name != "name"}


def test_equals_homeostatic_when_ask_and_chat_change_nothing():
    cfg = neutral_config()
    soc = SocialRobotEnv(cfg, models=stub_models(), utterances=UTTS)
    hom = HomeostaticEnv(homeostatic_fields(cfg))
    o1, _ = soc.reset(seed=5)
    o2, _ = hom.reset(seed=5)
    assert np.array_equal(o1[:9], o2)
    rng = np.random.default_rng(0)
    for t in range(cfg.episode_steps):
        a = int(rng.integers(7))
        s1, s2 = soc.step(a), hom.step(a)
        assert np.array_equal(s1[0][:9], s2[0]), t
        assert s1[1] == s2[1] and s1[3] == s2[3], t
        assert np.array_equal(s1[4]["drives"], s2[4]["drives"]) and s1[4]["mood_value"] == s2[4]["mood_value"]


def test_irrelevant_questions_leave_curiosity_unsatisfied():
    """Always-irrelevant questions: exactly Homeostatic-v0 whose asking does not satisfy NCur (and earns the
    irrelevant question's feedback)."""
    cfg = neutral_config()
    soc = SocialRobotEnv(cfg, models=stub_models(["is there a unicorn on the moon?"]), utterances=UTTS)
    h = homeostatic_fields(cfg)
    h["satisfy"] = list(h["satisfy"][:5]) + [0.0]
    h["user_positive"] = list(h["user_positive"][:4]) + [0.0] + list(h["user_positive"][5:])
    h["user_negative"] = list(h["user_negative"][:4]) + [cfg.irrelevant_negative] + list(h["user_negative"][5:])
    hom = HomeostaticEnv(h)
    soc.reset(seed=9)
    hom.reset(seed=9)
    rng = np.random.default_rng(1)
    n_ask = 0
    for t in range(cfg.episode_steps):
        a = int(rng.choice([0, 1, 4, 4, 4, 5, 6]))
        s1, s2 = soc.step(a), hom.step(a)
        assert np.array_equal(s1[0][:9], s2[0]), t
        assert s1[1] == pytest.approx(s2[1], abs=1e-12), t
        if a == 4:
            n_ask += 1
            assert s1[4]["answer"] is None and not s1[4]["question_relevant"]
    assert n_ask > 50
    # and a relevant question does satisfy it: the same seed and actions with relevant questions end lower in NCur
    rel = SocialRobotEnv(cfg, models=stub_models(), utterances=UTTS)
    irr = SocialRobotEnv(cfg, models=stub_models(["is there a unicorn on the moon?"]), utterances=UTTS)
    rel.reset(seed=2)
    irr.reset(seed=2)
    for _ in range(30):
        i1, i2 = rel.step(4)[4], irr.step(4)[4]
    assert i1["drives"][5] < i2["drives"][5]


def test_models_are_called_with_the_right_inputs():
    cfg = replace(SocialRobotConfig(cache=None, n_scenes=3, episode_steps=200))
    models = stub_models(["how many cats are there?", "what kind of place is this?"], cfg)
    env = SocialRobotEnv(cfg, models=models, utterances=UTTS)
    env.reset(seed=4)
    for t in range(200):
        a = 4 if t % 2 == 0 else 5
        v_before = env.core.mood_value()[0]
        e_before = float(env.core.state.emotion[0])
        scene = int(env.core.scene_seeds[env.core.scene[0]])
        n_vqg, n_chat = len(models.vqg.calls), len(models.chitchat.calls)
        obs, r, term, trunc, info = env.step(a)
        if a == 4:
            image, n, seed = models.vqg.calls[n_vqg]
            assert np.array_equal(image, render(scene_graph(scene))) and n == cfg.vqg_samples
            assert seed == draw_seed(scene, info["draw"], cfg.question_draws) and info["scene_seed"] == scene
            assert info["question"] in models.vqg.questions
        else:
            assert models.chitchat.calls[n_chat] == [info["utterance"]] and info["utterance"] in UTTS
            want = intended_style(v_before, e_before, cfg.mood_eta, cfg.cheer_up)
            assert models.translator.calls[n_chat] == ([f"reply to {info['utterance']}"], want)
            assert models.judge.calls[n_chat] == [info["reply"]]
            assert info["reply_style"] == want and info["raw_reply"] == f"reply to {info['utterance']}"
            assert info["reply"] == f"reply to {info['utterance']} ({want})"
        assert info["mood"] in ("positive", "negative")
    # the robot does not repeat a question about a scene while it has others
    assert len(models.vqg.calls) == 100


def test_reply_style_drives_feedback_and_emotion():
    """In a positive mood (eta above every reachable v), a translator whose output the judge reads in the opposite
    (negative) style earns worse feedback than one whose output reads as intended."""
    cfg = SocialRobotConfig(cache=None, n_scenes=2, episode_steps=1000, human_leave=0.0, human_arrive=1.0, mood_eta=1.09)
    good = SocialModels(StubVQG(["what kind of place is this?"]), StubChat(), StubTranslator(), StubJudge(), 10, 16)
    bad = SocialModels(StubVQG(["what kind of place is this?"]), StubChat(), StubTranslator(), StubJudge(flip=True), 10, 16)
    totals = []
    for m in (good, bad):
        env = SocialRobotEnv(cfg, models=m, utterances=UTTS)
        env.reset(seed=0)
        totals.append(sum(env.step(5)[4]["reward_external"] for _ in range(1000)))
    assert totals[0] > totals[1] + 50


def test_seeding_and_batching():
    cfg = neutral_config()
    a = SocialRobotEnv(cfg, models=stub_models(), utterances=UTTS)
    b = SocialRobotEnv(cfg, models=stub_models(), utterances=UTTS)
    vec = SocialRobotVectorEnv(3, cfg, models=stub_models(), utterances=UTTS)
    a.reset(seed=7)
    b.reset(seed=7)
    vobs, _ = vec.reset(seed=[7, 8, 9])
    single = [SocialRobotEnv(cfg, models=stub_models(), utterances=UTTS) for _ in range(3)]
    sobs = [e.reset(seed=s)[0] for e, s in zip(single, (7, 8, 9))]
    assert np.array_equal(vobs, np.stack(sobs))
    rng = np.random.default_rng(3)
    for _ in range(150):
        acts = rng.integers(7, size=3)
        ra, rb = a.step(int(acts[0])), b.step(int(acts[0]))
        assert np.array_equal(ra[0], rb[0]) and ra[1] == rb[1] and ra[4].get("utterance") == rb[4].get("utterance")
        vo, vr, _, _, vinfo = vec.step(acts)
        so = [e.step(int(x)) for e, x in zip(single, acts)]
        assert np.array_equal(vo, np.stack([s[0] for s in so])) and np.array_equal(vr, [s[1] for s in so])
        for i, s in enumerate(so):
            if "question" in s[4]:
                assert vinfo["_question"][i] and vinfo["question"][i] == s[4]["question"]
    c, d = SocialRobotEnv(cfg, models=stub_models(), utterances=UTTS), SocialRobotEnv(cfg, models=stub_models(), utterances=UTTS)
    c.reset(seed=1)
    d.reset(seed=2)
    assert any(not np.array_equal(c.step(5)[0], d.step(5)[0]) for _ in range(50))


def test_env_checkers():
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    cfg = neutral_config()
    check_env(SocialRobotEnv(cfg, models=stub_models(), utterances=UTTS), skip_render_check=True)
    sb3_check_env(SocialRobotEnv(cfg, models=stub_models(), utterances=UTTS))
    env = SocialRobotEnv(cfg, models=stub_models(), utterances=UTTS, render_mode="rgb_array")
    env.reset(seed=0)
    img = env.render()
    scene = render(scene_graph(int(env.core.scene_seeds[env.core.scene[0]])))
    k = img.shape[0] // scene.shape[0]
    assert img.dtype == np.uint8 and img.shape[0] == 240 and img.shape[1] > k * scene.shape[1]
    assert np.array_equal(img[: k * scene.shape[0]: k, : k * scene.shape[1]: k], scene)  # the camera's scene, then the drive bars


def test_bad_input_is_named():
    cfg = neutral_config(episode_steps=2)
    env = SocialRobotEnv(cfg, models=stub_models(), utterances=UTTS)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.step(7)
    env.step(0)
    env.step(0)
    with pytest.raises(RuntimeError, match="after the episode ended"):
        env.step(0)
    with pytest.raises(ConfigError, match="env.n_scenes"):
        SocialRobotConfig(n_scenes=0)
    with pytest.raises(ConfigError, match="env.utterance_split"):
        SocialRobotConfig(utterance_split="valid")
    with pytest.raises(ConfigError, match="env.chat_positive_if_positive"):
        SocialRobotConfig(chat_positive_if_positive=0.8, chat_negative_if_positive=0.5)
    with pytest.raises(TypeError, match="unknown social robot env option"):
        SocialRobotEnv({"n_scene": 3}, models=stub_models(), utterances=UTTS)
    with pytest.raises(ValueError, match="render_mode"):
        SocialRobotEnv(cfg, models=stub_models(), utterances=UTTS, render_mode="human")


def test_user_answers_from_the_scene_graph():
    g = SceneGraph("room", [ObjectGroup("cat", "black", 3, "small", 0), ObjectGroup("sofa", "red", 1, "large", 1),
                            ObjectGroup("lamp", "white", 2, "small", 2)])
    assert answer("how many cats are there?", g) == "three"
    assert answer("What color is the sofa ?", g) == "red"
    assert answer("is there a cat in the picture?", g) == "yes"
    assert answer("is there a bus in the picture?", g) is None  # about something not in the scene
    assert answer("is there a red sofa?", g) == "yes" and answer("is there a blue sofa?", g) == "no, it is red"
    assert answer("is the cat to the left of the sofa?", g) == "yes" and answer("is the lamp left of the cat?", g) == "no"
    assert answer("what is next to the sofa?", g) == "three cats and two lamps"
    assert answer("why are there so many cats?", g) is not None and answer("why are there so many lamps?", g) is None
    assert answer("what is on the table?", g) is None
    assert answer("where are the cats?", g) == "they are on the left"
    assert answer("what kind of place is this?", g) == "a living room"
    assert answer("is this a street?", g) == "no, it is a living room"
    assert answer("colorless green ideas?", g) is None and answer("", g) is None


def test_intended_style_and_style_reply():
    assert intended_style(0.2) == "positive" and intended_style(0.44) == "positive" and intended_style(0.45) == "negative"
    assert intended_style(0.8, user_emotion=-1) == "positive"  # cheer up a user in a negative emotion
    assert intended_style(0.8, user_emotion=-1, cheer_up=False) == "negative"
    assert intended_style("negative", user_emotion=1) == "negative"
    with pytest.raises(ConfigError, match="mood"):
        intended_style("happy")
    with pytest.raises(ConfigError, match="mood"):
        intended_style(float("nan"))
    tr = StubTranslator()
    assert style_reply(tr, "i am fine .", 0.9) == ("i am fine . (negative)", "negative")
    assert style_reply(tr, "i am fine .", 0.9, user_emotion=-1) == ("i am fine . (positive)", "positive")
    with pytest.raises(TypeError, match="reply"):
        style_reply(tr, ["x"], 0.1)


def test_cache_equals_live_and_round_trips(tmp_path):
    cfg = neutral_config(n_scenes=3)
    models = stub_models(["how many cats are there?", "what kind of place is this?", "what is on the table?"], cfg)
    scenes = {int(s): [models.vqg.generate(render(scene_graph(int(s))), n=cfg.vqg_samples, seed=draw_seed(int(s), j, cfg.question_draws))
                       for j in range(cfg.question_draws)] for s in range(cfg.scene_seed, cfg.scene_seed + cfg.n_scenes)}
    utts = {}
    for u in UTTS:
        raw = models.chitchat.reply([u])[0]
        st = {s: models.translator.transfer([raw], s)[0] for s in ("positive", "negative")}
        utts[u] = {"raw": raw, "styled": st, "judged": {s: models.judge.style_of([st[s]])[0] for s in st}}
    cache = ModelCache.load(ModelCache(scenes, utts, {"note": "test"}).save(tmp_path / "c.json"))
    live = SocialRobotEnv(cfg, models=models, utterances=UTTS)
    fast = SocialRobotEnv(cfg, cache=cache, utterances=UTTS)
    live.reset(seed=3)
    fast.reset(seed=3)
    rng = np.random.default_rng(5)
    for _ in range(300):
        a = int(rng.integers(7))
        x, y = live.step(a), fast.step(a)
        assert np.array_equal(x[0], y[0]) and x[1] == y[1]
        assert {k: x[4].get(k) for k in ("question", "answer", "reply")} == {k: y[4].get(k) for k in ("question", "answer", "reply")}
    with pytest.raises(DataError, match="scene seed"):
        SocialRobotEnv(replace(cfg, n_scenes=4), cache=cache, utterances=UTTS)
    with pytest.raises(DataError, match="utterance"):
        SocialRobotEnv(cfg, cache=cache, utterances=UTTS + ["never cached"])
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(DataError, match="not valid JSON"):
        ModelCache.load(tmp_path / "bad.json")
    with pytest.raises(DataError, match="not found"):
        ModelCache.load(tmp_path / "missing.json")


def test_storyboard_is_written(tmp_path):
    cfg = neutral_config(episode_steps=120)
    res = social_rollout(lambda o: np.where(np.arange(len(o)) % 2 == 0, 4, 5) if o.ndim == 2 else 4, cfg, [11, 12],
                         models=stub_models(["how many cats are there?", "what kind of place is this?"], cfg), utterances=UTTS)
    assert res["asks"] and res["chats"]
    path = write_storyboard(tmp_path / "sb", res["trace"], eta=cfg.mood_eta)
    page = path.read_text()
    assert "what kind of place is this?" in page or "how many cats are there?" in page
    assert (tmp_path / "sb" / "drives_mood.png").stat().st_size > 1000
    assert list((tmp_path / "sb").glob("scene_*.png"))


def test_make_vec_builds_the_batched_env():
    import gymnasium

    import irobotics.envs  # noqa: F401

    vec = gymnasium.make_vec("irobotics/SocialRobot-v0", num_envs=3, vectorization_mode="vector_entry_point", max_episode_steps=50,
                             models=stub_models(), utterances=UTTS, render_mode="rgb_array")
    obs, info = vec.reset(seed=0)
    assert obs.shape == (3, 11) and info["_mood"].all()
    truncated = False
    for _ in range(50):
        obs, r, term, truncated, info = vec.step(np.full(3, 4))
    assert truncated.all() and info["_question"].all()  # the registration's 50 steps end the episodes
    assert vec.render().shape == (3, 64, 64, 3)
