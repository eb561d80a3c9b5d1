"""Config schema of the FSS-CNN classifier of Hwang and Hwang (``configs/agent/fss_cnn.yaml``)."""

from __future__ import annotations

from dataclasses import dataclass, field

from irobotics.errors import check


@dataclass
class FSSCNNConfig:
    name: str = "fss_cnn"
    epsilon: float = 0.5  # eq. (3) bias (paper: 0.5)
    vigilance: list[float] = field(default_factory=lambda: [0.6, 0.4, 0.9])  # V per SOS stage 1, 2, 3 (paper: 0.1, 0.4, 0.9; see docs/fss_cnn.md)
    maxnet_eta_scale: float = 0.9  # MAXNET eta = scale / p, so eta < 1/p always holds (Lippmann's bound)
    prune_eta: float = 0.1  # Step 7: Pr_j <- Pr_j - prune_eta * (Pr_j - prune_min)
    prune_min: float = 0.95  # Step 7: Pr_min (the largest deactivation probability is 1 - Pr_min)
    seed_cell: int = 5  # receptive field of a stage-1 seed cell (k x k), odd
    window2: int = 3  # stage-2 window over the C1 planes (k x k x K1), odd
    theta1: float = 0.7  # S1-cell threshold on the kernel/patch cosine
    theta2: float = 0.5  # S2-cell threshold
    c1_weight: float = 1.0  # norm of the C1 part of the top stage's input
    c2_weight: float = 0.0  # norm of the C2 part
    global_weight: float = 0.0  # norm of the whole-retina part (each S1/S2 plane's maximum over positions)
    max_planes1: int = 32  # capacity of SOS stage 1 (= S1 planes)
    max_planes2: int = 96  # capacity of SOS stage 2 (= S2 planes)
    plastic_patterns: int = 30  # training-phase patterns during which stages 1-2 learn (-1: always)
    center: bool = True  # geometric-mean centring of the whole pattern before stage 1
    # the training phase also teaches the top stage the pattern's deformed variants (cnn.deformed_variants):
    augment_shift: int = 0  # every shift by up to this many pixels per axis (0: none)
    augment_scales: list[float] = field(default_factory=list)  # and these scalings about the centre (e.g. [0.93, 1.07])

    def __post_init__(self) -> None:
        check(self.name == "fss_cnn", "agent.name", f"must be 'fss_cnn', got {self.name!r}")
        check(self.epsilon > 0, "agent.epsilon", f"must be > 0, got {self.epsilon}")
        check(len(self.vigilance) == 3, "agent.vigilance", f"needs one value per SOS stage (3), got {list(self.vigilance)}")
        for i, v in enumerate(self.vigilance):
            check(0.0 < v <= 1.0, f"agent.vigilance[{i}]", f"must be in (0, 1], got {v}")
        check(0.0 < self.maxnet_eta_scale < 1.0, "agent.maxnet_eta_scale",
              f"must be in (0, 1): MAXNET needs eta = scale/p < 1/p, got {self.maxnet_eta_scale}")
        check(0.0 <= self.prune_eta <= 1.0, "agent.prune_eta", f"must be in [0, 1], got {self.prune_eta}")
        check(0.0 <= self.prune_min <= 1.0, "agent.prune_min", f"must be in [0, 1], got {self.prune_min}")
        check(self.seed_cell in (3, 5, 7, 9), "agent.seed_cell", f"must be 3, 5, 7 or 9, got {self.seed_cell}")
        check(self.window2 in (1, 3, 5), "agent.window2", f"must be 1, 3 or 5, got {self.window2}")
        check(0.0 <= self.theta1 < 1.0, "agent.theta1", f"must be in [0, 1), got {self.theta1}")
        check(0.0 <= self.theta2 < 1.0, "agent.theta2", f"must be in [0, 1), got {self.theta2}")
        for name in ("c1_weight", "c2_weight", "global_weight"):
            check(getattr(self, name) >= 0, f"agent.{name}", f"must be >= 0, got {getattr(self, name)}")
        check(self.c1_weight + self.c2_weight + self.global_weight > 0, "agent.c1_weight", "the three feature weights cannot all be 0")
        check(self.max_planes1 >= 1, "agent.max_planes1", f"must be >= 1, got {self.max_planes1}")
        check(self.max_planes2 >= 1, "agent.max_planes2", f"must be >= 1, got {self.max_planes2}")
        check(self.augment_shift in (0, 1, 2), "agent.augment_shift", f"must be 0, 1 or 2 (pixels), got {self.augment_shift}")
        for i, z in enumerate(self.augment_scales):
            check(0.5 <= z <= 2.0 and z != 1.0, f"agent.augment_scales[{i}]", f"must be in [0.5, 2] and not 1, got {z}")
        check(self.plastic_patterns >= -1, "agent.plastic_patterns", f"must be >= -1, got {self.plastic_patterns}")
