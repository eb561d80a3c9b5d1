"""``irobotics/SocialRobot-v0``: the social robot of Wu et al. 2019 (Section III, Figs. 1-2) as one system.

The homeostatic robot (drives, stimuli, motivations, reward eqs. (2)-(3), mood eq. (4); composed from
:mod:`irobotics.envs.homeostatic.drives`, unchanged) plus a scene in front of its camera and a simulated user:

* **asking question** (action 4): the VQG generates questions about the current scene image (noise seed drawn
  per ask, :mod:`~irobotics.envs.social.models`); the robot asks the first one it has not asked about this scene;
  the user answers from the scene graph (:func:`~irobotics.envs.social.user.answer`). Curiosity (NCur) is
  satisfied only when the question is relevant and answerable; after an irrelevant one the drive evolves as if
  the robot had not asked, and the user's feedback is -1 w.p. ``irrelevant_negative`` (never +1).
* **chatting** (action 5): the user says an utterance of the held-out dialogue pairs, the chit-chat model
  replies, the style-transfer model rewrites the reply in the style of the robot's mood (eq. 4; the positive
  style for a user in a negative emotion: :func:`~irobotics.envs.social.speech.intended_style`), and with a user
  present the feedback (eq. 3) and the user's emotion respond to the style that the sentiment judge reads in the
  styled reply. The emotion enters the mood (eq. 4), so the translator's quality enters the reward.
* every other action, and everything else, is ``Homeostatic-v0`` step for step.

Exactness: the homeostatic step runs first; the social layer then replaces only what the models change
(NCur after an irrelevant question, recomputed from the step's own random draws; the feedback of ask / chat
steps, from the step's own feedback draw; the user's emotion), and recomputes the motivations, reward and mood
with the homeostatic functions. With models that always ask relevant questions and a user whose chat feedback
ignores the style, the observation's first nine entries and the reward equal ``Homeostatic-v0``'s (tested).
The social draws (which noise seed, which utterance, the emotion response, the next scene) come from a second
counter-based stream of the same seed, so N robots in a batch are exactly N single robots.

Observation (float32, 11): the homeostatic nine (six motivations, stimuli SOver, SHum, SEnc), the user's
emotion ``(e + 1) / 2`` (0 negative, 0.5 neutral or nobody there, 1 positive) and the mood (1 positive, eq. 4).
``info``: the homeostatic entries, ``mood`` ("positive" / "negative") always, ``scene_seed``;
``question``, ``answer`` (``None`` when irrelevant), ``question_relevant`` on an ask step; ``utterance``,
``raw_reply``, ``reply``, ``reply_style`` (intended), ``judged_style`` on a chat step.
"""

from __future__ import annotations

import logging
from dataclasses import replace
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from irobotics.datasets.scenes import SceneGraph, generate_graph, render
from irobotics.envs.conventions import check_render_mode, check_seed, check_step, config_of, with_masks
from irobotics.envs.homeostatic.drives import (
    _FEEDBACK,
    _GROWTH,
    N_SLOTS,
    SOCIAL_DRIVES,
    Params,
    RobotState,
    motivations,
    observation,
    reset_robots,
    step_robots,
)
from irobotics.envs.homeostatic.env import render_drives, validate_actions
from irobotics.envs.homeostatic.metrics import is_secure
from irobotics.envs.homeostatic.mood import is_positive, mood_value
from irobotics.envs.homeostatic.reward import external_reward, internal_reward
from irobotics.envs.social.config import SocialRobotConfig
from irobotics.envs.social.models import ModelCache, SocialModels
from irobotics.envs.social.speech import intended_style
from irobotics.envs.social.user import answer
from irobotics.rng import mix64, seed_to_key, uniforms

log = logging.getLogger(__name__)
ASK, CHAT = 4, 5
CURIOSITY = 5  # NCur
OBS_DIM = 11
OBSERVATION_SPACE = spaces.Box(0.0, 1.0, shape=(OBS_DIM,), dtype=np.float32)
ACTION_SPACE = spaces.Discrete(7)
SCENE_STREAM = 0x5C3E  # scene graphs: default_rng([SCENE_STREAM, scene seed])
_SOCIAL_TAG = np.uint64(0xA5A5_5A5A_C3C3_3C3C)
_Q_DRAW, _U_DRAW, _EMO_DRAW, _SCENE_DRAW = range(4)
MAX_ASKED = 64  # questions remembered per scene visit


def make_config(config: SocialRobotConfig | dict | None = None, **overrides: Any) -> SocialRobotConfig:
    """A validated config from a dataclass, a mapping (e.g. a Hydra node) or keyword overrides."""
    return config_of(SocialRobotConfig, config, overrides, "social robot env")


def scene_graph(seed: int) -> SceneGraph:
    """The scene of a scene seed (the same graph in every mode and process)."""
    return generate_graph(np.random.default_rng([SCENE_STREAM, int(seed)]))


def utterance_pool(split: str) -> list[str]:
    """The user's utterances: the distinct prompts of a dialogue split."""
    from irobotics.datasets.dialogue import grouped, load_pairs

    return grouped(load_pairs()[split])[0]


class SocialCore:
    """N social robots stepped together (numpy + the models' outputs); the engine of every SocialRobot env."""

    def __init__(self, num_envs: int, config: SocialRobotConfig, models: SocialModels | None = None, cache: ModelCache | None = None,
                 utterances: list[str] | None = None):
        self.n = int(num_envs)
        self.config = config
        self.params = Params.from_config(config)
        self.state = RobotState.empty(self.n)
        self.scene_seeds = np.arange(config.n_scenes, dtype=np.int64) + config.scene_seed
        self._graphs: dict[int, SceneGraph] = {}
        self._images: dict[int, np.ndarray] = {}
        self.utterances = list(utterances) if utterances is not None else utterance_pool(config.utterance_split)
        if not self.utterances:
            raise ValueError("SocialRobot: the user has no utterances")
        if models is None:
            if cache is None:
                if config.cache is None:
                    raise ValueError("SocialRobot: env.cache is null, so pass models= (irobotics.agents.social.load_social_models)")
                from irobotics.checkpoint import repo_path

                cache = ModelCache.load(repo_path(config.cache))
            cache.check_covers(self.scene_seeds, config.question_draws, self.utterances)
            stale = cache.stale_models()
            if stale:
                log.warning("SocialRobot: the model cache was made with other weights than %s now hold; rebuild it "
                            "(irobotics.agents.social.build_cache) to use the current models", ", ".join(stale))
        self.models, self.cache = models, cache
        self.oracle = models if models is not None else cache
        self.scene = np.zeros(self.n, np.int64)  # index into scene_seeds
        self.asked = np.zeros((self.n, MAX_ASKED), dtype=object)
        self.n_asked = np.zeros(self.n, np.int64)
        self.set_seeds(np.arange(self.n) + int(np.random.SeedSequence().entropy % (1 << 62)))

    # -- seeding and scenes -----------------------------------------------------------------------
    def set_seeds(self, seeds: np.ndarray) -> None:
        self.state.key[:] = seed_to_key(np.asarray(seeds))
        self.state.counter[:] = 0

    @property
    def social_key(self) -> np.ndarray:
        return mix64(self.state.key ^ _SOCIAL_TAG)

    def graph(self, scene_seed: int) -> SceneGraph:
        g = self._graphs.get(int(scene_seed))
        if g is None:
            g = self._graphs[int(scene_seed)] = scene_graph(scene_seed)
        return g

    def image(self, scene_seed: int) -> np.ndarray:
        im = self._images.get(int(scene_seed))
        if im is None:
            im = self._images[int(scene_seed)] = render(self.graph(scene_seed))
        return im

    def _new_scene(self, mask: np.ndarray, u: np.ndarray) -> None:
        self.scene[mask] = np.minimum((u[mask] * self.config.n_scenes).astype(np.int64), self.config.n_scenes - 1)
        self.n_asked[mask] = 0
        self.asked[mask] = None

    # -- episode ----------------------------------------------------------------------------------
    def reset(self, mask: np.ndarray) -> None:
        us = uniforms(self.social_key[mask], self.state.counter[mask], 4)
        reset_robots(self.state, mask, self.params)
        full = np.zeros(self.n, np.float32)
        full[mask] = us[_SCENE_DRAW]
        self._new_scene(mask, full)

    def observation(self) -> np.ndarray:
        base = observation(self.state, self.params)
        v = self.mood_value()
        extra = np.stack([(self.state.emotion + 1.0) / 2.0, is_positive(v, self.config.mood_eta).astype(np.float32)], -1)
        return np.concatenate([base, extra.astype(np.float32)], -1)

    def mood_value(self) -> np.ndarray:
        p, st = self.params, self.state.stimuli(self.params)
        return mood_value(self.state.drives, st[:, 2], self.state.emotion, p.mood_weights, p.cfg.mood_mu, p.cfg.mood_epsilon)

    def step(self, action: np.ndarray, want_text: bool = True) -> tuple[dict[str, np.ndarray], list[dict]]:
        """One step of every robot; returns the arrays and, per robot, the text exchanged (``[]`` unless ``want_text``)."""
        cfg, p, s = self.config, self.params, self.state
        counter = s.counter.copy()
        us = uniforms(self.social_key, counter, 4)
        m_prev = motivations(s.drives, s.stimuli(p), p)
        d_prev = s.drives.copy()
        v_prev = self.mood_value()
        emotion_prev = s.emotion.copy()

        out = step_robots(s, action, p)
        u = uniforms(s.key, counter, N_SLOTS)  # the draws the homeostatic step used
        human = s.human
        r_ext = out["reward_external"].copy()
        texts: list[dict] = [{} for _ in range(self.n)]
        changed = False

        for i in np.flatnonzero(action == ASK):
            seed = int(self.scene_seeds[self.scene[i]])
            draw = min(int(us[_Q_DRAW, i] * cfg.question_draws), cfg.question_draws - 1)
            qs = self.oracle.questions(seed, draw, self.image(seed) if self.models is not None else None)
            asked = set(self.asked[i, :self.n_asked[i]])
            q = next((x for x in qs if x not in asked), qs[0] if qs else "")
            if q not in asked and self.n_asked[i] < MAX_ASKED:
                self.asked[i, self.n_asked[i]] = q
                self.n_asked[i] += 1
            ans = answer(q, self.graph(seed))
            if ans is None:  # curiosity unsatisfied: NCur as if the robot had not asked
                g = p.growth[CURIOSITY] * (np.float32(1.0) + np.float32(cfg.growth_noise) * (np.float32(2.0) * u[_GROWTH][CURIOSITY, i] - np.float32(1.0)))
                if SOCIAL_DRIVES[CURIOSITY] and s.encourage_left[i] > 0:
                    g = g * np.float32(cfg.encourage_growth_factor)
                s.drives[i, CURIOSITY] = np.clip(d_prev[i, CURIOSITY] + g, np.float32(0.0), np.float32(1.0))
                r_ext[i] = external_reward(u[_FEEDBACK, i], 0.0, cfg.irrelevant_negative, human[i])
                changed = True
            texts[i] = {"question": q, "answer": ans, "question_relevant": ans is not None, "scene_seed": seed, "draw": draw}

        for i in np.flatnonzero(action == CHAT):
            k = min(int(us[_U_DRAW, i] * len(self.utterances)), len(self.utterances) - 1)
            utt = self.utterances[k]
            style = intended_style(float(v_prev[i]), float(emotion_prev[i]), cfg.mood_eta, cfg.cheer_up)
            raw, styled, judged = self.oracle.chat(utt, style)
            if human[i]:
                pos = judged == "positive"
                pp = cfg.chat_positive_if_positive if pos else cfg.chat_positive_if_negative
                pn = cfg.chat_negative_if_positive if pos else cfg.chat_negative_if_negative
                r_ext[i] = external_reward(u[_FEEDBACK, i], pp, pn, True)
                e = s.emotion[i]
                if pos and e < 0 and us[_EMO_DRAW, i] < cfg.cheer_up_prob:
                    s.emotion[i] = 0.0
                elif not pos and us[_EMO_DRAW, i] < cfg.hurt_prob:
                    s.emotion[i] = max(e - 1.0, -1.0)
                changed = True
            texts[i] = {"utterance": utt, "raw_reply": raw, "reply": styled, "reply_style": style, "judged_style": judged}

        if changed:  # recompute with the homeostatic functions what the social layer changed
            st = s.stimuli(p)
            m = motivations(s.drives, st, p)
            target = p.target[action]
            r_int = internal_reward(m_prev, m, target, p.lower, p.upper, cfg.kappa, cfg.lam, cfg.nu)
            out["obs"] = np.concatenate([m, st], axis=-1).astype(np.float32)
            out["reward_internal"], out["reward_external"] = r_int, r_ext
            out["reward"] = r_int + r_ext
            out["mood_value"] = mood_value(s.drives, st[:, 2], s.emotion, p.mood_weights, cfg.mood_mu, cfg.mood_epsilon)
            out["secure"] = is_secure(s.drives)
        out["obs"] = np.concatenate([out["obs"], np.stack([(s.emotion + 1.0) / 2.0, is_positive(out["mood_value"], cfg.mood_eta)], -1)
                                     .astype(np.float32)], -1)
        out["scene_seed"] = self.scene_seeds[self.scene].copy()
        new_scene = (s.t % cfg.scene_steps == 0) & ~out["truncated"]
        if new_scene.any():
            self._new_scene(new_scene, us[_SCENE_DRAW])
        out["stimuli"] = s.stimuli(p)
        return out, (texts if want_text else [])

    def info(self, out: dict | None) -> dict[str, np.ndarray]:
        s, p = self.state, self.params
        v = out["mood_value"] if out is not None else self.mood_value()
        pos = is_positive(v, self.config.mood_eta)
        info = {"drives": s.drives.copy(), "stimuli": s.stimuli(p) if out is None else out["stimuli"], "temperature": s.temperature.copy(),
                "mood_value": v, "mood_positive": pos, "mood": np.where(pos, "positive", "negative").astype(object),
                "secure": is_secure(s.drives) if out is None else out["secure"], "emotion": s.emotion.copy(),
                "scene_seed": self.scene_seeds[self.scene].copy() if out is None else out["scene_seed"]}
        if out is not None:
            info["reward_internal"], info["reward_external"] = out["reward_internal"], out["reward_external"]
        return info


TEXT_KEYS = ("question", "answer", "question_relevant", "utterance", "raw_reply", "reply", "reply_style", "judged_style")


class SocialRobotEnv(gym.Env):
    """One social robot. ``models``: live :class:`SocialModels`; else the cache of ``config.cache`` (or ``cache=``)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, config: SocialRobotConfig | dict | None = None, models: SocialModels | None = None, cache: ModelCache | None = None,
                 utterances: list[str] | None = None, render_mode: str | None = None, **overrides: Any):
        self.render_mode = check_render_mode(render_mode, "SocialRobot-v0")
        self.config = make_config(config, **overrides)
        self.core = SocialCore(1, self.config, models, cache, utterances)
        self.observation_space, self.action_space = OBSERVATION_SPACE, ACTION_SPACE
        self._done: bool | None = None  # None: not reset yet

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            seed = check_seed(seed, "SocialRobot-v0")
        super().reset(seed=seed)
        if seed is not None:
            self.core.set_seeds(np.array([int(seed)]))
        self.core.reset(np.ones(1, bool))
        self._done = False
        return self.core.observation()[0], {k: v[0] for k, v in self.core.info(None).items()}

    def step(self, action):
        check_step(self._done, "SocialRobot-v0")
        a = validate_actions(action, 1)
        out, texts = self.core.step(a)
        info = {k: v[0] for k, v in self.core.info(out).items()}
        info.update(texts[0])
        truncated = bool(out["truncated"][0])
        self._done = truncated
        return out["obs"][0], float(out["reward"][0]), False, truncated, info

    def render(self):
        """With ``render_mode="rgb_array"``: the scene in front of the camera (scaled to the bars' height) beside the
        drive and mood bars of ``Homeostatic-v0``, one uint8 RGB picture; else ``None``."""
        if self.render_mode != "rgb_array":
            return None
        bars = render_drives(self.core.state.drives[0], float(self.core.mood_value()[0]))
        scene = self.core.image(int(self.core.scene_seeds[self.core.scene[0]]))
        k = max(1, bars.shape[0] // scene.shape[0])
        scene = np.kron(scene, np.ones((k, k, 1), dtype=scene.dtype))  # nearest-neighbour upscaling
        pad = np.full((bars.shape[0] - scene.shape[0], scene.shape[1], 3), 255, dtype=np.uint8)
        return np.concatenate([np.concatenate([scene.astype(np.uint8), pad]), bars], axis=1)


class SocialRobotVectorEnv(VectorEnv):
    """N social robots stepped together, auto-resetting in the same step (like ``HomeostaticVectorEnv``); the text
    of each robot is in ``info[key]`` (object arrays) with the mask ``info["_" + key]``."""

    metadata = {"render_modes": ["rgb_array"], "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_envs: int = 1, config: SocialRobotConfig | dict | None = None, models: SocialModels | None = None,
                 cache: ModelCache | None = None, utterances: list[str] | None = None, text: bool = True, render_mode: str | None = None,
                 max_episode_steps: int | None = None, **overrides: Any):
        if int(num_envs) < 1:
            raise ValueError(f"num_envs must be >= 1, got {num_envs}")
        self.num_envs = int(num_envs)
        self.render_mode = check_render_mode(render_mode, "SocialRobot-v0 (vector)")
        self.config = make_config(config, **overrides)
        if max_episode_steps is not None:  # the registration's TimeLimit (gymnasium.make_vec passes it): the shorter wins
            self.config = replace(self.config, episode_steps=min(self.config.episode_steps, int(max_episode_steps)))
        self.core = SocialCore(self.num_envs, self.config, models, cache, utterances)
        self.text = text
        self.single_observation_space, self.single_action_space = OBSERVATION_SPACE, ACTION_SPACE
        self.observation_space = batch_space(OBSERVATION_SPACE, self.num_envs)
        self.action_space = batch_space(ACTION_SPACE, self.num_envs)

    def reset(self, *, seed: int | list[int] | None = None, options: dict | None = None):
        if seed is not None:
            seed = check_seed(seed, "SocialRobot-v0", self.num_envs)
            seeds = np.arange(self.num_envs) + int(seed) if np.isscalar(seed) else np.asarray(seed)
            if seeds.shape != (self.num_envs,):
                raise ValueError(f"SocialRobot-v0: seed must be an int or {self.num_envs} ints, got {seed!r}")
            self.core.set_seeds(seeds)
        self.core.reset(np.ones(self.num_envs, bool))
        return self.core.observation(), with_masks(self.core.info(None), self.num_envs)

    def step(self, actions):
        a = validate_actions(actions, self.num_envs)
        out, texts = self.core.step(a, want_text=self.text)
        info = self.core.info(out)
        for key in TEXT_KEYS if self.text else ():
            vals = np.empty(self.num_envs, dtype=object)
            mask = np.zeros(self.num_envs, bool)
            for i, t in enumerate(texts):
                if key in t:
                    vals[i], mask[i] = t[key], True
            if mask.any():
                info[key], info["_" + key] = vals, mask
        obs, truncated = out["obs"], out["truncated"]
        if truncated.any():
            info["final_obs"], info["_final_obs"] = obs.copy(), truncated.copy()
            self.core.reset(truncated)
            obs = np.where(truncated[:, None], self.core.observation(), obs)
        return obs, out["reward"], np.zeros(self.num_envs, bool), truncated, with_masks(info, self.num_envs)

    def render(self):
        """The scenes in front of the N cameras, ``(N, 64, 64, 3)``, with ``render_mode="rgb_array"``, else ``None``."""
        if self.render_mode != "rgb_array":
            return None
        return np.stack([self.core.image(int(self.core.scene_seeds[i])) for i in self.core.scene])
