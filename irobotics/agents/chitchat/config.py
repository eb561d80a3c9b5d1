"""Hyper-parameters of the chit-chat models: the seq2seq model (``configs/agent/chitchat.yaml``), the response
ranker (``chitchat_ranker.yaml``) and the person-emotion reader (``person_emotion.yaml``)."""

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


@dataclass
class RankerConfig:
    """``configs/agent/chitchat_ranker.yaml``."""

    name: str = "chitchat_ranker"
    # chosen on dev hits@1: lr 1e-3 / weight decay 1e-4 peaked at 0.555 (step 400) then over-fitted; 3e-4 / 0.01 reached
    # 0.561 after 4 epochs, still rising
    lr: float = 3e-4
    weight_decay: float = 0.01
    batch_size: int = 512
    epochs: int = 6
    init_scale: float = 20.0
    candidates: int = 20  # hits@1 among this many (the true reply and candidates - 1 others)
    pool_size: int = 40000  # the most frequent filtered training replies first, then the rest by corpus order
    dev_every: int = 200  # optimisation steps between dev evaluations

    def __post_init__(self) -> None:
        for k in ("batch_size", "epochs", "candidates", "pool_size", "dev_every"):
            check(getattr(self, k) >= 1, f"agent.{k}", f"must be >= 1, got {getattr(self, k)}")
        check(self.candidates >= 2, "agent.candidates", f"must be >= 2, got {self.candidates}")
        check(self.lr > 0, "agent.lr", f"must be > 0, got {self.lr}")
        check(self.weight_decay >= 0, "agent.weight_decay", f"must be >= 0, got {self.weight_decay}")
        check(self.init_scale > 0, "agent.init_scale", f"must be > 0, got {self.init_scale}")


@dataclass
class EmotionConfig:
    """``configs/agent/person_emotion.yaml``."""

    name: str = "person_emotion"
    # chosen on the dev utterances (corpus_dev + robot_dev; never the test sets) over lr {0.003, 0.01, 0.03, 0.05} and
    # class weights {none, inverse frequency ** 0.5}, 600 epochs: lr 0.03 with the square-root weights, best dev 0.832
    # (the plain cross-entropy 0.816) at epoch 40
    lr: float = 0.03
    weight_decay: float = 0.01
    epochs: int = 300  # full-batch epochs
    dev_every: int = 10
    balance: float = 0.5  # class weights (1 / class frequency) ** balance, mean 1: 0 the plain cross-entropy, 1 balanced

    def __post_init__(self) -> None:
        check(self.lr > 0, "agent.lr", f"must be > 0, got {self.lr}")
        check(self.weight_decay >= 0, "agent.weight_decay", f"must be >= 0, got {self.weight_decay}")
        check(self.epochs >= 1, "agent.epochs", f"must be >= 1, got {self.epochs}")
        check(0 <= self.balance <= 1, "agent.balance", f"must be in [0, 1], got {self.balance}")
        check(self.dev_every >= 1, "agent.dev_every", f"must be >= 1, got {self.dev_every}")
