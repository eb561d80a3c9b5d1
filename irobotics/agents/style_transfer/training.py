"""Training machinery of the style-transfer models (Wu et al. 2019, Sections III-C, IV-B): resumable stages and
fp16 storage.

* :func:`run_stage`: one training stage (judge, LM, pretraining, ...) on the shared loop of
  :mod:`irobotics.agents.common.training`; it saves a train state (weights, optimizer, torch RNG, step) every
  ``save_every`` steps through :meth:`irobotics.run.Run.save_train_state` and continues from it after a kill.
  Its batches come from :class:`~irobotics.agents.common.training.Batcher`, cut on the CPU and moved to the
  device of the stage's modules (``device``, :mod:`irobotics.agents.common.device`).
* :func:`to_storage` / :func:`quantize_`: checkpoints store float16 weights (small published folders); the
  trained model is rounded to float16 before it is evaluated, so the published model is the evaluated one and a
  save/load round trip is exact.
"""

from __future__ import annotations

import logging
from typing import Callable, Mapping

import torch
from torch import nn

from irobotics.agents.common.device import module_device, rng_state, set_rng_state
from irobotics.agents.common.training import train_loop, window_means

log = logging.getLogger(__name__)


def to_storage(state: Mapping[str, torch.Tensor], prefix: str = "") -> dict[str, torch.Tensor]:
    return {prefix + k: (v.half() if v.is_floating_point() else v) for k, v in state.items()}


def from_storage(tensors: Mapping[str, torch.Tensor], prefix: str = "") -> dict[str, torch.Tensor]:
    return {k[len(prefix):]: (v.float() if v.is_floating_point() else v) for k, v in tensors.items() if k.startswith(prefix)}


@torch.no_grad()
def quantize_(module: nn.Module) -> nn.Module:
    """Round every floating parameter / buffer to float16 and back (what a checkpoint stores)."""
    for t in list(module.parameters()) + list(module.buffers()):
        if t.is_floating_point():
            t.copy_(t.half().float())
    return module


def run_stage(name: str, run, modules: Mapping[str, nn.Module], optimizers: Mapping[str, torch.optim.Optimizer], total_steps: int,
              step_fn: Callable[[int], Mapping[str, float]], *, save_every: int = 200, log_every: int = 50,
              progress: bool = True, extra: Callable[[], dict] | None = None, restore_extra: Callable[[dict], None] | None = None,
              on_step: Callable[[int], None] | None = None) -> dict:
    """Run ``step_fn(step)`` for ``step`` in ``[start, total_steps)``; resumable (see the module docstring).

    Returns ``{"steps": ..., "seconds": ..., "last": {loss means of the last log window}}``; ``seconds`` adds
    up the wall-clock of every (resumed) piece of the stage.
    """
    start, seconds = 0, 0.0
    device = module_device(next(iter(modules.values())))  # the stage's device: its random state is recorded too
    state = run.load_train_state() if run is not None else None
    if state is not None and state.get("stage") == name:
        for k, m in modules.items():
            m.load_state_dict(state["modules"][k])
        for k, o in optimizers.items():
            o.load_state_dict(state["optimizers"][k])
        set_rng_state(state["torch_rng"], device)
        start, seconds = int(state["step"]), float(state["seconds"])
        if restore_extra is not None:
            restore_extra(state.get("extra", {}))
        log.info("[%s] resumed at step %d", name, start)

    def save(step: int, spent: float) -> None:
        run.save_train_state({"stage": name, "step": step, "seconds": spent,
                              "modules": {k: m.state_dict() for k, m in modules.items()},
                              "optimizers": {k: o.state_dict() for k, o in optimizers.items()},
                              "torch_rng": rng_state(device), "extra": extra() if extra else {}})

    last: dict[str, float] = {}

    def on_log(step: int, window: dict[str, list[float]]) -> dict:
        last.clear()
        last.update(window_means(window))
        if not progress:
            log.info("[%s] step %d/%d %s", name, step, total_steps, " ".join(f"{k} {v:.4f}" for k, v in last.items()))
        return {k: f"{v:.3f}" for k, v in last.items()}

    for m in modules.values():
        m.train()
    seconds = train_loop(name, start, total_steps, step_fn, save=save if run is not None else None, save_every=save_every,
                         log_every=log_every, on_log=on_log, on_step=on_step, seconds=seconds, progress=progress,
                         modules=modules, scalar=run.scalar if run is not None else None,
                         scalar_every=run.log_every if run is not None else 1000)
    for m in modules.values():
        m.eval()
    return {"steps": total_steps, "seconds": seconds, "last": dict(last)}
