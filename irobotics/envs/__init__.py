"""Gymnasium environments of irobotics; importing this module registers them (``irobotics/NAME-vN``).

Every registration carries ``max_episode_steps`` (the env's default episode length; ``gymnasium.make(ID,
max_episode_steps=N)`` for longer episodes) and keeps Gymnasium's env checker on; the conventions every env
follows are in :mod:`irobotics.envs.conventions`."""

from gymnasium.envs.registration import register, registry

_ENVS = {
    "irobotics/Homeostatic-v0": dict(
        entry_point="irobotics.envs.homeostatic.env:HomeostaticEnv",
        vector_entry_point="irobotics.envs.homeostatic.env:HomeostaticVectorEnv",
        max_episode_steps=1000,
    ),
    "irobotics/TerrainPatrol-v0": dict(entry_point="irobotics.envs.terrain.env:TerrainPatrolEnv", max_episode_steps=50),
    "irobotics/ArmForceRegulation-v0": dict(entry_point="irobotics.envs.arm.envs:ArmForceRegulationEnv", max_episode_steps=1050),
    "irobotics/ArmSurfaceTracking-v0": dict(entry_point="irobotics.envs.arm.envs:ArmSurfaceTrackingEnv", max_episode_steps=1300),
    "irobotics/ArmCompliantTeaching-v0": dict(entry_point="irobotics.envs.arm.envs:ArmCompliantTeachingEnv", max_episode_steps=740),
    "irobotics/OmniResidual-v0": dict(entry_point="irobotics.envs.omni.envs:OmniResidualEnv", max_episode_steps=200),
    "irobotics/HouseExplore-v0": dict(entry_point="irobotics.envs.house.explore:HouseExploreEnv", max_episode_steps=1000),
    "irobotics/SocialRobot-v0": dict(
        entry_point="irobotics.envs.social.env:SocialRobotEnv",
        vector_entry_point="irobotics.envs.social.env:SocialRobotVectorEnv",
        max_episode_steps=1000,
    ),
}

for _env_id, _spec in _ENVS.items():
    if _env_id not in registry:
        register(id=_env_id, **_spec)

ENV_IDS = tuple(_ENVS)
