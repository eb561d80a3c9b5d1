"""Configuration of the homeostatic robot: dynamics, motivations, reward and mood parameters.

The paper (Wu et al. 2019, Sec. III-B) fixes the structure (six drives, three stimuli, Table II,
reward eqs. (2)-(3), mood eq. (4)) but not the numbers; every number here is a design choice of this
project, documented in :mod:`irobotics.envs.homeostatic.drives` and the README. A *personality* is a
choice of desired ranges and user preferences: another YAML in ``configs/env/``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from irobotics.errors import check

DRIVES = ("NEner", "NSaR", "NBel", "NEst", "NSA", "NCur")
STIMULI = ("SOver", "SHum", "SEnc")
MOTIVATIONS = ("survival", "rest", "relationship", "achievement", "social_interaction", "asking")
ACTIONS = ("charging", "resting", "finding_people", "singing_dancing", "asking_question", "chatting", "standing_by")
# Motivation (== drive) index each action serves; standing by serves none (-1).
ACTION_TARGET = (0, 1, 2, 3, 5, 4, -1)
STAND_BY = 6


def _six(values) -> list[float]:
    return list(values)


@dataclass
class HomeostaticConfig:
    name: str = "homeostatic"
    episode_steps: int = 1000  # the paper's "epoch"; truncation, never termination
    init_drive_max: float = 0.6  # drives start uniform in [0, init_drive_max]
    # --- drive dynamics (per step) -------------------------------------------------------------
    growth: list[float] = field(default_factory=lambda: _six([0.0096, 0.0064, 0.0088, 0.008, 0.0096, 0.0088]))
    growth_noise: float = 0.6  # growth is multiplied by U(1 - noise, 1 + noise)
    satisfy: list[float] = field(default_factory=lambda: _six([0.22, 0.20, 0.22, 0.22, 0.22, 0.22]))
    setup_efficacy: float = 0.3  # efficacy of the first step of a new activity (docking, approaching)
    no_human_factor: float = 0.25  # efficacy of singing / asking / chatting with nobody present
    energy_cost: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.02, 0.025, 0.008, 0.008, 0.0])
    # --- overheating (SOver) ---------------------------------------------------------------------
    heat: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.09, 0.12, 0.0, 0.0, 0.0])
    cooling: float = 0.02  # per step, any action
    rest_cooling: float = 0.25  # extra cooling while resting
    overheat_threshold: float = 0.7
    overheat_growth: float = 0.03  # extra NSaR growth per step while overheated
    # --- human presence (SHum) and encouragement (SEnc) -----------------------------------------
    human_arrive: float = 0.02
    human_leave: float = 0.06
    find_success: float = 0.7
    encourage_prob: float = 0.3  # per interactive action with a human present
    encourage_steps: int = 8  # satisfaction "lasts a while"
    encourage_growth_factor: float = 0.3  # social drives grow this much slower while encouraged
    # --- motivations (Table II): m = clip(d + W st) ---------------------------------------------
    # rows: motivations; columns: SOver, SHum, SEnc
    stimulus_weights: list[list[float]] = field(
        default_factory=lambda: [
            [0.0, 0.0, 0.0],
            [0.25, 0.0, 0.0],
            [0.0, -0.10, -0.05],
            [0.0, 0.05, -0.05],
            [0.0, 0.05, -0.05],
            [0.0, 0.05, -0.05],
        ]
    )
    # --- reward eqs. (2)-(3) --------------------------------------------------------------------
    desired_lower: list[float] = field(default_factory=lambda: _six([0.05] * 6))
    desired_upper: list[float] = field(default_factory=lambda: _six([0.6, 0.6, 0.65, 0.65, 0.65, 0.65]))
    kappa: float = 0.2  # small: acting (< kappa * 1.4) must never pay more than standing by secure (+1)
    lam: float = -0.5
    nu: int = 5  # standing by earns +1 only when all six motivations are in range
    # simulated user: probability of positive / negative feedback for each action while present
    user_positive: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.1, 0.4, 0.2, 0.3, 0.0])
    user_negative: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.05, 0.1, 0.2, 0.05, 0.0])
    # --- mood eq. (4) ----------------------------------------------------------------------------
    mood_weights: list[float] = field(default_factory=lambda: _six([0.25, 0.15, 0.15, 0.15, 0.15, 0.15]))
    mood_mu: float = 0.2
    mood_epsilon: float = 0.1
    mood_eta: float = 0.44
    emotion_change: float = 0.05  # per-step chance that a present human's emotion changes

    def __post_init__(self) -> None:
        six = {
            "growth": self.growth,
            "satisfy": self.satisfy,
            "desired_lower": self.desired_lower,
            "desired_upper": self.desired_upper,
            "mood_weights": self.mood_weights,
        }
        for key, values in six.items():
            check(len(values) == 6, f"env.{key}", f"needs 6 values (one per drive {DRIVES}), got {len(values)}")
        seven = {"energy_cost": self.energy_cost, "heat": self.heat, "user_positive": self.user_positive,
                 "user_negative": self.user_negative}
        for key, values in seven.items():
            check(len(values) == 7, f"env.{key}", f"needs 7 values (one per action {ACTIONS}), got {len(values)}")
        for key in ("growth", "satisfy", "energy_cost", "heat"):
            for i, v in enumerate(getattr(self, key)):
                check(v >= 0, f"env.{key}[{i}]", f"rates must be non-negative, got {v}")
        check(0 <= self.setup_efficacy <= 1, "env.setup_efficacy", f"must be in [0, 1], got {self.setup_efficacy}")
        for key in ("growth_noise", "cooling", "rest_cooling", "overheat_growth", "no_human_factor",
                    "encourage_growth_factor"):
            check(getattr(self, key) >= 0, f"env.{key}", f"must be non-negative, got {getattr(self, key)}")
        check(self.growth_noise <= 1, "env.growth_noise", f"must be in [0, 1], got {self.growth_noise}")
        for key in ("human_arrive", "human_leave", "find_success", "encourage_prob", "emotion_change",
                    "init_drive_max", "overheat_threshold"):
            v = getattr(self, key)
            check(0 <= v <= 1, f"env.{key}", f"must be a probability / level in [0, 1], got {v}")
        for i in range(7):
            p, n = self.user_positive[i], self.user_negative[i]
            check(p >= 0 and n >= 0 and p + n <= 1, f"env.user_positive[{i}]/user_negative[{i}]",
                  f"need non-negative probabilities summing to <= 1, got {p} and {n}")
        for i, (lo, hi) in enumerate(zip(self.desired_lower, self.desired_upper)):
            check(0 <= lo <= hi <= 1, f"env.desired_lower[{i}]/desired_upper[{i}]",
                  f"desired range of {MOTIVATIONS[i]} needs 0 <= lower <= upper <= 1, got [{lo}, {hi}]")
        check(0 < self.kappa < 1, "env.kappa", f"must be in (0, 1) (eq. 2), got {self.kappa}")
        check(self.lam < 0, "env.lam", f"lambda must be negative (eq. 2), got {self.lam}")
        check(0 <= self.nu < 6, "env.nu", f"must be an integer in [0, 5], got {self.nu}")
        check(self.episode_steps >= 1, "env.episode_steps", f"must be >= 1, got {self.episode_steps}")
        check(self.encourage_steps >= 0, "env.encourage_steps", f"must be >= 0, got {self.encourage_steps}")
        check(len(self.stimulus_weights) == 6 and all(len(r) == 3 for r in self.stimulus_weights),
              "env.stimulus_weights", "needs a 6x3 matrix (motivations x stimuli SOver, SHum, SEnc)")
        check(abs(sum(self.mood_weights) - 1) < 1e-6, "env.mood_weights",
              f"must sum to 1 (eq. 4), got {sum(self.mood_weights)}")
        check(all(w >= 0 for w in self.mood_weights), "env.mood_weights", "must be non-negative")
        lo, hi = -self.mood_mu - abs(self.mood_epsilon), 1.0 + abs(self.mood_epsilon)  # the range of v (eq. 4)
        check(lo < self.mood_eta < hi, "env.mood_eta",
              f"must lie inside the range of the mood value v, ({lo:g}, {hi:g}), or the mood never changes; got {self.mood_eta}")
