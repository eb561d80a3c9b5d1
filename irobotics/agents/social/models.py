"""The frozen models of ``irobotics/SocialRobot-v0`` (Wu et al. 2019, Section III): the VQG (III-D), the
seq2seq chit-chat (III-C), the style-transfer translator (III-C) and the sentiment judge that reads the style of
the robot's replies, each loaded with ``irobotics.load_checkpoint``; and :func:`build_cache`, which runs them
once over a scene pool and an utterance pool and stores their outputs for the environment's fast mode."""

from __future__ import annotations

import logging
from typing import Sequence

import torch
from tqdm.auto import tqdm

from irobotics.agents.loading import load_checkpoint
from irobotics.checkpoint import read_meta, repo_path
from irobotics.envs.social.config import SocialRobotConfig
from irobotics.envs.social.env import scene_graph
from irobotics.envs.social.models import ModelCache, SocialModels, draw_seed
from irobotics.envs.social.speech import STYLES

log = logging.getLogger(__name__)


def load_social_models(cfg: SocialRobotConfig, record: bool = False) -> SocialModels:
    """The four frozen models named by the env config (``env.vqg_checkpoint`` ...), in eval mode."""
    models = SocialModels(load_checkpoint(repo_path(cfg.vqg_checkpoint)), load_checkpoint(repo_path(cfg.chitchat_checkpoint)),
                          load_checkpoint(repo_path(cfg.translator_checkpoint)), load_checkpoint(repo_path(cfg.judge_checkpoint)),
                          vqg_samples=cfg.vqg_samples, question_draws=cfg.question_draws, record=record)
    return models


def model_fingerprints(cfg: SocialRobotConfig) -> dict[str, str]:
    """The weights' SHA-256 of each model checkpoint (stored in the cache's meta; a resumed training refuses a cache
    whose models have changed since)."""
    out = {}
    for name in ("vqg_checkpoint", "chitchat_checkpoint", "translator_checkpoint", "judge_checkpoint"):
        meta = read_meta(repo_path(getattr(cfg, name)))
        out[name] = meta["sha256"]["model.safetensors"]
    return out


@torch.no_grad()
def build_cache(models: SocialModels, cfg: SocialRobotConfig, scene_seeds: Sequence[int], utterances: Sequence[str],
                progress: bool = True) -> ModelCache:
    """The models' outputs for every (scene, draw) and every (utterance, style) -- what live steps would return."""
    from irobotics.datasets.scenes import render

    scenes = {}
    vqg = models.vqg
    for s in tqdm(list(scene_seeds), desc="cache: VQG", disable=not progress, mininterval=5):
        image = render(scene_graph(int(s)))
        scenes[int(s)] = [list(vqg.generate(image, n=cfg.vqg_samples, seed=draw_seed(int(s), j, cfg.question_draws)))
                          for j in range(cfg.question_draws)]
    utterances = list(dict.fromkeys(utterances))
    raws = models.chitchat.reply(utterances)
    styled = {st: models.translator.transfer(raws, st) for st in STYLES}
    judged = {st: models.judge.style_of(styled[st]) for st in STYLES}
    utts = {u: {"raw": raws[i], "styled": {st: styled[st][i] for st in STYLES}, "judged": {st: judged[st][i] for st in STYLES}}
            for i, u in enumerate(utterances)}
    meta = {"vqg_samples": cfg.vqg_samples, "question_draws": cfg.question_draws, "models": model_fingerprints(cfg),
            "checkpoints": {k: getattr(cfg, k) for k in ("vqg_checkpoint", "chitchat_checkpoint", "translator_checkpoint", "judge_checkpoint")}}
    log.info("cached %d scenes x %d draws and %d utterances", len(scenes), cfg.question_draws, len(utts))
    return ModelCache(scenes, utts, meta)
