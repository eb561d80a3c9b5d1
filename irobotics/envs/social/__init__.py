"""``irobotics/SocialRobot-v0`` (Wu et al. 2019, Section III): the homeostatic robot with a scene, a simulated user
and the frozen VQG / chit-chat / style-transfer models, in import order:

* :mod:`~irobotics.envs.social.config`: :class:`SocialRobotConfig` (the homeostatic fields plus scene, user, models);
* :mod:`~irobotics.envs.social.user`: the simulated user's answers from the scene graph;
* :mod:`~irobotics.envs.social.speech`: :func:`intended_style` and :func:`style_reply` (a reply in the mood's style);
* :mod:`~irobotics.envs.social.models`: the models as the env calls them, live or cached;
* :mod:`~irobotics.envs.social.env`: the Gymnasium env, the vector env and their shared core;
* :mod:`~irobotics.envs.social.torchrl_env`: the batched torchrl env for training;
* :mod:`~irobotics.envs.social.storyboard`: an episode as an HTML page (scenes, questions, replies, drives, mood).
"""

from irobotics.lazy import lazy_exports

_EXPORTS = {
    "SocialRobotConfig": ".config",
    "intended_style": ".speech",
    "style_reply": ".speech",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = sorted(_EXPORTS)
