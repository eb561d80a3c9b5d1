"""Config schemas of the VQG system: the model (``configs/agent/vqg.yaml``) and the generated scene data
(``configs/dataset/vqg_scenes.yaml``). Wu et al. 2019, Sections III-D and IV-C."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

from irobotics.errors import check


@dataclass
class VQGConfig:
    name: str = "vqg"
    # image encoder E_I (a narrower VGG-style net; see docs/VQG.md for the measured VGG16 cost)
    enc_blocks: list[list[int]] = field(default_factory=lambda: [[16], [32], [64, 64], [128, 128]])  # conv3x3 widths per block, 2x2 max-pool after each
    fc1: int = 512  # "fc1" width (VGG16: 4096); frozen after pretraining
    feature: int = 512  # the trainable FC on top of fc1 (paper: 512)
    pretrain_epochs: float = 5.0  # attribute pretraining of E_I (scene type, categories, colours, counts, slots)
    pretrain_batch: int = 64
    pretrain_lr: float = 3e-3  # Adam, cosine-decayed to 0
    # question model
    embed: int = 64
    hidden: int = 256  # E_z, G and D2 LSTM width
    latent: bool = True  # False: the plain LSTM captioner ablation (no E_z, no z, token sampling)
    latent_vars: int = 4  # K categorical latent variables ...
    latent_classes: int = 10  # ... of this many classes each
    tau_start: float = 1.0  # Gumbel-softmax temperature, annealed exponentially to tau_end
    tau_end: float = 0.5
    kl_weight: float = 1.0
    free_bits: float = 1.0  # nats per latent variable not penalised by the KL term
    hard_z: bool = False  # straight-through one-hot z in training (default: the relaxed Gumbel-softmax sample)
    ez_canonical: bool = True  # E_z reads the question's meaning in canonical phrasing (when the data has frames): z = what to ask, not how
    word_dropout: float = 0.3  # share of teacher-forced input words replaced by <unk> (makes G use z)
    kl_warmup: float = 0.2  # fraction of the steps over which the KL weight rises from 0
    use_d1: bool = True  # professor forcing discriminator (TextCNN over hidden sequences)
    use_d2: bool = True  # image-question relatedness discriminator (CNN-LSTM . image feature)
    lambda_d1: float = 0.02
    lambda_d2: float = 0.02
    adv_start: float = 0.7  # fraction of the steps trained by maximum likelihood only before the discriminators join
    soft_tau: float = 0.5  # temperature of the relaxed tokens fed back while free running
    straight_through: bool = True  # relaxed tokens are one-hot forward (softmax gradient)
    d_filters: int = 64  # D1 TextCNN filters per width (2, 3, 4); D2 CNN filters
    d_hidden: int = 128  # D2 LSTM width
    steps: int = 3500
    batch: int = 64
    lr: float = 1e-3
    d_lr: float = 5e-4
    grad_clip: float = 5.0
    max_len: int = 12  # tokens incl. the end token
    encoder_init: Optional[str] = None  # reuse the pretrained E_I (conv + fc1) of this checkpoint / run dir instead of pretraining
    # generation
    decode: str = "greedy"  # greedy: one question per noise sample; sample: tokens drawn at `temperature`
    temperature: float = 1.0
    min_logprob: Optional[float] = None  # drop generated questions whose mean token log-prob under G is lower (None: keep all)
    verify: bool = False  # perception check of generated questions (not in the paper): irobotics/agents/vqg/verify.py
    verify_threshold: float = 0.5  # presence probability above which the attribute head "sees" a category
    gen_seed: int = 0
    n_samples: int = 100
    # bookkeeping
    save_every: int = 500  # optimisation steps between resumable train states (both phases)
    log_every: int = 100
    monitor_images: int = 100  # validation images scored (DM/RI/RS) at every log_every*10 steps

    def __post_init__(self) -> None:
        check(self.name == "vqg", "agent.name", f"must be 'vqg', got {self.name!r}")
        check(len(self.enc_blocks) >= 1 and all(len(b) >= 1 and all(w >= 1 for w in b) for b in self.enc_blocks),
              "agent.enc_blocks", f"must be a non-empty list of non-empty lists of positive widths, got {self.enc_blocks}")
        for k in ("fc1", "feature", "pretrain_batch", "embed", "hidden", "latent_vars", "d_filters", "d_hidden", "steps", "batch", "log_every",
                  "save_every"):
            check(getattr(self, k) >= 1, f"agent.{k}", f"must be >= 1, got {getattr(self, k)}")
        check(self.latent_classes >= 2, "agent.latent_classes", f"must be >= 2, got {self.latent_classes}")
        check(self.pretrain_epochs >= 0, "agent.pretrain_epochs", f"must be >= 0, got {self.pretrain_epochs}")
        for k in ("pretrain_lr", "lr", "d_lr", "tau_start", "tau_end", "soft_tau", "temperature", "grad_clip"):
            check(getattr(self, k) > 0, f"agent.{k}", f"must be > 0, got {getattr(self, k)}")
        check(self.tau_end <= self.tau_start, "agent.tau_end", f"must be <= tau_start ({self.tau_start}), got {self.tau_end}")
        check(0 <= self.word_dropout < 1, "agent.word_dropout", f"must be in [0, 1), got {self.word_dropout}")
        for k in ("kl_weight", "lambda_d1", "lambda_d2", "free_bits"):
            check(getattr(self, k) >= 0, f"agent.{k}", f"must be >= 0, got {getattr(self, k)}")
        for k in ("kl_warmup", "adv_start"):
            check(0 <= getattr(self, k) <= 1, f"agent.{k}", f"must be in [0, 1], got {getattr(self, k)}")
        check(self.max_len >= 4, "agent.max_len", f"must be >= 4, got {self.max_len}")
        check(self.decode in ("greedy", "sample"), "agent.decode", f"must be 'greedy' or 'sample', got {self.decode!r}")
        check(self.latent or self.decode == "sample", "agent.decode",
              "the plain captioner (agent.latent=false) has no noise to vary: it needs decode=sample")
        check(self.min_logprob is None or self.min_logprob <= 0, "agent.min_logprob", f"must be <= 0 (a log-probability) or null, got {self.min_logprob}")
        check(0 < self.verify_threshold < 1, "agent.verify_threshold", f"must be in (0, 1), got {self.verify_threshold}")
        check(self.n_samples >= 1, "agent.n_samples", f"must be >= 1, got {self.n_samples}")
        check(self.monitor_images >= 0, "agent.monitor_images", f"must be >= 0, got {self.monitor_images}")
