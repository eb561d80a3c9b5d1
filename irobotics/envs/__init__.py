"""Gymnasium environments of irobotics; importing this module registers them (``irobotics/NAME-vN``)."""

from gymnasium.envs.registration import register, registry

_ENVS = {
    "irobotics/Homeostatic-v0": dict(
        entry_point="irobotics.envs.homeostatic.env:HomeostaticEnv",
        vector_entry_point="irobotics.envs.homeostatic.env:HomeostaticVectorEnv",
        disable_env_checker=True,  # the test suite runs gymnasium's and SB3's checkers explicitly
    ),
    "irobotics/TerrainPatrol-v0": dict(entry_point="irobotics.envs.terrain.env:TerrainPatrolEnv", disable_env_checker=True),
    "irobotics/ArmForceRegulation-v0": dict(entry_point="irobotics.envs.arm.envs:ArmForceRegulationEnv", disable_env_checker=True),
    "irobotics/ArmSurfaceTracking-v0": dict(entry_point="irobotics.envs.arm.envs:ArmSurfaceTrackingEnv", disable_env_checker=True),
    "irobotics/ArmCompliantTeaching-v0": dict(entry_point="irobotics.envs.arm.envs:ArmCompliantTeachingEnv", disable_env_checker=True),
    "irobotics/OmniResidual-v0": dict(entry_point="irobotics.envs.omni.envs:OmniResidualEnv", disable_env_checker=True),
}

for _env_id, _spec in _ENVS.items():
    if _env_id not in registry:
        register(id=_env_id, **_spec)

ENV_IDS = tuple(_ENVS)
