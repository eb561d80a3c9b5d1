"""Scores of chit-chat replies on held-out (prompt, references) pairs.

* BLEU: sacrebleu's corpus BLEU of the replies against all reference replies of their prompt
  (:func:`irobotics.agents.common.bleu.corpus_bleu`).
* distinct-1 / distinct-2 (Li et al. 2016): distinct unigrams / bigrams over all replies, divided by the total
  number of unigrams / bigrams.
* **Acceptability proxy** (:func:`acceptable`): a reply counts as one a reader would accept when it is
  *well formed* -- 1 to ``max_tokens`` tokens, no ``<unk>``, no word three times in a row, no bigram twice -- and
  *on topic*: its best unigram F1 against the prompt's reference replies, counted over content words (punctuation
  and the function words of :data:`FUNCTION_WORDS` left out, so that a generic "i am a ." earns nothing), is at
  least ``min_f1`` (0.3), i.e. it says roughly what a human answer of the corpus says. It measures fluency plus agreement with the
  references; it is a lower bound on what a person would accept (a sensible reply that differs from every
  reference counts as rejected), so compare systems with it, do not read it as a human rating.
"""

from __future__ import annotations

from collections import Counter
from typing import Sequence

from irobotics.agents.common.bleu import corpus_bleu
from irobotics.datasets.dialogue import tokenize

FUNCTION_WORDS = frozenset(
    "a an the i me my you your we our it its is are am was were be been do does did to of in on at for with and or but so "
    "that this these those there here what who how why when where which not no yes can could would will should just very "
    "have has had he she they them his her their as if than then too also".split())


def content_words(text: str) -> list[str]:
    return [w for w in tokenize(text) if w not in FUNCTION_WORDS and any(ch.isalnum() for ch in w)]


def distinct_n(replies: Sequence[str], n: int) -> float:
    grams: list[tuple[str, ...]] = []
    for r in replies:
        t = tokenize(r)
        grams += [tuple(t[i:i + n]) for i in range(len(t) - n + 1)]
    return len(set(grams)) / len(grams) if grams else 0.0


def unigram_f1(hyp: Sequence[str], ref: Sequence[str]) -> float:
    if not hyp or not ref:
        return 0.0
    common = sum((Counter(hyp) & Counter(ref)).values())
    if common == 0:
        return 0.0
    p, r = common / len(hyp), common / len(ref)
    return 2 * p * r / (p + r)


def well_formed(reply: str, max_tokens: int = 30) -> bool:
    if "<unk>" in reply:
        return False
    t = tokenize(reply)
    if not 1 <= len(t) <= max_tokens:
        return False
    if any(t[i] == t[i + 1] == t[i + 2] for i in range(len(t) - 2)):
        return False
    bigrams = [tuple(t[i:i + 2]) for i in range(len(t) - 1)]
    return len(bigrams) == len(set(bigrams))


def acceptable(reply: str, references: Sequence[str], min_f1: float = 0.3, max_tokens: int = 30) -> bool:
    """The acceptability proxy of the module docstring."""
    if not well_formed(reply, max_tokens):
        return False
    hyp = content_words(reply)
    return max(unigram_f1(hyp, content_words(r)) if hyp else 0.0 for r in references) >= min_f1


def score_replies(replies: Sequence[str], references: Sequence[Sequence[str]], min_f1: float = 0.3) -> dict[str, float]:
    """``bleu``, ``distinct_1``, ``distinct_2``, ``accept_share``, ``well_formed_share`` of ``replies[i]`` for references ``references[i]``."""
    if len(replies) != len(references):
        raise ValueError(f"score_replies: {len(replies)} replies for {len(references)} reference lists")
    norm_refs = [[" ".join(tokenize(r)) for r in refs] for refs in references]
    norm_hyps = [" ".join(tokenize(r)) for r in replies]
    n = max(len(replies), 1)
    return {"bleu": corpus_bleu(norm_hyps, norm_refs), "distinct_1": distinct_n(replies, 1), "distinct_2": distinct_n(replies, 2),
            "accept_share": sum(acceptable(h, r, min_f1) for h, r in zip(replies, references)) / n,
            "well_formed_share": sum(well_formed(h) for h in replies) / n}
