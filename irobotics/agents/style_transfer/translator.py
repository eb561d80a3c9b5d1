"""The object ``irobotics.load_checkpoint("checkpoints/style_transfer[_paper]")`` returns (Wu et al. 2019, III-C).

``transfer(sentences, to_style)`` rewrites every sentence into ``"positive"`` or ``"negative"`` (batched; tokens
joined by single spaces like the data); ``style_of(sentences)`` labels sentences with the evaluation judge
(the TextCNN of :mod:`irobotics.agents.style_transfer.textcnn`, loaded lazily from the path stored in the
translator's config; the translator itself never uses it). Bad input never drops a sentence: empty or blank
strings give ``""``, unknown / non-ASCII words map to ``<unk>`` inside the model (the infill model copies them
through), long input is truncated to ``max_tokens``; an unknown style name raises :class:`ConfigError`.

The translator wraps any model with ``transfer_tokens``, ``config``, ``tensors`` and ``from_tensors``; a
checkpoint's ``model`` entry names its class in :data:`MODELS` (``"module:Class"``, imported when a checkpoint of
that model is loaded, as :data:`irobotics.agents.loading.LOADERS` does for kinds).
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

from irobotics.agents.style_transfer.vocab import Vocab, detokenize, tokenize
from irobotics.datasets.yelp import STYLES
from irobotics.errors import CheckpointError, ConfigError


def style_label(style) -> int:
    """``"negative"`` -> 0, ``"positive"`` -> 1; anything else is a :class:`ConfigError` naming the value."""
    if isinstance(style, str) and style.strip().lower() in STYLES:
        return STYLES.index(style.strip().lower())
    raise ConfigError(f"to_style: unknown style {style!r}; expected one of {list(STYLES)}")


# a checkpoint's config["model"] -> "module:Class" of the model class that loads it (imported lazily)
MODELS: dict[str, str] = {
    "cross_aligned": "irobotics.agents.style_transfer.cross_aligned:CrossAligned",
    "mask_infill": "irobotics.agents.style_transfer.infill:MaskInfill",
}


def model_class(name: str) -> type:
    """The model class of a checkpoint's ``model`` entry (:data:`MODELS`)."""
    import importlib

    module, attr = MODELS[name].split(":")
    return getattr(importlib.import_module(module), attr)


class StyleTranslator:
    kind = "style_transfer"

    def __init__(self, vocab: Vocab, model, judge_checkpoint: str = "checkpoints/style_evaluators/judge", max_tokens: int = 30,
                 batch_size: int = 500, judge=None):
        self.vocab, self.model = vocab, model
        self.judge_checkpoint, self.max_tokens, self.batch_size = judge_checkpoint, max_tokens, batch_size
        self._judge = judge

    @property
    def name(self) -> str:
        return self.model.model

    def to(self, device) -> "StyleTranslator":
        """Translate on ``device`` (a ``torch.device`` or its name); the sentences are the same."""
        self.model.to(device)
        return self

    def transfer(self, sentences: Sequence[str], to_style: str) -> list[str]:
        target = style_label(to_style)
        if isinstance(sentences, str):
            raise TypeError("transfer: pass a list of sentences, not a single string")
        sentences = list(sentences)
        out: list[str] = []
        for i in range(0, len(sentences), self.batch_size):
            toks = [tokenize(s, self.max_tokens) for s in sentences[i:i + self.batch_size]]
            res = self.model.transfer_tokens(toks, target)
            out.extend(detokenize(t) if len(src) else "" for t, src in zip(res, toks))
        assert len(out) == len(sentences)
        return out

    # -- the evaluator --------------------------------------------------------------------------
    @property
    def judge(self):
        if self._judge is None:
            from irobotics.agents.loading import load_checkpoint
            from irobotics.checkpoint import repo_path

            path = repo_path(self.judge_checkpoint)
            if not (path / "meta.json").exists():
                raise CheckpointError(f"style_of: the judge checkpoint {path} is missing "
                                      "(train it: python train.py experiment=style_evaluators)")
            self._judge = load_checkpoint(path)
        return self._judge

    def style_of(self, sentences: Sequence[str]) -> list[str]:
        return self.judge.style_of(list(sentences))

    # -- checkpoint -----------------------------------------------------------------------------
    def save(self, directory, experiment: str, metrics: dict | None = None, extra_meta: dict | None = None) -> Path:
        from irobotics.checkpoint import save_checkpoint

        config = {**self.model.config(), "vocab": self.vocab.to_list(), "judge_checkpoint": str(self.judge_checkpoint),
                  "max_tokens": self.max_tokens}
        return save_checkpoint(directory, self.model.tensors(), config, kind=self.kind, experiment=experiment, step=0,
                               metrics=metrics, extra_meta=extra_meta)

    @classmethod
    def from_checkpoint(cls, ckpt) -> "StyleTranslator":
        name = ckpt.config.get("model")
        if name not in MODELS:
            raise CheckpointError(f"{ckpt.path}: unknown style-transfer model {name!r}; known: {sorted(MODELS)}")
        vocab = Vocab(ckpt.config["vocab"])
        model = model_class(name).from_tensors(vocab, ckpt.config, ckpt.tensors)
        return cls(vocab, model, ckpt.config.get("judge_checkpoint", "checkpoints/style_evaluators/judge"),
                   ckpt.config.get("max_tokens", 30))
