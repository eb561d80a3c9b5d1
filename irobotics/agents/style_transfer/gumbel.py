"""Gumbel-softmax relaxation of sampled tokens (Jang et al. 2017; Wu et al. 2019 Section III-C, following Shen et
al. 2017's continuous relaxation) and its straight-through variant.

``gumbel_softmax(logits, tau)`` = ``softmax((logits + g) / tau)`` with ``g = -log(-log U)``, ``U ~ Uniform(0, 1)``:
a differentiable sample whose distribution approaches one-hot samples of ``softmax(logits)`` as ``tau -> 0``.
With ``hard=True`` the forward value is the one-hot ``argmax`` of the relaxed sample, and the gradient is the
relaxed sample's (straight-through: ``y_hard - y_soft.detach() + y_soft``).
"""

from __future__ import annotations

import torch


def gumbel_noise(shape, generator: torch.Generator | None = None, device=None, eps: float = 1e-10) -> torch.Tensor:
    u = torch.rand(shape, generator=generator, device=device)
    return -torch.log(-torch.log(u + eps) + eps)


def gumbel_softmax(logits: torch.Tensor, tau: float = 1.0, hard: bool = False, noise: torch.Tensor | None = None,
                   generator: torch.Generator | None = None) -> torch.Tensor:
    """Relaxed (``hard=False``) or straight-through (``hard=True``) Gumbel-softmax sample over the last axis."""
    if tau <= 0:
        raise ValueError(f"gumbel_softmax: tau must be > 0, got {tau}")
    g = gumbel_noise(logits.shape, generator, logits.device) if noise is None else noise
    soft = torch.softmax((logits + g) / tau, dim=-1)
    if not hard:
        return soft
    index = soft.argmax(dim=-1, keepdim=True)
    one_hot = torch.zeros_like(soft).scatter_(-1, index, 1.0)
    return one_hot - soft.detach() + soft
