"""irobotics: training and evaluation of the robotic systems of iRobotics vol. 2 no. 3 (2019).

Other code needs only two entry points::

    import irobotics
    policy = irobotics.load_checkpoint("checkpoints/homeostatic_ddqn")
    action = policy.act(obs)

    import gymnasium, irobotics.envs
    env = gymnasium.make("irobotics/Homeostatic-v0")
"""

__version__ = "0.1.0"


def load_checkpoint(path):
    """Load a checkpoint folder (or a run folder holding ``checkpoint/``) into a ready object."""
    from irobotics.agents.loading import load_checkpoint as _load

    return _load(path)


__all__ = ["load_checkpoint", "__version__"]
