"""Tokenization and vocabulary of the Yelp style-transfer data (Wu et al. 2019, Section IV-B).

The paper's rules: sentences of more than 15 words are dropped from training, and words seen fewer than
5 times in the training split become the unknown token. :func:`tokenize` is the one tokenizer every
model and evaluator uses: lower-case, split on whitespace (the data is already tokenized), tokens of
non-ASCII characters kept as tokens (they map to ``<unk>``), and input longer than ``max_tokens``
truncated, so no sentence is ever dropped at inference time (an empty or blank string gives ``[]``).
The tokenizer and the vocabulary are those of :mod:`irobotics.agents.common.vocab`, with the five specials
below (the ids the models use).
"""

from __future__ import annotations

from irobotics.agents.common import vocab as _common
from irobotics.agents.common.vocab import BOS, EOS, MASK, PAD, UNK, detokenize, tokenize

SPECIALS = (PAD, UNK, BOS, EOS, MASK)
PAD_ID, UNK_ID, BOS_ID, EOS_ID, MASK_ID = range(5)

__all__ = ["BOS", "BOS_ID", "EOS", "EOS_ID", "MASK", "MASK_ID", "PAD", "PAD_ID", "SPECIALS", "UNK", "UNK_ID", "Vocab",
           "detokenize", "tokenize"]


class Vocab(_common.Vocab):
    """Word <-> id map: the five specials first, then training words with count >= ``min_count``."""

    specials = SPECIALS
