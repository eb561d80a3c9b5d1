"""Hyper-parameters of the chit-chat seq2seq model (``configs/agent/chitchat.yaml``)."""

from __future__ import annotations

from dataclasses import dataclass

from irobotics.errors import check


@dataclass
class ChitChatConfig:
    """LSTM encoder-decoder with attention (Luong et al. 2015 "general" score, input feeding), trained with
    cross-entropy under teacher forcing; greedy decoding at inference."""

    name: str = "chitchat"
    embed: int = 128
    hidden: int = 256  # decoder width; the bidirectional encoder has hidden // 2 per direction
    dropout: float = 0.3
    lr: float = 2e-3
    batch_size: int = 32
    steps: int = 2500  # optimisation steps
    grad_clip: float = 5.0
    label_smoothing: float = 0.1
    max_reply_tokens: int = 30  # decoding stops after this many tokens
    dev_every: int = 250  # steps between dev evaluations (model selection by dev BLEU)
    save_every: int = 250  # steps between resumable train states
    log_every: int = 50

    def __post_init__(self) -> None:
        for k in ("embed", "hidden", "batch_size", "steps", "max_reply_tokens", "dev_every", "save_every", "log_every"):
            check(getattr(self, k) >= 1, f"agent.{k}", f"must be >= 1, got {getattr(self, k)}")
        check(self.hidden % 2 == 0, "agent.hidden", f"must be even (two encoder directions), got {self.hidden}")
        check(0.0 <= self.dropout < 1.0, "agent.dropout", f"must be in [0, 1), got {self.dropout}")
        check(self.lr > 0, "agent.lr", f"must be > 0, got {self.lr}")
        check(self.grad_clip > 0, "agent.grad_clip", f"must be > 0, got {self.grad_clip}")
        check(0.0 <= self.label_smoothing < 1.0, "agent.label_smoothing", f"must be in [0, 1), got {self.label_smoothing}")
