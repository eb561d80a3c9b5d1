"""The resumable training loop of the text agents of Wu et al., iRobotics 2(3) 2019: the stages of text style
transfer (Sections II-B, III-C: the judge, the language model, LM pretraining, the auto-encoder warm-up, the
cross-aligned training, the infill MLM) and the two phases of visual question generation (Section III-D: E_I
pretraining, CVAE + adversarial training).

* :class:`Batcher`: the batch of optimisation step ``k`` depends only on ``(seed, stream, k)`` (a fresh seeded
  permutation per epoch), so a resumed run sees exactly the batches an uninterrupted one would.
* :func:`train_loop`: runs ``step_fn(step)`` for the steps ``[start, total)``. The caller restores its own state
  (weights, optimisers, torch RNG, counters) before and passes the step to start at and the seconds spent
  before; every ``save_every`` optimisation steps it calls ``save(step, seconds)`` so that the caller writes
  that state. The values ``step_fn`` returns are collected, and every ``log_every`` steps (and at the last)
  handed to ``on_log(step, window)``, which may return the progress bar's postfix. It is also the divergence
  guard (:mod:`irobotics.agents.common.guard`): a non-finite value returned by ``step_fn`` stops the loop with a
  :class:`irobotics.errors.DivergenceError` naming it and the step, and the weights of ``modules`` are checked
  before every save, so nothing diverged is ever written.
"""

from __future__ import annotations

import logging
import time
from typing import TYPE_CHECKING, Callable, Mapping

import numpy as np

from irobotics.agents.common.guard import check_finite_params, check_finite_values

if TYPE_CHECKING:
    import torch

log = logging.getLogger(__name__)


class Batcher:
    """Deterministic batches: epoch ``e`` is the permutation of ``default_rng([seed, *stream, e])``, cut into
    batches of ``batch_size`` (a smaller last batch with ``drop_last=False``, else dropped)."""

    def __init__(self, n: int, batch_size: int, seed: int, *, stream: tuple[int, ...] = (), drop_last: bool = True):
        if n <= 0:
            raise ValueError("Batcher: empty data set")
        self.n, self.bs, self.seed, self.stream = n, min(batch_size, n), seed, tuple(stream)
        self.per_epoch = max(1, n // self.bs) if drop_last else -(-n // self.bs)
        self._epoch, self._perm = -1, None

    def indices(self, step: int) -> np.ndarray:
        epoch, k = divmod(step, self.per_epoch)
        if epoch != self._epoch:
            self._perm = np.random.default_rng([self.seed, *self.stream, epoch]).permutation(self.n)
            self._epoch = epoch
        return self._perm[k * self.bs:(k + 1) * self.bs]


def window_means(window: Mapping[str, list[float]]) -> dict[str, float]:
    """The mean of each logged value over the window."""
    return {k: float(np.mean(v)) for k, v in window.items()}


def train_loop(name: str, start: int, total: int, step_fn: Callable[[int], Mapping[str, float]], *,
               save: Callable[[int, float], None] | None = None, save_every: int = 0, save_at_end: bool = False,
               log_every: int = 50, on_log: Callable[[int, dict[str, list[float]]], Mapping | None] | None = None,
               on_step: Callable[[int], None] | None = None, seconds: float = 0.0, progress: bool = True,
               modules: Mapping[str, "torch.nn.Module"] | None = None,
               scalar: Callable[[str, float, int], None] | None = None, scalar_every: int = 1000) -> float:
    """Run the steps ``[start, total)``; return the seconds spent in all (resumed) runs of this loop.

    After step ``k`` (``done = k + 1`` steps): ``on_log(done, window)`` when ``done`` is a multiple of ``log_every``
    or ``total`` (``window``: each value's list since the last log), then ``on_step(done)``, then
    ``save(done, seconds so far)`` when ``done`` is a multiple of ``save_every`` (``0``: never) before the end, or
    at the end with ``save_at_end``. A non-finite value of ``step_fn``, or a non-finite weight of ``modules`` before
    a save, raises :class:`irobotics.errors.DivergenceError`. With ``scalar`` (``Run.scalar``), every value's mean
    over the last ``scalar_every`` steps (``logger.log_every``) is written as ``f"{name}/{key}"`` at those steps and at
    the last.
    """
    from tqdm import tqdm

    t0 = time.time()
    window: dict[str, list[float]] = {}
    tb_window: dict[str, list[float]] = {}
    bar = tqdm(total=total, initial=start, desc=name, disable=not progress, mininterval=5)
    for step in range(start, total):
        values = step_fn(step)
        done = step + 1
        check_finite_values(values, name, done)
        for k, v in values.items():
            window.setdefault(k, []).append(float(v))
            if scalar is not None:
                tb_window.setdefault(k, []).append(float(v))
        if scalar is not None and (done % scalar_every == 0 or done == total):
            for k, v in window_means(tb_window).items():
                scalar(f"{name}/{k}", v, done)
            tb_window = {}
        bar.update(1)
        if done % log_every == 0 or done == total:
            postfix = on_log(done, window) if on_log is not None else None
            window = {}
            if postfix:
                bar.set_postfix(postfix)
        if on_step is not None:
            on_step(done)
        periodic = save_every > 0 and done % save_every == 0 and done < total
        if save is not None and (periodic or (save_at_end and done == total)):
            for key, module in (modules or {}).items():
                check_finite_params(((f"{key}.{n}", p) for n, p in module.named_parameters()), name, done)
            save(done, seconds + time.time() - t0)
    bar.close()
    return seconds + time.time() - t0
