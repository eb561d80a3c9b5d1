"""Talking to the robot: the dialogue manager of Wu et al. (2019), Section III-C and Fig. 2, as a Python API.

    from irobotics.apps.robot import Robot
    robot = Robot.create(seed=0)                 # loads the published models once
    turn = robot.say("hello there", mode="chitchat")
    turn.reply, turn.style, turn.mood, turn.drives
    robot.say("what time is it?", mode="qa").reply

The person chooses the kind of dialogue (``mode``, the touch-pad buttons of the paper): ``"chitchat"`` passes
the text to the chit-chat model, whose answer the style-transfer model rewrites in the style of the robot's mood
(eq. 4; a person in a negative emotion is cheered up with the positive style, the paper's rule, as in
:func:`irobotics.envs.social.speech.intended_style`) and :func:`pretty` writes as a person would;
``"qa"`` passes it through category detection and keyword extraction to the QA functions
(:mod:`irobotics.apps.qa`). Each turn is also a step of the robot's life (:class:`irobotics.apps.body.Body`):
chatting with a person present, whose emotion (the sentiment of what they said, by the style judge) and
encouragement (praise of the robot, :data:`PRAISE`) move the mood. With the policy on, the published
Dueling DQN (the social robot's, ``checkpoints/social_robot_ddqn``, trained in ``SocialRobot-v0``; the
``Homeostatic-v0`` one, ``checkpoints/homeostatic_ddqn``, works too) acts ``steps_per_turn`` times between
turns (and, in the web app, once every ``tick_seconds``); when it chooses *asking question*, the robot asks the VQG's question about its current camera frame.

The models are shared by every session (:class:`Models`); a :class:`Robot` is one person's conversation.
Any model can be replaced by an object with the same method (tests inject stubs): ``chitchat.reply(list[str])
-> list[str]``, ``styler(list[str], style) -> list[str]``, ``sentiment(list[str]) -> probabilities of
positive``, ``policy.act(obs) -> int``, ``classifier.classify(text) -> (category, p)``.
"""

from __future__ import annotations

import copy
import datetime as dt
import logging
import re
import threading
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field, fields
from typing import Any, Callable, Iterator, Mapping, Sequence

import numpy as np

from irobotics.apps.body import ASKING, FINDING, Body, Camera
from irobotics.apps.knowledge import DEFAULT_DIR, KnowledgeBase
from irobotics.apps.qa import FUNCTIONS, QABot, QAContext
from irobotics.checkpoint import repo_path
from irobotics.dialogue.text import pretty  # noqa: F401  (the robot's replies as a person writes them)
from irobotics.envs.homeostatic.config import ACTIONS, HomeostaticConfig
from irobotics.envs.social.speech import intended_style
from irobotics.errors import ConfigError

log = logging.getLogger(__name__)

MODES = ("chitchat", "qa")
MAX_TEXT_CHARS = 1000
PRAISE = re.compile(
    r"\b(good (robot|job|boy|girl|work)|well done|great (job|work)|nice (job|work|robot)|bravo|thank(s| you)|"
    r"you('re| are) (so |very |really |such )?(a |an )?(great|awesome|smart|clever|nice|amazing|cute|wonderful|the best|good)|"
    r"i (like|love) (you|talking to you|chatting with you)|love you|proud of you)\b", re.I)


REQUEST = re.compile(r"^(what|what's|whats|when|where|how|is|are|will|does|do|can you|could you|would you|show|take|tell me|give me|find|"
                     r"search|look up|play|snap|shoot|get me|any)\b", re.I)


def check_text(text: Any, limit: int = MAX_TEXT_CHARS) -> str:
    """The person's utterance, stripped; a :class:`ConfigError` naming ``text`` when empty, too long or not text."""
    if not isinstance(text, str):
        raise ConfigError(f"text: expected a string, got {type(text).__name__}")
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as exc:  # a lone surrogate ("\ud800" in JSON) is no character: nothing could say it
        raise ConfigError(f"text: character {exc.start + 1} is a lone surrogate U+{ord(text[exc.start]):04X}, "
                          "not text; send Unicode characters") from None
    text = text.replace("\x00", "").strip()
    if not text:
        raise ConfigError("text: empty; say something")
    if len(text) > limit:
        raise ConfigError(f"text: {len(text)} characters is over the limit of {limit}")
    return text


def check_mode(mode: Any) -> str:
    if not isinstance(mode, str) or mode.strip().lower() not in MODES:
        raise ConfigError(f"mode: unknown mode {mode!r}; expected one of {list(MODES)}")
    return mode.strip().lower()


@dataclass
class RobotConfig:
    """Which models the robot uses (paths are repository-relative) and how it behaves."""

    ranker: str | None = "checkpoints/chitchat_ranker"  # the served chit-chat (irobotics.dialogue.system.Talk) with emotion
    emotion: str | None = "checkpoints/person_emotion"  # the person's emotion reader (eq. 4's beta); both needed for Talk
    chitchat: str | None = "checkpoints/chitchat"  # without the two above: the paper's seq2seq; None or missing: retrieval
    style_transfer: str | None = "checkpoints/style_transfer"
    policy: str | None = "checkpoints/social_robot_ddqn"  # or checkpoints/homeostatic_ddqn (9 inputs)
    vqg: str | None = "checkpoints/vqg"
    intent: str | None = "checkpoints/dialogue_intent"
    knowledge_base: str = DEFAULT_DIR
    # QA function -> "package.module:Class", or its options: {"url": ..., "timeout": ...} ({"class": ..., **options})
    providers: dict[str, Any] = field(default_factory=dict)
    policy_on: bool = False  # the page's toggle starts off: the robot keeps still between turns
    steps_per_turn: int = 3
    tick_seconds: float = 2.0
    emotion_margin: float = 0.2  # |P(positive) - 0.5| above this counts as a positive / negative emotion
    cheer_up: bool = True  # a person in a negative emotion gets the positive style whatever the mood (the paper's rule)

    def __post_init__(self) -> None:
        from irobotics.errors import check

        check(self.steps_per_turn >= 0, "robot.steps_per_turn", f"must be >= 0, got {self.steps_per_turn}")
        check(self.tick_seconds > 0, "robot.tick_seconds", f"must be > 0, got {self.tick_seconds}")
        check(0 <= self.emotion_margin < 0.5, "robot.emotion_margin", f"must be in [0, 0.5), got {self.emotion_margin}")
        for k, v in self.providers.items():
            check(k in FUNCTIONS, f"robot.providers.{k}", f"unknown QA function; known: {list(FUNCTIONS)}")
            check(isinstance(v, (str, Mapping)) or hasattr(v, "answer"), f"robot.providers.{k}",
                  f"expected 'package.module:Class' or a mapping of options, got {type(v).__name__}")


def _load(path: str | None):
    if not path:
        return None
    p = repo_path(path)
    if not (p / "meta.json").exists():
        return None
    from irobotics import load_checkpoint

    return load_checkpoint(p)


class TranslatorStyler:
    """``styler(sentences, style)``: the style-transfer model rewriting sentences into ``"positive"`` / ``"negative"``."""

    def __init__(self, translator):
        self.translator = translator

    def __call__(self, sentences: Sequence[str], style: str) -> list[str]:
        from irobotics.agents.style_transfer.mood import style_for_mood

        return self.translator.transfer(list(sentences), style_for_mood(style))


@dataclass
class Models:
    """The models every session shares, and a lock that serialises their use."""

    chitchat: Any
    styler: Callable[[Sequence[str], str], list[str]] | None
    sentiment: Callable[[Sequence[str]], np.ndarray] | None
    policy: Any
    vqg: Any
    classifier: Any
    kb: KnowledgeBase
    env_config: dict | None = None
    chitchat_name: str = "unknown"
    lock: threading.RLock = field(default_factory=threading.RLock)
    talk: Any = None  # irobotics.dialogue.system.Talk: memory, persona, ranker, emotion and the style by edits

    @classmethod
    def load(cls, config: RobotConfig | None = None) -> "Models":
        """Load the published checkpoints named in ``config`` (a missing optional one is left out and logged)."""
        c = config or RobotConfig()
        talk = None
        if c.ranker and c.emotion and (repo_path(c.ranker) / "meta.json").exists() and (repo_path(c.emotion) / "meta.json").exists():
            from irobotics.dialogue.system import Talk

            talk = Talk.load(c.ranker, c.emotion)
        chit = _load(c.chitchat) if talk is None else None
        name = f"ranked chit-chat with memory and persona ({c.ranker})" if talk is not None else f"seq2seq chit-chat ({c.chitchat})"
        if chit is None and talk is None:
            from irobotics.apps.fallback import NAME, fallback_chitchat

            chit, name = fallback_chitchat(), NAME
            log.warning("no chit-chat checkpoint at %s: using %s", c.chitchat, name)
        translator = _load(c.style_transfer)
        styler = TranslatorStyler(translator) if translator is not None else None
        sentiment = (lambda texts: translator.judge.proba(list(texts))) if translator is not None else None
        policy = _load(c.policy)
        env_config = None
        if policy is not None and isinstance(getattr(policy, "config", None), dict):
            # the homeostatic part of the policy's env (SocialRobot-v0 adds scene, user and model fields)
            known = {f.name for f in fields(HomeostaticConfig)} - {"name"}
            env_config = {k: v for k, v in (policy.config.get("env") or {}).items() if k in known}
        if talk is not None:
            styler, sentiment = None, None
        return cls(chit, styler, sentiment, policy, _load(c.vqg), _load(c.intent), KnowledgeBase.load(c.knowledge_base),
                   env_config, name, talk=talk)


@dataclass
class Turn:
    """One exchange: what the person said and everything the robot answers and shows."""

    text: str
    mode: str
    reply: str
    style: str | None  # the style the reply was spoken in (chit-chat; the mood's, or positive to cheer a sad person up)
    mood: str
    mood_value: float
    drives: dict[str, float]
    raw_reply: str | None = None  # the chit-chat model's answer before style transfer (as the model writes it)
    style_applied: bool | None = None  # False: the rewrite had no word left, the raw reply was said
    category: str | None = None  # QA function
    detector: str | None = None  # "keywords", "classifier" or "default"
    keywords: list[str] = field(default_factory=list)
    entities: list[list[str]] = field(default_factory=list)
    offline: bool = False
    image: str | None = None  # data URL of a photo
    wav: bytes | None = None  # a tune
    emotion: int = 0
    encouraged: bool = False
    actions: list[str] = field(default_factory=list)  # the policy's actions between the turns
    question: str | None = None  # the robot's own question, when its policy chose to ask
    source: str | None = None  # where the chit-chat reply came from: memory, persona, reflection, ranker, opinion, fallback, guard
    routed: bool = False  # typed in chit-chat mode, answered by the QA bot (a factual question or a QA request)

    def to_dict(self) -> dict:
        d = asdict(self)
        d.pop("wav")
        return d


class Robot:
    """One person's conversation with the robot (see the module docstring)."""

    def __init__(self, models: Models, config: RobotConfig | None = None, seed: int = 0,
                 clock: Callable[[], dt.datetime] | None = None):
        self.models, self.config, self.seed = models, config or RobotConfig(), int(seed)
        self.body = Body(models.env_config, seed=self.seed)
        self.camera = Camera(models.vqg, seed=self.seed)
        self.qa = QABot(models.kb, models.classifier, self.config.providers)
        self.policy_on = bool(self.config.policy_on) and models.policy is not None
        self.policy_obs_dim = int(getattr(models.policy, "obs_dim", 9))
        self.context = QAContext(camera=self.camera, seed=self.seed)
        if clock is not None:
            self.context.now = clock
        self.question: str | None = None
        self.asks = 0  # the robot's own questions so far
        self.person_present = False  # set by the app while a person uses the pad: SHum is then observed, not simulated
        from irobotics.dialogue.chat import ChatSession

        self.session = ChatSession(seed=self.seed)  # what the chit-chat remembers of this person
        self.history: list[Turn] = []
        self.lock = threading.RLock()
        self._atomic = False  # inside an atomic() block

    @classmethod
    def create(cls, config: RobotConfig | None = None, seed: int = 0, **kwargs) -> "Robot":
        return cls(Models.load(config), config, seed, **kwargs)

    # -- between turns -----------------------------------------------------------------------------
    def set_policy(self, on: bool) -> None:
        if on and self.models.policy is None:
            raise ConfigError("policy: no policy checkpoint is loaded (RobotConfig.policy)")
        self.policy_on = bool(on)

    def act(self, n: int = 1) -> list[str]:
        """Let the policy act ``n`` steps (nothing when the policy is off); the actions' names. While
        :attr:`person_present` is set, the person's presence (SHum) is what the robot observes at every step, in place
        of the environment's simulated arrivals and departures."""
        out = []
        if not self.policy_on or self.models.policy is None:
            return out
        with self.lock:
            for _ in range(int(n)):
                if self.person_present:
                    self.body.state.human[:] = True
                with self.models.lock:
                    a = int(self.models.policy.act(self.body.observation(self.policy_obs_dim)))
                self.body.step(a)
                if self.person_present:
                    self.body.state.human[:] = True
                out.append(ACTIONS[a])
                if a == FINDING:
                    self.camera.look_elsewhere()
                elif a == ASKING:
                    with self.models.lock:
                        self.question = self.camera.question()
                    self.asks += 1
        return out

    def look_elsewhere(self) -> None:
        with self.lock:
            self.camera.look_elsewhere()
            self.question = None

    # -- a turn ----------------------------------------------------------------------------------------
    def _saved(self) -> dict:
        """Everything a turn changes (see :meth:`atomic`); the shared models are not the session's."""
        b, c = self.body, self.camera
        return {"body": (copy.deepcopy(b.state), b.steps, b.last_action), "camera": (c.count, c.asked, c.frame),
                "context": (self.context.mood, self.context.last_topic), "session": copy.deepcopy(self.session),
                "history": list(self.history), "robot": (self.question, self.asks, self.person_present, self.policy_on)}

    def _restore(self, saved: dict) -> None:
        self.body.state, self.body.steps, self.body.last_action = saved["body"]
        self.camera.count, self.camera.asked, self.camera.frame = saved["camera"]
        self.context.mood, self.context.last_topic = saved["context"]
        self.session = saved["session"]
        self.history[:] = saved["history"]
        self.question, self.asks, self.person_present, self.policy_on = saved["robot"]

    @contextmanager
    def atomic(self) -> Iterator[None]:
        """A turn is applied whole or not at all: when the block raises, the robot is put back as it was before it
        (drives, stimuli and the body's random stream, the camera, the chit-chat's memory and history, the QA
        context, its own question), and the exception goes on. Held under the robot's lock; blocks nest."""
        with self.lock:
            if self._atomic:  # inside an outer block, which puts everything back
                yield
                return
            saved, self._atomic = self._saved(), True
            try:
                yield
            except BaseException:
                self._restore(saved)
                raise
            finally:
                self._atomic = False

    def perceive_person(self, text: str) -> tuple[int, bool]:
        """The person's emotion in {-1, 0, +1} (the sentiment of ``text``) and whether they encourage the robot."""
        emotion = 0
        if self.models.talk is not None:
            with self.models.lock:
                emotion = self.models.talk.emotion(text)
        elif self.models.sentiment is not None:
            with self.models.lock:
                p = float(self.models.sentiment([text])[0])
            if p >= 0.5 + self.config.emotion_margin:
                emotion = 1
            elif p <= 0.5 - self.config.emotion_margin:
                emotion = -1
        return emotion, bool(PRAISE.search(text))

    def phrases(self) -> dict[str, str]:
        """The persona's placeholders from the body: ``{mood_phrase}``, ``{drive_phrase}`` (the most pressing drive)."""
        from irobotics.dialogue.persona import body_phrases

        snap = self.body.snapshot()
        return body_phrases("positive" if snap["mood"] == "positive" else "negative", snap.get("drives") or {})

    def _seq2seq_turn(self, text: str, style: str) -> tuple[str, dict]:
        """The chit-chat without the served system: the seq2seq (or retrieval) reply, rewritten by the style model."""
        with self.models.lock:
            raw = self.models.chitchat.reply([text])[0]
            styled = self.models.styler([raw], style)[0] if self.models.styler is not None else raw
        # a rewrite left without a single word (the translator can turn "hi" into "!") is not said
        applied = bool(re.search(r"[A-Za-z]", styled))
        return pretty(styled if applied else raw), {"style": style, "raw_reply": raw, "style_applied": applied}

    def routes_to_qa(self, text: str) -> bool:
        """Does ``text``, typed in chit-chat mode, belong to the QA bot? A factual question ("what is the capital of
        Peru?"), or a request or question whose cue words name a service function (time, weather, news, maps, a
        photo) or asks to play music; statements ("i love music") stay with the chit-chat."""
        from irobotics.agents.dialogue_intent.keywords import is_factual, keyword_category

        if is_factual(text):
            return True
        category = keyword_category(text)
        asks = bool(REQUEST.match(text.strip())) or text.rstrip().endswith("?")
        if category in ("time", "weather", "news", "map", "photo") and asks:
            return True
        return category == "music" and bool(re.match(r"^\W*(please )?(can you |could you |would you )?(play|put on)\b", text, re.I))

    def say(self, text: str, mode: str = "chitchat") -> Turn:
        """The robot's answer to ``text`` in ``mode`` (``"chitchat"`` or ``"qa"``); bad input is a ``ConfigError``. A QA
        question typed in chit-chat mode is answered by the QA bot (:meth:`routes_to_qa`; the turn says ``routed``).
        The turn is atomic (:meth:`atomic`): when it fails, the robot is as it was before it."""
        text, mode = check_text(text), check_mode(mode)
        routed = mode == "chitchat" and self.models.talk is not None and self.routes_to_qa(text)
        if routed:
            mode = "qa"
        with self.atomic():  # a model failing half-way leaves the robot as it was
            self.question = None
            actions = self.act(self.config.steps_per_turn)
            emotion, encouraged = self.perceive_person(text)
            self.body.chat_turn(emotion, encouraged)
            mood = self.body.mood
            turn_kw: dict[str, Any] = {}
            if mode == "chitchat":
                style = intended_style(self.body.mood_value(), emotion, self.body.config.mood_eta, self.config.cheer_up)
                if self.models.talk is not None:
                    with self.models.lock:
                        t = self.models.talk.turn(self.session, text, style, self.phrases())
                    turn_kw = {"style": style, "raw_reply": t.raw.text, "style_applied": bool(t.styled and t.styled.applied),
                               "source": t.raw.source}
                    reply = t.text
                else:
                    reply, turn_kw = self._seq2seq_turn(text, style)
            else:
                self.context.mood = mood
                with self.models.lock:
                    q, a = self.qa.answer(text, self.context)
                reply = a.text
                turn_kw = {"style": None, "category": q.category, "detector": q.detector, "keywords": q.analysis.keywords,
                           "entities": [list(e) for e in q.analysis.entities], "offline": a.offline,
                           "image": a.data.get("image"), "wav": a.data.get("wav")}
            snap = self.body.snapshot()
            turn = Turn(text, mode, reply, mood=snap["mood"], mood_value=snap["mood_value"], drives=snap["drives"],
                        emotion=emotion, encouraged=encouraged, actions=actions, question=self.question, routed=routed, **turn_kw)
            self.history.append(turn)
            del self.history[:-50]
            return turn

    def state(self) -> dict:
        """What the page shows besides the conversation: drives, mood, policy, scene and the robot's question."""
        with self.lock:
            return {**self.body.snapshot(), "policy_on": self.policy_on, "policy_available": self.models.policy is not None,
                    "scene": self.camera.data_url(), "frame": self.camera.frame.index, "question": self.question,
                    "asks": self.asks}


def robot_config(values: Mapping[str, Any] | None = None) -> RobotConfig:
    """A :class:`RobotConfig` from a mapping; an unknown key is a ``ConfigError`` naming it."""
    from dataclasses import fields

    values = dict(values or {})
    known = {f.name for f in fields(RobotConfig)}
    unknown = sorted(set(values) - known)
    if unknown:
        raise ConfigError(f"robot: unknown option(s) {unknown}; known: {sorted(known)}")
    return RobotConfig(**values)
