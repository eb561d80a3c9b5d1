"""The frozen models inside ``irobotics/SocialRobot-v0`` as the environment sees them, and the cache of their
outputs (fast mode).

The environment never imports a model class (the layers go agents -> envs): it calls whatever object it is given.

* :class:`SocialModels` (live): ``vqg.generate(image, n=, seed=) -> list[str]``, ``chitchat.reply(list[str])``,
  ``translator.transfer(list[str], style)`` and ``judge.style_of(list[str])`` -- the objects that
  ``irobotics.load_checkpoint`` returns for the ``vqg``, ``chitchat``, ``style_transfer`` and ``style_judge``
  checkpoints (``irobotics.agents.social.load_social_models`` loads them), or any stubs with those methods.
* :class:`ModelCache` (fast): the same outputs computed once per scene / utterance and stored as JSON
  (``irobotics.agents.social.build_cache`` writes it). Every ask of a scene draws one of ``question_draws``
  noise seeds, so the cached questions of draw ``j`` are exactly what the live VQG returns for that draw and
  live and cached episodes are identical (tested).

Both answer the same two questions: :meth:`questions` (scene seed, draw) and :meth:`chat` (utterance, style)
``-> (raw reply, styled reply, the judge's reading of the styled reply)``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from irobotics.errors import DataError

CACHE_FORMAT = "irobotics.social_robot_cache"
CACHE_VERSION = 1


def draw_seed(scene_seed: int, draw: int, draws: int) -> int:
    """The VQG noise seed of draw ``draw`` about the scene of ``scene_seed``."""
    return int(scene_seed) * int(draws) + int(draw)


@dataclass
class SocialModels:
    """The live models (or stubs with the same methods)."""

    vqg: Any
    chitchat: Any
    translator: Any
    judge: Any
    vqg_samples: int = 10
    question_draws: int = 16
    calls: list = field(default_factory=list)  # (model, input) of every call when ``record`` is on
    record: bool = False

    def questions(self, scene_seed: int, draw: int, image: np.ndarray) -> list[str]:
        seed = draw_seed(scene_seed, draw, self.question_draws)
        if self.record:
            self.calls.append(("vqg", scene_seed, seed))
        return list(self.vqg.generate(image, n=self.vqg_samples, seed=seed))

    def chat(self, utterance: str, style: str) -> tuple[str, str, str]:
        raw = self.chitchat.reply([utterance])[0]
        styled = self.translator.transfer([raw], style)[0]
        judged = self.judge.style_of([styled])[0]
        if self.record:
            self.calls += [("chitchat", utterance), ("translator", raw, style), ("judge", styled)]
        return raw, styled, judged


class ModelCache:
    """Cached model outputs: ``scenes[scene_seed][draw] -> questions``; ``utterances[text] -> raw reply, styled and
    judged per style``."""

    def __init__(self, scenes: dict[int, list[list[str]]], utterances: dict[str, dict], meta: dict | None = None):
        self.scenes, self.utterances, self.meta = scenes, utterances, dict(meta or {})

    def questions(self, scene_seed: int, draw: int, image=None) -> list[str]:
        try:
            return self.scenes[int(scene_seed)][int(draw)]
        except (KeyError, IndexError):
            raise DataError(f"model cache: no questions for scene seed {scene_seed}, draw {draw} "
                            f"(the cache holds {len(self.scenes)} scenes; rebuild it for this env.scene_seed / n_scenes)") from None

    def chat(self, utterance: str, style: str) -> tuple[str, str, str]:
        e = self.utterances.get(utterance)
        if e is None:
            raise DataError(f"model cache: utterance {utterance!r} is not cached (rebuild the cache for this env.utterance_split)")
        return e["raw"], e["styled"][style], e["judged"][style]

    def stale_models(self) -> list[str]:
        """The model checkpoints (``meta["checkpoints"]``) whose weights differ from those the cache was made with
        (``meta["models"]``, their SHA-256), or that are gone; ``[]`` for a cache without that record."""
        from irobotics.checkpoint import read_meta, repo_path

        out = []
        for name, path in (self.meta.get("checkpoints") or {}).items():
            try:
                sha = read_meta(repo_path(path))["sha256"]["model.safetensors"]
            except Exception:  # noqa: BLE001 - a missing or unreadable checkpoint is reported as stale
                sha = None
            if sha != (self.meta.get("models") or {}).get(name):
                out.append(f"{name}={path}")
        return out

    def check_covers(self, scene_seeds: Sequence[int], draws: int, utterances: Sequence[str]) -> None:
        missing = [s for s in scene_seeds if int(s) not in self.scenes or len(self.scenes[int(s)]) < draws]
        if missing:
            raise DataError(f"model cache: scene seed {missing[0]} missing or with fewer than {draws} draws "
                            f"({len(missing)} scenes missing); rebuild it (irobotics.agents.social.build_cache)")
        lacking = [u for u in utterances if u not in self.utterances]
        if lacking:
            raise DataError(f"model cache: utterance {lacking[0]!r} missing ({len(lacking)} missing); rebuild it")

    # -- file -----------------------------------------------------------------------------------
    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        doc = {"format": CACHE_FORMAT, "version": CACHE_VERSION, "meta": self.meta,
               "scenes": {str(k): v for k, v in self.scenes.items()}, "utterances": self.utterances}
        tmp = path.with_suffix(path.suffix + ".tmp")
        tmp.write_text(json.dumps(doc, indent=None, separators=(",", ":")) + "\n")
        tmp.replace(path)
        return path

    @classmethod
    def load(cls, path: str | Path) -> "ModelCache":
        path = Path(path)
        if not path.is_file():
            raise DataError(f"model cache {path} not found: build it with python train.py experiment=social_robot_ddqn "
                            "(or pass models= for live inference, env.cache=null)")
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
        except (json.JSONDecodeError, UnicodeDecodeError) as exc:
            raise DataError(f"model cache {path} is not valid JSON: {exc}") from exc
        if not isinstance(doc, dict) or doc.get("format") != CACHE_FORMAT or doc.get("version") != CACHE_VERSION:
            raise DataError(f"model cache {path}: not a {CACHE_FORMAT} v{CACHE_VERSION} file")
        try:
            scenes = {int(k): [[str(q) for q in qs] for qs in v] for k, v in doc["scenes"].items()}
            utts = {str(u): {"raw": str(e["raw"]), "styled": {s: str(e["styled"][s]) for s in ("positive", "negative")},
                             "judged": {s: str(e["judged"][s]) for s in ("positive", "negative")}} for u, e in doc["utterances"].items()}
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise DataError(f"model cache {path}: malformed entry ({exc})") from exc
        return cls(scenes, utts, doc.get("meta"))
