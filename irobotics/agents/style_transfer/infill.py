"""The stronger model: mask-and-infill style transfer, trained from scratch on the training split.

Why this model (the issue leaves the choice open): on Yelp the sentiment of a sentence sits in a few marker
words ("terrible", "not worth", "great"); everything else is content. Editing only those words keeps far more
content (self-BLEU) than re-generating the sentence from a latent code, and it trains in minutes on a CPU.

1. **Style markers** (Li et al. 2018, "Delete, retrieve, generate", Section 3.1): the salience of an n-gram
   ``u`` (n <= ``ngram``) for style ``s`` is ``(count(u, s) + lambda) / (count(u, s') + lambda)`` over the
   training split; the tokens of the source sentence covered by n-grams with salience >= ``gamma`` are masked.
2. **Infill** (Wu et al. 2019, "Mask and Infill: applying masked language model to sentiment transfer"): a
   small Transformer encoder, conditioned on the style through a style embedding added at every position,
   predicts each masked token. It is trained as a masked language model on the training split: a sentence of
   style ``s`` has its own markers (and a random ``mask_prob`` of other tokens) masked and is rebuilt given ``s``.
   At transfer time the source markers are masked and filled given the *target* style, in ``fill_passes``
   passes (the most confident masks first); source-style marker words are banned from the fills.
3. **Candidates**: one masking per threshold in ``thresholds`` (strictest first; a fallback masks the single most
   source-salient token). The first candidate that the model's *own* classifier (a naive Bayes over the same
   n-gram counts, :class:`NgramTable`) puts in the target style with probability >= ``accept_prob`` is kept,
   else the most target-styled one. The evaluation judge (the TextCNN) is never used by this model.

Words outside the vocabulary are copied through unchanged; tokens beyond the first ``max_len`` positions are
kept unchanged (only the first ``max_len`` are edited), so no content is lost on long input.
"""

from __future__ import annotations

import logging
import math
from dataclasses import asdict
from typing import Sequence

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from irobotics.agents.common.device import module_device
from irobotics.agents.common.training import Batcher
from irobotics.agents.style_transfer.training import from_storage, quantize_, run_stage, to_storage
from irobotics.agents.style_transfer.translator import StyleTranslator
from irobotics.agents.style_transfer.vocab import MASK_ID, PAD_ID, SPECIALS, Vocab, tokenize

log = logging.getLogger(__name__)

BASE = 1 << 16  # n-gram key: sum_k (id_k + 1) * BASE**k  (ids < 65535)


def ngram_keys(ids: np.ndarray, n: int) -> np.ndarray:
    """Keys of the n-grams along the last axis: ``(..., T - n + 1)`` int64 (``(..., 0)`` when ``T < n``)."""
    ids = np.asarray(ids, dtype=np.int64)
    T = ids.shape[-1]
    if T < n:
        return np.zeros(ids.shape[:-1] + (0,), np.int64)
    k = np.zeros(ids.shape[:-1] + (T - n + 1,), np.int64)
    for j in range(n):
        k += (ids[..., j:T - n + 1 + j] + 1) * (BASE ** j)
    return k


def pad_batch(seqs: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """``(B, T)`` ids (PAD_ID-padded) and the bool validity mask."""
    T = max([len(q) for q in seqs] + [1])
    ids = np.full((len(seqs), T), PAD_ID, np.int64)
    valid = np.zeros((len(seqs), T), bool)
    for i, q in enumerate(seqs):
        ids[i, : len(q)] = q
        valid[i, : len(q)] = True
    return ids, valid


class NgramTable:
    """Per-style counts of every n-gram (n = 1..``ngram``) seen >= ``min_count`` times in training.

    Gives the salience of Li et al. 2018 (:meth:`markers`) and the model's own naive-Bayes style classifier
    (:meth:`proba`, over unigrams and bigrams, no class prior). Every method works on padded batches.
    """

    def __init__(self, keys: np.ndarray, counts: np.ndarray, totals: np.ndarray, ngram: int, smoothing: float = 1.0):
        order = np.argsort(keys)
        self.keys, self.counts = keys[order].astype(np.int64), counts[order].astype(np.float64)
        self.totals = totals.astype(np.float64)  # (ngram, 2) n-gram tokens per order and style
        self.ngram, self.smoothing = ngram, smoothing

    @classmethod
    def build(cls, seqs: Sequence[np.ndarray], labels: Sequence[int], ngram: int = 3, min_count: int = 5, smoothing: float = 1.0):
        ids, valid = pad_batch(seqs)
        labels = np.asarray(labels)
        all_keys, all_counts, totals = [], [], np.zeros((ngram, 2))
        for n in range(1, ngram + 1):
            keys, ok = ngram_keys(ids, n), cls._valid(valid, n)
            per = []
            for s in (0, 1):
                ks = keys[labels == s][ok[labels == s]]
                totals[n - 1, s] = len(ks)
                per.append(np.unique(ks, return_counts=True))
            u = np.union1d(per[0][0], per[1][0])
            c = np.zeros((len(u), 2))
            for s in (0, 1):
                c[np.searchsorted(u, per[s][0]), s] = per[s][1]
            keep = c.sum(1) >= min_count
            all_keys.append(u[keep])
            all_counts.append(c[keep])
        return cls(np.concatenate(all_keys), np.concatenate(all_counts), totals, ngram, smoothing)

    @staticmethod
    def _valid(valid: np.ndarray, n: int) -> np.ndarray:
        T = valid.shape[-1]
        if T < n:
            return np.zeros(valid.shape[:-1] + (0,), bool)
        ok = valid[..., : T - n + 1].copy()
        for j in range(1, n):
            ok &= valid[..., j:T - n + 1 + j]
        return ok

    def lookup(self, keys: np.ndarray) -> np.ndarray:
        """Counts ``keys.shape + (2,)``; unseen n-grams count 0."""
        flat = keys.reshape(-1)
        out = np.zeros((len(flat), 2))
        if len(self.keys) and len(flat):
            pos = np.minimum(np.searchsorted(self.keys, flat), len(self.keys) - 1)
            hit = self.keys[pos] == flat
            out[hit] = self.counts[pos[hit]]
        return out.reshape(keys.shape + (2,))

    def salience(self, ids: np.ndarray, n: int, style) -> np.ndarray:
        """``(B, T - n + 1)`` salience of each n-gram of the padded batch ``ids`` for ``style`` (scalar or ``(B,)``)."""
        c = self.lookup(ngram_keys(ids, n))
        st = np.broadcast_to(np.asarray(style).reshape(-1, 1) if np.ndim(style) else np.asarray(style), c.shape[:-1])
        own = np.where(st == 1, c[..., 1], c[..., 0])
        other = np.where(st == 1, c[..., 0], c[..., 1])
        return (own + self.smoothing) / (other + self.smoothing)

    def markers(self, ids: np.ndarray, valid: np.ndarray, style, gammas: Sequence[float], min_count: int = 0) -> np.ndarray:
        """``(len(gammas), B, T)`` bool: positions covered by n-grams of salience >= gamma for ``style``."""
        B, T = ids.shape
        out = np.zeros((len(gammas), B, T), bool)
        for n in range(1, self.ngram + 1):
            if T < n:
                break
            c = self.lookup(ngram_keys(ids, n))
            st = np.asarray(style).reshape(-1, 1) if np.ndim(style) else np.full((B, 1), style)
            own = np.where(st == 1, c[..., 1], c[..., 0])
            other = np.where(st == 1, c[..., 0], c[..., 1])
            sal = (own + self.smoothing) / (other + self.smoothing)
            ok = self._valid(valid, n) & (c.sum(-1) >= min_count)
            for g, gamma in enumerate(gammas):
                hit = ok & (sal >= gamma)
                for j in range(n):
                    out[g, :, j:T - n + 1 + j] |= hit
        return out

    def unigram_markers(self, vocab_size: int, style: int, gamma: float) -> np.ndarray:
        """Bool ``(vocab_size,)``: word ids that are markers of ``style`` at threshold ``gamma``."""
        sal = self.salience(np.arange(vocab_size)[:, None], 1, style)[:, 0]
        return sal >= gamma

    def log_odds(self, ids: np.ndarray, valid: np.ndarray) -> np.ndarray:
        """Naive-Bayes log P(positive) - log P(negative) over unigrams and bigrams (Laplace-smoothed, no prior)."""
        score = np.zeros(len(ids))
        for n in (1, 2):
            if ids.shape[1] < n:
                continue
            c = self.lookup(ngram_keys(ids, n))
            t = self.totals[n - 1]
            w = np.log((c[..., 1] + 1) / (t[1] + 1)) - np.log((c[..., 0] + 1) / (t[0] + 1))
            score += (w * self._valid(valid, n)).sum(1)
        return score

    def proba(self, seqs: Sequence[np.ndarray]) -> np.ndarray:
        ids, valid = pad_batch(seqs)
        return 1.0 / (1.0 + np.exp(-np.clip(self.log_odds(ids, valid), -50, 50)))

    def tensors(self) -> dict[str, torch.Tensor]:
        return {"ngram.keys": torch.from_numpy(self.keys), "ngram.counts": torch.from_numpy(self.counts.astype(np.int32)),
                "ngram.totals": torch.from_numpy(self.totals.astype(np.int64))}

    @classmethod
    def from_tensors(cls, t, ngram: int, smoothing: float) -> "NgramTable":
        return cls(t["ngram.keys"].numpy(), t["ngram.counts"].numpy(), t["ngram.totals"].numpy(), ngram, smoothing)


class InfillMLM(nn.Module):
    """Style-conditioned masked LM: token + position + style embeddings -> Transformer encoder -> tied output."""

    def __init__(self, vocab_size: int, d_model: int = 256, layers: int = 3, heads: int = 4, dropout: float = 0.1, max_len: int = 15):
        super().__init__()
        self.emb = nn.Embedding(vocab_size, d_model, padding_idx=PAD_ID)
        self.pos = nn.Embedding(max_len, d_model)
        self.style = nn.Embedding(2, d_model)
        layer = nn.TransformerEncoderLayer(d_model, heads, 2 * d_model, dropout, batch_first=True)
        self.enc = nn.TransformerEncoder(layer, layers, enable_nested_tensor=False)
        self.norm = nn.LayerNorm(d_model)
        self.bias = nn.Parameter(torch.zeros(vocab_size))
        self.max_len = max_len
        nn.init.normal_(self.emb.weight, std=d_model ** -0.5)

    def hidden(self, ids: torch.Tensor, style: torch.Tensor) -> torch.Tensor:
        T = ids.shape[1]
        x = self.emb(ids) * math.sqrt(self.emb.embedding_dim) + self.pos.weight[:T][None] + self.style(style)[:, None]
        return self.norm(self.enc(x, src_key_padding_mask=ids == PAD_ID))

    def logits(self, h: torch.Tensor) -> torch.Tensor:
        return h @ self.emb.weight.t() + self.bias


class MaskInfill:
    """The trained mask-and-infill model: ``transfer_tokens(token_lists, target) -> token_lists``."""

    model = "mask_infill"

    def __init__(self, vocab: Vocab, table: NgramTable, net: InfillMLM, cfg: dict, max_len: int = 15):
        self.vocab, self.table, self.net, self.cfg, self.max_len = vocab, table, net.eval(), dict(cfg), max_len
        lowest = min(cfg["thresholds"])
        banned = [torch.from_numpy(table.unigram_markers(len(vocab), s, lowest)) for s in (0, 1)]
        special = torch.zeros(len(vocab), dtype=torch.bool)
        special[: len(SPECIALS)] = True
        self.banned = [b | special for b in banned]  # banned[source_style]: never filled in
        # fill score = MLM log-probability + style_boost * clip(log salience for the target style, 0, 3)
        sal = [table.salience(np.arange(len(vocab))[:, None], 1, s)[:, 0] for s in (0, 1)]
        self.boost = [torch.from_numpy(np.clip(np.log(x), 0.0, 3.0)).float() * float(cfg.get("style_boost", 0.0)) for x in sal]

    def to(self, device) -> "MaskInfill":
        """Infill on ``device`` (a ``torch.device`` or its name); the n-gram table stays in NumPy."""
        self.net.to(device)
        self.banned = [b.to(device) for b in self.banned]
        self.boost = [b.to(device) for b in self.boost]
        return self

    # -- masking ------------------------------------------------------------------------------------
    def candidates(self, seqs: Sequence[np.ndarray], source: int) -> list[list[np.ndarray]]:
        """Per sentence, its distinct mask sets (bool arrays), fewest masks first: the ``top_k_edits`` most
        source-salient known words (minimal edits), then the markers at each threshold (capped at ``max_masks``);
        at least one for a non-empty sentence."""
        if not seqs:
            return []
        ids, valid = pad_batch(seqs)
        marks = self.table.markers(ids, valid, source, self.cfg["thresholds"], self.cfg["min_ngram_count"])
        uni = self.table.salience(ids, 1, source)
        uni[~valid] = -1.0
        uni[(ids < len(SPECIALS)) & valid] = 0.0
        lowest = min(self.cfg["thresholds"])
        out: list[list[np.ndarray]] = []
        for i, q in enumerate(seqs):
            L, cands = len(q), []
            if L == 0:
                out.append(cands)
                continue
            order = np.argsort(-uni[i, :L], kind="stable")
            for k in self.cfg.get("top_k_edits", []):
                top = [j for j in order[:k] if uni[i, j] >= lowest] or [int(order[0])]
                m = np.zeros(L, bool)
                m[top] = True
                cands.append(m)
            for g in range(len(self.cfg["thresholds"])):
                m = marks[g, i, :L]
                if m.sum() > self.cfg["max_masks"]:
                    keep = np.argsort(-(uni[i, :L] * m))[: self.cfg["max_masks"]]
                    m = np.zeros(L, bool)
                    m[keep] = True
                cands.append(m)
            if not any(m.any() for m in cands):
                m = np.zeros(L, bool)
                m[int(order[0])] = True
                cands.append(m)
            uniq: list[np.ndarray] = []
            for m in sorted((m for m in cands if m.any()), key=lambda m: int(m.sum())):
                if not any((m == o).all() for o in uniq):
                    uniq.append(m)
            out.append(uniq)
        return out

    # -- infilling ----------------------------------------------------------------------------------
    @torch.no_grad()
    def fill(self, seqs: list[np.ndarray], masks: list[np.ndarray], target: int) -> list[np.ndarray]:
        """Replace every masked position of each id sequence by the MLM's choice given ``target``."""
        B = len(seqs)
        if B == 0:
            return []
        T = max(len(s) for s in seqs)
        ids = torch.full((B, T), PAD_ID, dtype=torch.long)
        todo = torch.zeros((B, T), dtype=torch.bool)
        for i, (s, m) in enumerate(zip(seqs, masks)):
            ids[i, : len(s)] = torch.from_numpy(s.astype(np.int64))
            todo[i, : len(s)] = torch.from_numpy(m)
        dev = module_device(self.net)
        ids, todo = ids.to(dev), todo.to(dev)
        ids[todo] = MASK_ID
        banned = self.banned[1 - target]
        passes = self.cfg["fill_passes"]
        for p in range(passes):
            active = todo.any(1).nonzero(as_tuple=True)[0]
            if len(active) == 0:
                break
            sub, sub_todo = ids[active], todo[active]
            h = self.net.hidden(sub, torch.full((len(active),), target, dtype=torch.long, device=dev))
            rows, cols = sub_todo.nonzero(as_tuple=True)
            logits = self.net.logits(h[rows, cols])
            logits = logits.log_softmax(-1) + self.boost[target]
            logits[:, banned] = -1e9
            # no immediate repetition of a known neighbour ("the the", "and and")
            for nb in (cols - 1, cols + 1):
                ok = (nb >= 0) & (nb < T)
                tok = sub[rows[ok], nb[ok]]
                real = tok >= len(SPECIALS)
                logits[ok.nonzero(as_tuple=True)[0][real], tok[real]] = -1e9
            conf, best = logits.max(-1)
            if p < passes - 1:  # this pass fills the most confident ceil(left / passes_left) masks of each sentence
                left = sub_todo.sum(1)
                c = torch.full(sub.shape, -float("inf"), device=dev)
                c[rows, cols] = conf
                order = c.argsort(1, descending=True)
                rank = torch.empty_like(order)
                rank.scatter_(1, order, torch.arange(T, device=dev).expand(len(active), T).contiguous())
                need = (left + passes - p - 1) // (passes - p)
                take = rank[rows, cols] < need[rows]
                rows, cols, best = rows[take], cols[take], best[take]
            ids[active[rows], cols] = best
            todo[active[rows], cols] = False
        ids = ids.cpu()
        return [ids[i, : len(s)].numpy() for i, s in enumerate(seqs)]

    def transfer_tokens(self, token_lists: Sequence[Sequence[str]], target: int) -> list[list[str]]:
        source = 1 - target
        heads = [list(t[: self.max_len]) for t in token_lists]
        seqs = [np.array(self.vocab.ids(t), dtype=np.int64) for t in heads]
        cands = self.candidates(seqs, source)
        result: list[np.ndarray | None] = [None] * len(seqs)
        best_p = np.full(len(seqs), -1.0)
        best: dict[int, np.ndarray] = {}
        for s, q in enumerate(seqs):
            if len(q) == 0:
                result[s] = q
        level = 0
        while True:
            active = [i for i in range(len(seqs)) if result[i] is None and level < len(cands[i])]
            pending = [i for i in range(len(seqs)) if result[i] is None and level >= len(cands[i])]
            for i in pending:
                result[i] = best[i]
            if not active:
                break
            filled = self.fill([seqs[i] for i in active], [cands[i][level] for i in active], target)
            p = self.table.proba(filled)
            pt = p if target == 1 else 1 - p
            for j, i in enumerate(active):
                if pt[j] > best_p[i]:
                    best_p[i] = pt[j]
                    best[i] = filled[j]
                if pt[j] >= self.cfg["accept_prob"]:
                    result[i] = filled[j]
            level += 1
        out = []
        for toks, src_ids, new_ids, full in zip(heads, seqs, result, token_lists):
            words = [w if a == b else self.vocab.itos[int(b)] for w, a, b in zip(toks, src_ids, new_ids)]
            out.append(words + list(full[self.max_len:]))
        return out

    # -- storage --------------------------------------------------------------------------------------
    def tensors(self) -> dict[str, torch.Tensor]:
        return {**to_storage(self.net.state_dict(), "mlm."), **self.table.tensors()}

    def config(self) -> dict:
        return {"model": self.model, "max_len": self.max_len, "agent": self.cfg}

    @classmethod
    def build_net(cls, vocab_size: int, cfg: dict, max_len: int) -> InfillMLM:
        return InfillMLM(vocab_size, cfg["d_model"], cfg["layers"], cfg["heads"], cfg["dropout"], max_len)

    @classmethod
    def from_tensors(cls, vocab: Vocab, config: dict, tensors) -> "MaskInfill":
        cfg = config["agent"]
        net = cls.build_net(len(vocab), cfg, config["max_len"])
        net.load_state_dict(from_storage(tensors, "mlm."))
        table = NgramTable.from_tensors(tensors, cfg["ngram"], cfg["smoothing"])
        return cls(vocab, table, net, cfg, config["max_len"])


def _training_masks(table: NgramTable, seqs: Sequence[np.ndarray], labels: Sequence[int], cfg, chunk: int = 20000) -> np.ndarray:
    """``(N, len(thresholds), T)`` own-style marker masks of every training sentence (the training masks)."""
    labels = np.asarray(labels)
    T = max(len(q) for q in seqs)
    out = np.zeros((len(seqs), len(cfg.thresholds), T), bool)
    for a in range(0, len(seqs), chunk):
        ids, valid = pad_batch(seqs[a:a + chunk])
        m = table.markers(ids, valid, labels[a:a + chunk], cfg.thresholds, cfg.min_ngram_count)
        out[a:a + chunk, :, : m.shape[2]] = m.transpose(1, 0, 2)
    return out


def train_mask_infill(vocab: Vocab, data: dict, cfg, d, *, seed: int, run=None, progress: bool = True,
                      device: "torch.device | str" = "cpu"):
    """Build the n-gram table, train the style-conditioned MLM on ``device`` (initialised on the CPU, then moved;
    batches are built on the CPU and moved); return (StyleTranslator, info)."""
    import time


    t0 = time.time()
    save_every = cfg.save_every
    train = data["train"]
    seqs = [np.array(vocab.ids(tokenize(s, d.max_len)), dtype=np.int64) for s in train.sentences]
    labels = np.asarray(train.labels)
    table = NgramTable.build(seqs, labels, cfg.ngram, cfg.min_ngram_count, cfg.smoothing)
    masks = _training_masks(table, seqs, labels, cfg)
    prep = time.time() - t0
    log.info("n-gram table %d entries, markers found in %.3f of training sentences (%.0f s)", len(table.keys),
             masks[:, -1].any(-1).mean(), prep)
    torch.manual_seed(seed)
    c = asdict(cfg)
    net = MaskInfill.build_net(len(vocab), c, d.max_len).to(device)
    opt = torch.optim.AdamW(net.parameters(), lr=cfg.lr, weight_decay=0.01)
    sched = torch.optim.lr_scheduler.LambdaLR(
        opt, lambda k: min(1.0, (k + 1) / max(1, cfg.warmup)) * max(0.05, 1 - k / max(1, cfg.steps)))
    batcher = Batcher(len(seqs), cfg.batch_size, seed)

    def step(k: int) -> dict:
        idx = batcher.indices(k)
        rng = np.random.default_rng([seed, 7, k])
        T = max(len(seqs[i]) for i in idx)
        ids = torch.full((len(idx), T), PAD_ID, dtype=torch.long)
        m = torch.zeros((len(idx), T), dtype=torch.bool)
        for j, i in enumerate(idx):
            q = seqs[i]
            if len(q) == 0:
                continue
            mk = masks[i, rng.integers(len(cfg.thresholds)), : len(q)].copy()
            if mk.sum() > cfg.max_masks:
                mk[np.nonzero(mk)[0][cfg.max_masks:]] = False
            mk |= rng.random(len(q)) < cfg.mask_prob
            if not mk.any():
                mk[rng.integers(len(q))] = True
            ids[j, : len(q)] = torch.from_numpy(q)
            m[j, : len(q)] = torch.from_numpy(mk)
        ids, m = ids.to(device), m.to(device)
        target = ids[m]
        inp = ids.clone()
        inp[m] = MASK_ID
        style = torch.as_tensor(labels[idx], dtype=torch.long).to(device)
        h = net.hidden(inp, style)
        logits = net.logits(h[m])
        loss = F.cross_entropy(logits, target)
        opt.zero_grad()
        loss.backward()
        nn.utils.clip_grad_norm_(net.parameters(), 1.0)
        opt.step()
        sched.step()
        return {"loss": loss.item(), "acc": (logits.argmax(-1) == target).float().mean().item()}

    info = run_stage("mlm", run, {"mlm": net}, {"mlm": opt}, cfg.steps, step, save_every=save_every, progress=progress,
                     extra=lambda: {"sched": sched.state_dict()}, restore_extra=lambda e: sched.load_state_dict(e["sched"]))
    quantize_(net.eval())
    model = MaskInfill(vocab, table, net, c, d.max_len).to(device)
    info = {"stages": {"mlm": info}, "prep_seconds": prep, "seconds_total": prep + info["seconds"],
            "ngram_entries": int(len(table.keys))}
    return StyleTranslator(vocab, model, judge_checkpoint=d.judge_checkpoint, max_tokens=d.max_tokens), info
