"""LSTM language model: the perplexity evaluator of transferred sentences (Wu et al. 2019, Section IV-B).

One-layer LSTM over the shared vocabulary, trained on both styles of the training split to predict each
next token and ``<eos>``. :meth:`LanguageModel.perplexity` is the corpus perplexity
``exp(sum of token NLL / number of predicted tokens)`` (``<eos>`` counted, ``<bos>`` not), the usual
fluency figure of the style-transfer literature. It shares no weights with any translator.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Sequence

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from irobotics.agents.common.device import module_device
from irobotics.agents.common.training import Batcher
from irobotics.agents.style_transfer.training import from_storage, quantize_, run_stage, to_storage
from irobotics.agents.style_transfer.vocab import PAD_ID, Vocab, tokenize


class LSTMLM(nn.Module):
    def __init__(self, vocab_size: int, emb_dim: int = 128, hidden: int = 256, dropout: float = 0.2):
        super().__init__()
        self.emb = nn.Embedding(vocab_size, emb_dim, padding_idx=PAD_ID)
        self.lstm = nn.LSTM(emb_dim, hidden, batch_first=True)
        self.drop = nn.Dropout(dropout)
        self.proj = nn.Linear(hidden, vocab_size)

    def forward(self, ids: torch.Tensor) -> torch.Tensor:
        h, _ = self.lstm(self.drop(self.emb(ids)))
        return self.proj(self.drop(h))


def nll_sum(net: LSTMLM, ids: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """``ids`` = ``<bos> w1 .. wn <eos>`` padded; returns (summed NLL per sentence, predicted tokens per sentence)."""
    logits = net(ids[:, :-1])
    tgt = ids[:, 1:]
    nll = F.cross_entropy(logits.reshape(-1, logits.shape[-1]), tgt.reshape(-1), ignore_index=PAD_ID, reduction="none").view(tgt.shape)
    return nll.sum(1), (tgt != PAD_ID).sum(1)


class LanguageModel:
    kind = "style_lm"

    def __init__(self, vocab: Vocab, net: LSTMLM, config: dict, max_tokens: int = 30, batch_size: int = 500):
        self.vocab, self.net, self.config = vocab, net.eval(), dict(config)
        self.max_tokens, self.batch_size = max_tokens, batch_size

    def to(self, device) -> "LanguageModel":
        """Score on ``device`` (a ``torch.device`` or its name)."""
        self.net.to(device)
        return self

    @torch.no_grad()
    def sentence_nll(self, sentences: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
        nlls, counts = [], []
        dev = module_device(self.net)
        for i in range(0, len(sentences), self.batch_size):
            toks = [tokenize(s, self.max_tokens) for s in sentences[i:i + self.batch_size]]
            ids, _ = self.vocab.batch(toks, bos=True, eos=True)
            n, c = nll_sum(self.net, ids.to(dev))
            nlls.append(n.cpu().numpy())
            counts.append(c.cpu().numpy())
        return (np.concatenate(nlls), np.concatenate(counts)) if nlls else (np.zeros(0), np.zeros(0))

    def perplexity(self, sentences: Sequence[str]) -> float:
        n, c = self.sentence_nll(list(sentences))
        return float(math.exp(n.sum() / max(c.sum(), 1))) if len(n) else float("nan")

    def save(self, directory, experiment: str, metrics: dict | None = None, extra_meta: dict | None = None) -> Path:
        from irobotics.checkpoint import save_checkpoint

        return save_checkpoint(directory, to_storage(self.net.state_dict()), {**self.config, "vocab": self.vocab.to_list()},
                               kind=self.kind, experiment=experiment, step=0, metrics=metrics, extra_meta=extra_meta)

    @classmethod
    def build(cls, vocab: Vocab, cfg: dict) -> "LanguageModel":
        return cls(vocab, LSTMLM(len(vocab), cfg["emb_dim"], cfg["hidden"], cfg["dropout"]), cfg)

    @classmethod
    def from_checkpoint(cls, ckpt) -> "LanguageModel":

        lm = cls.build(Vocab(ckpt.config["vocab"]), {k: v for k, v in ckpt.config.items() if k != "vocab"})
        lm.net.load_state_dict(from_storage(ckpt.tensors))
        lm.net.eval()
        return lm


def train_lm(vocab: Vocab, sentences: Sequence[str], cfg, *, seed: int, run=None, progress: bool = True, save_every: int = 200,
             max_len: int = 15, device: "torch.device | str" = "cpu") -> tuple[LanguageModel, dict]:
    """Train the LSTM LM on ``sentences`` (cfg: :class:`~irobotics.agents.style_transfer.config.LMConfig`) on
    ``device`` (initialised on the CPU, then moved); a train state every ``save_every`` steps."""
    from dataclasses import asdict

    torch.manual_seed(seed)
    c = asdict(cfg)
    c.pop("steps"), c.pop("lr"), c.pop("batch_size")
    lm = LanguageModel.build(vocab, c).to(device)
    ids, lengths = vocab.batch([tokenize(s, max_len) for s in sentences], bos=True, eos=True)
    opt = torch.optim.Adam(lm.net.parameters(), lr=cfg.lr)
    batcher = Batcher(len(sentences), cfg.batch_size, seed)

    def step(k: int) -> dict:
        idx = torch.as_tensor(batcher.indices(k))
        b = ids[idx, : int(lengths[idx].max())].to(device)
        n, cnt = nll_sum(lm.net, b)
        loss = n.sum() / cnt.sum()
        opt.zero_grad()
        loss.backward()
        nn.utils.clip_grad_norm_(lm.net.parameters(), 5.0)
        opt.step()
        return {"nll": loss.item()}

    info = run_stage("lm", run, {"lm": lm.net}, {"lm": opt}, cfg.steps, step,
                     save_every=save_every, progress=progress)
    quantize_(lm.net.eval())
    return lm, info
