"""FSS-CNN (Hwang and Hwang 2019): self-organizing synthesizer (``sos``), S/C-cell CNN (``cnn``) and the
online classifier (``online``). ``irobotics.load_checkpoint(path)`` returns an :class:`FSSCNNClassifier`."""

from irobotics.lazy import lazy_exports

_EXPORTS = {
    "FSSCNNConfig": ".config",
    "FSSCNNClassifier": ".online",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = sorted(_EXPORTS)
