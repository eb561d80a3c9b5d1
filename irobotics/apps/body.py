"""The robot the page talks to: its drives and mood (the homeostatic robot of Wu et al. 2019, Section III-B,
mood eq. (4)) and its camera (a generated scene of :mod:`irobotics.datasets.scenes`, seen through the VQG's
image encoder, Section III-D).

:class:`Body` keeps one robot's state (:class:`irobotics.envs.homeostatic.drives.RobotState`) and steps it with
the environment's own dynamics (:func:`~irobotics.envs.homeostatic.drives.step_robots`), under the parameters of
the published policy's environment, so the policy acts in the world it was trained in. A chat turn is the
action *chatting* with a person present; the person's emotion (from the sentiment of what they said) and
their encouragement (praise of the robot) are the observed beta_emotion and SEnc of eq. (4).

:class:`Camera` holds the current scene, renders it, describes it from what the VQG's perception (E_I's
attribute head, :func:`irobotics.agents.vqg.verify.perceived_graphs`) sees, never from the ground truth, and
asks the VQG's question about it.
"""

from __future__ import annotations

import base64
from dataclasses import dataclass

import cv2
import numpy as np

from irobotics.envs.homeostatic.config import ACTIONS, DRIVES, MOTIVATIONS, HomeostaticConfig
from irobotics.envs.homeostatic.drives import Params, RobotState, observation, reset_robots, step_robots
from irobotics.envs.homeostatic.env import make_config
from irobotics.envs.homeostatic.mood import mood_label, mood_value
from irobotics.rng import seed_to_key

CHATTING = ACTIONS.index("chatting")
ASKING = ACTIONS.index("asking_question")
FINDING = ACTIONS.index("finding_people")
DRIVE_NAMES = dict(zip(DRIVES, ("energy", "rest", "belonging", "esteem", "social interaction", "curiosity")))


class Body:
    """One homeostatic robot: drives, stimuli, the person's emotion, the mood of eq. (4)."""

    def __init__(self, config: HomeostaticConfig | dict | None = None, seed: int = 0):
        self.config = make_config(config)
        self.params = Params.from_config(self.config)
        self.state = RobotState.empty(1)
        self.state.key[:] = seed_to_key(int(seed))
        reset_robots(self.state, np.ones(1, bool), self.params)
        self.steps = 0
        self.last_action: int | None = None

    def observation(self, dim: int = 9) -> np.ndarray:
        """The homeostatic observation (9: motivations, stimuli); with ``dim=11`` that of ``SocialRobot-v0``, which adds
        the person's emotion ``(e + 1) / 2`` and the mood (1 positive)."""
        obs = observation(self.state, self.params)[0]
        if dim == 9:
            return obs
        if dim != 11:
            raise ValueError(f"dim: a policy observes 9 (Homeostatic-v0) or 11 (SocialRobot-v0) values, got {dim}")
        extra = np.array([(float(self.state.emotion[0]) + 1) / 2, float(self.mood == "positive")], np.float32)
        return np.concatenate([obs, extra])

    def step(self, action: int) -> None:
        if not (isinstance(action, (int, np.integer)) and 0 <= int(action) < len(ACTIONS)):
            raise ValueError(f"action must be an integer in 0..{len(ACTIONS) - 1} ({ACTIONS}), got {action!r}")
        step_robots(self.state, np.array([int(action)]), self.params)
        self.state.t[:] = 0  # a robot on the pad lives on: no episode truncation
        self.steps += 1
        self.last_action = int(action)

    def chat_turn(self, emotion: int, encouraged: bool) -> None:
        """One step of chatting with the person present; then the observed emotion and encouragement apply."""
        if emotion not in (-1, 0, 1):
            raise ValueError(f"emotion must be -1, 0 or +1, got {emotion!r}")
        self.state.human[:] = True
        self.step(CHATTING)
        self.state.human[:] = True
        self.state.emotion[:] = float(emotion)
        if encouraged:
            self.state.encourage_left[:] = self.config.encourage_steps

    def mood_value(self) -> float:
        st = self.state.stimuli(self.params)
        c = self.config
        return float(mood_value(self.state.drives, st[:, 2], self.state.emotion, c.mood_weights, c.mood_mu, c.mood_epsilon)[0])

    @property
    def mood(self) -> str:
        return mood_label(self.mood_value(), self.config.mood_eta)

    def snapshot(self) -> dict:
        st = self.state.stimuli(self.params)[0]
        obs = self.observation()
        return {
            "drives": {DRIVE_NAMES[d]: round(float(v), 4) for d, v in zip(DRIVES, self.state.drives[0])},
            "motivations": {m: round(float(v), 4) for m, v in zip(MOTIVATIONS, obs[:6])},
            "stimuli": {"overheated": bool(st[0]), "human_present": bool(st[1]), "encouraged": bool(st[2])},
            "emotion": int(self.state.emotion[0]),
            "mood": self.mood,
            "mood_value": round(self.mood_value(), 4),
            "mood_threshold": self.config.mood_eta,
            "steps": self.steps,
            "last_action": None if self.last_action is None else ACTIONS[self.last_action],
        }


def png_data_url(image: np.ndarray, scale: int = 4) -> str:
    """``data:image/png;base64,...`` of an RGB uint8 image, enlarged ``scale`` times (nearest neighbour)."""
    big = cv2.resize(image, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST) if scale != 1 else image
    ok, buf = cv2.imencode(".png", cv2.cvtColor(big, cv2.COLOR_RGB2BGR))
    if not ok:
        raise RuntimeError("PNG encoding of the camera frame failed")
    return "data:image/png;base64," + base64.b64encode(buf.tobytes()).decode()


_NUMBER_WORDS = ("no", "one", "two", "three", "four")


def describe_graph(graph) -> str:
    """A sentence of what a (perceived) scene graph holds, left to right."""
    from irobotics.datasets.scenes import SCENE_NAMES, plural

    parts = []
    for g in sorted(graph.groups, key=lambda g: g.slot):
        n = int(g.count)
        noun = g.category if n == 1 else plural(g.category)
        parts.append(f"{'a' if n == 1 else _NUMBER_WORDS[n] if n < len(_NUMBER_WORDS) else n} {g.colour} {noun}")
    place = SCENE_NAMES.get(graph.scene, graph.scene)
    if not parts:
        return f"I see a {place}, but nothing I can name."
    things = parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]
    return f"I see a {place} with {things}."


@dataclass
class Frame:
    image: np.ndarray  # (S, S, 3) uint8 RGB
    graph: object  # the ground-truth SceneGraph (for tests and reports; the robot describes what it perceives)
    index: int


class Camera:
    """The robot's camera: the current generated scene, its description and the VQG's question about it."""

    def __init__(self, vqg=None, seed: int = 0, size: int = 64):
        self.vqg, self.seed, self.size = vqg, int(seed), int(size)
        self.count, self.asked = -1, 0
        self.frame = self.look_elsewhere()

    def look_elsewhere(self) -> Frame:
        from irobotics.datasets.scenes import generate_graph, render

        self.count += 1
        rng = np.random.default_rng([self.seed, self.count])
        graph = generate_graph(rng, self.size)
        self.frame = Frame(render(graph, self.size), graph, self.count)
        return self.frame

    def perceived(self):
        """The scene graph the VQG's image encoder perceives in the current frame (None without a VQG head)."""
        if self.vqg is None or getattr(self.vqg, "head", None) is None:
            return None
        import torch

        from irobotics.agents.vqg.verify import perceived_graphs

        img = np.ascontiguousarray(self.frame.image)
        with torch.no_grad():
            fc1 = self.vqg.encoder.fc1_features(torch.from_numpy(img[None]))
            return perceived_graphs(self.vqg.head, fc1, getattr(self.vqg.cfg, "verify_threshold", 0.5))[0]

    def describe(self) -> str:
        g = self.perceived()
        return describe_graph(g) if g is not None else "I took a photo, but I have no perception model to describe it."

    def question(self, n: int = 20) -> str | None:
        """The VQG's question about the current frame: each ask of the same frame takes the next distinct question
        of ``n`` noise samples (so the robot does not repeat itself)."""
        if self.vqg is None:
            return None
        self.asked += 1
        qs = self.vqg.generate(self.frame.image, n=n, seed=self.seed * 100_003 + self.count * 1009 + self.asked)
        return qs[(self.asked - 1) % len(qs)] if qs else None

    def data_url(self) -> str:
        return png_data_url(self.frame.image)
