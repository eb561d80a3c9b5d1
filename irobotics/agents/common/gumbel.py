"""Gumbel-softmax: the continuous relaxation of a categorical sample (Jang et al. 2017), used by two parts of
Wu et al., iRobotics 2(3) 2019:

* text style transfer (Sections II-B, III-C): the cross-aligned generator feeds back the relaxed sample of each
  token while it runs free (professor forcing, following Shen et al. 2017's continuous relaxation);
* visual question generation (Sections II-C, III-D): E_z's categorical latent code z (reparameterisation) and
  the relaxed samples of its uniform prior at generation time.

``gumbel_softmax(logits, tau)`` = ``softmax((logits + g) / tau)`` over the last axis, with ``g = -log(-log U)``,
``U ~ Uniform(0, 1)``: a differentiable sample whose distribution approaches one-hot samples of
``softmax(logits)`` as ``tau -> 0``. With ``hard=True`` the forward value is the one-hot ``argmax`` of the relaxed
sample and the gradient is the relaxed sample's (straight-through: ``y_hard - y_soft.detach() + y_soft``).

Each call draws one ``torch.rand`` of the logits' shape, dtype and device, from ``generator`` when one is given
(seeded sampling) and from torch's global generator otherwise. Two guards keep ``log`` away from zero; from the
same uniform draw they give slightly different noise, so a caller always passes the same one: ``clamp=None``
adds ``eps`` inside both logarithms (style transfer), ``clamp=(lo, hi)`` clips ``U`` to ``[lo, hi]`` first (VQG).
"""

from __future__ import annotations

import torch


def gumbel_noise(shape, generator: torch.Generator | None = None, *, dtype: torch.dtype | None = None, device=None,
                 eps: float = 1e-10, clamp: tuple[float, float] | None = None) -> torch.Tensor:
    """Standard Gumbel noise ``-log(-log U)`` of ``shape`` (guarded by ``eps`` or by ``clamp``, see the module)."""
    u = torch.rand(shape, generator=generator, dtype=dtype, device=device)
    if clamp is not None:
        return -torch.log(-torch.log(u.clamp(*clamp)))
    return -torch.log(-torch.log(u + eps) + eps)


def gumbel_softmax(logits: torch.Tensor, tau: float = 1.0, hard: bool = False, *, generator: torch.Generator | None = None,
                   noise: torch.Tensor | None = None, eps: float = 1e-10, clamp: tuple[float, float] | None = None) -> torch.Tensor:
    """Relaxed (``hard=False``) or straight-through (``hard=True``) Gumbel-softmax sample over the last axis.

    ``noise`` replaces the Gumbel draw (then nothing is drawn); ``generator``, ``eps`` and ``clamp`` are those of
    :func:`gumbel_noise`.
    """
    if tau <= 0:
        raise ValueError(f"gumbel_softmax: tau must be > 0, got {tau}")
    if noise is None:
        noise = gumbel_noise(logits.shape, generator, dtype=logits.dtype, device=logits.device, eps=eps, clamp=clamp)
    soft = torch.softmax((logits + noise) / tau, dim=-1)
    if not hard:
        return soft
    one_hot = torch.zeros_like(soft).scatter_(-1, soft.argmax(dim=-1, keepdim=True), 1.0)
    return one_hot - soft.detach() + soft
