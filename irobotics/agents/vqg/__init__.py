"""Visual question generation (Wu et al. 2019, Sections II-C, III-D, IV-C): networks (``model``),
training (``train``), the ready generator (``generator``) and the automatic DM / RI / RS metrics
(``metrics``). ``irobotics.load_checkpoint(path)`` returns a :class:`QuestionGenerator`."""

from irobotics.agents.vqg.config import VQGConfig
from irobotics.agents.vqg.generator import QuestionGenerator

__all__ = ["VQGConfig", "QuestionGenerator"]
