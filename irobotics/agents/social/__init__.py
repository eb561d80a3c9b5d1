"""The social robot as one system (Wu et al. 2019, Section III): the frozen models of
``irobotics/SocialRobot-v0`` loaded from their checkpoints and the cache of their outputs
(:mod:`~irobotics.agents.social.models`), and its Dueling DQN (:mod:`~irobotics.agents.social.dqn`)."""

from irobotics.agents.social.models import build_cache, load_social_models

__all__ = ["build_cache", "load_social_models"]
