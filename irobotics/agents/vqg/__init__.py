"""Visual question generation (Wu et al. 2019, Sections II-C, III-D, IV-C): networks (``model``), E_I's
attribute pretraining pieces (``attributes``), the automatic DM / RI / RS metrics (``metrics``), the perception
check (``verify``), the ready generator (``generator``) and training (``train``), each importing only those
before it. ``irobotics.load_checkpoint(path)`` returns a :class:`QuestionGenerator`."""

from irobotics.lazy import lazy_exports

_EXPORTS = {
    "VQGConfig": ".config",
    "QuestionGenerator": ".generator",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = sorted(_EXPORTS)
