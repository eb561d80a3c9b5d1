"""E_I's attribute pretraining targets, head and loss (Wu et al. 2019, Section III-D; the paper's VGG16 is
ImageNet-pretrained, here the conv blocks and fc1 learn the scene graphs' attributes instead): scene type,
which categories are present, and per present category its colour, count (1-4) and left-to-right slot.

Used by the training (:mod:`irobotics.agents.vqg.train`), by the perception check of generated questions
(:mod:`irobotics.agents.vqg.verify`, which reads the head's predictions) and by the generator when its
checkpoint holds the head.
"""

from __future__ import annotations

from typing import Sequence

import torch
from torch.nn import functional as F

from irobotics.agents.vqg.model import AttributeHead
from irobotics.datasets.scenes import ALL_CATEGORIES, COLOUR_NAMES, MAX_COUNT, MAX_GROUPS, SCENES, SceneGraph


def attribute_targets(graphs: Sequence[SceneGraph]) -> dict[str, torch.Tensor]:
    """Pretraining targets: scene (B,), present (B, C), colour / count / slot (B, C) with -1 where absent."""
    B, C = len(graphs), len(ALL_CATEGORIES)
    cat_i = {c: i for i, c in enumerate(ALL_CATEGORIES)}
    scene = torch.tensor([SCENES.index(g.scene) for g in graphs])
    present = torch.zeros(B, C)
    colour, count, slot = (torch.full((B, C), -1, dtype=torch.long) for _ in range(3))
    for b, g in enumerate(graphs):
        for grp in g.groups:
            i = cat_i[grp.category]
            present[b, i] = 1
            colour[b, i] = COLOUR_NAMES.index(grp.colour)
            count[b, i] = grp.count - 1
            slot[b, i] = grp.slot
    return {"scene": scene, "present": present, "colour": colour, "count": count, "slot": slot}


def single_object_targets(categories: Sequence[str], colours: Sequence[str], category_names: Sequence[str],
                          colour_names: Sequence[str]) -> dict[str, torch.Tensor]:
    """:func:`attribute_targets`' layout for images that hold one object each (easy-VQA: one shape of one colour): one
    scene type, the object's category present, its colour, count 1, slot 0."""
    B, C = len(categories), len(category_names)
    present = torch.zeros(B, C)
    colour, count, slot = (torch.full((B, C), -1, dtype=torch.long) for _ in range(3))
    for b, (cat, col) in enumerate(zip(categories, colours, strict=True)):
        i = list(category_names).index(cat)
        present[b, i] = 1
        colour[b, i] = list(colour_names).index(col)
        count[b, i] = 0
        slot[b, i] = 0
    return {"scene": torch.zeros(B, dtype=torch.long), "present": present, "colour": colour, "count": count, "slot": slot}


def single_object_head(cfg, n_categories: int, n_colours: int) -> AttributeHead:
    """The pretraining head of :func:`single_object_targets`."""
    return AttributeHead(cfg.fc1, 1, n_categories, n_colours, 1, 1)


def attribute_head(cfg) -> AttributeHead:
    return AttributeHead(cfg.fc1, len(SCENES), len(ALL_CATEGORIES), len(COLOUR_NAMES), MAX_COUNT, MAX_GROUPS)


def attribute_loss(out, t: dict[str, torch.Tensor]) -> tuple[torch.Tensor, dict[str, float]]:
    s, p, col, cnt, slot = out
    losses = {"scene": F.cross_entropy(s, t["scene"]), "present": F.binary_cross_entropy_with_logits(p, t["present"])}
    for name, lg in (("colour", col), ("count", cnt), ("slot", slot)):
        losses[name] = F.cross_entropy(lg.flatten(0, 1), t[name].flatten(), ignore_index=-1)
    return sum(losses.values()), {k: float(v.detach()) for k, v in losses.items()}
