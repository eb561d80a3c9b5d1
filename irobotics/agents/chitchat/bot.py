"""The trained chit-chat (Wu et al. 2019, Section III-C): ``irobotics.load_checkpoint("checkpoints/chitchat")``
returns a :class:`ChitChat`; ``reply(["hello", "how are you?"])`` answers each utterance (batched, greedy,
deterministic). Replies are lower-case tokens joined by single spaces (``"i am doing well ."``), the form the
style-transfer models read.

Bad input never drops an utterance: an empty or blank one, or one of only unknown words, still gets a reply
(the model reads ``<unk>`` tokens); long input is truncated to ``max_tokens``; a non-string raises ``TypeError``
and a single string instead of a list raises ``TypeError`` naming the argument.
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import torch

from irobotics.agents.chitchat.config import ChitChatConfig
from irobotics.agents.chitchat.model import Seq2Seq
from irobotics.agents.common.device import module_device
from irobotics.agents.common.vocab import Vocab
from irobotics.datasets.dialogue import tokenize

KIND = "chitchat"


class ChitChat:
    kind = KIND

    def __init__(self, vocab: Vocab, cfg: ChitChatConfig, model: Seq2Seq | None = None, max_tokens: int = 30, batch_size: int = 256):
        self.vocab, self.cfg, self.max_tokens, self.batch_size = vocab, cfg, max_tokens, batch_size
        self.model = model if model is not None else Seq2Seq(len(vocab), cfg.embed, cfg.hidden, cfg.dropout, vocab.pad)
        self.model.eval()

    def encode(self, utterances: Sequence[str]) -> tuple[torch.Tensor, torch.Tensor]:
        """Padded ids (on the model's device) and lengths (CPU, as ``pack_padded_sequence`` reads them)."""
        ids, lens = self.vocab.batch([tokenize(u, self.max_tokens) for u in utterances])
        return ids.to(module_device(self.model)), lens

    def to(self, device) -> "ChitChat":
        """Run the model on ``device`` (a ``torch.device`` or its name); replies are the same strings."""
        self.model.to(device)
        return self

    @torch.no_grad()
    def reply(self, utterances: Sequence[str]) -> list[str]:
        if isinstance(utterances, str):
            raise TypeError("reply: utterances must be a list of strings, not a single string")
        utterances = list(utterances)
        for i, u in enumerate(utterances):
            if not isinstance(u, str):
                raise TypeError(f"reply: utterances[{i}] must be str, got {type(u).__name__}")
        was_training = self.model.training
        self.model.eval()
        out: list[str] = []
        for i in range(0, len(utterances), self.batch_size):
            src, lens = self.encode(utterances[i:i + self.batch_size])
            ids, _ = self.model.greedy(src, lens, self.vocab.bos, self.vocab.eos, self.cfg.max_reply_tokens,
                                       banned=(self.vocab.unk, self.vocab.pad, self.vocab.bos))
            out.extend(" ".join(self.vocab.words(row)) for row in ids.tolist())
        self.model.train(was_training)
        return out

    @torch.no_grad()
    def log_likelihood(self, prompts: Sequence[str], replies: Sequence[str]) -> "torch.Tensor":
        """Mean log-probability per token (``<eos>`` included) of each reply given its prompt, teacher-forced: the
        seq2seq model as a scorer of candidate replies (response selection)."""
        from torch.nn import functional as F

        self.model.eval()
        out = []
        for i in range(0, len(prompts), self.batch_size):
            src, lens = self.encode(prompts[i:i + self.batch_size])
            tgt, _ = self.vocab.batch([tokenize(r, self.max_tokens) for r in replies[i:i + self.batch_size]], bos=True, eos=True)
            tgt = tgt.to(src.device)
            logits = self.model(src, lens, tgt[:, :-1])
            lp = -F.cross_entropy(logits.transpose(1, 2), tgt[:, 1:], ignore_index=self.vocab.pad, reduction="none")
            mask = (tgt[:, 1:] != self.vocab.pad).float()
            out.append(((lp * mask).sum(1) / mask.sum(1).clamp(min=1)).cpu())
        return torch.cat(out) if out else torch.zeros(0)

    @torch.no_grad()
    def attention(self, utterance: str) -> tuple[list[str], list[str], torch.Tensor]:
        """(prompt tokens, reply tokens, attention weights ``(reply, prompt)``) of one utterance."""
        src, lens = self.encode([utterance])
        self.model.eval()
        ids, a = self.model.greedy(src, lens, self.vocab.bos, self.vocab.eos, self.cfg.max_reply_tokens,
                                   banned=(self.vocab.unk, self.vocab.pad, self.vocab.bos))
        words = self.vocab.words(ids[0].tolist())
        return tokenize(utterance, self.max_tokens), words, a[0, :len(words), :max(int(lens[0]), 1)].cpu()

    # -- checkpoint -----------------------------------------------------------------------------
    def save(self, directory, experiment: str, step: int, metrics: dict | None = None, extra_meta: dict | None = None) -> Path:
        from dataclasses import asdict

        from irobotics.checkpoint import save_checkpoint

        config = {"agent": asdict(self.cfg), "vocab": self.vocab.to_list(), "max_tokens": self.max_tokens}
        return save_checkpoint(directory, self.model.state_dict(), config, kind=KIND, experiment=experiment, step=step,
                               metrics=metrics, extra_meta=extra_meta)

    @classmethod
    def from_checkpoint(cls, ckpt) -> "ChitChat":
        vocab = Vocab(ckpt.config["vocab"])  # specials first (<pad> <unk> <bos> <eos>), then the training words
        bot = cls(vocab, ChitChatConfig(**ckpt.config["agent"]), max_tokens=int(ckpt.config.get("max_tokens", 30)))
        bot.model.load_state_dict(ckpt.tensors)
        bot.model.eval()
        return bot
