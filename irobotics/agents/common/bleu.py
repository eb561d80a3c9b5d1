"""BLEU (Papineni et al. 2002) through sacrebleu, for two parts of Wu et al., iRobotics 2(3) 2019:

* text style transfer (Sections II-B, IV-B): self-BLEU of transferred sentences against their sources, BLEU
  against human references, and the dev-set model selection of the cross-aligned model;
* visual question generation (Section IV-C): generated questions against the ground-truth questions of their
  image (corpus BLEU, and the oracle's best sentence BLEU per image).

:func:`corpus_bleu` is sacrebleu's corpus BLEU (default 13a tokenization) where ``refs[i]`` are the references
of ``hyps[i]``, any number per hypothesis (padded to equal counts by repeating the first); it is NaN without
hypotheses. sacrebleu's warnings are silenced: the data is tokenized on purpose.
"""

from __future__ import annotations

import logging
from typing import Sequence


def _sacrebleu():
    import sacrebleu  # the [text] extra

    logging.getLogger("sacrebleu").setLevel(logging.ERROR)
    return sacrebleu


def corpus_bleu(hyps: Sequence[str], refs: Sequence[Sequence[str]]) -> float:
    """Corpus BLEU of ``hyps`` (0-100); ``refs[i]``: the non-empty list of references of ``hyps[i]``."""
    if not hyps:
        return float("nan")
    k = max(len(r) for r in refs)
    streams = [[r[j] if j < len(r) else r[0] for r in refs] for j in range(k)]
    return float(_sacrebleu().corpus_bleu(list(hyps), streams).score)


def sentence_bleu(hyp: str, refs: Sequence[str]) -> float:
    """sacrebleu's sentence BLEU of one hypothesis against its references (0-100)."""
    return float(_sacrebleu().sentence_bleu(hyp, list(refs)).score)
