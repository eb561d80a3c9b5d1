"""Word <-> id vocabulary with special tokens, and the whitespace tokenizer of already tokenized text. Used by
two parts of Wu et al., iRobotics 2(3) 2019:

* text style transfer (Sections II-B, III-C, IV-B): one vocabulary over the Yelp training split for every
  translator and evaluator (specials ``<pad> <unk> <bos> <eos> <mask>``), stored whole in each checkpoint;
* visual question generation (Section III-D): the question vocabulary (specials ``<pad> <bos> <eos> <unk>``),
  stored in the checkpoint without its specials.

A :class:`Vocab` is its specials (ids ``0 .. len(specials) - 1``, in the given order) followed by the other
words in the given order; a special inside ``words`` is not repeated, so ``Vocab(v.to_list(), v.specials)`` and
``Vocab(v.word_list(), v.specials)`` both rebuild ``v``. Every vocabulary has ``<pad>``, ``<unk>``, ``<bos>`` and
``<eos>``; subclasses fix their specials through the class attribute :attr:`Vocab.specials`.
"""

from __future__ import annotations

from collections import Counter
from typing import Callable, Iterable, Sequence

import torch

PAD, UNK, BOS, EOS, MASK = "<pad>", "<unk>", "<bos>", "<eos>", "<mask>"
REQUIRED = (PAD, UNK, BOS, EOS)


def tokenize(sentence: str, max_tokens: int | None = None) -> list[str]:
    """Lower-case, split on whitespace, keep the first ``max_tokens`` (an empty or blank string gives ``[]``)."""
    if not isinstance(sentence, str):
        raise TypeError(f"sentences must be str, got {type(sentence).__name__}")
    toks = sentence.lower().split()
    return toks[:max_tokens] if max_tokens is not None else toks


def detokenize(tokens: Sequence[str]) -> str:
    """Tokens joined by single spaces."""
    return " ".join(tokens)


class Vocab:
    specials: tuple[str, ...] = REQUIRED

    def __init__(self, words: Iterable[str], specials: Sequence[str] | None = None):
        specials = tuple(type(self).specials if specials is None else specials)
        missing = [t for t in REQUIRED if t not in specials]
        if missing:
            raise ValueError(f"Vocab: the specials {specials} lack {missing}")
        self.specials = specials
        self.itos = list(specials) + [w for w in words if w not in specials]
        self.stoi = {w: i for i, w in enumerate(self.itos)}
        self.pad, self.unk, self.bos, self.eos = (self.stoi[t] for t in REQUIRED)

    @classmethod
    def build(cls, sentences: Iterable[str], min_count: int = 5, max_len: int | None = 15,
              tokenizer: Callable[[str], list[str]] = tokenize, specials: Sequence[str] | None = None) -> "Vocab":
        """The words of the ``sentences`` of at most ``max_len`` tokens seen >= ``min_count`` times, most frequent
        first (ties alphabetical)."""
        skip = set(cls.specials if specials is None else specials)
        counts: Counter = Counter()
        for s in sentences:
            toks = tokenizer(s)
            if max_len is not None and len(toks) > max_len:
                continue
            counts.update(toks)
        kept = sorted((w for w, c in counts.items() if c >= min_count and w not in skip), key=lambda w: (-counts[w], w))
        return cls(kept, specials)

    def __len__(self) -> int:
        return len(self.itos)

    def __contains__(self, word: str) -> bool:
        return word in self.stoi

    def ids(self, tokens: Sequence[str]) -> list[int]:
        """Token ids (``<unk>`` for unknown tokens)."""
        return [self.stoi.get(t, self.unk) for t in tokens]

    def words(self, ids: Iterable[int], stop_at_eos: bool = True) -> list[str]:
        """Tokens of ``ids`` up to the first ``<eos>`` (unless ``stop_at_eos`` is false), without ``<pad>`` / ``<bos>``;
        ids outside the vocabulary read as ``<unk>``."""
        out = []
        for i in ids:
            i = int(i)
            if i == self.eos and stop_at_eos:
                break
            if i in (self.pad, self.bos):
                continue
            out.append(self.itos[i] if 0 <= i < len(self.itos) else UNK)
        return out

    def batch(self, token_lists: Sequence[Sequence[str]], bos: bool = False, eos: bool = False) -> tuple[torch.Tensor, torch.Tensor]:
        """Padded id matrix ``(B, T)`` and lengths ``(B,)`` (lengths count BOS/EOS when added; >= 1 with either)."""
        seqs = [([self.bos] if bos else []) + self.ids(t) + ([self.eos] if eos else []) for t in token_lists]
        T = max([len(s) for s in seqs] + [1])
        out = torch.full((len(seqs), T), self.pad, dtype=torch.long)
        for i, s in enumerate(seqs):
            if s:
                out[i, : len(s)] = torch.tensor(s, dtype=torch.long)
        return out, torch.tensor([len(s) for s in seqs], dtype=torch.long)

    def encode(self, tokens: Sequence[str], max_len: int) -> list[int]:
        """Exactly ``max_len`` ids: the first ``max_len - 1`` tokens, ``<eos>``, then ``<pad>``."""
        ids = self.ids(tokens)[: max_len - 1] + [self.eos]
        return ids + [self.pad] * (max_len - len(ids))

    def to_list(self) -> list[str]:
        """Every entry, specials first."""
        return list(self.itos)

    def word_list(self) -> list[str]:
        """The entries after the specials."""
        return self.itos[len(self.specials):]
