"""The divergence guard of every trainer: a non-finite loss, weight or gradient stops training with one clear
:class:`irobotics.errors.DivergenceError` (``"<trainer>: non-finite <what> at step <k>"``) before anything of
the diverged model is saved, so a checkpoint (best or last) never holds diverged weights.

* :func:`check_finite_values`: the scalar losses of one step (cheap: Python floats), every step;
* :func:`check_finite_params`: every parameter of a module, before a save and at the end;
* :func:`check_grad_norm`: the total gradient norm that ``torch.nn.utils.clip_grad_norm_`` returns.

:func:`irobotics.agents.common.training.train_loop` applies the first to whatever its step function returns;
the SB3 callbacks of :mod:`irobotics.agents.common.sb3` to SB3's recorded losses and the policy's weights.
"""

from __future__ import annotations

import math
from typing import Any, Iterable, Mapping

from irobotics.errors import DivergenceError


def _advice() -> str:
    return "lower agent.lr (or the loss's scale) or check the data; nothing of the diverged model was saved"


def check_finite_values(values: Mapping[str, Any], where: str, step: int) -> None:
    """Raise :class:`DivergenceError` if a value (a float or a 0-d tensor) is NaN or infinite."""
    for name, v in values.items():
        try:
            x = float(v)
        except (TypeError, ValueError):
            continue
        if not math.isfinite(x):
            raise DivergenceError(f"{where}: non-finite {name} ({x}) at step {step}; {_advice()}")


def check_finite_params(module_or_params: Any, where: str, step: int, grads: bool = False) -> None:
    """Raise :class:`DivergenceError` if a parameter (or, with ``grads``, its gradient) of a module (or of an
    iterable of ``(name, tensor)``) holds NaN or infinity."""
    import torch

    named: Iterable = module_or_params.named_parameters() if isinstance(module_or_params, torch.nn.Module) else module_or_params
    for name, p in named:
        if not bool(torch.isfinite(p.detach()).all()):
            raise DivergenceError(f"{where}: non-finite weights in {name} at step {step}; {_advice()}")
        if grads and p.grad is not None and not bool(torch.isfinite(p.grad).all()):
            raise DivergenceError(f"{where}: non-finite gradient of {name} at step {step}; {_advice()}")


def check_grad_norm(norm: Any, where: str, step: int) -> None:
    """Raise :class:`DivergenceError` if the total gradient norm (``clip_grad_norm_``'s result) is not finite."""
    x = float(norm)
    if not math.isfinite(x):
        raise DivergenceError(f"{where}: non-finite gradient norm ({x}) at step {step}; {_advice()}")
