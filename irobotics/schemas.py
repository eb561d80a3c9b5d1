"""Every system's config schemas, registered with :func:`irobotics.config.register_schema`."""

from irobotics.agents.dqn.config import DuelingDQNConfig, SB3DQNConfig
from irobotics.agents.fss_cnn.config import DigitsDataConfig, FSSCNNConfig, TerrainDataConfig
from irobotics.config import register_schema
from irobotics.envs.homeostatic.config import HomeostaticConfig

register_schema("env", "homeostatic", HomeostaticConfig)
register_schema("agent", "ddqn", DuelingDQNConfig)
register_schema("agent", "sb3_dqn", SB3DQNConfig)
register_schema("agent", "fss_cnn", FSSCNNConfig)
register_schema("dataset", "digits", DigitsDataConfig)
register_schema("dataset", "terrain", TerrainDataConfig)

from irobotics.envs.arm.config import ArmForceConfig, ArmSurfaceConfig, ArmTeachingConfig  # noqa: E402

register_schema("env", "arm_force", ArmForceConfig)
register_schema("env", "arm_surface", ArmSurfaceConfig)
register_schema("env", "arm_teaching", ArmTeachingConfig)

from irobotics.agents.residual.config import SACResidualConfig  # noqa: E402
from irobotics.envs.omni.config import OmniConfig  # noqa: E402

register_schema("env", "omni", OmniConfig)
register_schema("agent", "sac_residual", SACResidualConfig)

from irobotics.agents.style_transfer.config import CrossAlignedConfig, MaskInfillConfig, StyleEvaluatorsConfig, YelpDataConfig  # noqa: E402

register_schema("dataset", "yelp", YelpDataConfig)
register_schema("agent", "style_evaluators", StyleEvaluatorsConfig)
register_schema("agent", "cross_aligned", CrossAlignedConfig)
register_schema("agent", "mask_infill", MaskInfillConfig)

from irobotics.agents.vqg.config import VQGConfig, VQGScenesConfig  # noqa: E402

register_schema("agent", "vqg", VQGConfig)
register_schema("dataset", "vqg_scenes", VQGScenesConfig)
