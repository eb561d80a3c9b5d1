"""Config schemas of the datasets (``configs/dataset/*.yaml``, placed at ``cfg.data``): the FSS-CNN's digits
and laser-line terrain patterns, the Yelp sentences of the style transfer, the generated VQG scenes. Every
field is checked in ``__post_init__``; errors name the field (``data.FIELD``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

from irobotics.errors import check


def _positive(obj, prefix: str, *names: str) -> None:
    for n in names:
        v = getattr(obj, n)
        check(v > 0, f"{prefix}.{n}", f"must be > 0, got {v}")


@dataclass
class DigitsDataConfig:
    """``configs/dataset/digits.yaml``: the digit experiment (Simulation 2)."""

    name: str = "digits"
    threshold: float = 0.4  # binarization of the resized digits
    test_images: Optional[str] = None  # any IDX image file to score; default: the vendored held-out 2,000
    test_labels: Optional[str] = None
    budgets: list[int] = field(default_factory=lambda: [10, 20, 30, 50, 100, 300, 1000])
    seeds: int = 5  # learning-curve repetitions (presentation orders)
    train_patterns: int = 1000  # presented patterns for the published checkpoint
    cnn_steps: int = 300  # Adam steps of the small-CNN baseline per budget

    def __post_init__(self) -> None:
        check(0.0 < self.threshold < 1.0, "data.threshold", f"must be in (0, 1), got {self.threshold}")
        check((self.test_images is None) == (self.test_labels is None), "data.test_images",
              "give both data.test_images and data.test_labels, or neither")
        check(len(self.budgets) >= 1 and all(0 < b <= 6000 for b in self.budgets) and list(self.budgets) == sorted(self.budgets),
              "data.budgets", f"must be increasing, each in 1..6000 (the training pool), got {list(self.budgets)}")
        check(self.seeds >= 1, "data.seeds", f"must be >= 1, got {self.seeds}")
        check(1 <= self.train_patterns <= 6000, "data.train_patterns", f"must be in 1..6000, got {self.train_patterns}")
        check(self.cnn_steps >= 1, "data.cnn_steps", f"must be >= 1, got {self.cnn_steps}")


@dataclass
class TerrainDataConfig:
    """``configs/dataset/terrain.yaml``: the laser-line terrain experiment (Simulation 1 and the learning curve)."""

    name: str = "terrain"
    held_out: int = 2000  # randomized held-out patterns, generated from eval.seed_base
    budgets: list[int] = field(default_factory=lambda: [4, 8, 12, 20, 30, 50])
    seeds: int = 5
    train_patterns: int = 50  # the published checkpoint: the 12 paper patterns, then randomized ones
    active_pool: int = 500  # unlabelled patterns per seed for the active-presentation curve (0: no such curve)
    cnn_steps: int = 300  # Adam steps of the small-CNN baseline per budget
    max_shift: int = 1
    scale_min: float = 0.92
    scale_max: float = 1.08
    drop: float = 0.03
    spurious: int = 1

    def __post_init__(self) -> None:
        check(self.held_out >= 1, "data.held_out", f"must be >= 1, got {self.held_out}")
        check(len(self.budgets) >= 1 and all(b > 0 for b in self.budgets) and list(self.budgets) == sorted(self.budgets),
              "data.budgets", f"must be increasing and positive, got {list(self.budgets)}")
        check(self.seeds >= 1, "data.seeds", f"must be >= 1, got {self.seeds}")
        check(self.train_patterns >= 12, "data.train_patterns", f"must be >= 12 (the paper set), got {self.train_patterns}")
        check(self.active_pool == 0 or self.active_pool >= max(self.budgets), "data.active_pool",
              f"must be 0 (off) or at least the largest budget ({max(self.budgets)}), got {self.active_pool}")
        check(self.cnn_steps >= 1, "data.cnn_steps", f"must be >= 1, got {self.cnn_steps}")
        check(0 <= self.max_shift <= 4, "data.max_shift", f"must be in 0..4, got {self.max_shift}")
        check(0 < self.scale_min <= self.scale_max, "data.scale_min", f"need 0 < scale_min <= scale_max, got {self.scale_min}, {self.scale_max}")
        check(0.0 <= self.drop < 1.0, "data.drop", f"must be in [0, 1), got {self.drop}")
        check(self.spurious >= 0, "data.spurious", f"must be >= 0, got {self.spurious}")


@dataclass
class YelpDataConfig:
    """The Yelp data, the test files and the evaluators (judge TextCNN and language model) used by eval."""

    name: str = "yelp"
    max_len: int = 15  # training sentences with more tokens are dropped (paper: 15)
    min_count: int = 5  # words seen fewer times in training become <unk> (paper: 5)
    max_tokens: int = 30  # inference: longer inputs are truncated to this many tokens (never dropped)
    test_files: list[str] = field(default_factory=list)  # [negative_file, positive_file]; empty: the vendored dev split
    reference_file: Optional[str] = None  # source<TAB>reference lines -> BLEU against references
    max_test: int = 0  # score only the first N sentences of each style (0: all)
    examples: int = 6  # examples per direction in the report (Table V)
    batch_size: int = 500  # inference batch
    judge_checkpoint: str = "checkpoints/style_evaluators/judge"  # the TextCNN evaluator (transfer accuracy)
    lm_checkpoint: str = "checkpoints/style_evaluators/lm"  # the language model (perplexity)

    def __post_init__(self) -> None:
        check(self.name == "yelp", "data.name", f"must be 'yelp', got {self.name!r}")
        _positive(self, "data", "max_len", "min_count", "max_tokens", "batch_size")
        check(len(self.test_files) in (0, 2), "data.test_files", f"needs [negative_file, positive_file], got {list(self.test_files)}")
        check(self.max_test >= 0, "data.max_test", f"must be >= 0, got {self.max_test}")
        check(self.examples >= 0, "data.examples", f"must be >= 0, got {self.examples}")


@dataclass
class EasyVQAConfig:
    """easy-VQA 1.0 (``easy-vqa`` on PyPI, MIT; :mod:`irobotics.datasets.easy_vqa`): 4,000 train / 1,000 test images."""

    name: str = "easy_vqa"
    val_images: int = 400  # the last train images, held apart for choosing the decoding (never trained on)
    answerer: str = "checkpoints/vqa_answerer_easyvqa"  # the independent VQA answerer that judges answerability
    test_limit: Optional[int] = None  # score the first N test images only (None: all 1,000)
    examples: int = 8  # test images drawn with their generated questions in the report

    def __post_init__(self) -> None:
        check(self.name == "easy_vqa", "data.name", f"must be 'easy_vqa', got {self.name!r}")
        check(1 <= self.val_images < 4000, "data.val_images", f"must be in [1, 3999], got {self.val_images}")
        check(self.test_limit is None or self.test_limit >= 1, "data.test_limit", f"must be >= 1 or null, got {self.test_limit}")
        check(self.examples >= 0, "data.examples", f"must be >= 0, got {self.examples}")


@dataclass
class VQGScenesConfig:
    """Generated scenes with scene graphs and 3-5 questions each (:mod:`irobotics.datasets.scenes`)."""

    name: str = "vqg_scenes"
    image_size: int = 64
    seed: int = 0  # seed of the fixed train / val / test splits
    train_size: int = 20_000
    val_size: int = 2_000
    test_size: int = 500
    test_seed: Optional[int] = None  # a fresh test split from this seed (scenes nobody tuned on)
    q_min: int = 3
    q_max: int = 5
    examples: int = 8  # test images drawn with their generated questions in the report (Fig. 10)
    real_images: Optional[str] = None  # eval also on real VQG-format data: an image folder ...
    real_annotations: Optional[str] = None  # ... and its CSV / JSON of questions (BLEU and distinct only: no scene graph)

    def __post_init__(self) -> None:
        check(self.name == "vqg_scenes", "data.name", f"must be 'vqg_scenes', got {self.name!r}")
        check(32 <= self.image_size <= 256, "data.image_size", f"must be in [32, 256], got {self.image_size}")
        for k in ("train_size", "val_size", "test_size"):
            check(getattr(self, k) >= 1, f"data.{k}", f"must be >= 1, got {getattr(self, k)}")
        check(1 <= self.q_min <= self.q_max, "data.q_min", f"need 1 <= q_min <= q_max, got {self.q_min}, {self.q_max}")
        check(self.examples >= 0, "data.examples", f"must be >= 0, got {self.examples}")
        check((self.real_images is None) == (self.real_annotations is None), "data.real_images",
              "give both data.real_images and data.real_annotations, or neither")
