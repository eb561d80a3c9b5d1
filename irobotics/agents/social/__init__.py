"""The social robot as one system (Wu et al. 2019, Section III): the frozen models of
``irobotics/SocialRobot-v0`` loaded from their checkpoints and the cache of their outputs
(:mod:`~irobotics.agents.social.models`), and its Dueling DQN (:mod:`~irobotics.agents.social.dqn`)."""

from irobotics.lazy import lazy_exports

_EXPORTS = {
    "build_cache": ".models",
    "load_social_models": ".models",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = sorted(_EXPORTS)
