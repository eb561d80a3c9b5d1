"""``irobotics.load_checkpoint``: a checkpoint folder -> the ready object its ``meta.json`` ``kind`` names.

Each kind maps to a class with ``from_checkpoint(Checkpoint)``; the class is imported only when a
checkpoint of its kind is loaded, so loading a policy does not import the text models.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from typing import Any

from irobotics.checkpoint import read_checkpoint
from irobotics.errors import CheckpointError

# kind -> "module:attribute" of a class with ``from_checkpoint(Checkpoint)``; imported lazily.
LOADERS: dict[str, str] = {
    "homeostatic_ddqn": "irobotics.agents.dqn.policy:DuelingDQNPolicy",
    "homeostatic_sb3_dqn": "irobotics.agents.dqn.baselines:SB3DQNPolicy",
    "fss_cnn": "irobotics.agents.fss_cnn.online:FSSCNNClassifier",
    "dialogue_intent": "irobotics.agents.dialogue_intent.model:IntentClassifier",
    "omni_residual": "irobotics.agents.residual.policy:ResidualPolicy",
    "arm_residual": "irobotics.agents.residual.arm:ArmResidualPolicy",
    "style_judge": "irobotics.agents.style_transfer.textcnn:StyleJudge",
    "style_lm": "irobotics.agents.style_transfer.lm:LanguageModel",
    "style_transfer": "irobotics.agents.style_transfer.translator:StyleTranslator",
    "vqg": "irobotics.agents.vqg.generator:QuestionGenerator",
    "chitchat": "irobotics.agents.chitchat.bot:ChitChat",
    "chitchat_ranker": "irobotics.agents.chitchat.ranker:ResponseRanker",
    "person_emotion": "irobotics.agents.chitchat.emotion:EmotionReader",
    "social_robot_ddqn": "irobotics.agents.social.dqn:SocialDQNPolicy",
}


def load_checkpoint(path: str | Path) -> Any:
    """Return the ready object stored at ``path`` (see :data:`LOADERS`); no Hydra needed."""
    ckpt = read_checkpoint(path)
    kind = ckpt.meta.get("kind")
    if kind not in LOADERS:
        raise CheckpointError(f"{ckpt.path}: unknown checkpoint kind {kind!r}; known: {sorted(LOADERS)}")
    module, attr = LOADERS[kind].split(":")
    cls = getattr(importlib.import_module(module), attr)
    try:
        return cls.from_checkpoint(ckpt)
    except CheckpointError:
        raise
    except (KeyError, RuntimeError, ValueError, TypeError) as exc:
        raise CheckpointError(f"{ckpt.path}: weights or config do not fit a {kind} model: {exc}") from exc
