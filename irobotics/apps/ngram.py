"""A word n-gram language model in ARPA format, for the robot's speech to text (Wu et al. 2019, Section III-C, Fig. 2:
"what the human says will be transferred into text by speech-to-text module").

:func:`build_arpa` counts the n-grams of tokenized sentences (each wrapped in ``<s> ... </s>``) and smooths them
with interpolated **Witten-Bell** discounting (Witten & Bell 1991; Chen & Goodman 1998, Section 2.5):

    P(w | h) = (c(h, w) + T(h) P(w | h')) / (c(h) + T(h))

where ``c(h, w)`` counts ``w`` after the history ``h``, ``c(h)`` is their sum, ``T(h)`` the number of distinct words
seen after ``h`` and ``h'`` the history without its oldest word; the unigram level interpolates with the uniform
distribution over the vocabulary (``<s>`` excluded, ``</s>`` included) the same way. In ARPA's back-off form a seen
n-gram is written with its interpolated probability, and the back-off weight of a history is the mass left for
unseen words, which for Witten-Bell is exactly ``T(h) / (c(h) + T(h))``: the model an ARPA reader computes equals
the interpolated one for every word (:meth:`NGramCounts.prob` is that reference, checked by the tests).
"""

from __future__ import annotations

import math
from collections import Counter, defaultdict
from typing import Iterable, Sequence

BOS, EOS = "<s>", "</s>"


class NGramCounts:
    """Counts of every order up to ``order`` and the interpolated Witten-Bell probabilities over them."""

    def __init__(self, sentences: Iterable[Sequence[str]], order: int = 3, weights: Iterable[float] | None = None):
        if order < 1:
            raise ValueError(f"order: must be >= 1, got {order}")
        self.order = order
        self.counts: list[Counter] = [Counter() for _ in range(order)]  # counts[k][(w_1..w_k+1)]
        ws = iter(weights) if weights is not None else None
        for s in sentences:
            wgt = next(ws) if ws is not None else 1.0
            toks = [BOS, *s, EOS]
            for k in range(order):
                for i in range(max(1, k), len(toks)):  # an n-gram ends on a real word or </s>, never on <s>
                    self.counts[k][tuple(toks[i - k:i + 1])] += wgt
        self.vocab = sorted({g[0] for g in self.counts[0]} | {EOS})
        self.hist_total: list[dict] = []  # per order k >= 1: history -> (c(h), T(h))
        for k in range(1, order):
            tot: dict = defaultdict(lambda: [0.0, 0])
            for g, c in self.counts[k].items():
                t = tot[g[:-1]]
                t[0] += c
                t[1] += 1
            self.hist_total.append({h: (c, n) for h, (c, n) in tot.items()})
        self.n_tokens = sum(self.counts[0].values())
        self.n_types = len(self.counts[0])
        self._cache: dict = {}

    def _unigram(self, w: str) -> float:
        v = len(self.vocab)
        return (self.counts[0].get((w,), 0.0) + self.n_types / v) / (self.n_tokens + self.n_types)

    def prob(self, word: str, history: Sequence[str] = ()) -> float:
        """Interpolated Witten-Bell P(word | the last order-1 words of history)."""
        h = tuple(history)[-(self.order - 1):] if self.order > 1 else ()
        key = (word, h)
        if key in self._cache:
            return self._cache[key]
        if not h:
            p = self._unigram(word) if word != BOS else 0.0
        else:
            lower = self.prob(word, h[1:])
            ct = self.hist_total[len(h) - 1].get(h)
            if ct is None:
                p = lower
            else:
                c_h, t_h = ct
                p = (self.counts[len(h)].get(h + (word,), 0.0) + t_h * lower) / (c_h + t_h)
        self._cache[key] = p
        return p

    def backoff(self, history: tuple[str, ...]) -> float:
        """The ARPA back-off weight of ``history``: T(h) / (c(h) + T(h)) (1 for a history never followed by a word)."""
        ct = self.hist_total[len(history) - 1].get(history) if 0 < len(history) < self.order else None
        return 1.0 if ct is None else ct[1] / (ct[0] + ct[1])


def _log10(p: float) -> float:
    return math.log10(p) if p > 0 else -99.0


def build_arpa(sentences: Iterable[Sequence[str]], order: int = 3, weights: Iterable[float] | None = None) -> str:
    """The ARPA text of the interpolated Witten-Bell model of ``sentences`` (lists of word tokens); ``weights``
    (one per sentence) scale their counts."""
    m = NGramCounts(sentences, order, weights)
    grams: list[list[tuple]] = [sorted(m.counts[0]) + ([(EOS,)] if (EOS,) not in m.counts[0] else [])]
    if (BOS,) not in m.counts[0]:
        grams[0].append((BOS,))
    for k in range(1, order):
        grams.append(sorted(m.counts[k]))
    lines = ["\\data\\"] + [f"ngram {k + 1}={len(g)}" for k, g in enumerate(grams)] + [""]
    for k, gs in enumerate(grams):
        lines.append(f"\\{k + 1}-grams:")
        for g in gs:
            p = -99.0 if g == (BOS,) else _log10(m.prob(g[-1], g[:-1]))
            row = f"{p:.6f}\t{' '.join(g)}"
            if k < order - 1 and g[-1] != EOS:
                row += f"\t{_log10(m.backoff(g)):.6f}"
            lines.append(row)
        lines.append("")
    lines.append("\\end\\")
    return "\n".join(lines) + "\n"


def arpa_prob(arpa: str, word: str, history: Sequence[str]) -> float:
    """P(word | history) as an ARPA reader computes it (back-off), for checking :func:`build_arpa`."""
    probs: dict[tuple, float] = {}
    bows: dict[tuple, float] = {}
    section = 0
    for line in arpa.splitlines():
        line = line.strip()
        if line.endswith("-grams:"):
            section = int(line[1:line.index("-")])
            continue
        if not line or section == 0 or line.startswith("\\"):
            continue
        parts = line.split("\t")
        g = tuple(parts[1].split())
        probs[g] = float(parts[0])
        if len(parts) > 2:
            bows[g] = float(parts[2])
    order = max(len(g) for g in probs)
    h = tuple(history)[-(order - 1):] if order > 1 else ()
    logp = 0.0
    while True:
        if h + (word,) in probs:
            return 10 ** (logp + probs[h + (word,)])
        if not h:
            return 0.0
        logp += bows.get(h, 0.0)
        h = h[1:]
