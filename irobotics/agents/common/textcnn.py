"""TextCNN (Kim 2014): parallel 1-D convolutions of several widths over a ``(B, T, D)`` sequence, each feature
max-pooled over time, one linear layer on top. Used by two parts of Wu et al., iRobotics 2(3) 2019:

* text style transfer (Sections II-B, III-C, IV-B): the sentiment judge (over word embeddings) and the
  cross-aligned discriminator D (over generator hidden states). Wide convolutions (``padding = width - 1``)
  and positions beyond each sequence's length zeroed first, so padding never changes a score;
* visual question generation (Section III-D): D1, the professor-forcing discriminator over G's hidden states
  (valid convolutions, ``wide=False``, no dropout, one logit, ``split_ties=True``).

Max-pooling over time often meets ties (padded or masked windows all give the same value): by default the
gradient goes to one of the tied positions (``torch.max``); ``split_ties=True`` shares it evenly among them
(``torch.amax``). The forward values are the same; each model keeps the one it was trained with.

The parameters are ``convs.{i}.weight`` / ``convs.{i}.bias`` (one convolution per width, in order) and
``out.weight`` / ``out.bias``, the names of the published judge's state dict.
"""

from __future__ import annotations

from typing import Sequence

import torch
import torch.nn.functional as F
from torch import nn


def length_mask(lengths: torch.Tensor, T: int) -> torch.Tensor:
    """``(B, T)`` bool: True at the positions before each sequence's length."""
    return torch.arange(T, device=lengths.device)[None, :] < lengths[:, None]


class TextCNN(nn.Module):
    def __init__(self, in_dim: int, n_classes: int, widths: Sequence[int] = (3, 4, 5), filters: int = 100, dropout: float = 0.5,
                 wide: bool = True, split_ties: bool = False):
        super().__init__()
        self.split_ties = split_ties
        self.convs = nn.ModuleList([nn.Conv1d(in_dim, filters, w, padding=w - 1 if wide else 0) for w in widths])
        self.drop = nn.Dropout(dropout)
        self.out = nn.Linear(filters * len(widths), n_classes)

    def forward(self, x: torch.Tensor, lengths: torch.Tensor | None = None) -> torch.Tensor:
        """Class logits ``(B, n_classes)`` of the sequences ``x`` ``(B, T, in_dim)`` (``lengths``: zero the rest)."""
        if lengths is not None:
            x = x * length_mask(lengths, x.shape[1]).unsqueeze(-1).to(x.dtype)
        h = x.transpose(1, 2)
        acts = [F.relu(c(h)) for c in self.convs]
        feats = torch.cat([a.amax(dim=2) if self.split_ties else a.max(dim=2).values for a in acts], dim=1)
        return self.out(self.drop(feats))

    def logit(self, x: torch.Tensor, lengths: torch.Tensor | None = None) -> torch.Tensor:
        """The one logit ``(B,)`` of a binary TextCNN (``n_classes == 1``)."""
        return self(x, lengths).squeeze(-1)
