"""Config schemas of the style-transfer systems (``configs/dataset/yelp.yaml``, ``configs/agent/{style_evaluators,
cross_aligned,mask_infill}.yaml``). Every field is checked in ``__post_init__``; errors name the field."""

from __future__ import annotations

from dataclasses import dataclass, field

from irobotics.errors import check


def _positive(obj, prefix: str, *names: str) -> None:
    for n in names:
        v = getattr(obj, n)
        check(v > 0, f"{prefix}.{n}", f"must be > 0, got {v}")


def _steps(obj, prefix: str, *names: str) -> None:
    for n in names:
        v = getattr(obj, n)
        check(v >= 0, f"{prefix}.{n}", f"must be >= 0, got {v}")


@dataclass
class JudgeConfig:
    """TextCNN sentiment classifier (Kim 2014): the transfer-accuracy judge."""

    emb_dim: int = 128
    filters: int = 100
    widths: list[int] = field(default_factory=lambda: [3, 4, 5])
    dropout: float = 0.5
    batch_size: int = 128
    steps: int = 3000
    lr: float = 1e-3


@dataclass
class LMConfig:
    """One-layer LSTM language model over both styles: the perplexity of transferred sentences."""

    emb_dim: int = 128
    hidden: int = 256
    dropout: float = 0.2
    batch_size: int = 128
    steps: int = 1000
    lr: float = 2e-3


@dataclass
class StyleEvaluatorsConfig:
    """``agent=style_evaluators``: trains the judge and the LM (``experiment=style_evaluators``)."""

    name: str = "style_evaluators"
    judge: JudgeConfig = field(default_factory=JudgeConfig)
    lm: LMConfig = field(default_factory=LMConfig)
    save_every: int = 200  # optimisation steps between resumable train states

    def __post_init__(self) -> None:
        check(self.name == "style_evaluators", "agent.name", f"must be 'style_evaluators', got {self.name!r}")
        _positive(self.judge, "agent.judge", "emb_dim", "filters", "batch_size", "lr")
        check(len(self.judge.widths) >= 1 and all(w >= 1 for w in self.judge.widths), "agent.judge.widths",
              f"needs >= 1 positive widths, got {list(self.judge.widths)}")
        check(0 <= self.judge.dropout < 1, "agent.judge.dropout", f"must be in [0, 1), got {self.judge.dropout}")
        _positive(self.lm, "agent.lm", "emb_dim", "hidden", "batch_size", "lr")
        check(0 <= self.lm.dropout < 1, "agent.lm.dropout", f"must be in [0, 1), got {self.lm.dropout}")
        _steps(self.judge, "agent.judge", "steps")
        _steps(self.lm, "agent.lm", "steps")
        _positive(self, "agent", "save_every")


@dataclass
class CrossAlignedConfig:
    """The paper's model (Section III-C, Fig. 5) and its ablations (Table IV).

    ``discriminator: n_plus_1`` is the paper's three-class D (reconstructed positive / reconstructed negative /
    transferred); ``two`` is Shen et al.'s pair of binary discriminators. ``style_autoencoder: false`` drops
    the style auto-encoder loss (the paper's "W/O style auto-encoder" row).
    """

    name: str = "cross_aligned"
    emb_dim: int = 128
    dim_y: int = 64  # style representation y = E_y(delta)
    dim_z: int = 256  # content z (top state of the two-layer LSTM E_z)
    dropout: float = 0.2
    discriminator: str = "n_plus_1"  # n_plus_1 | two
    style_autoencoder: bool = True
    cycle_weight: float = 1.0  # cycle-consistency loss (0: off)
    adv_weight: float = 1.0  # lambda of the adversarial loss
    style_ae_weight: float = 1.0
    d_filters: int = 128
    d_widths: list[int] = field(default_factory=lambda: [3, 4, 5])
    gumbel_tau: float = 0.1  # Gumbel-softmax temperature of the transferred (free-running) sequence
    straight_through: bool = False
    batch_size: int = 64  # per style (a step sees 2 x batch_size sentences)
    pretrain_steps: int = 300  # language-model pretraining of E_z and G (Ramachandran et al. 2017)
    ae_steps: int = 0  # auto-encoder warm-up (L_rec + L_styleAE) between LM pretraining and cross-aligned training
    steps: int = 1000  # cross-aligned training steps
    lr: float = 5e-4
    d_lr: float = 5e-4
    grad_clip: float = 30.0
    dev_every: int = 250  # steps between dev-set model selections (own-classifier accuracy and self-BLEU)
    select_by: str = "gm"  # gm: sqrt(accuracy % x self-BLEU) | accuracy
    dev_sentences: int = 200  # per style
    save_every: int = 100  # optimisation steps between resumable train states
    max_gen_len: int = 20  # decoding limit

    def __post_init__(self) -> None:
        check(self.name == "cross_aligned", "agent.name", f"must be 'cross_aligned', got {self.name!r}")
        check(self.discriminator in ("n_plus_1", "two"), "agent.discriminator", f"must be 'n_plus_1' or 'two', got {self.discriminator!r}")
        _positive(self, "agent", "emb_dim", "dim_y", "dim_z", "d_filters", "gumbel_tau", "batch_size", "lr", "d_lr",
                  "grad_clip", "dev_every", "dev_sentences", "save_every", "max_gen_len")
        _steps(self, "agent", "pretrain_steps", "ae_steps", "steps")
        check(self.select_by in ("gm", "accuracy"), "agent.select_by", f"must be 'gm' or 'accuracy', got {self.select_by!r}")
        for n in ("cycle_weight", "adv_weight", "style_ae_weight"):
            check(getattr(self, n) >= 0, f"agent.{n}", f"must be >= 0, got {getattr(self, n)}")
        check(0 <= self.dropout < 1, "agent.dropout", f"must be in [0, 1), got {self.dropout}")
        check(len(self.d_widths) >= 1 and all(w >= 1 for w in self.d_widths), "agent.d_widths", f"got {list(self.d_widths)}")


@dataclass
class MaskInfillConfig:
    """The stronger model: style-marker masking (Li et al. 2018 salience) + a style-conditioned masked LM
    (Wu et al. 2019 "Mask and Infill"), candidates re-ranked by the model's own bag-of-n-grams classifier."""

    name: str = "mask_infill"
    ngram: int = 3  # longest marker n-gram
    smoothing: float = 1.0  # lambda of the salience ratio (count(u, s) + lambda) / (count(u, s') + lambda)
    thresholds: list[float] = field(default_factory=lambda: [15.0, 5.0, 2.5])  # gamma per candidate, strictest first
    min_ngram_count: int = 5
    d_model: int = 256
    layers: int = 2
    heads: int = 4
    dropout: float = 0.1
    mask_prob: float = 0.15  # extra random masking of non-marker tokens during training
    max_masks: int = 6
    fill_passes: int = 2  # iterative infilling passes (most confident masks first)
    batch_size: int = 128
    steps: int = 2000
    lr: float = 5e-4
    warmup: int = 200
    save_every: int = 300  # optimisation steps between resumable train states
    accept_prob: float = 0.5  # a candidate is accepted once the own classifier gives the target style >= this
    top_k_edits: list[int] = field(default_factory=lambda: [1, 2, 3])  # minimal-edit candidates: mask the k most salient words
    style_boost: float = 2.0  # fills: MLM log-prob + style_boost * clip(log target salience, 0, 3)

    def __post_init__(self) -> None:
        check(self.name == "mask_infill", "agent.name", f"must be 'mask_infill', got {self.name!r}")
        _positive(self, "agent", "ngram", "smoothing", "min_ngram_count", "d_model", "layers", "heads", "max_masks",
                  "fill_passes", "batch_size", "lr", "save_every")
        _steps(self, "agent", "steps", "warmup")
        check(self.d_model % self.heads == 0, "agent.heads", f"must divide d_model={self.d_model}, got {self.heads}")
        check(len(self.thresholds) >= 1 and all(t > 1 for t in self.thresholds) and list(self.thresholds) == sorted(self.thresholds, reverse=True),
              "agent.thresholds", f"need decreasing values > 1, got {list(self.thresholds)}")
        check(0 <= self.mask_prob < 1, "agent.mask_prob", f"must be in [0, 1), got {self.mask_prob}")
        check(0 <= self.dropout < 1, "agent.dropout", f"must be in [0, 1), got {self.dropout}")
        check(0 < self.accept_prob < 1, "agent.accept_prob", f"must be in (0, 1), got {self.accept_prob}")
        check(all(k >= 1 for k in self.top_k_edits), "agent.top_k_edits", f"need values >= 1, got {list(self.top_k_edits)}")
        check(self.style_boost >= 0, "agent.style_boost", f"must be >= 0, got {self.style_boost}")
