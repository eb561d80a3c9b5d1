"""Task registry: ``cfg.task`` names a module with ``train(cfg, run)`` and ``evaluate(cfg, run)``.

Both take the validated :class:`irobotics.config.RunConfig` and an :class:`irobotics.run.Run`,
write their artefacts through it and return the metrics dict.
"""

from __future__ import annotations

import importlib
from types import ModuleType

from irobotics.errors import ConfigError

TASKS: dict[str, str] = {
    "homeostatic": "irobotics.tasks.homeostatic",
    "arm": "irobotics.tasks.arm",
    "fss_cnn": "irobotics.tasks.fss_cnn",
    "omni": "irobotics.tasks.omni",
    "ogm": "irobotics.tasks.ogm",
    "style_transfer": "irobotics.tasks.style_transfer",
    "vqg": "irobotics.tasks.vqg",
    "vqg_easyvqa": "irobotics.tasks.vqg_easyvqa",
    "ekf": "irobotics.tasks.ekf",
    "chitchat": "irobotics.tasks.chitchat",
    "chitchat_ranker": "irobotics.tasks.chitchat_ranker",
    "person_emotion": "irobotics.tasks.person_emotion",
    "social": "irobotics.tasks.social",
}


def get_task(name: str) -> ModuleType:
    if name not in TASKS:
        raise ConfigError(f"task: unknown task {name!r}; known: {sorted(TASKS)}")
    return importlib.import_module(TASKS[name])
