"""Every trainer learns on a tiny budget: on a fixed seed, the trained model beats its own untrained start (and,
where there is one, the random baseline) by a margin on a fixed held-out evaluation."""

from __future__ import annotations

from dataclasses import asdict, replace

import numpy as np
import pytest
import torch

import irobotics

from .conftest import ROOT

pytestmark = [pytest.mark.slow, pytest.mark.usefixtures("one_torch_thread")]

EVAL_SEED = 1_000_000  # held-out seeds / noise seed, as in the experiment configs' eval.seed_base


# -- homeostatic robot: Dueling DQN (torchrl) and SB3's DQN ------------------------------------
def _homeostatic_eval(act, env) -> float:
    from irobotics.envs.homeostatic.rollout import rollout

    return rollout(act, env, [EVAL_SEED + i for i in range(16)], trace_episode=None)["rsr"]


def test_dueling_dqn_learns_a_secure_policy():
    from irobotics.agents.dqn.baselines import RandomPolicy
    from irobotics.agents.dqn.config import DuelingDQNConfig
    from irobotics.agents.dqn.policy import DuelingDQNPolicy, build_network
    from irobotics.agents.dqn.train import DuelingDQNTrainer
    from irobotics.envs.homeostatic.config import HomeostaticConfig

    env = HomeostaticConfig(episode_steps=200)
    agent = DuelingDQNConfig(total_frames=20_000, num_envs=16, batch_size=128, buffer_size=20_000, learning_starts=1000,
                             lr=1e-3, hidden=[64, 64], head_hidden=64, eps_fraction=0.5, dev_every=5000,
                             checkpoint_every=20_000, dev_episodes=8)
    trainer = DuelingDQNTrainer(env, agent, seed=0)
    start = build_network(agent.hidden, agent.head_hidden)
    start.load_state_dict(trainer.network.state_dict())
    untrained = _homeostatic_eval(DuelingDQNPolicy(start).act, env)
    trained = _homeostatic_eval(trainer.run(progress=False).policy.act, env)
    random = _homeostatic_eval(RandomPolicy(seed=0).act, env)
    # measured: untrained 0.25, random 0.61, trained 1.0 (the best of 4 dev evaluations, dev seeds 500000-)
    assert trained >= 0.95 and trained > untrained + 0.5 and trained > random + 0.25, (untrained, random, trained)


def test_sb3_dqn_learns_a_secure_policy():
    from irobotics.agents.dqn.baselines import RandomPolicy, train_sb3_dqn
    from irobotics.agents.dqn.config import SB3DQNConfig
    from irobotics.envs.homeostatic.config import HomeostaticConfig

    env = HomeostaticConfig(episode_steps=200)
    agent = SB3DQNConfig(total_timesteps=10_000, learning_starts=1000, buffer_size=10_000, batch_size=64, train_freq=4,
                         target_update_interval=500, exploration_fraction=0.5, net_arch=[64, 64], lr=1e-3, save_every=10**9)
    # the same model at its untrained start: one rollout past learning_starts, so at most one gradient step (a run
    # that would never update is refused by the config)
    start, _ = train_sb3_dqn(env, replace(agent, total_timesteps=agent.learning_starts + 1), 0, progress=False)
    policy, rewards = train_sb3_dqn(env, agent, 0, progress=False)
    untrained, trained = _homeostatic_eval(start.act, env), _homeostatic_eval(policy.act, env)
    random = _homeostatic_eval(RandomPolicy(seed=0).act, env)
    # measured: untrained 0.15, random 0.61, trained 1.0
    assert trained >= 0.9 and trained > untrained + 0.5 and trained > random + 0.25, (untrained, random, trained)
    assert np.mean(rewards[-5:]) > np.mean(rewards[:5]) + 30  # training episodes: -61 -> +31


# -- omni robot: SB3 SAC (the residual trainer; base none = the RL policy alone) ---------------
def _omni_return(env, base: str, act) -> float:
    """Mean episode return (the training reward) over 16 held-out conditions per scenario."""
    from irobotics.envs.omni.scenarios import SCENARIOS, eval_conditions
    from irobotics.envs.omni.sim import ClosedLoop

    total = []
    for sc in SCENARIOS:
        cond = eval_conditions(env, sc, [EVAL_SEED + i for i in range(16)])
        loop = ClosedLoop(env, base=base)
        obs, ret = loop.reset(cond), np.zeros(cond.n)
        while not loop.done:
            obs, r = loop.step(np.asarray(act(obs), float).reshape(cond.n, 3))
            ret += r
        total.append(ret.mean())
    return float(np.mean(total))


# base pdc: a residual on the T-S fuzzy PDC, which leaves room to learn; measured returns (untrained -> trained):
# none -150 -> -39, pdc -76 -> -50. On the fuzzy SMC (the published base, no priors) the same budget gives
# -26.6 -> -27.4: the SMC is already close to what this reward asks, and a tiny budget finds nothing to add.
@pytest.mark.parametrize("base, margin", [("none", 60.0), ("pdc", 15.0)])
def test_sac_learns_on_the_omni_robot(base, margin):
    from irobotics.agents.residual.config import SACResidualConfig
    from irobotics.agents.residual.train import train_sac
    from irobotics.envs.omni.config import OmniConfig

    env = OmniConfig(duration=2.0, alpha_tol=0.05)
    agent = SACResidualConfig(total_timesteps=16_000, learning_starts=2000, num_envs=16, batch_size=128, net_arch=[64, 64],
                              gradient_steps=1, lr=1e-3, save_every=10**9, train_rl_only=False)
    # the same model before any gradient step (fewer steps than learning_starts): its untrained start
    start, _ = train_sac(env, replace(agent, total_timesteps=16), 0, base=base, progress=False)
    policy, _ = train_sac(env, agent, 0, base=base, progress=False)
    untrained, trained = _omni_return(env, base, start.act), _omni_return(env, base, policy.act)
    assert trained > untrained + margin, (untrained, trained)


# -- FSS-CNN online learner --------------------------------------------------------------------
def test_fss_cnn_learns_terrain_patterns_online():
    from irobotics.agents.fss_cnn.config import FSSCNNConfig
    from irobotics.agents.fss_cnn.online import FSSCNNClassifier
    from irobotics.datasets.laser_patterns import CLASSES, generate

    agent = irobotics.load_checkpoint(ROOT / "checkpoints/fss_cnn_terrain").config  # the published settings
    assert isinstance(agent, FSSCNNConfig)
    hx, hy = generate(200, EVAL_SEED)
    x, y = generate(30, 0)
    clf = FSSCNNClassifier(CLASSES, agent, seed=0)
    curve = {}
    for i in range(30):
        clf.learn(x[i], int(y[i]))
        if i + 1 in (4, 30):
            curve[i + 1] = float((clf.predict(hx) == hy).mean())
    untrained = float((FSSCNNClassifier(CLASSES, agent, seed=0).predict(hx) == hy).mean())
    # measured: untrained 0.0 (predicts nothing), chance 0.25, after 4 patterns 0.62, after 30 0.96
    assert untrained == 0.0 and curve[30] >= 0.85 and curve[30] > curve[4] + 0.1, (untrained, curve)


def test_fss_cnn_learns_digits_online():
    from irobotics.agents.fss_cnn.online import FSSCNNClassifier
    from irobotics.datasets.mnist import load_vendored

    clf0 = irobotics.load_checkpoint(ROOT / "checkpoints/fss_cnn_digits")
    data = load_vendored()
    order = np.random.default_rng(0).permutation(len(data["train_x"]))[:100]
    tx, ty = data["test_x"][:500], data["test_y"][:500]
    clf = FSSCNNClassifier(clf0.classes, clf0.config, seed=0)
    clf.fit_online(data["train_x"][order], data["train_y"][order])
    acc = float((clf.predict(tx) == ty).mean())
    untrained = float((FSSCNNClassifier(clf0.classes, clf0.config, seed=0).predict(tx) == ty).mean())
    assert untrained == 0.0 and acc >= 0.6, (untrained, acc)  # measured 0.81 after 100 digits; chance 0.1


# -- text style transfer: the evaluators and both transfer models --------------------------------
@pytest.fixture(scope="module")
def yelp():
    """20,000 training sentences (fixed draw), their vocabulary, and 200 + 200 dev sentences."""
    from irobotics.agents.style_transfer.vocab import Vocab
    from irobotics.datasets.yelp import Corpus, load_vendored

    data = load_vendored(max_len=15)
    idx = np.random.default_rng(0).permutation(len(data["train"]))[:20_000]
    train = Corpus([data["train"].sentences[i] for i in idx], [data["train"].labels[i] for i in idx])
    dev = data["dev"]
    keep = [i for s in (0, 1) for i in [j for j, y in enumerate(dev.labels) if y == s][:200]]
    dev = Corpus([dev.sentences[i] for i in keep], [dev.labels[i] for i in keep])
    return {"train": train, "dev": dev, "vocab": Vocab.build(train.sentences, min_count=5, max_len=15)}


def _untrained(build, seed: int, cfg):
    c = asdict(cfg)
    for k in ("steps", "lr", "batch_size"):
        c.pop(k)
    torch.manual_seed(seed)  # what the trainer does before building its model
    model = build(c)
    model.net.eval()
    return model


def test_style_judge_learns(yelp):
    from irobotics.agents.style_transfer.config import JudgeConfig
    from irobotics.agents.style_transfer.textcnn import StyleJudge, train_judge

    tr, dev, vocab = yelp["train"], yelp["dev"], yelp["vocab"]
    cfg = JudgeConfig(emb_dim=64, filters=32, batch_size=64, steps=300)
    untrained = _untrained(lambda c: StyleJudge.build(vocab, c), 0, cfg).accuracy(dev.sentences, dev.labels)
    judge, _ = train_judge(vocab, tr.sentences, tr.labels, cfg, seed=0, progress=False)
    trained = judge.accuracy(dev.sentences, dev.labels)
    assert trained >= 0.75 and trained > untrained + 0.2, (untrained, trained)  # measured 0.46 -> 0.84


def test_style_language_model_learns(yelp):
    from irobotics.agents.style_transfer.config import LMConfig
    from irobotics.agents.style_transfer.lm import LanguageModel, train_lm

    tr, dev, vocab = yelp["train"], yelp["dev"], yelp["vocab"]
    cfg = LMConfig(emb_dim=32, hidden=64, batch_size=64, steps=150)
    untrained = _untrained(lambda c: LanguageModel.build(vocab, c), 1, cfg).perplexity(dev.sentences)
    lm, _ = train_lm(vocab, tr.sentences, cfg, seed=1, progress=False)
    trained = lm.perplexity(dev.sentences)
    assert trained < 200 and trained < 0.1 * untrained, (untrained, trained)  # measured 2415 -> 133 (vocabulary 2400)


@pytest.fixture(scope="module")
def evaluators():
    from irobotics.datasets.config import YelpDataConfig

    d = YelpDataConfig()
    return irobotics.load_checkpoint(ROOT / d.judge_checkpoint), irobotics.load_checkpoint(ROOT / d.lm_checkpoint)


def _transfer_scores(translator, dev, evaluators) -> dict:
    from irobotics.tasks.style_transfer import score_outputs, transfer_corpus

    outputs, _ = transfer_corpus(translator, dev, 500)
    return score_outputs(dev.sentences, dev.labels, outputs, *evaluators, None)


def test_mask_infill_learns(yelp, evaluators):
    """The n-gram table (markers, salience) is counted before the masked LM trains, so the untrained start is the
    table with a random masked LM; training must make the fills fluent (the published LM's perplexity of the
    outputs) and more often of the target style (the published judge)."""
    from irobotics.agents.style_transfer.config import MaskInfillConfig
    from irobotics.agents.style_transfer.infill import MaskInfill, train_mask_infill
    from irobotics.agents.style_transfer.translator import StyleTranslator
    from irobotics.datasets.config import YelpDataConfig

    vocab, dev = yelp["vocab"], yelp["dev"]
    cfg = MaskInfillConfig(d_model=64, layers=1, heads=2, steps=150, batch_size=64, warmup=20)
    translator, _ = train_mask_infill(vocab, {"train": yelp["train"], "dev": dev}, cfg, YelpDataConfig(), seed=0, progress=False)
    m = translator.model
    torch.manual_seed(0)
    start = StyleTranslator(vocab, MaskInfill(vocab, m.table, MaskInfill.build_net(len(vocab), m.cfg, m.max_len), m.cfg, m.max_len))
    before, after = _transfer_scores(start, dev, evaluators), _transfer_scores(translator, dev, evaluators)
    # measured: accuracy 0.93 -> 0.985, perplexity 159 -> 100, self-BLEU 56.2 -> 61.1
    assert after["perplexity"] < 0.8 * before["perplexity"], (before, after)
    assert after["accuracy"] > before["accuracy"] + 0.03 and after["self_bleu"] > before["self_bleu"], (before, after)


def test_cross_aligned_autoencoder_learns(yelp, evaluators):
    """At a budget of seconds the paper's model learns to reconstruct (dev reconstruction loss, fluency of its
    outputs); transfer accuracy needs the full budget (35 minutes) and is not asserted here."""
    from irobotics.agents.style_transfer.config import CrossAlignedConfig
    from irobotics.agents.style_transfer.cross_aligned import CrossAligned, autoencoder_losses, train_cross_aligned
    from irobotics.agents.style_transfer.translator import StyleTranslator
    from irobotics.agents.style_transfer.vocab import tokenize
    from irobotics.datasets.config import YelpDataConfig

    vocab = yelp["vocab"]
    dev = type(yelp["dev"])(yelp["dev"].sentences[:100] + yelp["dev"].sentences[-100:], yelp["dev"].labels[:100] + yelp["dev"].labels[-100:])
    cfg = CrossAlignedConfig(emb_dim=64, dim_y=16, dim_z=64, d_filters=16, batch_size=32, pretrain_steps=100, ae_steps=100,
                             steps=20, dev_every=20, dev_sentences=50, adv_weight=0.1)
    translator, _ = train_cross_aligned(vocab, {"train": yelp["train"], "dev": dev}, cfg, YelpDataConfig(), seed=0, progress=False)
    torch.manual_seed(0)
    start = CrossAligned(vocab, CrossAligned.build_net(len(vocab), translator.model.cfg), translator.model.cfg, translator.model.max_len)
    ids, lengths = vocab.batch([tokenize(s, 15) for s in dev.sentences])
    labels = torch.tensor(dev.labels)
    with torch.no_grad():
        rec = [float(autoencoder_losses(m.net.eval(), ids, lengths, labels, cfg)["rec"]) for m in (start, translator.model)]
    ppl = [_transfer_scores(t, dev, evaluators)["perplexity"] for t in (StyleTranslator(vocab, start), translator)]
    # measured: reconstruction 7.77 -> 4.76 nats per token; perplexity of the outputs 31787 -> 21
    assert rec[1] < rec[0] - 2.0, rec
    assert ppl[1] < 0.01 * ppl[0], ppl


# -- VQG ---------------------------------------------------------------------------------------
def test_vqg_learns_to_ask_about_the_scene():
    from irobotics.agents.vqg.config import VQGConfig
    from irobotics.agents.vqg.generator import QuestionGenerator
    from irobotics.agents.vqg.metrics import score_images
    from irobotics.agents.vqg.train import Trainer, attribute_accuracy, encode_questions
    from irobotics.datasets.questions import vocabulary
    from irobotics.datasets.vqg_splits import make_split, split_seed

    train, val = make_split(2000, split_seed("train", 0)), make_split(40, split_seed("val", 0))
    cfg = VQGConfig(enc_blocks=[[8], [16], [16], [32]], fc1=64, feature=64, embed=32, hidden=64, d_filters=8, d_hidden=16,
                    latent_vars=2, latent_classes=5, steps=800, batch=32, pretrain_epochs=2, pretrain_batch=32, log_every=50,
                    n_samples=20, monitor_images=0)
    torch.manual_seed(0)
    model = QuestionGenerator(cfg, vocabulary(), 64)
    trainer = Trainer(model, seed=0)

    def score() -> dict:
        return score_images(model.generate_batch(val["images"], cfg.n_samples, EVAL_SEED), val["graphs"], val["questions"])

    before, attr_before = score(), attribute_accuracy(model.encoder, trainer.head, val["images"], val["graphs"])
    trainer.pretrain(train["images"], train["graphs"], lambda: None, progress=False)  # phase 1: E_I on the attributes
    attr_after = attribute_accuracy(model.encoder, trainer.head, val["images"], val["graphs"])
    for p in list(model.encoder.features.parameters()) + list(model.encoder.fc1.parameters()):
        p.requires_grad_(False)
    with torch.no_grad():
        fc1 = model.encoder.fc1_features(torch.from_numpy(train["images"]))
    img, toks, lens, ez_toks, ez_lens = encode_questions(model.vocab, train["questions"], cfg.max_len, train["frames"])
    trainer.train_vqg(fc1, img, toks, lens, lambda: None, None, progress=False, ez_toks=ez_toks, ez_lens=ez_lens)
    model.eval()
    after = score()
    # measured: scene type 0.33 -> 1.0, categories present 0.39 -> 0.84
    assert attr_after["scene"] > attr_before["scene"] + 0.4 and attr_after["present"] > attr_before["present"] + 0.3
    # measured: parseable 0 -> 0.77, RS 0 -> 0.77, RI 0 -> 0.39, DM 0 -> 0.77
    assert before["parsed"] == 0.0 and after["parsed"] >= 0.5 and after["rs"] >= 0.5 and after["ri"] >= 0.2, (before, after)
