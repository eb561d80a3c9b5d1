"""FSS-CNN (Hwang and Hwang 2019): self-organizing synthesizer (``sos``), S/C-cell CNN (``cnn``) and the
online classifier (``online``). ``irobotics.load_checkpoint(path)`` returns an :class:`FSSCNNClassifier`."""

from irobotics.agents.fss_cnn.config import FSSCNNConfig
from irobotics.agents.fss_cnn.online import FSSCNNClassifier

__all__ = ["FSSCNNConfig", "FSSCNNClassifier"]
