"""VQG model: Gumbel-softmax statistics, shapes, exact resume, checkpoint round trip, determinism, bad input,
the published checkpoint, the CLI end to end on a tiny config."""

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import torch

import irobotics
from irobotics.agents.common.gumbel import gumbel_softmax
from irobotics.agents.vqg.config import VQGConfig
from irobotics.agents.vqg.generator import EMPTY_IMAGE_QUESTIONS, QuestionGenerator
from irobotics.agents.vqg.model import LATENT_NOISE_CLAMP, RelatednessD, Vocab, kl_uniform, prior_sample, sequence_discriminator
from irobotics.agents.vqg.train import Trainer, encode_questions
from irobotics.datasets.questions import vocabulary
from irobotics.datasets.vqg_splits import make_split
from irobotics.errors import ConfigError

ROOT = Path(__file__).resolve().parent.parent
SMALL = dict(enc_blocks=[[8], [8], [16], [16]], fc1=32, feature=32, embed=16, hidden=32, d_filters=8, d_hidden=16,
             latent_vars=2, latent_classes=5, steps=8, batch=8, adv_start=0.25, pretrain_epochs=1, pretrain_batch=16)


def small_model(**kw) -> QuestionGenerator:
    torch.manual_seed(0)
    return QuestionGenerator(VQGConfig(**{**SMALL, **kw}), vocabulary(), 64)


def test_gumbel_softmax_matches_the_categorical_distribution():
    torch.manual_seed(0)
    probs = torch.tensor([0.5, 0.3, 0.15, 0.05])
    logits = probs.log().expand(40000, 4)
    y = gumbel_softmax(logits, tau=1.0, hard=True, clamp=LATENT_NOISE_CLAMP)
    assert torch.all(y.sum(-1) == 1) and set(y.unique().tolist()) <= {0.0, 1.0}
    freq = y.mean(0)
    assert torch.allclose(freq, probs, atol=0.01)  # argmax(logits + Gumbel) ~ Categorical(probs)
    soft = gumbel_softmax(logits[:1000], tau=0.5)
    assert torch.allclose(soft.sum(-1), torch.ones(1000), atol=1e-5) and soft.min() >= 0
    # lower temperature -> closer to one-hot
    assert gumbel_softmax(logits[:2000], 0.1).amax(-1).mean() > gumbel_softmax(logits[:2000], 2.0).amax(-1).mean()
    # straight-through: the hard sample passes the relaxed gradient
    lg = torch.zeros(3, 4, requires_grad=True)
    (gumbel_softmax(lg, 1.0, hard=True) * torch.arange(4.0)).sum().backward()
    assert lg.grad is not None and lg.grad.abs().sum() > 0


def test_kl_and_prior():
    assert float(kl_uniform(torch.zeros(5, 3, 10))) == pytest.approx(0.0, abs=1e-6)
    peaked = torch.full((1, 2, 10), -1e4)
    peaked[..., 0] = 0
    assert float(kl_uniform(peaked)) == pytest.approx(2 * math.log(10), rel=1e-4)
    z = prior_sample(3000, 2, 5, torch.Generator().manual_seed(0))
    assert z.shape == (3000, 10) and torch.all(z.view(3000, 2, 5).sum(-1) == 1)
    assert torch.allclose(z.view(3000, 2, 5).mean(0), torch.full((2, 5), 0.2), atol=0.03)


def test_shapes_through_the_model():
    m = small_model()
    B, T, V = 4, m.cfg.max_len, len(m.vocab)
    img = make_split(B, 0)["images"]
    fc1 = m.encoder.fc1_features(torch.from_numpy(img))
    feat = m.encoder.project(fc1)
    assert fc1.shape == (B, 32) and feat.shape == (B, 32)
    tok = torch.randint(4, V, (B, T))
    q = m.ez(tok, torch.full((B,), T), feat)
    assert q.shape == (B, 2, 5)
    z = gumbel_softmax(q, 1.0, hard=True).flatten(1)
    logits, hs = m.gen.teacher_forced(tok, z, feat)
    assert logits.shape == (B, T, V) and hs.shape == (B, T, 32)
    lg, p, h = m.gen.free_running(z, feat, T, m.vocab.bos, 0.5)
    assert lg.shape == (B, T, V) and torch.allclose(p.sum(-1), torch.ones(B, T), atol=1e-5) and h.shape == (B, T, 32)
    assert sequence_discriminator(32, 8).logit(hs).shape == (B,)
    d2 = RelatednessD(V, 16, 8, 16, 32)
    assert d2(tok, torch.ones(B, T), fc1).shape == (B,) and d2(p, torch.ones(B, T), fc1).shape == (B,)
    ids, score = m.gen.decode(z, feat, T, m.vocab.bos, m.vocab.eos)
    assert ids.shape[0] == B and ids.shape[1] <= T and score.shape == (B,) and torch.all(score <= 0)


def test_canonical_ez_input_ignores_phrasing_and_number():
    from irobotics.datasets.questions import Frame

    v = Vocab(vocabulary())
    f = Frame("where", "person")
    qs = [["where are the people in the picture?", "where is the person?"]]
    _, toks, _, etoks, elens = encode_questions(v, qs, 12, frames=[[f, f]])
    assert not torch.equal(toks[0], toks[1]) and torch.equal(etoks[0], etoks[1])
    assert v.decode(etoks[0]) == "where is the person?" and int(elens[0]) == 6  # 4 words, ?, end
    fc = Frame("exist_colour", "car", "red")
    _, _, _, ec, _ = encode_questions(v, [["is there a red car?"]], 12, frames=[[fc]])
    assert v.decode(ec[0]) == "is there a color car?"  # the colour is the image's business, not z's
    _, toks2, _, etoks2, _ = encode_questions(v, qs, 12)
    assert torch.equal(toks2, etoks2)


def test_vocab_round_trip():
    v = Vocab(vocabulary())
    ids = v.encode("how many cups are there ?".split(), 12)
    assert len(ids) == 12 and ids[6] == v.eos and v.decode(ids) == "how many cups are there?"


def _trainer_and_data():
    m = small_model()
    tr = Trainer(m, seed=3)
    d = make_split(24, 1)
    fc1 = m.encoder.fc1_features(torch.from_numpy(d["images"])).detach()
    img, toks, lens, _, _ = encode_questions(m.vocab, d["questions"], m.cfg.max_len)
    return tr, fc1, img, toks, lens


def test_training_step_runs_all_losses_and_resume_is_exact():
    torch.manual_seed(0)
    tr, fc1, img, toks, lens = _trainer_and_data()
    tr.step = 4  # past adv_start * steps: D1 and D2 take part
    logs = tr.train_step(fc1[img[:8]], toks[:8], lens[:8], fc1[:8])
    assert {"rec", "kl", "d1_acc", "d2_acc", "d_loss"} <= set(logs)
    # resume: state after 2 steps, then 3 more steps, equals the uninterrupted run
    torch.manual_seed(1)
    a, fc1, img, toks, lens = _trainer_and_data()
    for _ in range(2):
        pi, other = a.batch(len(toks), len(fc1))
        a.train_step(fc1[img[pi]], toks[pi], lens[pi], fc1[other])
        a.step += 1
    st = copy.deepcopy(a.state())  # state() holds live tensors; save_train_state writes them at once
    for _ in range(3):
        pi, other = a.batch(len(toks), len(fc1))
        a.train_step(fc1[img[pi]], toks[pi], lens[pi], fc1[other])
        a.step += 1
    b, *_ = _trainer_and_data()
    b.load(st)
    for _ in range(3):
        pi, other = b.batch(len(toks), len(fc1))
        b.train_step(fc1[img[pi]], toks[pi], lens[pi], fc1[other])
        b.step += 1
    for (ka, va), (kb, vb) in zip(a.model.tensors().items(), b.model.tensors().items()):
        assert ka == kb and torch.equal(va, vb), ka


class _Killed(Exception):
    pass


def test_both_phases_resume_exactly_from_a_saved_state():
    """Pretraining and VQG training through their loops, killed after a saved state and resumed from it in a
    fresh trainer, end with the weights of an uninterrupted run (same batches, same noise)."""

    def run(kill_at=None, state=None):
        torch.manual_seed(0)
        m = small_model(steps=6, pretrain_epochs=3)
        tr = Trainer(m, seed=3)
        tr.save_every = 2
        if state is not None:
            tr.load(state)
        d = make_split(24, 1)
        saved = []

        def save():
            saved.append(copy.deepcopy(tr.state()))
            if kill_at is not None and len(saved) == kill_at:
                raise _Killed

        try:
            tr.pretrain(d["images"], d["graphs"], save, progress=False)
            with torch.no_grad():
                fc1 = m.encoder.fc1_features(torch.from_numpy(d["images"]))
            img, toks, lens, _, _ = encode_questions(m.vocab, d["questions"], m.cfg.max_len)
            tr.train_vqg(fc1, img, toks, lens, save, progress=False)
        except _Killed:
            pass
        return tr, saved

    whole, saves = run()
    assert [(s["pre_step"], s["step"]) for s in saves] == [(2, 0), (4, 0), (5, 0), (5, 2), (5, 4), (5, 6)]
    for kill_at in (2, 4):  # inside pretraining, inside VQG training
        _, saved = run(kill_at=kill_at)
        again, _ = run(state=saved[-1])
        for (k, a), b in zip(whole.model.tensors().items(), again.model.tensors().values()):
            assert torch.equal(a, b), (kill_at, k)


def test_checkpoint_round_trip_and_determinism(tmp_path):
    m = small_model()
    img = make_split(1, 2)["images"][0]
    m.save(tmp_path / "ck", experiment="test", step=0)
    m2 = irobotics.load_checkpoint(tmp_path / "ck")
    assert isinstance(m2, QuestionGenerator)
    for k, v in m.tensors().items():
        assert torch.equal(v, m2.tensors()[k])
    a, b = m.generate(img, 30, seed=5), m2.generate(img, 30, seed=5)
    assert a == b and m.generate(img, 30, seed=5) == a
    assert len(a) == len(set(a)) and 1 <= len(a) <= 30
    assert m.generate_batch(img[None], 30, seed=5)[0] == a
    # the no-latent captioner samples tokens and is just as reproducible
    c = small_model(latent=False, use_d1=False, use_d2=False, decode="sample")
    assert c.generate(img, 20, seed=1) == c.generate(img, 20, seed=1)


def test_checkpoint_config_may_hold_retired_fields(monkeypatch):
    from irobotics.agents.vqg import generator

    values = {**SMALL, "state_every_s": 180.0, "retired_knob": 1}
    monkeypatch.setattr(generator, "RETIRED_FIELDS", ("state_every_s", "retired_knob"))
    cfg = generator.agent_config(values)
    assert cfg.hidden == SMALL["hidden"] and not hasattr(cfg, "retired_knob")
    with pytest.raises(TypeError, match="unknown_knob"):
        generator.agent_config({**SMALL, "unknown_knob": 1})


def test_confidence_filter_keeps_a_subset():
    m = small_model()
    img = make_split(1, 2)["images"][0]
    all_q = m.generate(img, 40, seed=2)
    m.cfg.min_logprob = -0.01  # an untrained G is never this sure: only the best question survives
    few = m.generate(img, 40, seed=2)
    assert 1 <= len(few) < len(all_q) and set(few) <= set(all_q)


def test_perception_check_keeps_true_questions_one_per_meaning():
    from irobotics.agents.vqg.verify import FALLBACK_QUESTION, verify_questions
    from irobotics.datasets.scenes import ObjectGroup, SceneGraph

    g = SceneGraph("table", [ObjectGroup("cup", "red", 1, "small", 0), ObjectGroup("apple", "green", 3, "small", 1)])
    qs = ["how many cups are there?", "how many cups can you see?",  # one meaning, two phrasings
          "is there a pizza in the picture?",  # pizza not seen
          "why are there so many apples?",  # 3 apples: true
          "why are there so many cups?",  # 1 cup: false
          "is the cup to the left of the apples?",  # slot 0 < 1: true
          "cup cup cup ?",  # does not parse
          "is there a red cup?", "is there a green cup?"]
    assert verify_questions(qs, g) == ["how many cups are there?", "why are there so many apples?",
                                       "is the cup to the left of the apples?", "is there a red cup?"]
    assert verify_questions(["is there a pizza in the picture?"], g) == [FALLBACK_QUESTION]


def test_perceived_graph_reads_the_attribute_predictions():
    from irobotics.agents.vqg.attributes import attribute_head
    from irobotics.agents.vqg.verify import perceived_graphs
    from irobotics.datasets.scenes import ALL_CATEGORIES, COLOUR_NAMES, SCENES

    head = attribute_head(VQGConfig(**SMALL))
    with torch.no_grad():  # a head that ignores its input: scene "room", a blue cat (2 of them) in slot 1
        head.out.weight.zero_()
        b = torch.full_like(head.out.bias, -5.0)
        n_s, n_c, n_col, n_cnt, n_slot = head.sizes[0], head.dims[0], head.dims[1], head.dims[2], head.dims[3]
        cat = ALL_CATEGORIES.index("cat")
        b[SCENES.index("room")] = 5
        b[n_s + cat] = 5
        off = n_s + n_c
        b[off + cat * n_col + COLOUR_NAMES.index("blue")] = 5
        off += n_c * n_col
        b[off + cat * n_cnt + 1] = 5
        off += n_c * n_cnt
        b[off + cat * n_slot + 1] = 5
        head.out.bias.copy_(b)
    (g,) = perceived_graphs(head, torch.zeros(1, 32))
    assert g.scene == "room" and [(x.category, x.colour, x.count, x.slot) for x in g.groups] == [("cat", "blue", 2, 1)]


def test_checkpoint_with_attribute_head_round_trips(tmp_path):
    from irobotics.agents.vqg.attributes import attribute_head

    m = small_model()
    m.head = attribute_head(m.cfg)
    m.cfg.verify = True
    img = make_split(1, 2)["images"][0]
    m.save(tmp_path / "ck", experiment="test", step=0)
    m2 = irobotics.load_checkpoint(tmp_path / "ck")
    assert m2.head is not None and m2.cfg.verify and m2.generate(img, 30, seed=5) == m.generate(img, 30, seed=5)
    m2.head = None
    with pytest.raises(RuntimeError, match="attribute head"):
        m2.generate(img, 5)


def test_bad_input_is_rejected_with_a_named_argument():
    m = small_model()
    img = make_split(1, 2)["images"][0]
    with pytest.raises(ValueError, match="image: dtype must be uint8"):
        m.generate(img.astype(np.float32))
    with pytest.raises(ValueError, match="image: expected shape"):
        m.generate(img[..., 0])
    with pytest.raises(ValueError, match="image: expected 3 channels"):
        m.generate(np.zeros((64, 64, 4), np.uint8))
    with pytest.raises(TypeError, match="image: expected a numpy"):
        m.generate([[1, 2, 3]])
    with pytest.raises(ValueError, match="image: empty"):
        m.generate(np.zeros((0, 64, 3), np.uint8))
    for n in (0, -3):
        with pytest.raises(ValueError, match="n: must be >= 1"):
            m.generate(img, n)
    with pytest.raises(TypeError, match="n: expected an integer"):
        m.generate(img, 2.5)
    # documented fallbacks: other sizes are resized, uniform (all-black) images get scene-agnostic questions
    big = np.ascontiguousarray(np.repeat(np.repeat(img, 2, 0), 2, 1))
    assert len(m.generate(big, 10)) >= 1
    assert m.generate(np.zeros((64, 64, 3), np.uint8), 100) == list(EMPTY_IMAGE_QUESTIONS)
    assert m.generate(np.full((30, 50, 3), 255, np.uint8), 1) == list(EMPTY_IMAGE_QUESTIONS[:1])


def test_config_errors_name_the_field():
    with pytest.raises(ConfigError, match="agent.decode"):
        VQGConfig(latent=False, decode="greedy")
    with pytest.raises(ConfigError, match="agent.latent_classes"):
        VQGConfig(latent_classes=1)
    with pytest.raises(ConfigError, match="agent.tau_end"):
        VQGConfig(tau_start=0.5, tau_end=1.0)


PUBLISHED = ROOT / "checkpoints" / "vqg"


@pytest.mark.skipif(not (PUBLISHED / "meta.json").exists(), reason="checkpoints/vqg not published yet")
def test_published_checkpoint_asks_true_diverse_questions():
    from irobotics.agents.vqg.metrics import score_images
    from irobotics.datasets.vqg_splits import split_seed

    m = irobotics.load_checkpoint(PUBLISHED)
    assert isinstance(m, QuestionGenerator)
    assert sum(f.stat().st_size for f in PUBLISHED.iterdir()) < 15e6
    d = make_split(20, split_seed("test", 0, test_seed=99))
    gen = m.generate_batch(d["images"], 100, seed=0)
    s = score_images(gen, d["graphs"])
    # the published operating point (docs/VQG.md, 500 test scenes: DM 1.000, RI 0.977, RS 1.000, 17.5 distinct)
    assert s["distinct_per_image"] >= 14 and s["ri"] >= 0.93 and s["rs"] >= 0.98 and s["dm"] >= 0.98
    m.cfg.verify = False  # the same weights without the perception check ask less relevant questions
    plain = score_images(m.generate_batch(d["images"], 100, seed=0), d["graphs"])
    assert plain["ri"] < s["ri"] and plain["dm"] < s["dm"]
    m.cfg.verify = True
    assert m.generate(d["images"][0], 100, seed=0) == gen[0]


@pytest.mark.slow
def test_cli_train_and_eval_tiny(cli, tmp_path):
    from tests.conftest import run_dir_of

    args = ["experiment=vqg", "data.train_size=60", "data.val_size=10", "data.test_size=4", "data.examples=2",
            "agent.enc_blocks=[[8],[8],[16],[16]]", "agent.fc1=32", "agent.feature=32", "agent.hidden=32", "agent.embed=16",
            "agent.pretrain_epochs=1", "agent.steps=6", "agent.log_every=3", "agent.monitor_images=2", "agent.n_samples=5",
            "eval.baseline_checkpoints={}", "progress=false", f"paths.run_root={tmp_path}", "logger=none"]
    proc = cli("train.py", *args)
    rd = run_dir_of(proc)
    import json

    m = json.loads((rd / "metrics.json").read_text())
    assert {"dm", "ri", "rs", "distinct_per_image"} <= set(m) and (rd / "examples.png").exists()
    proc = cli("eval.py", "experiment=vqg", f"checkpoint={rd / 'checkpoint'}", "data.test_seed=7", "data.test_size=3",
               "agent.n_samples=5", "eval.baseline_checkpoints={}", f"paths.run_root={tmp_path}")
    m2 = json.loads((run_dir_of(proc) / "metrics.json").read_text())
    assert m2["test_images"] == 3 and m2["test_seed"] != m["test_seed"]
    bad = cli("train.py", "experiment=vqg", "agent.latent_classes=1", f"paths.run_root={tmp_path}", check=False)
    assert bad.returncode == 2 and "agent.latent_classes" in bad.stderr


@pytest.mark.slow
def test_republish_with_perception_check_fits_the_head_and_turns_it_on(tmp_path):
    from irobotics.tasks.vqg import republish_with_perception_check

    m = small_model()
    m.save(tmp_path / "plain", experiment="vqg", step=3)
    out = republish_with_perception_check(str(tmp_path / "plain"), str(tmp_path / "checked"), train_size=40, head_steps=5)
    m2 = irobotics.load_checkpoint(out)
    assert m2.cfg.verify and m2.head is not None and m2.tensors().keys() >= m.tensors().keys()
    meta = irobotics.checkpoint.read_checkpoint(out).meta
    assert meta["experiment"] == "vqg" and meta["training"]["attribute_head_refit"] == {"steps": 5, "train_scenes": 40}
    assert {"scene", "present"} <= set(meta["training"]["attribute_accuracy"]) and meta["training"]["decode_selection_verified"]
    img = make_split(1, 2)["images"][0]
    assert m2.generate(img, 20, seed=1) == m2.generate(img, 20, seed=1)
