"""Every system's config schemas, registered with :func:`irobotics.config.register_schema`."""

from irobotics.agents.dqn.config import DuelingDQNConfig, SB3DQNConfig
from irobotics.config import register_schema
from irobotics.envs.homeostatic.config import HomeostaticConfig

register_schema("env", "homeostatic", HomeostaticConfig)
register_schema("agent", "ddqn", DuelingDQNConfig)
register_schema("agent", "sb3_dqn", SB3DQNConfig)
