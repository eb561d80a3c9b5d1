"""Configuration of ``irobotics/SocialRobot-v0``: the homeostatic robot's fields (all of
:class:`~irobotics.envs.homeostatic.config.HomeostaticConfig`, the same defaults) plus the scene, the user and
the frozen models' outputs. Every value is a design choice of this project (the paper gives none)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from irobotics.envs.homeostatic.config import HomeostaticConfig
from irobotics.errors import check

DEFAULT_CACHE = "checkpoints/social_robot_ddqn/model_cache.json"


@dataclass
class SocialRobotConfig(HomeostaticConfig):
    name: str = "social_robot"
    # --- the scene the camera sees ---------------------------------------------------------------
    scene_seed: int = 7_000_000  # scene pool: generated from the seeds scene_seed .. scene_seed + n_scenes - 1
    n_scenes: int = 64
    scene_steps: int = 250  # the robot sees a new scene of the pool every so many steps (and at reset)
    question_draws: int = 16  # an ask draws one of this many VQG noise seeds per scene ...
    vqg_samples: int = 10  # ... and asks the first not yet asked of the distinct questions of that many noise samples
    # --- the user's utterances -------------------------------------------------------------------
    utterance_split: str = "dev"  # the dialogue pairs the user's utterances come from (train / dev / test)
    # --- how the user answers the robot's speech ---------------------------------------------------
    irrelevant_negative: float = 0.25  # feedback -1 w.p. this after an irrelevant question (a relevant one: user_positive / user_negative)
    chat_positive_if_positive: float = 0.4  # feedback +1 / -1 to a reply the judge reads as positive ...
    chat_negative_if_positive: float = 0.05
    chat_positive_if_negative: float = 0.05  # ... and to one it reads as negative
    chat_negative_if_negative: float = 0.35
    cheer_up: bool = True  # the paper's rule: a user in a negative emotion gets the positive style
    cheer_up_prob: float = 0.5  # a positive reply lifts a user's negative emotion to neutral w.p. this
    hurt_prob: float = 0.3  # a negative reply lowers the user's emotion by one w.p. this
    # --- the frozen models ------------------------------------------------------------------------
    cache: Optional[str] = DEFAULT_CACHE  # their outputs per scene / utterance (fast mode); null: call the models
    vqg_checkpoint: str = "checkpoints/vqg"
    chitchat_checkpoint: str = "checkpoints/chitchat_chatterbot"  # the seq2seq the published model cache and DDQN were made with
    translator_checkpoint: str = "checkpoints/style_transfer"
    judge_checkpoint: str = "checkpoints/style_evaluators/judge"

    def __post_init__(self) -> None:
        super().__post_init__()
        check(0 <= self.scene_seed < 2**62, "env.scene_seed", f"must be in [0, 2**62), got {self.scene_seed}")
        for k in ("n_scenes", "scene_steps", "question_draws", "vqg_samples"):
            check(getattr(self, k) >= 1, f"env.{k}", f"must be >= 1, got {getattr(self, k)}")
        check(self.utterance_split in ("train", "dev", "test"), "env.utterance_split",
              f"must be train, dev or test, got {self.utterance_split!r}")
        for k in ("irrelevant_negative", "cheer_up_prob", "hurt_prob"):
            check(0 <= getattr(self, k) <= 1, f"env.{k}", f"must be a probability in [0, 1], got {getattr(self, k)}")
        for a, b in (("chat_positive_if_positive", "chat_negative_if_positive"), ("chat_positive_if_negative", "chat_negative_if_negative")):
            pa, pb = getattr(self, a), getattr(self, b)
            check(pa >= 0 and pb >= 0 and pa + pb <= 1, f"env.{a}/{b}", f"need non-negative probabilities summing to <= 1, got {pa} and {pb}")
