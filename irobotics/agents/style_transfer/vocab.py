"""Tokenization and vocabulary of the Yelp style-transfer data (Wu et al. 2019, Section IV-B).

The paper's rules: sentences of more than 15 words are dropped from training, and words seen fewer than
5 times in the training split become the unknown token. :func:`tokenize` is the one tokenizer every
model and evaluator uses: lower-case, split on whitespace (the data is already tokenized), tokens of
non-ASCII characters kept as tokens (they map to ``<unk>``), and input longer than ``max_tokens``
truncated, so no sentence is ever dropped at inference time (an empty or blank string gives ``[]``).
"""

from __future__ import annotations

from collections import Counter
from typing import Iterable, Sequence

import torch

PAD, UNK, BOS, EOS, MASK = "<pad>", "<unk>", "<bos>", "<eos>", "<mask>"
SPECIALS = (PAD, UNK, BOS, EOS, MASK)
PAD_ID, UNK_ID, BOS_ID, EOS_ID, MASK_ID = range(5)


def tokenize(sentence: str, max_tokens: int | None = None) -> list[str]:
    if not isinstance(sentence, str):
        raise TypeError(f"sentences must be str, got {type(sentence).__name__}")
    toks = sentence.lower().split()
    return toks[:max_tokens] if max_tokens is not None else toks


class Vocab:
    """Word <-> id map: the five specials first, then training words with count >= ``min_count``."""

    def __init__(self, words: Sequence[str]):
        words = list(words)
        if tuple(words[: len(SPECIALS)]) != SPECIALS:
            words = list(SPECIALS) + [w for w in words if w not in SPECIALS]
        self.itos = words
        self.stoi = {w: i for i, w in enumerate(words)}

    @classmethod
    def build(cls, sentences: Iterable[str], min_count: int = 5, max_len: int | None = 15) -> "Vocab":
        """Count the words of ``sentences`` of at most ``max_len`` tokens; keep those seen >= ``min_count`` times."""
        counts: Counter = Counter()
        for s in sentences:
            toks = tokenize(s)
            if max_len is not None and len(toks) > max_len:
                continue
            counts.update(toks)
        kept = sorted((w for w, c in counts.items() if c >= min_count and w not in SPECIALS), key=lambda w: (-counts[w], w))
        return cls(list(SPECIALS) + kept)

    def __len__(self) -> int:
        return len(self.itos)

    def __contains__(self, word: str) -> bool:
        return word in self.stoi

    def ids(self, tokens: Sequence[str]) -> list[int]:
        return [self.stoi.get(t, UNK_ID) for t in tokens]

    def words(self, ids: Iterable[int], stop_at_eos: bool = True) -> list[str]:
        out = []
        for i in ids:
            i = int(i)
            if i == EOS_ID and stop_at_eos:
                break
            if i in (PAD_ID, BOS_ID):
                continue
            out.append(self.itos[i] if 0 <= i < len(self.itos) else UNK)
        return out

    def batch(self, token_lists: Sequence[Sequence[str]], bos: bool = False, eos: bool = False) -> tuple[torch.Tensor, torch.Tensor]:
        """Padded id matrix ``(B, T)`` and lengths ``(B,)`` (lengths count BOS/EOS when added; >= 1 with either)."""
        seqs = [([BOS_ID] if bos else []) + self.ids(t) + ([EOS_ID] if eos else []) for t in token_lists]
        T = max([len(s) for s in seqs] + [1])
        out = torch.full((len(seqs), T), PAD_ID, dtype=torch.long)
        for i, s in enumerate(seqs):
            if s:
                out[i, : len(s)] = torch.tensor(s, dtype=torch.long)
        return out, torch.tensor([len(s) for s in seqs], dtype=torch.long)

    def to_list(self) -> list[str]:
        return list(self.itos)


def detokenize(tokens: Sequence[str]) -> str:
    """Tokens joined by single spaces, like the data."""
    return " ".join(tokens)
