"""Shared training machinery of the style-transfer models: deterministic batches, resumable stages, fp16 storage.

* :class:`Batcher`: the batch of optimisation step ``k`` depends only on (seed, k) (a fresh seeded permutation
  per epoch), so a resumed run sees exactly the batches an uninterrupted one would.
* :func:`run_stage`: the loop of one training stage (judge, LM, pretraining, ...) that saves a train state
  (weights, optimizer, torch RNG, step) every ``state_every`` steps through :meth:`irobotics.run.Run.save_train_state`
  and continues from it after a kill.
* :func:`to_storage` / :func:`quantize_`: checkpoints store float16 weights (small published folders); the
  trained model is rounded to float16 before it is evaluated, so the published model is the evaluated one and a
  save/load round trip is exact.
"""

from __future__ import annotations

import time
from typing import Callable, Mapping

import numpy as np
import torch
from torch import nn


class Batcher:
    def __init__(self, n: int, batch_size: int, seed: int):
        if n <= 0:
            raise ValueError("Batcher: empty data set")
        self.n, self.bs, self.seed = n, min(batch_size, n), seed
        self.per_epoch = max(1, n // self.bs)
        self._epoch, self._perm = -1, None

    def indices(self, step: int) -> np.ndarray:
        epoch, k = divmod(step, self.per_epoch)
        if epoch != self._epoch:
            self._perm = np.random.default_rng([self.seed, epoch]).permutation(self.n)
            self._epoch = epoch
        return self._perm[k * self.bs:(k + 1) * self.bs]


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
              step_fn: Callable[[int], Mapping[str, float]], *, state_every: int = 200, log_every: int = 50,
              progress: bool = True, extra: Callable[[], dict] | None = None, restore_extra: Callable[[dict], None] | None = None,
              on_step: Callable[[int], None] | None = None) -> dict:
    """Run ``step_fn(step)`` for ``step`` in ``[start, total_steps)``; resumable (see the module docstring).

    Returns ``{"steps": ..., "seconds": ..., "last": {loss means of the last log window}}``; ``seconds`` adds
    up the wall-clock of every (resumed) piece of the stage.
    """
    from tqdm import tqdm

    start, seconds = 0, 0.0
    state = run.load_train_state() if run is not None else None
    if state is not None and state.get("stage") == name:
        for k, m in modules.items():
            m.load_state_dict(state["modules"][k])
        for k, o in optimizers.items():
            o.load_state_dict(state["optimizers"][k])
        torch.set_rng_state(state["torch_rng"])
        start, seconds = int(state["step"]), float(state["seconds"])
        if restore_extra is not None:
            restore_extra(state.get("extra", {}))
        print(f"[{name}] resumed at step {start}", flush=True)

    def save(step: int, spent: float) -> None:
        if run is None:
            return
        run.save_train_state({"stage": name, "step": step, "seconds": spent,
                              "modules": {k: m.state_dict() for k, m in modules.items()},
                              "optimizers": {k: o.state_dict() for k, o in optimizers.items()},
                              "torch_rng": torch.get_rng_state(), "extra": extra() if extra else {}})

    for m in modules.values():
        m.train()
    window: dict[str, list[float]] = {}
    t0 = time.time()
    bar = tqdm(range(start, total_steps), desc=name, disable=not progress, mininterval=5, initial=start, total=total_steps)
    last = {}
    for step in bar:
        losses = step_fn(step)
        for k, v in losses.items():
            window.setdefault(k, []).append(float(v))
        if (step + 1) % log_every == 0 or step + 1 == total_steps:
            last = {k: float(np.mean(v)) for k, v in window.items()}
            window = {}
            if run is not None:
                for k, v in last.items():
                    run.scalar(f"{name}/{k}", v, step + 1)
            bar.set_postfix({k: f"{v:.3f}" for k, v in last.items()})
            if not progress:
                print(f"[{name}] step {step + 1}/{total_steps} " + " ".join(f"{k} {v:.4f}" for k, v in last.items()), flush=True)
        if on_step is not None:
            on_step(step + 1)
        if (step + 1) % state_every == 0 and step + 1 < total_steps:
            save(step + 1, seconds + time.time() - t0)
    bar.close()
    seconds += time.time() - t0
    for m in modules.values():
        m.eval()
    return {"steps": total_steps, "seconds": seconds, "last": last}
