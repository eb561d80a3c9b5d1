"""Style-transfer models on tiny corpora: Gumbel-softmax, the discriminator's three classes, the cycle loss,
salience markers, checkpoint round trips and odd inputs (Wu et al. 2019, Section III-C)."""

import math

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from irobotics import load_checkpoint
from irobotics.agents.common.gumbel import gumbel_softmax
from irobotics.agents.common.textcnn import TextCNN
from irobotics.agents.style_transfer.config import CrossAlignedConfig, MaskInfillConfig
from irobotics.agents.style_transfer.cross_aligned import TRANSFERRED, CrossAlignedNet, Discriminators, cross_aligned_losses
from irobotics.agents.style_transfer.infill import NgramTable, train_mask_infill
from irobotics.agents.style_transfer.mood import speak, style_for_mood
from irobotics.agents.style_transfer.translator import StyleTranslator, style_label
from irobotics.agents.style_transfer.vocab import Vocab
from irobotics.datasets.config import YelpDataConfig
from irobotics.datasets.yelp import Corpus
from irobotics.errors import ConfigError

torch.set_num_threads(1)  # the tiny models here run far faster on one thread of the shared machine

POS = ["the food was great .", "great service and friendly staff .", "i love this place !", "the pizza was great and fresh .",
       "friendly people , great prices .", "we love the staff ."]
NEG = ["the food was awful .", "awful service and rude staff .", "i hate this place !", "the pizza was awful and cold .",
       "rude people , awful prices .", "we hate the staff ."]
ODD = ["", "   ", "the food was awful " * 20, "café naïve ☕ awful", "zzqx blorf wibble", "awful"]


def tiny_data():
    train = Corpus(NEG * 4 + POS * 4, [0] * 24 + [1] * 24)
    dev = Corpus(NEG + POS, [0] * 6 + [1] * 6)
    return {"train": train, "dev": dev}, Vocab.build(train.sentences, min_count=1)


# -- Gumbel-softmax -------------------------------------------------------------------------------------
def test_gumbel_softmax_relaxation():
    logits = torch.tensor([[2.0, 0.5, -1.0], [0.0, 0.0, 0.0]])
    noise = torch.tensor([[0.1, -0.3, 0.2], [0.5, 0.0, -0.5]])
    y = gumbel_softmax(logits, tau=0.5, noise=noise)
    assert torch.allclose(y, torch.softmax((logits + noise) / 0.5, -1))  # the definition, by hand
    assert torch.allclose(y.sum(-1), torch.ones(2))
    cold = gumbel_softmax(logits, tau=1e-3, noise=noise)
    assert torch.allclose(cold, F.one_hot((logits + noise).argmax(-1), 3).float(), atol=1e-4)  # -> one-hot as tau -> 0
    # the sample's distribution is softmax(logits): frequencies of the argmax over many draws
    g = torch.Generator().manual_seed(0)
    draws = gumbel_softmax(logits[:1].expand(20000, 3), tau=1.0, generator=g).argmax(-1)
    freq = torch.bincount(draws, minlength=3).float() / 20000
    assert torch.allclose(freq, torch.softmax(logits[0], -1), atol=0.015)
    with pytest.raises(ValueError, match="tau"):
        gumbel_softmax(logits, tau=0.0)


def test_gumbel_straight_through_gradient():
    logits = torch.tensor([[1.0, 2.0, 0.5]], requires_grad=True)
    noise = torch.tensor([[0.2, -0.1, 0.3]])
    w = torch.tensor([[1.0, -2.0, 3.0]])
    hard = gumbel_softmax(logits, 0.7, hard=True, noise=noise)
    assert hard.tolist() == [[0.0, 1.0, 0.0]]  # forward: one-hot of the argmax
    (hard * w).sum().backward()
    g_hard = logits.grad.clone()
    logits.grad = None
    (gumbel_softmax(logits, 0.7, hard=False, noise=noise) * w).sum().backward()
    assert torch.allclose(g_hard, logits.grad)  # backward: the relaxed sample's gradient
    assert g_hard.abs().sum() > 0


# -- discriminator ---------------------------------------------------------------------------------------
def test_textcnn_ignores_padding():
    torch.manual_seed(0)
    cnn = TextCNN(4, 3, (2, 3), 5, 0.0).eval()
    x = torch.randn(1, 4, 4)
    padded = torch.cat([x, torch.randn(1, 3, 4)], 1)
    assert torch.allclose(cnn(x, torch.tensor([4])), cnn(padded, torch.tensor([4])), atol=1e-6)


def test_n_plus_1_discriminator_three_classes():
    torch.manual_seed(0)
    disc = Discriminators("n_plus_1", 6, 4, (2,), 0.0).eval()
    h = torch.randn(4, 5, 6)
    lengths = torch.tensor([5, 4, 3, 5])
    assert disc.classify(h, lengths).shape == (4, 3)
    style = torch.tensor([0, 1, 1, 0])
    h_t = torch.randn(4, 5, 6)
    expected = (F.cross_entropy(disc.classify(h, lengths), style)
                + F.cross_entropy(disc.classify(h_t, lengths), torch.full((4,), TRANSFERRED)))
    assert torch.allclose(disc.d_loss(h, lengths, style, h_t, lengths, 1 - style), expected)
    # the generator wants a sequence transferred to s classified as "reconstructed s"
    assert torch.allclose(disc.g_loss(h_t, lengths, 1 - style), F.cross_entropy(disc.classify(h_t, lengths), 1 - style))
    # training D separates the three classes on separable inputs
    disc = Discriminators("n_plus_1", 6, 8, (2,), 0.0)
    opt = torch.optim.Adam(disc.parameters(), lr=0.05)
    proto = 2 * torch.randn(3, 6)
    rec = proto[style].unsqueeze(1).expand(4, 5, 6) + 0.05 * torch.randn(4, 5, 6)
    tsf = proto[2].expand(4, 5, 6) + 0.05 * torch.randn(4, 5, 6)
    for _ in range(100):
        opt.zero_grad()
        disc.d_loss(rec, lengths, style, tsf, lengths, 1 - style).backward()
        opt.step()
    disc.eval()
    assert disc.classify(rec, lengths).argmax(-1).tolist() == style.tolist()
    assert disc.classify(tsf, lengths).argmax(-1).tolist() == [TRANSFERRED] * 4
    two = Discriminators("two", 6, 4, (2,), 0.0)
    assert len(two.d) == 2 and two.d_loss(h, lengths, style, h_t, lengths, 1 - style).ndim == 0


def test_cycle_loss_decreases_on_tiny_corpus():
    data, vocab = tiny_data()
    torch.manual_seed(0)
    cfg = CrossAlignedConfig(emb_dim=16, dim_y=8, dim_z=16, d_filters=8, dropout=0.0)
    net = CrossAlignedNet(len(vocab), 16, 8, 16, 0.0)
    disc = Discriminators("n_plus_1", 24, 8, (3,), 0.0)
    ids, lengths = vocab.batch([s.split() for s in data["dev"].sentences])
    labels = torch.tensor(data["dev"].labels)
    opt = torch.optim.Adam(net.parameters(), lr=0.01)
    first = None
    for _ in range(40):
        losses = cross_aligned_losses(net, disc, ids, lengths, labels, cfg)
        first = first if first is not None else losses["cyc"].item()
        opt.zero_grad()
        losses["cyc"].backward()
        opt.step()
    assert losses["cyc"].item() < 0.5 * first
    assert set(losses) == {"rec", "adv", "cyc", "sae", "d", "g"}


# -- salience markers (Li et al. 2018) -------------------------------------------------------------------------
def test_salience_hand_computed():
    v = Vocab(["<pad>", "<unk>", "<bos>", "<eos>", "<mask>", "good", "bad", "food"])
    seqs = [np.array(v.ids(s.split())) for s in ["good food", "good food", "good", "bad food"]]
    t = NgramTable.build(seqs, [1, 1, 1, 0], ngram=2, min_count=1, smoothing=1.0)
    ids = np.array([v.ids(["good", "food"])])
    assert t.salience(ids, 1, 1)[0].tolist() == [(3 + 1) / (0 + 1), (2 + 1) / (1 + 1)]
    assert t.salience(ids, 2, 1)[0].tolist() == [(2 + 1) / (0 + 1)]
    m = t.markers(ids, np.ones_like(ids, bool), 1, [3.5, 1.4])
    assert m[0].tolist() == [[True, False]] and m[1].tolist() == [[True, True]]


# -- translators: round trip, odd inputs, bad styles ----------------------------------------------------------------
@pytest.fixture(scope="module")
def translators(tmp_path_factory):
    data, vocab = tiny_data()
    d = YelpDataConfig()
    infill, _ = train_mask_infill(vocab, data, MaskInfillConfig(d_model=32, layers=1, heads=2, steps=30, min_ngram_count=1,
                                                                batch_size=16, warmup=5), d, seed=0, progress=False)
    from irobotics.agents.style_transfer.cross_aligned import train_cross_aligned

    paper, _ = train_cross_aligned(vocab, data, CrossAlignedConfig(emb_dim=16, dim_y=8, dim_z=16, d_filters=8, batch_size=4,
                                                                   pretrain_steps=3, ae_steps=3, steps=3, dev_every=3, dev_sentences=3), d,
                                   seed=0, progress=False)
    return {"infill": infill, "paper": paper, "dir": tmp_path_factory.mktemp("ckpt")}


@pytest.mark.parametrize("name", ["infill", "paper"])
def test_checkpoint_round_trip_identical_outputs(translators, name):
    tr = translators[name]
    path = tr.save(translators["dir"] / name, experiment="test")
    again = load_checkpoint(path)
    assert isinstance(again, StyleTranslator) and again.name == tr.name
    for style in ("positive", "negative"):
        assert again.transfer(NEG + POS, style) == tr.transfer(NEG + POS, style)
    assert again.transfer(NEG, "positive") == again.transfer(NEG, "positive")  # deterministic


@pytest.mark.parametrize("name", ["infill", "paper"])
def test_odd_inputs_keep_length(translators, name):
    tr = translators[name]
    for style in ("positive", "negative"):
        out = tr.transfer(ODD, style)
        assert len(out) == len(ODD) and all(isinstance(o, str) for o in out)
        assert out[0] == "" and out[1] == ""
    tr.batch_size = 2  # several batches give the same outputs as one
    assert tr.transfer(ODD, "positive") == StyleTranslator(tr.vocab, tr.model).transfer(ODD, "positive")
    assert tr.transfer([], "positive") == []
    with pytest.raises(ConfigError, match="'happy'"):
        tr.transfer(NEG, "happy")
    with pytest.raises(TypeError):
        tr.transfer("a single string", "positive")


def test_infill_copies_content_and_edits_markers(translators):
    tr = translators["infill"]
    out = tr.transfer(["the food was awful .", "zzqx food was awful ."], "positive")
    assert out[0].split()[:3] == ["the", "food", "was"] and "awful" not in out[0].split()
    assert out[1].split()[0] == "zzqx"  # an unknown word is copied through
    long = "the food was awful " * 20  # 80 tokens: the translator keeps max_tokens (30); the model edits the first 15
    assert tr.max_tokens == 30 and tr.transfer([long], "positive")[0].split()[15:] == long.split()[15:30]


def test_style_names_and_mood():
    assert style_label("positive") == 1 and style_label(" Negative ") == 0
    with pytest.raises(ConfigError, match="42"):
        style_label(42)
    assert style_for_mood(0.2) == "positive" and style_for_mood(0.44) == "positive" and style_for_mood(0.45) == "negative"
    assert style_for_mood(True) == "positive" and style_for_mood("negative") == "negative"
    with pytest.raises(ConfigError, match="grumpy"):
        style_for_mood("grumpy")
    with pytest.raises(ConfigError):
        style_for_mood(math.nan)


def test_speak_uses_the_mood(translators):
    tr = translators["infill"]
    assert speak(tr, NEG, 0.1) == tr.transfer(NEG, "positive")
    assert speak(tr, NEG, 0.9) == tr.transfer(NEG, "negative")


def test_stage_resumes_exactly_after_a_kill(tmp_path):
    from irobotics.agents.common.training import Batcher
    from irobotics.agents.style_transfer.training import run_stage
    from irobotics.run import Run

    def make():
        torch.manual_seed(0)
        net = torch.nn.Sequential(torch.nn.Linear(3, 4), torch.nn.Dropout(0.5), torch.nn.Linear(4, 1))
        return net, torch.optim.Adam(net.parameters(), lr=0.01)

    x = torch.randn(40, 3)
    batcher = Batcher(40, 8, seed=3)

    def stepper(net, opt, die_at=None):
        def step(k):
            if k == die_at:
                raise KeyboardInterrupt
            loss = net(x[torch.as_tensor(batcher.indices(k))]).pow(2).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
            return {"loss": loss.item()}
        return step

    net, opt = make()
    run_stage("s", None, {"n": net}, {"o": opt}, 10, stepper(net, opt), progress=False)
    run = Run(tmp_path / "r")
    net2, opt2 = make()
    with pytest.raises(KeyboardInterrupt):
        run_stage("s", run, {"n": net2}, {"o": opt2}, 10, stepper(net2, opt2, die_at=7), save_every=3, progress=False)
    net3, opt3 = make()  # a fresh process: starts from the state saved at step 6
    info = run_stage("s", run, {"n": net3}, {"o": opt3}, 10, stepper(net3, opt3), save_every=3, progress=False)
    assert info["steps"] == 10
    for a, b in zip(net.state_dict().values(), net3.state_dict().values()):
        assert torch.equal(a, b)
    assert (Batcher(40, 8, 3).indices(7) == batcher.indices(7)).all()


def test_resumed_cross_aligned_run_keeps_the_earlier_stages_records(tmp_path):
    from irobotics.agents.style_transfer.cross_aligned import train_cross_aligned
    from irobotics.run import Run

    data, vocab = tiny_data()
    cfg = CrossAlignedConfig(emb_dim=16, dim_y=8, dim_z=16, d_filters=8, batch_size=4, pretrain_steps=3, ae_steps=3, steps=6,
                             dev_every=3, dev_sentences=3, save_every=2)
    run = Run(tmp_path / "r")
    _, first = train_cross_aligned(vocab, data, cfg, YelpDataConfig(), seed=0, run=run, progress=False)
    assert set(first["stages"]) == {"pretrain", "autoencoder", "cross_aligned"}
    # the last train state is the cross-aligned one of step 4: a new process resumes there and finishes the stage
    _, again = train_cross_aligned(vocab, data, cfg, YelpDataConfig(), seed=0, run=Run(tmp_path / "r"), progress=False)
    assert set(again["stages"]) == {"pretrain", "autoencoder", "cross_aligned"}
    for name in ("pretrain", "autoencoder"):
        assert again["stages"][name]["seconds"] == first["stages"][name]["seconds"] > 0
    assert again["seconds_total"] >= again["stages"]["pretrain"]["seconds"] + again["stages"]["autoencoder"]["seconds"]


def test_a_fresh_interpreter_knows_both_translator_models():
    """The translator imports no model module and still names both; each name resolves to its model class."""
    import subprocess
    import sys

    code = ("import sys; import irobotics.agents.style_transfer.translator as t; "
            "assert sorted(t.MODELS) == ['cross_aligned', 'mask_infill'], t.MODELS; "
            "assert not any(m.endswith(('cross_aligned', 'infill')) for m in sys.modules), 'a model module was imported'; "
            "assert [t.model_class(n).model for n in sorted(t.MODELS)] == ['cross_aligned', 'mask_infill']")
    subprocess.run([sys.executable, "-c", code], check=True)
