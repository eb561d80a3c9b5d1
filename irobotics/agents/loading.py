"""``irobotics.load_checkpoint``: a checkpoint folder -> the ready object its ``meta.json`` ``kind`` names.

Each kind maps to a class with ``from_checkpoint(Checkpoint)``; the class is imported only when a
checkpoint of its kind is loaded, so loading a policy does not import the text models.
"""

from __future__ import annotations

import importlib
import re
from pathlib import Path
from typing import Any, Callable, Mapping

from irobotics.checkpoint import WEIGHTS, Checkpoint, read_checkpoint
from irobotics.errors import CheckpointError, one_line

MAX_WIDTH = 1 << 20  # the widest layer a checkpoint's config may ask for (the published ones: <= 2048)

# kind -> "module:attribute" of a class with ``from_checkpoint(Checkpoint)``; imported lazily.
LOADERS: dict[str, str] = {
    "homeostatic_ddqn": "irobotics.agents.dqn.policy:DuelingDQNPolicy",
    "homeostatic_sb3_dqn": "irobotics.agents.dqn.baselines:SB3DQNPolicy",
    "fss_cnn": "irobotics.agents.fss_cnn.online:FSSCNNClassifier",
    "dialogue_intent": "irobotics.agents.dialogue_intent.model:IntentClassifier",
    "memory_reader": "irobotics.agents.memory_reader.model:MemoryReader",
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
    "vqa_answerer": "irobotics.agents.vqa_answerer.model:VQAAnswerer",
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
    except (KeyError, RuntimeError, ValueError, TypeError, IndexError, AttributeError) as exc:
        raise CheckpointError(f"{ckpt.path}: weights or config do not fit a {kind} model: {_torch_summary(exc)}") from exc


def _torch_summary(exc: BaseException) -> str:
    """One line of a loader's error: torch's ``load_state_dict`` lists every mismatch on lines of its own."""
    text = str(exc)
    if "Error(s) in loading state_dict" in text:
        problems = [" ".join(p.split()) for p in re.split(r"\n\s*", text)[1:] if p.strip()]
        return one_line(f"{problems[0]}" + (f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""), 300)
    return one_line(f"{type(exc).__name__}: {text}", 300)


def config_widths(ckpt: Checkpoint, key: str, *, many: bool) -> Any:
    """``agent.<key>`` of a checkpoint's ``config.yaml``: a layer width (``many``: a non-empty list of them), each a
    whole number in [1, MAX_WIDTH]; a one-line :class:`CheckpointError` naming the field otherwise."""
    agent = ckpt.config.get("agent")
    where = f"{ckpt.path}/config.yaml: agent.{key}"
    if not isinstance(agent, Mapping) or key not in agent:
        raise CheckpointError(f"{where} is missing")
    value = agent[key]
    items = value if many else [value]
    if many and (not isinstance(value, list) or not value or len(value) > 64):
        raise CheckpointError(f"{where} must be a list of 1 to 64 layer widths, got {value!r:.60}")
    for w in items:
        if not (isinstance(w, int) and not isinstance(w, bool) and 1 <= w <= MAX_WIDTH):
            raise CheckpointError(f"{where} must hold whole numbers in [1, {MAX_WIDTH}], got {value!r:.60}")
    return list(value) if many else value


def check_shapes(ckpt: Checkpoint, expected: Mapping[str, tuple[int, ...]] | Callable[[], Any], needs: str) -> None:
    """Compare the tensors of ``ckpt`` with what its config asks for, before the model is built (a crafted config
    must not allocate a huge network first): ``expected`` maps names to shapes, or builds the model, which is then
    done on torch's ``meta`` device (no memory). A one-line :class:`CheckpointError` naming the first difference."""
    if callable(expected):
        import torch

        with torch.device("meta"):
            model = expected()
        expected = {k: tuple(v.shape) for k, v in model.state_dict().items()}
    got = {k: tuple(v.shape) for k, v in ckpt.tensors.items()}
    where = ckpt.path / WEIGHTS
    missing, extra = sorted(set(expected) - set(got)), sorted(set(got) - set(expected))
    if missing:
        raise CheckpointError(f"{where}: weights and config do not fit: it lacks tensor {missing[0]!r}"
                              + (f" (and {len(missing) - 1} more)" if len(missing) > 1 else "") + f" of the model that {needs} describes")
    if extra:
        raise CheckpointError(f"{where}: weights and config do not fit: it holds tensor {extra[0]!r:.80}, which the model that {needs} "
                              "describes does not have")
    for k, shape in expected.items():
        if got[k] != tuple(shape):
            raise CheckpointError(f"{where}: weights and config do not fit: tensor {k!r} has shape {list(got[k])}, but {needs} needs {list(shape)}")
