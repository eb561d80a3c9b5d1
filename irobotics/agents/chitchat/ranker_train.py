"""Training of the response ranker (:mod:`irobotics.agents.chitchat.ranker`): in-batch InfoNCE on precomputed
MiniLM embeddings, resumable.

Every batch is a pure function of ``(seed, step)`` (:class:`~irobotics.agents.common.training.Batcher`). Every
``agent.dev_every`` steps and at the end the dev hits@1 among ``agent.candidates`` is measured (the negatives are
drawn once from the seed) and the best weights so far are kept: step 0 is the untrained ranker (MiniLM cosine),
so the published ranker is never worse on dev than the simple baseline. The train state (weights, best weights,
optimiser, torch RNG, counters, dev history) is handed to ``save`` at every dev evaluation.
"""

from __future__ import annotations

import copy
import logging
import time
from typing import Callable

import numpy as np
import torch

from irobotics.agents.chitchat.ranker import DualEncoder, Embedded, RankerConfig, draw_negatives, hits_at_1
from irobotics.agents.common.device import rng_state, set_rng_state
from irobotics.agents.common.guard import check_finite_params, check_finite_values
from irobotics.agents.common.training import Batcher

log = logging.getLogger(__name__)


class RankerTrainer:
    def __init__(self, train: Embedded, dev: Embedded, cfg: RankerConfig, seed: int):
        self.cfg, self.seed = cfg, int(seed)
        torch.manual_seed(self.seed)
        self.model = DualEncoder(cfg.init_scale)
        self.train, self.dev = train, dev
        self.t_last, self.t_prev, self.t_reply = (torch.from_numpy(a) for a in (train.last, train.prev, train.reply))
        self.dev_neg = draw_negatives(dev.conversation, cfg.candidates, self.seed)
        self.batcher = Batcher(len(train.reply), cfg.batch_size, self.seed, stream=(11,))
        self.total = cfg.epochs * self.batcher.per_epoch
        self.opt = torch.optim.AdamW(self.model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
        self.step, self.seconds = 0, 0.0
        self.history: list[dict] = []
        self.best_hits = self.dev_hits()
        self.best_step, self.best_state = 0, copy.deepcopy(self.model.state_dict())
        self.history.append({"step": 0, "dev_hits_at_1": self.best_hits, "loss": float("nan")})

    def dev_hits(self) -> float:
        self.model.eval()
        return hits_at_1(self.model, self.dev.last, self.dev.prev, self.dev.reply, self.dev_neg)

    def state_dict(self) -> dict:
        return {"model": self.model.state_dict(), "best": self.best_state, "opt": self.opt.state_dict(), "rng": rng_state("cpu"),
                "step": self.step, "seconds": self.seconds, "best_hits": self.best_hits, "best_step": self.best_step,
                "history": self.history}

    def load_state_dict(self, s: dict) -> None:
        self.model.load_state_dict(s["model"])
        self.best_state = s["best"]
        self.opt.load_state_dict(s["opt"])
        set_rng_state(s["rng"], "cpu")
        self.step, self.seconds = int(s["step"]), float(s["seconds"])
        self.best_hits, self.best_step, self.history = float(s["best_hits"]), int(s["best_step"]), list(s["history"])

    def best_model(self) -> DualEncoder:
        m = DualEncoder(self.cfg.init_scale)
        m.load_state_dict(self.best_state)
        return m.eval()

    def run(self, save: Callable[["RankerTrainer"], None] | None = None, scalar: Callable | None = None,
            progress: bool = False) -> None:
        from tqdm import tqdm

        bar = tqdm(total=self.total, initial=self.step, desc="ranker", disable=not progress, leave=False)
        losses: list[float] = []
        while self.step < self.total:
            t0 = time.perf_counter()
            self.model.train()
            idx = torch.from_numpy(self.batcher.indices(self.step))
            loss = self.model.loss(self.t_last[idx], self.t_prev[idx], self.t_reply[idx])
            check_finite_values({"loss": float(loss.detach())}, "ranker", self.step)
            self.opt.zero_grad()
            loss.backward()
            self.opt.step()
            self.step += 1
            losses.append(float(loss.detach()))
            self.seconds += time.perf_counter() - t0
            bar.update(1)
            if self.step % self.cfg.dev_every == 0 or self.step == self.total:
                hits = self.dev_hits()
                entry = {"step": self.step, "dev_hits_at_1": hits, "loss": float(np.mean(losses))}
                self.history.append(entry)
                losses = []
                if scalar is not None:
                    scalar("ranker/dev_hits_at_1", hits, self.step)
                    scalar("ranker/loss", entry["loss"], self.step)
                if hits > self.best_hits:
                    self.best_hits, self.best_step = hits, self.step
                    self.best_state = copy.deepcopy(self.model.state_dict())
                log.info("step %d: loss %.4f, dev hits@1 %.4f (best %.4f at %d)", self.step, entry["loss"], hits, self.best_hits,
                         self.best_step)
                check_finite_params(self.model, "ranker", self.step)
                if save is not None:
                    save(self)
        bar.close()
