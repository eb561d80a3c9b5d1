"""Perception check of generated questions: an addition to the paper, on when ``agent.verify`` is true.

The paper asks D2 (Section III-D) to make questions related to the image, and measures RI with human judges.
Here the generator can also check each question it produced against what its own image encoder sees: the
attribute head of E_I's pretraining (scene type, category presence, colour, count and slot per category; see
:mod:`irobotics.agents.vqg.attributes`) reads E_I's fc1 features, its predictions are assembled into a *perceived*
scene graph, and a question is kept only if

* it parses to a canonical meaning (:func:`irobotics.datasets.questions.parse`: G is trained on template
  questions only, so an unparseable output is a malformed question), and that meaning was not asked already
  (one question per meaning: the DM criterion of Wu et al. eq. 6 applied by the model to itself), and
* its presuppositions hold in the perceived graph (the category is seen, "why are there so many" needs a
  perceived count of 3 or more, "left of" the perceived order, ...: the same rules as eq. (7), applied to the
  perception, never to the ground truth).

When nothing survives, the scene-agnostic "what kind of place is this?" is returned. The check needs E_I's
attribute head in the checkpoint; ``python -m irobotics.tasks.vqg CHECKPOINT --out DIR`` fits it on the
frozen fc1 features of the training scenes (when the checkpoint has none), turns ``verify`` on and chooses the
decoding again on the validation scenes (what ``train.py`` does for a run with ``agent.verify=true``).
For real, free-form questions (``load_vqg_folder``) that do not follow the templates, leave ``verify`` off.
"""

from __future__ import annotations

from typing import Sequence

import torch

from irobotics.agents.vqg.attributes import attribute_loss, attribute_targets
from irobotics.agents.vqg.metrics import frame_true
from irobotics.datasets.questions import parse
from irobotics.datasets.scenes import ALL_CATEGORIES, COLOUR_NAMES, SCENES, ObjectGroup, SceneGraph

FALLBACK_QUESTION = "what kind of place is this?"


@torch.no_grad()
def perceived_graphs(head, fc1: torch.Tensor, threshold: float = 0.5) -> list[SceneGraph]:
    """Scene graphs read off the attribute head's predictions for fc1 features ``(B, fc1)``: the scene type,
    every category whose presence probability is >= ``threshold``, with its most likely colour, count, slot."""
    head.eval()
    s, p, col, cnt, slot = head(fc1)
    present = torch.sigmoid(p) >= threshold
    scene, col, cnt, slot = s.argmax(-1).tolist(), col.argmax(-1).tolist(), cnt.argmax(-1).tolist(), slot.argmax(-1).tolist()
    graphs = []
    for b in range(fc1.shape[0]):
        groups = [ObjectGroup(ALL_CATEGORIES[i], COLOUR_NAMES[col[b][i]], cnt[b][i] + 1, "unknown", slot[b][i])
                  for i in torch.nonzero(present[b]).flatten().tolist()]
        graphs.append(SceneGraph(SCENES[scene[b]], groups))
    return graphs


def verify_questions(questions: Sequence[str], graph: SceneGraph) -> list[str]:
    """The questions (in order) that parse, are the first of their meaning and are true of ``graph``."""
    kept, meanings = [], set()
    for q in questions:
        f = parse(q)
        if f is None or f in meanings or not frame_true(f, graph):
            continue
        meanings.add(f)
        kept.append(q)
    return kept or [FALLBACK_QUESTION]


def fit_head(head, fc1: torch.Tensor, graphs: Sequence[SceneGraph], *, steps: int = 3000, batch: int = 256, lr: float = 3e-3,
             seed: int = 0) -> dict[str, float]:
    """Train the attribute head alone on precomputed, frozen fc1 features (Adam, cosine decay); returns the
    last batch's losses."""
    g = torch.Generator().manual_seed(int(seed))
    targets = attribute_targets(graphs)
    opt = torch.optim.Adam(head.parameters(), lr=lr)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, steps)
    head.train()
    parts: dict[str, float] = {}
    for _ in range(steps):
        idx = torch.randint(0, fc1.shape[0], (batch,), generator=g)
        loss, parts = attribute_loss(head(fc1[idx.to(fc1.device)]), {k: v[idx].to(fc1.device) for k, v in targets.items()})
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
    head.eval()
    return parts
