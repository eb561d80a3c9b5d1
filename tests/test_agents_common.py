"""The shared pieces of the text agents (irobotics/agents/common): Gumbel-softmax guards and seeding, the TextCNN's
variants and parameter names, vocabularies with their own specials, BLEU, the resumable training loop."""

import math

import numpy as np
import pytest
import torch

from irobotics.agents.common.bleu import corpus_bleu, sentence_bleu
from irobotics.agents.common.gumbel import gumbel_noise, gumbel_softmax
from irobotics.agents.common.textcnn import TextCNN
from irobotics.agents.common.training import Batcher, train_loop, window_means
from irobotics.agents.common.vocab import BOS, EOS, MASK, PAD, UNK, Vocab


def test_gumbel_guards_share_the_uniform_draw_and_a_generator_seeds_it():
    a = gumbel_noise((2000,), torch.Generator().manual_seed(1))
    b = gumbel_noise((2000,), torch.Generator().manual_seed(1), clamp=(1e-10, 1.0 - 1e-7))
    assert torch.allclose(a, b, atol=1e-3)  # the same U, two guards against log(0)
    logits = torch.randn(5, 7)
    x = gumbel_softmax(logits, 0.5, generator=torch.Generator().manual_seed(3))
    y = gumbel_softmax(logits, 0.5, generator=torch.Generator().manual_seed(3))
    assert torch.equal(x, y) and not torch.equal(x, gumbel_softmax(logits, 0.5, generator=torch.Generator().manual_seed(4)))
    state = torch.get_rng_state()
    gumbel_softmax(logits, 0.5, generator=torch.Generator().manual_seed(3))
    assert torch.equal(state, torch.get_rng_state())  # a seeded draw leaves the global stream alone
    g = gumbel_noise(logits.shape, torch.Generator().manual_seed(3))
    assert torch.equal(x, gumbel_softmax(logits, 0.5, noise=g))


def test_textcnn_variants_keep_the_parameter_names():
    wide = TextCNN(6, 3, (2, 3), 4, 0.5)
    valid = TextCNN(6, 1, (2, 3), 4, 0.0, wide=False, split_ties=True)
    names = ["convs.0.weight", "convs.0.bias", "convs.1.weight", "convs.1.bias", "out.weight", "out.bias"]
    assert list(wide.state_dict()) == names and list(valid.state_dict()) == names
    x = torch.randn(4, 5, 6)
    assert wide(x, torch.tensor([5, 3, 2, 1])).shape == (4, 3) and valid.logit(x).shape == (4,)
    # ties: the same forward value; the gradient goes to one position, or is shared among them
    flat = torch.zeros(1, 4, 6, requires_grad=True)
    one = TextCNN(6, 1, (2,), 1, 0.0, wide=False)
    split = TextCNN(6, 1, (2,), 1, 0.0, wide=False, split_ties=True)
    split.load_state_dict(one.state_dict())
    with torch.no_grad():
        for m in (one, split):
            m.convs[0].bias.fill_(1.0)
    assert torch.equal(one(flat), split(flat))
    (g_one,) = torch.autograd.grad(one.logit(flat).sum(), flat)
    (g_split,) = torch.autograd.grad(split.logit(flat).sum(), flat)
    assert torch.allclose(g_one.sum(), g_split.sum()) and not torch.allclose(g_one, g_split)
    assert (g_one.abs().sum(-1) > 0).sum() == 2 and (g_split.abs().sum(-1) > 0).sum() == 4  # one window, or all three


def test_vocab_specials_are_a_parameter_and_round_trip():
    text = Vocab(["good", "food", PAD, "good"], (PAD, UNK, BOS, EOS, MASK))
    assert text.itos == [PAD, UNK, BOS, EOS, MASK, "good", "food", "good"] and (text.pad, text.unk, text.bos, text.eos) == (0, 1, 2, 3)
    questions = Vocab(["how", "many", "?"], (PAD, BOS, EOS, UNK))
    assert (questions.pad, questions.bos, questions.eos, questions.unk) == (0, 1, 2, 3)
    for v in (text, questions):
        assert Vocab(v.to_list(), v.specials).itos == v.itos == Vocab(v.word_list(), v.specials).itos
    assert questions.encode(["how", "zzz"], 5) == [4, 3, 2, 0, 0] and questions.words([4, 3, 2, 5]) == ["how", UNK]
    ids, lengths = questions.batch([["how"], []], bos=True, eos=True)
    assert ids.tolist() == [[1, 4, 2], [1, 2, 0]] and lengths.tolist() == [3, 2]
    built = Vocab.build(["b a", "a c", "a"], min_count=2, specials=(PAD, UNK, BOS, EOS))
    assert built.word_list() == ["a"]
    with pytest.raises(ValueError, match="<unk>"):
        Vocab(["a"], (PAD, BOS, EOS))


def test_corpus_bleu_pads_references_and_is_nan_without_hypotheses():
    import sacrebleu

    hyps = ["the food was great .", "i love it"]
    refs = [["the food was great .", "food great"], ["i love this"]]
    expected = sacrebleu.corpus_bleu(hyps, [[r[0] for r in refs], ["food great", "i love this"]]).score
    assert corpus_bleu(hyps, refs) == pytest.approx(expected) and corpus_bleu(hyps[:1], refs[:1]) == pytest.approx(100.0)
    assert math.isnan(corpus_bleu([], []))
    assert sentence_bleu("i love it", ["i love it"]) == pytest.approx(100.0)


def test_batcher_streams_and_last_batches():
    a, b = Batcher(10, 4, seed=1), Batcher(10, 4, seed=1, stream=(11,), drop_last=False)
    assert a.per_epoch == 2 and b.per_epoch == 3 and len(b.indices(2)) == 2
    assert (a.indices(2) == np.random.default_rng([1, 1]).permutation(10)[:4]).all()
    assert (b.indices(3) == np.random.default_rng([1, 11, 1]).permutation(10)[:4]).all()
    assert sorted(np.concatenate([b.indices(k) for k in range(3)]).tolist()) == list(range(10))


def test_train_loop_logs_saves_and_resumes():
    def run(start, total, seconds=0.0, **kw):
        calls = {"log": [], "save": [], "step": []}

        def step(k):
            calls["step"].append(k)
            return {"loss": float(k)}

        spent = train_loop("t", start, total, step, save=lambda k, s: calls["save"].append(k), log_every=3, progress=False,
                           on_log=lambda k, w: calls["log"].append((k, window_means(w))), seconds=seconds, **kw)
        return calls, spent

    calls, spent = run(0, 7, save_every=2)
    assert calls["step"] == list(range(7)) and calls["save"] == [2, 4, 6]  # not at the end
    assert calls["log"] == [(3, {"loss": 1.0}), (6, {"loss": 4.0}), (7, {"loss": 6.0})]
    calls, spent = run(4, 7, seconds=10.0, save_every=2, save_at_end=True)
    assert calls["step"] == [4, 5, 6] and calls["save"] == [6, 7] and spent >= 10.0
    assert calls["log"] == [(6, {"loss": 4.5}), (7, {"loss": 6.0})]
    calls, _ = run(7, 7, save_every=2, save_at_end=True)
    assert calls == {"log": [], "save": [], "step": []}
