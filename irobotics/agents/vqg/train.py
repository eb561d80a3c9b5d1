"""Training of the VQG model (Wu et al. 2019, Section III-D), in two resumable phases.

1. **E_I pretraining** (:mod:`irobotics.agents.vqg.attributes`, :class:`Trainer` phase ``pretrain``): the paper's
   VGG16 is ImageNet-pretrained; nothing can be downloaded here, so the conv blocks and fc1 learn the
   scene graphs' attributes instead: scene type (3-way), which categories are present (multi-label),
   and for each present category its colour, count (1-4) and left-to-right slot (cross-entropy,
   masked to present categories). Then they are frozen and fc1 activations are computed once.
2. **CVAE + adversarial training** (phase ``vqg``), per step on a batch of (image, question) pairs:
   ``z ~ GumbelSoftmax(E_z(question, f))`` (relaxed sample, temperature annealed ``tau_start ->
   tau_end``; E_z reads the question in canonical phrasing when its meaning is known, see
   :func:`encode_questions`, and ``agent.ez_canonical``); reconstruction cross-entropy of G teacher-forced from ``[z, f]`` plus
   ``kl_weight * KL(q(z | x, I) || uniform)`` (warmed up). After ``adv_start`` of the steps, G also
   runs free from prior noise on soft tokens and two discriminators join: D1 (TextCNN) separates
   teacher-forced from free-running hidden sequences (professor forcing), D2 separates (ground-truth
   question, image) from (generated question, image) and from (another image's question, image).
   D1 and D2 take one Adam step on their loss, then G/E_z/FC take one on
   ``rec + beta KL + lambda_d1 BCE(D1(free), real) + lambda_d2 BCE(D2(generated, image), real)``.

Every batch is a pure function of ``(seed, step)``, and the train state (weights, optimisers, torch
RNG, counters) is saved every ``agent.save_every`` optimisation steps of each phase and at its end (the shared
loop of :mod:`irobotics.agents.common.training`), so a killed run resumes exactly.
"""

from __future__ import annotations

import logging
import math
from typing import Callable, Sequence

import numpy as np
import torch
from torch.nn import functional as F

from irobotics.agents.common.device import rng_state, set_rng_state
from irobotics.agents.common.gumbel import gumbel_softmax
from irobotics.agents.common.training import Batcher, train_loop, window_means
from irobotics.agents.vqg.attributes import attribute_head, attribute_loss, attribute_targets
from irobotics.agents.vqg.generator import QuestionGenerator
from irobotics.agents.vqg.model import LATENT_NOISE_CLAMP, RelatednessD, kl_uniform, prior_sample, sequence_discriminator
from irobotics.datasets.questions import tokenize

log = logging.getLogger(__name__)



@torch.no_grad()
def attribute_accuracy(enc, head, images: np.ndarray, graphs, batch: int = 250) -> dict[str, float]:
    """Held-out accuracy of the pretrained E_I on each attribute (presence: per category and image)."""
    enc.eval()
    head.eval()
    t = attribute_targets(graphs)
    outs = [[o.cpu() for o in head(enc.fc1_features(torch.from_numpy(images[i:i + batch])))] for i in range(0, len(images), batch)]
    s, p, col, cnt, slot = (torch.cat([o[k] for o in outs]) for k in range(5))
    acc = {"scene": float((s.argmax(-1) == t["scene"]).float().mean()),
           "present": float(((p > 0).float() == t["present"]).float().mean()),
           "present_all_correct": float(((p > 0).float() == t["present"]).all(1).float().mean())}
    for name, lg in (("colour", col), ("count", cnt), ("slot", slot)):
        m = t[name] >= 0
        acc[name] = float((lg.argmax(-1)[m] == t[name][m]).float().mean())
    return acc


def encode_questions(vocab, questions: Sequence[Sequence[str]], max_len: int, frames=None):
    """Flatten per-image question lists into (image index, token ids (N, T), lengths incl. the end token,
    E_z token ids, E_z lengths). With ``frames`` (the ground-truth meanings), E_z reads each question
    in its canonical phrasing (main template, singular nouns, the colour word replaced by "color"), so
    z carries what is asked and not how (paraphrase, number) nor what the image answers (the colour):
    G's targets stay the raw questions. Without frames E_z reads the raw question."""
    from irobotics.datasets.questions import render_question

    img, toks, lens, etoks, elens = [], [], [], [], []
    for i, qs in enumerate(questions):
        for j, q in enumerate(qs):
            t = tokenize(q)
            img.append(i)
            toks.append(vocab.encode(t, max_len))
            lens.append(min(len(t), max_len - 1) + 1)
            f = frames[i][j] if frames is not None else None
            e = tokenize(render_question(f._replace(colour="color") if f.colour else f)) if f is not None else t
            etoks.append(vocab.encode(e, max_len))
            elens.append(min(len(e), max_len - 1) + 1)
    return torch.tensor(img), torch.tensor(toks), torch.tensor(lens), torch.tensor(etoks), torch.tensor(elens)


class Trainer:
    """Owns the generator, the discriminators, the optimisers and the counters of both phases. Every module is
    initialised on the CPU, then moved to ``device`` with ``model`` (batches are cut on the CPU and moved)."""

    def __init__(self, model: QuestionGenerator, seed: int, device: "torch.device | str" = "cpu", head=None):
        self.model = model
        c = model.cfg
        self.cfg, self.seed = c, int(seed)
        self.device = torch.device(device)
        V = len(model.vocab)
        # E_I's pretraining head: the generated scenes' attributes, or another dataset's (``head``, e.g. easy-VQA's shape and colour)
        self.head = (attribute_head(c) if head is None else head).to(self.device)
        self.d1 = sequence_discriminator(c.hidden, c.d_filters).to(self.device) if c.use_d1 else None
        self.d2 = RelatednessD(V, c.embed, c.d_filters, c.d_hidden, c.fc1).to(self.device) if c.use_d2 else None
        model.to(self.device)
        self.pre_opt = torch.optim.Adam(list(model.encoder.features.parameters()) + list(model.encoder.fc1.parameters())
                                        + list(self.head.parameters()), lr=c.pretrain_lr)
        g_params = list(model.encoder.fc.parameters()) + list(model.gen.parameters()) + (list(model.ez.parameters()) if model.ez else [])
        self.g_params = g_params
        self.g_opt = torch.optim.Adam(g_params, lr=c.lr)
        d_params = (list(self.d1.parameters()) if self.d1 else []) + (list(self.d2.parameters()) if self.d2 else [])
        self.d_params = d_params
        self.d_opt = torch.optim.Adam(d_params, lr=c.d_lr, betas=(0.5, 0.999)) if d_params else None
        self.save_every = c.save_every
        self.pre_step = 0
        self.step = 0
        self.elapsed = {"pretrain": 0.0, "vqg": 0.0}
        self.history: list[dict] = []
        self.info: dict = {}
        self.scalar = None  # Run.scalar: TensorBoard scalars of both phases every scalar_every steps (logger.log_every)
        self.scalar_every = 1000

    # -- state ---------------------------------------------------------------------------------
    def _modules(self):
        out = dict(self.model.modules())
        out["head"] = self.head
        if self.d1 is not None:
            out["d1"] = self.d1
        if self.d2 is not None:
            out["d2"] = self.d2
        return out

    def state(self) -> dict:
        return {"modules": {k: m.state_dict() for k, m in self._modules().items()},
                "opt": {"pre": self.pre_opt.state_dict(), "g": self.g_opt.state_dict(), "d": self.d_opt.state_dict() if self.d_opt else {}},
                "pre_step": self.pre_step, "step": self.step, "elapsed": dict(self.elapsed), "history": list(self.history),
                "info": dict(self.info), "torch_rng": rng_state(self.device)}

    def load(self, st: dict) -> None:
        for k, m in self._modules().items():
            m.load_state_dict(st["modules"][k])
        self.pre_opt.load_state_dict(st["opt"]["pre"])
        self.g_opt.load_state_dict(st["opt"]["g"])
        if self.d_opt is not None and st["opt"]["d"]:
            self.d_opt.load_state_dict(st["opt"]["d"])
        self.pre_step, self.step = int(st["pre_step"]), int(st["step"])
        self.elapsed = {k: float(v) for k, v in st["elapsed"].items()}
        self.history, self.info = list(st["history"]), dict(st["info"])
        set_rng_state(st["torch_rng"], self.device)

    # -- phase 1 -------------------------------------------------------------------------------
    def pretrain_steps(self, n_images: int) -> int:
        return int(math.ceil(self.cfg.pretrain_epochs * n_images / self.cfg.pretrain_batch))

    def pretrain(self, images: np.ndarray, graphs, save: Callable[[], None], progress: bool = True, targets=None) -> None:
        """Phase 1 up to :meth:`pretrain_steps`; ``save()`` writes :meth:`state` (every ``save_every`` steps and at the end).
        ``targets`` (the :func:`attribute_targets` layout) replaces the scene graphs' own for another dataset."""
        c = self.cfg
        total = self.pretrain_steps(len(images))
        if self.pre_step >= total:
            return
        targets = attribute_targets(graphs) if targets is None else targets
        enc, head = self.model.encoder, self.head
        enc.train()
        head.train()
        batches = Batcher(len(images), c.pretrain_batch, self.seed, stream=(11,), drop_last=False)

        def step(k: int) -> dict:
            idx = batches.indices(k)
            for grp in self.pre_opt.param_groups:  # cosine decay, a pure function of the step (exact resume)
                grp["lr"] = c.pretrain_lr * 0.5 * (1 + math.cos(math.pi * k / total))
            out = head(enc.fc1_features(torch.from_numpy(images[idx])))
            loss, parts = attribute_loss(out, {n: v[idx].to(self.device) for n, v in targets.items()})
            self.pre_opt.zero_grad()
            loss.backward()
            self.pre_opt.step()
            self.pre_step = k + 1
            return {"loss": float(loss.detach()), **parts}

        def on_log(k: int, window: dict[str, list[float]]) -> dict | None:
            if k % 50:  # the history holds every 50th pretraining step (the loop also logs the last)
                return None
            latest = {n: v[-1] for n, v in window.items()}
            self.history.append({"phase": "pretrain", "step": k, **latest})
            return {"loss": f"{latest['loss']:.3f}"}

        self.elapsed["pretrain"] = train_loop("E_I pretraining", self.pre_step, total, step, save=self._saver("pretrain", save),
                                              save_every=self.save_every, save_at_end=True, log_every=50, on_log=on_log,
                                              scalar=self.scalar, scalar_every=self.scalar_every, modules={"encoder": enc, "head": head},
                                              seconds=self.elapsed["pretrain"], progress=progress)
        enc.eval()

    def _saver(self, phase: str, save: Callable[[], None]) -> Callable[[int, float], None]:
        def save_state(step: int, seconds: float) -> None:
            self.elapsed[phase] = seconds
            save()

        return save_state

    # -- phase 2 -------------------------------------------------------------------------------
    def tau(self) -> float:
        c = self.cfg
        frac = min(1.0, self.step / max(1, c.steps))
        return c.tau_start * (c.tau_end / c.tau_start) ** frac

    def train_step(self, fc1: torch.Tensor, tok: torch.Tensor, lens: torch.Tensor, fc1_other: torch.Tensor,
                   ez_tok: torch.Tensor | None = None, ez_lens: torch.Tensor | None = None) -> dict:
        c, m = self.cfg, self.model
        dev = self.device
        fc1, tok, lens, fc1_other = fc1.to(dev), tok.to(dev), lens.to(dev), fc1_other.to(dev)
        ez_tok = ez_tok.to(dev) if ez_tok is not None else None
        ez_lens = ez_lens.to(dev) if ez_lens is not None else None
        B, T = tok.shape
        vocab = m.vocab
        feat = m.encoder.project(fc1)
        bos = torch.full((B, 1), vocab.bos, dtype=torch.long, device=dev)
        inputs = torch.cat([bos, tok[:, :-1]], 1)
        if c.word_dropout > 0:
            drop = torch.rand(B, T, device=dev) < c.word_dropout
            drop[:, 0] = False
            inputs = torch.where(drop, torch.full_like(inputs, vocab.unk), inputs)
        logs = {}
        z = None
        kl = torch.zeros(())
        if m.ez is not None:
            q = m.ez(tok if ez_tok is None else ez_tok, lens if ez_lens is None else ez_lens, feat)
            z = gumbel_softmax(q, self.tau(), hard=c.hard_z, clamp=LATENT_NOISE_CLAMP).flatten(1)
            kl = kl_uniform(q, c.free_bits)
        logits, h_tf = m.gen.teacher_forced(inputs, z, feat)
        # per-sentence negative log-likelihood (summed over tokens), on the scale of the KL term
        rec = F.cross_entropy(logits.flatten(0, 1), tok.flatten(), ignore_index=vocab.pad, reduction="sum") / B
        beta = c.kl_weight * min(1.0, self.step / max(1.0, c.kl_warmup * c.steps))
        loss = rec + beta * kl
        logs.update(rec=float(rec.detach()), kl=float(kl.detach()))
        adversarial = self.d_opt is not None and self.step >= c.adv_start * c.steps
        if adversarial:
            zp = prior_sample(B, c.latent_vars, c.latent_classes, tau=None if c.hard_z else self.tau()).to(dev) if m.ez is not None else None
            _, p_fr, h_fr = m.gen.free_running(zp, feat, T, vocab.bos, c.soft_tau, c.straight_through)
            p_eos = p_fr[..., vocab.eos]
            alive = torch.cat([torch.ones(B, 1, device=dev), torch.cumprod(1 - p_eos, 1)[:, :-1]], 1)  # 1 until the end token
            real_mask = (torch.arange(T, device=dev)[None] < lens[:, None]).float()
            if c.word_dropout > 0 and self.d1 is not None:  # D1's real sequences: teacher forcing on the clean words
                with torch.no_grad():
                    _, h_tf = m.gen.teacher_forced(torch.cat([bos, tok[:, :-1]], 1), z, feat)
            # discriminator step
            d_loss = torch.zeros(())
            if self.d1 is not None:
                r, f = self.d1.logit(h_tf.detach() * real_mask[..., None]), self.d1.logit(h_fr.detach() * alive.detach()[..., None])
                d_loss = (d_loss + F.binary_cross_entropy_with_logits(r, torch.ones_like(r))
                          + F.binary_cross_entropy_with_logits(f, torch.zeros_like(f)))
                logs["d1_acc"] = float(((r > 0).float().mean() + (f < 0).float().mean()) / 2)
            if self.d2 is not None:
                r = self.d2(tok, real_mask, fc1)
                f = self.d2(p_fr.detach(), alive.detach(), fc1)
                w = self.d2(tok, real_mask, fc1_other)  # the right question with a wrong image
                d_loss = d_loss + F.binary_cross_entropy_with_logits(r, torch.ones_like(r)) + F.binary_cross_entropy_with_logits(
                    f, torch.zeros_like(f)) + F.binary_cross_entropy_with_logits(w, torch.zeros_like(w))
                logs["d2_acc"] = float(((r > 0).float().mean() + (f < 0).float().mean() + (w < 0).float().mean()) / 3)
            self.d_opt.zero_grad()
            d_loss.backward()
            torch.nn.utils.clip_grad_norm_(self.d_params, c.grad_clip)
            self.d_opt.step()
            logs["d_loss"] = float(d_loss.detach())
            if self.d1 is not None:
                g1 = self.d1.logit(h_fr * alive[..., None])
                loss = loss + c.lambda_d1 * F.binary_cross_entropy_with_logits(g1, torch.ones_like(g1))
            if self.d2 is not None:
                g2 = self.d2(p_fr, alive, fc1)
                loss = loss + c.lambda_d2 * F.binary_cross_entropy_with_logits(g2, torch.ones_like(g2))
        self.g_opt.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(self.g_params, c.grad_clip)
        self.g_opt.step()
        if self.d_opt is not None:
            self.d_opt.zero_grad(set_to_none=True)
        logs["loss"] = float(loss.detach())
        return logs

    def batch(self, n_pairs: int, n_images: int):
        rng = np.random.default_rng([self.seed, 23, self.step])
        return rng.integers(0, n_pairs, self.cfg.batch), rng.integers(0, n_images, self.cfg.batch)

    def train_vqg(self, fc1_all: torch.Tensor, img_idx, toks, lens, save: Callable[[], None],
                  monitor: Callable[[], dict] | None = None, progress: bool = True, ez_toks=None, ez_lens=None) -> None:
        """Phase 2 up to ``agent.steps``; ``save()`` writes :meth:`state` (every ``save_every`` steps and at the end);
        ``monitor()`` scores the validation scenes every ``10 * log_every`` steps."""
        c, m = self.cfg, self.model

        def train_mode() -> None:
            for mod in list(m.modules().values()) + [x for x in (self.d1, self.d2) if x is not None]:
                mod.train()
            m.encoder.features.eval()

        def step(k: int) -> dict:
            pi, other = self.batch(len(toks), len(fc1_all))
            logs = self.train_step(fc1_all[img_idx[pi]], toks[pi], lens[pi], fc1_all[other],
                                   None if ez_toks is None else ez_toks[pi], None if ez_lens is None else ez_lens[pi])
            self.step = k + 1
            return logs

        def on_log(k: int, window: dict[str, list[float]]) -> dict:
            row = {"phase": "vqg", "step": k, "tau": self.tau(), **window_means(window)}
            if monitor is not None and (k % (10 * c.log_every) == 0 or k == c.steps):
                m.eval()
                row.update({f"val_{n}": v for n, v in monitor().items()})
                train_mode()
            self.history.append(row)
            if "val_ri" in row:
                log.info("step %d: %s", k, ", ".join(f"{n} {v:.3f}" for n, v in row.items() if isinstance(v, float)))
            return {"rec": f"{row.get('rec', 0):.3f}", "kl": f"{row.get('kl', 0):.2f}"}

        train_mode()
        self.elapsed["vqg"] = train_loop("VQG training", self.step, c.steps, step, save=self._saver("vqg", save),
                                         save_every=self.save_every, save_at_end=True, log_every=c.log_every, on_log=on_log,
                                         scalar=self.scalar, scalar_every=self.scalar_every, modules=self._modules(),
                                         seconds=self.elapsed["vqg"], progress=progress)
        m.eval()
