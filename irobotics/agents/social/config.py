"""Hyper-parameters of the social robot's Dueling DQN: those of the homeostatic one plus the warm start."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from irobotics.agents.dqn.config import DuelingDQNConfig


@dataclass
class SocialDDQNConfig(DuelingDQNConfig):
    name: str = "social_ddqn"
    init_from: Optional[str] = "checkpoints/homeostatic_ddqn"  # start from the Homeostatic-v0 policy (null: from scratch)
