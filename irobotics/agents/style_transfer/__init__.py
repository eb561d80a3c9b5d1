"""Text style transfer (Wu et al. 2019, Sections II-B, III-C, IV-B): the paper's cross-aligned model with a
style auto-encoder, a mask-and-infill model, and the TextCNN / language-model evaluators.

A checkpoint's model class is found by name (:data:`~irobotics.agents.style_transfer.translator.MODELS`), so
``irobotics.load_checkpoint`` of any ``style_transfer`` checkpoint imports only the model it holds."""
