"""The robot's response ranker: a dual encoder over frozen all-MiniLM-L6-v2 sentence embeddings, trained on the
Chit-Chat Challenge conversations to pick the reply that fits the conversation from a pool of human replies
(response selection, as in Henderson et al. 2019, "ConveRT"; Humeau et al. 2020, "Poly-encoders").

With ``e(.)`` the unit MiniLM embedding, the last turn ``u`` and the turn before it ``p`` (zeros when there is
none), the context and reply vectors are

    q = normalise(e(u) + W_u e(u) + W_p e(p)),     r = normalise(e(r) + V e(r)),     score = s * q . r

with ``W_u, W_p, V`` (384 x 384) starting at zero, so the untrained ranker is plain MiniLM cosine similarity of
the reply to the last turn (the simple baseline it is measured against), and a learned scale ``s``. Training
minimises the symmetric in-batch InfoNCE loss (every other reply of the batch is a negative) with AdamW; the dev
metric is hits@1 among 20 candidates (the true reply and 19 drawn from other dev conversations), and the best
weights on dev are kept.

The published :class:`ResponseRanker` holds the trained matrices and the **pool**: replies of the training
conversations that a robot can say (:func:`pool_filter`: one message of 2-25 words, plain text of dictionary words,
no digits, none of the human-only claims of :data:`HUMAN_ONLY`), written tidily (:func:`tidy`: "im" -> "I'm", a
capital and a full stop) and stored with their reply vectors ``r`` (float16).
"""

from __future__ import annotations

import logging
import re
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Sequence

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from irobotics.agents.chitchat.config import RankerConfig
from irobotics.agents.chitchat.encoder import DIM, ReadsSentences, SentenceEncoder, encode_cached

log = logging.getLogger(__name__)
KIND = "chitchat_ranker"

# what a human says of their own life and a robot cannot (school, family, body, places of the corpus's students)
HUMAN_ONLY = re.compile(
    r"\b(my|our) (mom|mother|dad|father|parents|wife|husband|girlfriend|boyfriend|fiance|fiancee|roommates?|sister|brother|"
    r"sisters|brothers|son|daughter|kids|children|family|grandma|grandpa|mission|major|classes|class|professor|teacher|boss|"
    r"job|car|apartment|house|church|ward|body|hair|stomach|legs?|feet|arms?|eyes)\b|"
    r"\b(byu|provo|utah|orem|campus|semester|homework|mission(ary)?|ward|stake|my classes)\b|"
    r"\bi('m| am) (a |an )?(student|freshman|sophomore|junior|senior|girl|boy|guy|woman|man|mom|dad|married|pregnant|hungry|"
    r"sick|\d+)\b|\bi (ate|eat|drank|slept|sleep|cooked|drove|drive|ran|run|swam|went to (school|class|church|work))\b|"
    r"\bi('ve| have) (a |an |\w+ )?(wife|husband|girlfriend|boyfriend|kids|children|roommates?|class|test|exam|job)\b|"
    r"\b(roommates?|my wife|my husband|my kids|my mom|my dad)\b",
    re.I)
_OK_CHARS = re.compile(r"^[A-Za-z0-9 ,.!?'\-:;()]+$")
_NAMEY = re.compile(r"\b(http|www\.|\.com|@|#)")


_CONTRACTIONS = {"im": "I'm", "ive": "I've", "dont": "don't", "cant": "can't", "didnt": "didn't", "doesnt": "doesn't", "isnt": "isn't",
                 "wasnt": "wasn't", "arent": "aren't", "couldnt": "couldn't", "wouldnt": "wouldn't", "shouldnt": "shouldn't", "thats": "that's",
                 "whats": "what's", "youre": "you're", "theyre": "they're", "havent": "haven't", "hasnt": "hasn't", "wont": "won't",
                 "i": "I", "i'm": "I'm", "i've": "I've", "i'll": "I'll", "i'd": "I'd"}
_STRETCHED = re.compile(r"([a-z])\1\1", re.I)


def tidy(reply: str) -> str:
    """A chat line written tidily: common contractions without their apostrophe restored, "i" as "I", a capital
    first letter and a full stop when it has no end punctuation."""
    words = [_CONTRACTIONS.get(w.lower(), w) if w.lower() in _CONTRACTIONS else w for w in reply.split()]
    s = " ".join(words)
    s = s[:1].upper() + s[1:]
    return s if s[-1:] in ".!?" else s + "."


def pool_filter(reply: str, parts: int = 1, known: frozenset[str] | None = None) -> bool:
    """A corpus reply the robot may say: one message (``parts``) of 2-25 words of plain text, no digits, link or
    handle, no stretched word ("sooo"), no human-only claim, and (with ``known``, a word list) 90 % known words."""
    words = reply.split()
    if parts != 1 or not 2 <= len(words) <= 25 or not _OK_CHARS.match(reply) or _NAMEY.search(reply) or HUMAN_ONLY.search(reply):
        return False
    if any(c.isdigit() for c in reply) or _STRETCHED.search(reply) or sum(c.isalpha() for c in reply) < 0.6 * len(reply):
        return False
    if known is not None:
        toks = [t.lower() for t in re.findall(r"[A-Za-z]+", reply)]
        if not toks or sum(t in known or t in _CONTRACTIONS for t in toks) < 0.9 * len(toks):
            return False
    return True


class DualEncoder(nn.Module):
    """The adapters of the module docstring (zero-initialised residual linear maps and a learned log-scale)."""

    def __init__(self, init_scale: float = 20.0):
        super().__init__()
        self.w_last = nn.Linear(DIM, DIM, bias=False)
        self.w_prev = nn.Linear(DIM, DIM, bias=False)
        self.v = nn.Linear(DIM, DIM, bias=False)
        for m in (self.w_last, self.w_prev, self.v):
            nn.init.zeros_(m.weight)
        self.log_scale = nn.Parameter(torch.tensor(float(np.log(init_scale))))

    def context(self, last: torch.Tensor, prev: torch.Tensor) -> torch.Tensor:
        return F.normalize(last + self.w_last(last) + self.w_prev(prev), dim=-1)

    def reply(self, r: torch.Tensor) -> torch.Tensor:
        return F.normalize(r + self.v(r), dim=-1)

    def loss(self, last: torch.Tensor, prev: torch.Tensor, r: torch.Tensor) -> torch.Tensor:
        logits = self.log_scale.exp() * self.context(last, prev) @ self.reply(r).T
        target = torch.arange(len(r))
        return 0.5 * (F.cross_entropy(logits, target) + F.cross_entropy(logits.T, target))


def hits_at_1(model: DualEncoder, last: np.ndarray, prev: np.ndarray, reply: np.ndarray, negatives: np.ndarray,
              rows: np.ndarray | None = None) -> float:
    """Share of examples whose true reply (row ``rows[i]`` of ``reply``, default ``i``) scores above its
    ``negatives[i]`` (indices into ``reply``); ties count against the true reply."""
    with torch.no_grad():
        q = model.context(torch.from_numpy(last), torch.from_numpy(prev))
        r = model.reply(torch.from_numpy(reply))
        true = (q * r[torch.from_numpy(np.arange(len(last)) if rows is None else np.asarray(rows))]).sum(-1)
        neg = torch.einsum("nd,nkd->nk", q, r[torch.from_numpy(negatives)])
    return float((true[:, None] > neg).all(1).float().mean())


def draw_negatives(conversations: Sequence[str], candidates: int, seed: int) -> np.ndarray:
    """``(N, candidates - 1)`` indices of replies from other conversations, a pure function of the seed."""
    conv = np.asarray(conversations)
    rng = np.random.default_rng(seed)
    n = len(conv)
    out = rng.integers(0, n, (n, candidates - 1))
    bad = conv[out] == conv[:, None]
    while bad.any():
        out[bad] = rng.integers(0, n, int(bad.sum()))
        bad = conv[out] == conv[:, None]
    return out


@dataclass
class Embedded:
    """Examples as embeddings: the last turn, the turn before (zeros if none), the reply, the conversation ids."""

    last: np.ndarray
    prev: np.ndarray
    reply: np.ndarray
    conversation: list[str]
    reply_text: list[str]


def embed_examples(examples, encoder: SentenceEncoder, cache_dir: str | Path | None, progress: bool = False) -> Embedded:
    texts = sorted({t for e in examples for t in (*e.context[-2:], e.reply)})
    vecs = encode_cached(encoder, texts, cache_dir, progress)
    index = {t: i for i, t in enumerate(texts)}
    zero = np.zeros(DIM, np.float32)
    last = np.stack([vecs[index[e.context[-1]]] for e in examples])
    prev = np.stack([vecs[index[e.context[-2]]] if len(e.context) >= 2 else zero for e in examples])
    reply = np.stack([vecs[index[e.reply]] for e in examples])
    return Embedded(last, prev, reply, [e.conversation for e in examples], [e.reply for e in examples])


class ResponseRanker(ReadsSentences):
    """``irobotics.load_checkpoint("checkpoints/chitchat_ranker")``: ``rank(last, prev) -> (indices, scores)`` of the
    pool's best replies for a conversation; ``texts[i]`` is reply ``i``."""

    kind = KIND

    def __init__(self, model: DualEncoder, texts: Sequence[str], vectors: np.ndarray, counts: np.ndarray, cfg: RankerConfig,
                 encoder: SentenceEncoder | None = None):
        self.model, self.texts, self.cfg = model.eval(), list(texts), cfg
        self.vectors = torch.from_numpy(np.asarray(vectors, np.float32))
        self.counts = np.asarray(counts, np.int64)
        self._encoder = encoder

    def to(self, device) -> "ResponseRanker":
        return self  # the matrices are small: the ranker runs on the CPU whatever the device

    @torch.no_grad()
    def context_vector(self, last: str, prev: str | None = None) -> torch.Tensor:
        e = self.encoder.encode([last] + ([prev] if prev else []))
        p = torch.from_numpy(e[1]) if prev else torch.zeros(DIM)
        return self.model.context(torch.from_numpy(e[0])[None], p[None])[0]

    @torch.no_grad()
    def rank(self, last: str, prev: str | None = None, k: int = 20) -> tuple[np.ndarray, np.ndarray]:
        q = self.context_vector(last, prev)
        scores = self.vectors @ q
        top = torch.topk(scores, min(k, len(scores)))
        return top.indices.numpy(), top.values.numpy()

    @torch.no_grad()
    def score_texts(self, last: str, prev: str | None, replies: Sequence[str]) -> np.ndarray:
        """Cosine scores ``q . r`` of replies outside the pool (persona and memory answers) on the pool's scale."""
        q = self.context_vector(last, prev)
        r = self.model.reply(torch.from_numpy(self.encoder.encode(list(replies))))
        return (r @ q).numpy()

    # -- checkpoint ------------------------------------------------------------------------------
    def save(self, directory, experiment: str, step: int, metrics: dict | None = None, extra_meta: dict | None = None) -> Path:
        from irobotics.checkpoint import save_checkpoint

        tensors = {**{f"model.{k}": v for k, v in self.model.state_dict().items()},
                   "pool.vectors": self.vectors.to(torch.float16), "pool.counts": torch.from_numpy(self.counts)}
        config = {"agent": asdict(self.cfg), "pool": self.texts, "encoder": "all-MiniLM-L6-v2"}
        return save_checkpoint(directory, tensors, config, kind=KIND, experiment=experiment, step=step, metrics=metrics,
                               extra_meta=extra_meta)

    @classmethod
    def from_checkpoint(cls, ckpt) -> "ResponseRanker":
        cfg = RankerConfig(**ckpt.config["agent"])
        model = DualEncoder(cfg.init_scale)
        model.load_state_dict({k[len("model."):]: v for k, v in ckpt.tensors.items() if k.startswith("model.")})
        texts = list(ckpt.config["pool"])
        vectors = ckpt.tensors["pool.vectors"].float().numpy()
        if vectors.shape != (len(texts), DIM):
            raise ValueError(f"pool.vectors has shape {tuple(vectors.shape)}, expected ({len(texts)}, {DIM})")
        return cls(model, texts, vectors, ckpt.tensors["pool.counts"].numpy(), cfg)


def build_pool(examples, limit: int, known: frozenset[str] | None = None) -> tuple[list[str], np.ndarray]:
    """The pool's replies as the corpus writes them (see the module docstring) and how often each occurs in the
    training replies; :func:`tidy` is applied when they are said."""
    counts: dict[str, int] = {}
    order: list[str] = []
    for e in examples:
        r = e.reply
        if pool_filter(r, e.parts, known):
            if r not in counts:
                counts[r] = 0
                order.append(r)
            counts[r] += 1
    rank = sorted(range(len(order)), key=lambda i: (-counts[order[i]], i))[:limit]
    texts = [order[i] for i in sorted(rank)]
    return texts, np.array([counts[t] for t in texts], np.int64)
