"""Cross-entropy training of the chit-chat seq2seq (Wu et al. 2019, Section III-C), resumable.

Adam on the label-smoothed cross-entropy of the reference reply under teacher forcing, gradient-norm clipping,
cosine learning-rate decay over ``agent.steps``. Every batch is a pure function of ``(seed, step)``
(:class:`~irobotics.agents.common.training.Batcher`). Every ``agent.dev_every`` steps the greedy replies to the
dev prompts are scored by corpus BLEU and the best weights so far are kept (model selection on dev only); the
train state (weights, best weights, optimiser, scheduler, torch RNG, counters) is handed to ``save`` every
``agent.save_every`` steps and at the end, so a killed run resumes where its last state left it.
"""

from __future__ import annotations

import logging
from typing import Callable, Sequence

import torch

from irobotics.agents.chitchat.bot import ChitChat
from irobotics.agents.chitchat.config import ChitChatConfig
from irobotics.agents.chitchat.metrics import score_replies
from irobotics.agents.common.device import cpu_state, rng_state, set_rng_state
from irobotics.agents.common.training import Batcher, train_loop, window_means
from irobotics.agents.common.vocab import Vocab
from irobotics.datasets.dialogue import Pair, grouped, tokenize

log = logging.getLogger(__name__)


def build_vocab(pairs: Sequence[Pair], min_count: int, max_tokens: int) -> Vocab:
    texts = [p.prompt for p in pairs] + [p.reply for p in pairs]
    return Vocab.build(texts, min_count=min_count, max_len=None, tokenizer=lambda s: tokenize(s, max_tokens))


class ChitChatTrainer:
    def __init__(self, train: Sequence[Pair], dev: Sequence[Pair], cfg: ChitChatConfig, seed: int, *, min_count: int = 1,
                 max_tokens: int = 30, device: "torch.device | str" = "cpu"):
        self.cfg, self.seed = cfg, int(seed)
        self.device = torch.device(device)
        torch.manual_seed(self.seed)
        self.vocab = build_vocab(train, min_count, max_tokens)
        self.bot = ChitChat(self.vocab, cfg, max_tokens=max_tokens)
        self.best_state = cpu_state(self.bot.model)  # the untrained weights, until a dev score beats -inf
        self.bot.to(self.device)  # initialised on the CPU (the same weights on every device), then moved
        v = self.vocab
        self.src, self.src_len = v.batch([tokenize(p.prompt, max_tokens) for p in train])
        tgt, _ = v.batch([tokenize(p.reply, max_tokens) for p in train], bos=True, eos=True)
        self.tgt_in, self.tgt_out = tgt[:, :-1], tgt[:, 1:]
        self.dev_prompts, self.dev_refs = grouped(list(dev))
        self.batcher = Batcher(len(train), cfg.batch_size, self.seed, stream=(7,))
        self.opt = torch.optim.Adam(self.bot.model.parameters(), lr=cfg.lr)
        self.sched = torch.optim.lr_scheduler.LambdaLR(
            self.opt, lambda k: 0.05 + 0.95 * 0.5 * (1 + torch.cos(torch.tensor(torch.pi * min(k, cfg.steps) / cfg.steps)).item()))
        self.step = 0
        self.seconds = 0.0
        self.best_bleu = float("-inf")
        self.best_step = 0
        self.history: list[dict] = []

    # -- state ---------------------------------------------------------------------------------
    def state_dict(self) -> dict:
        return {"model": self.bot.model.state_dict(), "best": self.best_state, "opt": self.opt.state_dict(),
                "sched": self.sched.state_dict(), "rng": rng_state(self.device), "step": self.step, "seconds": self.seconds,
                "best_bleu": self.best_bleu, "best_step": self.best_step, "history": self.history, "vocab": self.vocab.to_list()}

    def load_state_dict(self, s: dict) -> None:
        if list(s["vocab"]) != self.vocab.to_list():
            raise ValueError("resume: the saved vocabulary differs from the data's (data or data.min_count changed)")
        self.bot.model.load_state_dict(s["model"])
        self.best_state = s["best"]
        self.opt.load_state_dict(s["opt"])
        self.sched.load_state_dict(s["sched"])
        set_rng_state(s["rng"], self.device)
        self.step, self.seconds = int(s["step"]), float(s["seconds"])
        self.best_bleu, self.best_step, self.history = float(s["best_bleu"]), int(s["best_step"]), list(s["history"])

    # -- training ------------------------------------------------------------------------------
    def _step(self, step: int) -> dict[str, float]:
        m = self.bot.model
        m.train()
        idx = torch.from_numpy(self.batcher.indices(step))
        src, lens = self.src[idx], self.src_len[idx]  # cut on the CPU, then moved (lengths stay: packing reads them there)
        T = int(lens.max())
        tin, tout = self.tgt_in[idx], self.tgt_out[idx]
        U = int((tout != self.vocab.pad).sum(1).max())
        dev = self.device
        loss = m.loss(src[:, :T].to(dev), lens, tin[:, :U].to(dev), tout[:, :U].to(dev), self.cfg.label_smoothing)
        self.opt.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(m.parameters(), self.cfg.grad_clip)
        self.opt.step()
        self.sched.step()
        return {"loss": float(loss.detach())}

    def dev_score(self) -> dict[str, float]:
        return score_replies(self.bot.reply(self.dev_prompts), self.dev_refs)

    def run(self, *, scalar: Callable[[str, float, int], None] | None = None, save: Callable[["ChitChatTrainer"], None] | None = None,
            progress: bool = True) -> None:
        c = self.cfg

        def on_log(done: int, window: dict) -> dict:
            means = window_means(window)
            if scalar is not None:
                for k, v in means.items():
                    scalar(f"chitchat/{k}", v, done)
            return {k: f"{v:.3f}" for k, v in means.items()}

        def on_step(done: int) -> None:
            self.step = done
            if done % c.dev_every == 0 or done == c.steps:
                d = self.dev_score()
                self.history.append({"step": done, **d})
                if scalar is not None:
                    scalar("chitchat/dev_bleu", d["bleu"], done)
                if d["bleu"] > self.best_bleu:
                    self.best_bleu, self.best_step = d["bleu"], done
                    self.best_state = cpu_state(self.bot.model)
                log.info("step %d: dev BLEU %.2f, distinct-2 %.3f, accepted %.3f", done, d["bleu"], d["distinct_2"], d["accept_share"])

        def do_save(done: int, seconds: float) -> None:
            self.step, self.seconds = done, seconds
            if save is not None:
                save(self)

        self.seconds = train_loop("chitchat", self.step, c.steps, self._step, save=do_save, save_every=c.save_every, save_at_end=True,
                                  log_every=c.log_every, on_log=on_log, on_step=on_step, seconds=self.seconds, progress=progress)
        self.step = c.steps

    def best_bot(self) -> ChitChat:
        bot = ChitChat(self.vocab, self.cfg, max_tokens=self.bot.max_tokens)
        bot.model.load_state_dict(self.best_state)
        bot.model.eval()
        return bot
