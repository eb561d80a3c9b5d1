"""Text style transfer (Wu et al. 2019, Sections II-B, III-C, IV-B): the paper's cross-aligned model with a
style auto-encoder, a mask-and-infill model, and the TextCNN / language-model evaluators.

Importing the package registers both translator models (:data:`~irobotics.agents.style_transfer.translator.MODELS`),
so ``irobotics.load_checkpoint`` of any ``style_transfer`` checkpoint finds its model class."""

from irobotics.agents.style_transfer import cross_aligned, infill  # noqa: F401  (they register their models)
