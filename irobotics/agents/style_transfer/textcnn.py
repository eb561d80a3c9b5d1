"""The sentiment judge of Wu et al. 2019 Section IV-B: a TextCNN (Kim 2014) over word embeddings.

:class:`StyleJudge` is the evaluator: embedding + :class:`~irobotics.agents.common.textcnn.TextCNN` over the
shared vocabulary, trained on the training split; ``style_of`` / ``proba`` score any sentences (the paper's judge
scored 97.47 % on its test split). The same TextCNN is the core of the cross-aligned discriminator D.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from irobotics.agents.common.device import module_device
from irobotics.agents.common.textcnn import TextCNN
from irobotics.agents.common.training import Batcher
from irobotics.agents.style_transfer.training import from_storage, quantize_, run_stage, to_storage
from irobotics.agents.style_transfer.vocab import PAD_ID, Vocab, tokenize
from irobotics.datasets.yelp import STYLES


class SentimentCNN(nn.Module):
    def __init__(self, vocab_size: int, emb_dim: int = 128, widths: Sequence[int] = (3, 4, 5), filters: int = 100, dropout: float = 0.5):
        super().__init__()
        self.emb = nn.Embedding(vocab_size, emb_dim, padding_idx=PAD_ID)
        self.cnn = TextCNN(emb_dim, 2, widths, filters, dropout)

    def forward(self, ids: torch.Tensor, lengths: torch.Tensor | None = None) -> torch.Tensor:
        return self.cnn(self.emb(ids), lengths)


class StyleJudge:
    """The TextCNN evaluator: ``style_of(sentences) -> ["negative" | "positive", ...]``."""

    kind = "style_judge"

    def __init__(self, vocab: Vocab, net: SentimentCNN, config: dict, max_tokens: int = 30, batch_size: int = 1000):
        self.vocab, self.net, self.config = vocab, net.eval(), dict(config)
        self.max_tokens, self.batch_size = max_tokens, batch_size

    def to(self, device) -> "StyleJudge":
        """Score on ``device`` (a ``torch.device`` or its name)."""
        self.net.to(device)
        return self

    @torch.no_grad()
    def proba(self, sentences: Sequence[str]) -> np.ndarray:
        """P(positive) per sentence (an empty sentence scores as the all-padding input)."""
        out = []
        dev = module_device(self.net)
        for i in range(0, len(sentences), self.batch_size):
            toks = [tokenize(s, self.max_tokens) for s in sentences[i:i + self.batch_size]]
            ids, lengths = self.vocab.batch(toks)
            out.append(torch.softmax(self.net(ids.to(dev), lengths.to(dev)), -1)[:, 1].cpu().numpy())
        return np.concatenate(out) if out else np.zeros(0)

    def predict(self, sentences: Sequence[str]) -> np.ndarray:
        return (self.proba(sentences) >= 0.5).astype(np.int64)

    def style_of(self, sentences: Sequence[str]) -> list[str]:
        return [STYLES[int(p)] for p in self.predict(list(sentences))]

    def accuracy(self, sentences: Sequence[str], labels: Sequence[int]) -> float:
        return float((self.predict(list(sentences)) == np.asarray(labels)).mean()) if len(sentences) else float("nan")

    # -- checkpoint ---------------------------------------------------------------------------
    def save(self, directory, experiment: str, metrics: dict | None = None, extra_meta: dict | None = None) -> Path:
        from irobotics.checkpoint import save_checkpoint

        return save_checkpoint(directory, to_storage(self.net.state_dict()), {**self.config, "vocab": self.vocab.to_list()},
                               kind=self.kind, experiment=experiment, step=0, metrics=metrics, extra_meta=extra_meta)

    @classmethod
    def build(cls, vocab: Vocab, cfg: dict) -> "StyleJudge":
        net = SentimentCNN(len(vocab), cfg["emb_dim"], tuple(cfg["widths"]), cfg["filters"], cfg["dropout"])
        return cls(vocab, net, cfg)

    @classmethod
    def from_checkpoint(cls, ckpt) -> "StyleJudge":

        cfg = {k: v for k, v in ckpt.config.items() if k != "vocab"}
        judge = cls.build(Vocab(ckpt.config["vocab"]), cfg)
        judge.net.load_state_dict(from_storage(ckpt.tensors))
        judge.net.eval()
        return judge


def train_judge(vocab: Vocab, sentences: Sequence[str], labels: Sequence[int], cfg, *, seed: int, run=None, progress: bool = True,
                save_every: int = 200, max_len: int = 15, device: "torch.device | str" = "cpu") -> tuple[StyleJudge, dict]:
    """Train the TextCNN judge on ``sentences`` (cfg: :class:`~irobotics.agents.style_transfer.config.JudgeConfig`)
    on ``device`` (initialised on the CPU, then moved); a train state every ``save_every`` steps."""
    from dataclasses import asdict

    torch.manual_seed(seed)
    c = asdict(cfg)
    c.pop("steps"), c.pop("lr"), c.pop("batch_size")
    judge = StyleJudge.build(vocab, c).to(device)
    ids, lengths = vocab.batch([tokenize(s, max_len) for s in sentences])
    y = torch.as_tensor(np.asarray(labels), dtype=torch.long)
    opt = torch.optim.Adam(judge.net.parameters(), lr=cfg.lr)
    batcher = Batcher(len(sentences), cfg.batch_size, seed)

    def step(k: int) -> dict:
        idx = torch.as_tensor(batcher.indices(k))
        L = lengths[idx]
        yb = y[idx].to(device)
        logits = judge.net(ids[idx, : int(L.max())].to(device), L.to(device))
        loss = F.cross_entropy(logits, yb)
        opt.zero_grad()
        loss.backward()
        opt.step()
        return {"loss": loss.item(), "acc": (logits.argmax(-1) == yb).float().mean().item()}

    info = run_stage("judge", run, {"judge": judge.net}, {"judge": opt}, cfg.steps, step,
                     save_every=save_every, progress=progress)
    quantize_(judge.net.eval())
    return judge, info
