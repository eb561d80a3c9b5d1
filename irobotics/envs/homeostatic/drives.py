"""Drive, stimulus and motivation dynamics of the homeostatic robot (batched over robots, numpy).

The paper (Wu et al. 2019, Sec. III-B, Tables I-II) defines six drives d in [0, 1] (larger = more
needy), three binary stimuli (eq. 1) and six motivations, one per drive, "a linear combination of
drives and stimuli" (Table II). It gives no dynamics; this module's design, per step:

| quantity | dynamics (default values in ``HomeostaticConfig``) |
|---|---|
| drive growth | d_i += growth_i * U(1 - growth_noise, 1 + growth_noise) |
| overheat | temperature += heat[a] - cooling (- rest_cooling when resting); SOver = temperature > 0.7; while overheated NSaR grows by a further ``overheat_growth`` |
| energy | every action adds ``energy_cost[a]`` to NEner (motion costs most) |
| satisfaction | the action's drive falls by ``satisfy_i``, at ``setup_efficacy`` of that on the first step of a new activity (docking, approaching); singing, asking and chatting with nobody present work at ``no_human_factor`` of that; finding people satisfies NBel only when someone is (then) present |
| SHum | a Markov chain: arrives w.p. ``human_arrive``, leaves w.p. ``human_leave``; finding people brings someone w.p. ``find_success`` |
| SEnc | an interactive action (singing, asking, chatting) with a human present earns encouragement w.p. ``encourage_prob``; it lasts ``encourage_steps`` steps, during which the social drives (NBel, NEst, NSA, NCur) grow at ``encourage_growth_factor`` of their rate |
| emotion | a present human's emotion in {-1, 0, 1} changes w.p. ``emotion_change``; 0 when nobody is there |
| motivation | m = clip(d + W st, 0, 1), W = ``stimulus_weights`` (6 x 3, Table II's pattern) |

Random draws come from :mod:`irobotics.rng` (one key per robot), so a batch of N robots is exactly N
single robots. State and arithmetic are float32 (observations are float32 anyway; half the memory
traffic of float64); rewards are float64.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from irobotics.envs.homeostatic.config import ACTION_TARGET, HomeostaticConfig
from irobotics.envs.homeostatic.metrics import is_secure
from irobotics.envs.homeostatic.mood import mood_value
from irobotics.envs.homeostatic.reward import external_reward, internal_reward
from irobotics.rng import uniforms

RESTING, FINDING = 1, 2
INTERACTIVE = np.array([False, False, False, True, True, True, False])  # singing, asking, chatting
FEEDBACK = np.array([False, False, True, True, True, True, False])  # actions a user reacts to
SOCIAL_DRIVES = np.array([False, False, True, True, True, True])
# slots of the per-step uniform draws
_GROWTH = slice(0, 6)
_ARRIVE, _LEAVE, _FIND, _ENCOURAGE, _FEEDBACK, _EMO_CHANGE, _EMO_VALUE = range(6, 13)
N_SLOTS = 13


@dataclass
class Params:
    """``HomeostaticConfig`` as numpy arrays, built once per environment."""

    growth: np.ndarray
    satisfy: np.ndarray
    energy_cost: np.ndarray
    heat: np.ndarray
    weights: np.ndarray  # (3, 6): st @ weights adds to the motivations
    lower: np.ndarray
    upper: np.ndarray
    user_positive: np.ndarray
    user_negative: np.ndarray
    mood_weights: np.ndarray
    target: np.ndarray
    cfg: HomeostaticConfig
    offsets: np.ndarray = None  # (8, 6): W st for every binary stimulus vector, indexed 4*SOver + 2*SHum + SEnc

    def __post_init__(self) -> None:
        codes = np.array([[(c >> 2) & 1, (c >> 1) & 1, c & 1] for c in range(8)], dtype=np.float32)
        self.offsets = codes[:, 0:1] * self.weights[0] + codes[:, 1:2] * self.weights[1] + codes[:, 2:3] * self.weights[2]

    @classmethod
    def from_config(cls, cfg: HomeostaticConfig) -> "Params":
        f = lambda v: np.asarray(v, dtype=np.float32)  # noqa: E731
        return cls(f(cfg.growth), f(cfg.satisfy), f(cfg.energy_cost), f(cfg.heat), f(cfg.stimulus_weights).T,
                   f(cfg.desired_lower), f(cfg.desired_upper), f(cfg.user_positive), f(cfg.user_negative),
                   f(cfg.mood_weights), np.asarray(ACTION_TARGET), cfg)


@dataclass
class RobotState:
    """State of N robots. ``key``/``counter`` drive the counter-based RNG."""

    drives: np.ndarray  # (N, 6)
    temperature: np.ndarray  # (N,)
    human: np.ndarray  # (N,) bool
    encourage_left: np.ndarray  # (N,) int
    emotion: np.ndarray  # (N,) in {-1, 0, 1}
    prev_action: np.ndarray  # (N,) last action, -1 at the start of an episode
    t: np.ndarray  # (N,) steps into the episode
    key: np.ndarray  # (N,) uint64
    counter: np.ndarray  # (N,) uint64

    @classmethod
    def empty(cls, n: int) -> "RobotState":
        f32 = np.float32
        return cls(np.zeros((n, 6), f32), np.zeros(n, f32), np.zeros(n, bool), np.zeros(n, np.int64), np.zeros(n, f32),
                   np.full(n, -1, np.int64), np.zeros(n, np.int64), np.zeros(n, np.uint64), np.zeros(n, np.uint64))

    def stimuli(self, p: Params) -> np.ndarray:
        """(N, 3) binary stimuli SOver, SHum, SEnc (eq. 1)."""
        return np.stack([self.temperature > p.cfg.overheat_threshold, self.human, self.encourage_left > 0], axis=-1).astype(np.float32)


def motivations(drives: np.ndarray, stimuli: np.ndarray, p: Params) -> np.ndarray:
    """Table II: m = clip(d + W st, 0, 1) for ``(N, 6)`` drives and ``(N, 3)`` binary stimuli."""
    # W st takes only 8 values (binary stimuli): look them up, which is fast and, unlike a BLAS
    # product, bit-identical whatever the batch size (batched == single).
    code = (stimuli[:, 0] * 4 + stimuli[:, 1] * 2 + stimuli[:, 2]).astype(np.intp)
    return np.clip(drives + p.offsets[code], np.float32(0.0), np.float32(1.0))


def observation(state: RobotState, p: Params) -> np.ndarray:
    """(N, 9) float32: six motivation intensities, then the three stimuli."""
    st = state.stimuli(p)
    return np.concatenate([motivations(state.drives, st, p), st], axis=-1).astype(np.float32)


def reset_robots(state: RobotState, mask: np.ndarray, p: Params) -> None:
    """Start a new episode for the robots in ``mask`` (in place): random drives, temperature and presence."""
    if not mask.any():
        return
    u = uniforms(state.key[mask], state.counter[mask], 8)
    state.counter[mask] += np.uint64(1)
    state.drives[mask] = u[:6].T * np.float32(p.cfg.init_drive_max)
    state.temperature[mask] = u[6] * np.float32(0.5)
    state.human[mask] = u[7] < 0.5
    state.encourage_left[mask] = 0
    state.emotion[mask] = 0.0
    state.prev_action[mask] = -1
    state.t[mask] = 0


def step_robots(state: RobotState, action: np.ndarray, p: Params) -> dict[str, np.ndarray]:
    """Advance every robot one step under ``action`` (N,) in place; return reward parts and signals."""
    cfg = p.cfg
    n = action.shape[0]
    rows = np.arange(n)
    u = uniforms(state.key, state.counter, N_SLOTS)
    state.counter += np.uint64(1)
    m_prev = motivations(state.drives, state.stimuli(p), p)

    # exogenous human presence, then the effect of finding people
    human = np.where(state.human, u[_LEAVE] >= cfg.human_leave, u[_ARRIVE] < cfg.human_arrive)
    human |= (action == FINDING) & (u[_FIND] < cfg.find_success)

    # satisfaction of the targeted drive
    target = p.target[action]
    one, zero = np.float32(1.0), np.float32(0.0)
    efficacy = np.where(action == state.prev_action, one, np.float32(cfg.setup_efficacy))
    efficacy = np.where(INTERACTIVE[action] & ~human, efficacy * np.float32(cfg.no_human_factor), efficacy)
    efficacy = np.where((action == FINDING) & ~human, zero, efficacy)
    efficacy = np.where(target >= 0, efficacy, zero)
    idx = np.where(target >= 0, target, 0)
    drives = state.drives
    drives[rows, idx] -= p.satisfy[idx] * efficacy
    drives[:, 0] += p.energy_cost[action]

    # temperature and overheating
    temp = state.temperature + p.heat[action] - np.float32(cfg.cooling) - np.where(action == RESTING, np.float32(cfg.rest_cooling), zero)
    state.temperature = np.clip(temp, zero, one)
    overheated = state.temperature > cfg.overheat_threshold

    # encouragement and user feedback
    encouraged_now = INTERACTIVE[action] & human & (u[_ENCOURAGE] < cfg.encourage_prob)
    state.encourage_left = np.where(encouraged_now, cfg.encourage_steps, np.maximum(state.encourage_left - 1, 0))
    r_ext = external_reward(u[_FEEDBACK], p.user_positive[action], p.user_negative[action], human & FEEDBACK[action])

    # growth of every drive
    growth = p.growth * (one + np.float32(cfg.growth_noise) * (np.float32(2.0) * u[_GROWTH].T - one))
    growth = np.where(SOCIAL_DRIVES & (state.encourage_left > 0)[:, None], growth * np.float32(cfg.encourage_growth_factor), growth)
    growth[:, 1] += np.where(overheated, np.float32(cfg.overheat_growth), zero)
    np.clip(drives + growth, zero, one, out=drives)

    # the present human's emotion
    new_emotion = np.floor(u[_EMO_VALUE] * np.float32(3.0)) - one
    emotion = np.where(u[_EMO_CHANGE] < cfg.emotion_change, new_emotion, state.emotion)
    state.emotion = np.where(human, emotion, zero)
    state.human = human
    state.prev_action = action.astype(np.int64)
    state.t += 1

    st = state.stimuli(p)
    m = motivations(drives, st, p)
    r_int = internal_reward(m_prev, m, target, p.lower, p.upper, cfg.kappa, cfg.lam, cfg.nu)
    v = mood_value(drives, st[:, 2], state.emotion, p.mood_weights, cfg.mood_mu, cfg.mood_epsilon)
    return {
        "obs": np.concatenate([m, st], axis=-1).astype(np.float32),
        "stimuli": st,
        "reward": r_int + r_ext,
        "reward_internal": r_int,
        "reward_external": r_ext,
        "mood_value": v,
        "secure": is_secure(drives),
        "truncated": state.t >= cfg.episode_steps,
    }
