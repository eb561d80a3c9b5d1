"""The robot's chit-chat (Wu et al. 2019, Section III-C, "chatting"): what it answers a person in the context of the
conversation, before the mood's style is added (:mod:`irobotics.dialogue.style`).

:class:`ChitChat` holds the shared parts -- the trained response ranker over the pool of human replies
(:mod:`irobotics.agents.chitchat.ranker`), the persona (:mod:`irobotics.dialogue.persona`) -- and
:class:`ChatSession` one person's conversation: the turns so far and the session memory
(:mod:`irobotics.dialogue.memory`). A turn goes through these steps, first answer wins:

1. **Guard.** Text without letters, mostly non-Latin script, or mostly non-words gets a short request to say it
   again in English (``source="guard"``).
2. **Memory.** A question about the person is answered from what they said (``"memory"``).
3. **Follow-ups.** "another one" repeats the last persona intent with a reply not said yet; "what about you?" and
   "and you?" are matched as the robot's own question turned round (the robot's last question, else the person's
   previous turn, asked of the robot).
4. **A fact heard** ("i have a dog called Rex") is acknowledged, unless the turn also asks something (``"memory"``).
5. **Persona** when the nearest intent example is at least ``persona_threshold`` similar (``"persona"``).
6. **Reflection** of a statement about the person (``"reflection"``, :func:`reflection`): their words said back as a
   question, a reaction in the tone the emotion reader hears and a follow-up ("i got a tattoo" -> "You got a
   tattoo? How exciting! What was the best part?").
7. **Ranker**: the best pool reply for (this turn, the robot's previous reply) not said in this conversation and not
   an echo of the turn, when its score is at least ``rank_threshold`` (``"ranker"``); a score of at least
   ``rank_confident`` wins over steps 6 and 8.
8. **A robot's honest answer** to "do you like X?", "have you ever X?", "can you X?", "what do you think of X?"
   (``"opinion"``, :func:`honest_answer`).
9. **Persona** again with the lower ``persona_fallback`` threshold, then an honest "I'm not sure" family
   (``"fallback"``): a question gets "I'm not sure about that one", a statement an invitation to say more.

The thresholds are chosen on the dev prompts (``data/chat_eval/dev_*.jsonl``; docs/social_robot.md shows how); the
served reply is whichever source these steps pick.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from irobotics.agents.chitchat.ranker import tidy
from irobotics.dialogue.memory import Fact, SessionMemory, reflect, word_list
from irobotics.dialogue.persona import Persona, fill

FOLLOW_UP_YOU = re.compile(r"^\W*(and |so |how |what )?(about )?(you|yourself|u)\W*$|^\W*(what|how) about (you|u|yourself)\b.*$|"
                           r"^\W*and (you|u|yours)\b\W*$|^\W*you\?\W*$|^\W*your turn\W*$", re.I)
ANOTHER = re.compile(r"\b(another( one)?|one more|tell me more jokes?|more jokes?|again|next one|encore)\b", re.I)
_YOU_TAIL = re.compile(r"[,.!]?\s*(what about you|how about you|and you|and yours|and yourself|you\?)\s*\?*\s*$", re.I)
FALLBACK_QUESTION = ("I'm not sure about that one, to be honest. What do you think?",
                     "Good question. I don't know, but I'd love to hear your view.",
                     "Hmm, I don't know. What made you wonder about that?")
FALLBACK_STATEMENT = ("Tell me more about that.", "Oh, really? What happened then?", "I see. How do you feel about that?",
                      "Interesting. Go on, I'm listening.")
GUARD_NO_LETTERS = "I only understand words. Could you type that in words?"
GUARD_NOT_ENGLISH = "Sorry, I only speak English. Could you say that in English?"
GUARD_NONSENSE = "I didn't quite catch that. Could you say it another way?"


@dataclass
class ChatConfig:
    persona_threshold: float = 0.72
    persona_short: float = 0.6  # for turns of at most three words ("sup", "thanks a lot")
    rank_threshold: float = 0.6
    rank_confident: float = 0.7
    persona_fallback: float = 0.6
    echo: float = 0.6  # a pool reply sharing this share of its words with the turn only repeats it
    history: int = 20  # turns kept per session


NEG, NEU, POS = -1, 0, 1
REACTIONS = {POS: ("That's great!", "How exciting!", "That sounds wonderful!"),
             NEG: ("Oh no, I'm sorry to hear that.", "That sounds tough.", "Oh dear, that's not nice."),
             NEU: ("I see.", "Oh, I see.", "Right.")}
FOLLOW_UPS = {  # by the tone the emotion reader hears, then by the statement's time: past, present (habits), future
    POS: {"past": ("What was the best part?", "How did that happen?", "How did it feel?"),
          "present": ("What do you like most about it?", "How long have you been doing that?", "Tell me more!"),
          "future": ("What are you looking forward to most?", "When is it?", "That's something to look forward to!")},
    NEG: {"past": ("Do you want to talk about it?", "Is there anything that would help?", "How are you feeling about it now?"),
          "present": ("Do you want to talk about it?", "Is there anything that would help?", "How long has it been like that?"),
          "future": ("Is there anything that would help?", "Do you want to talk about it?", "I hope it goes better than you fear.")},
    NEU: {"past": ("How did you feel about it?", "What happened?", "Tell me more about it."),
          "present": ("What do you like about it?", "How long have you been doing that?", "Tell me more about it."),
          "state": ("How come?", "How do you feel about it?", "Tell me more about it."),
          "future": ("How do you feel about it?", "When is it?", "Tell me more about it.")},
}
FOLLOW_UPS[POS]["state"] = ("That's lovely to hear!", "What do you like most about it?", "Tell me more!")
FOLLOW_UPS[NEG]["state"] = FOLLOW_UPS[NEG]["present"]
# "present" is a habit or an activity ("i play guitar", "i'm learning piano"); "state" how things are ("my soup is
# too salty", "i don't know anybody yet"), where "how long have you been doing that?" makes no sense
_STATE = re.compile(r"\b(is|are|am|isn't|aren't|don't|doesn't|can't|cannot|haven't|hasn't|won't|feel|feels|seems?|looks?|"
                    r"have|has|need|needs|want|wants|miss|hate|know|think)\b|'s\b|'m (?!\w+ing\b)|\bi'm (?!\w+ing\b)", re.I)
_FUTURE = re.compile(r"\b(will|going to|gonna|tomorrow|tonight|next|soon|later|this (weekend|week|month|year|evening|afternoon)|"
                     r"planning|plan to|thinking of|about to|starts?|on (monday|tuesday|wednesday|thursday|friday|saturday|sunday))\b", re.I)
_PAST_VERB = re.compile(r"\b(\w+ed|got|went|ran|won|lost|had|made|saw|took|came|gave|ate|slept|bought|met|left|fell|broke|found|"
                        r"wrote|read|heard|told|said|did|was|were|became|began|drove|flew|forgot|kept|sold|sent|spent|thought|"
                        r"caught|brought|taught|fought|felt|paid|won|hit|cut|put|quit|missed|failed|passed|finished|started|blew|grew|knew|threw|drew|wore|"
                        r"tore|swam|sang|rang|drank|sank|woke|rode|spoke|chose|froze|stole|shook|hid|stood|sat|dug|hung|led|lit|meant|"
                        r"shot|shut|spun|stuck|struck|swept|wept|fed|fled|sped)\b", re.I)
WORLD_REACTIONS = {POS: ("That's great!", "Nice!"), NEG: ("Oh no.", "That's a shame."), NEU: ("Wow.", "Huh.", "I see.")}
WORLD_FOLLOW_UPS = ("Tell me more.", "What makes you say that?", "Oh, how come?")


def tense(clause: str) -> str:
    """``"future"``, ``"past"``, ``"present"`` (a habit or an activity) or ``"state"`` (how things are) of a statement,
    from its time words and verbs."""
    if _FUTURE.search(clause):
        return "future"
    if _PAST_VERB.search(clause):
        return "past"
    return "state" if _STATE.search(clause) else "present"


_CLAUSE = re.compile(r"(?<=[.!?;])\s+|\s*,\s*(?:but|and|so|because)\s+|\s+but\s+|\s*,\s+(?=i\b|i'm\b|my\b|we\b)", re.I)
_FIRST_PERSON = re.compile(r"^\W*(i|i'm|im|i've|ive|i'd|i'll|my|we|we're|we've|our)\b", re.I)
_FEELING_ONLY = re.compile(r"^\W*(i'm|i am|im|i feel|i'm feeling|feeling)\s+(so |really |very |kinda |a bit |a little |pretty |super |quite )?"
                           r"[a-z]+\W*$", re.I)
_QUESTION = re.compile(r"^(what|why|how|who|where|when|which|do|does|did|can|could|are|is|will|would|should|have|has)\b", re.I)


def is_question(text: str) -> bool:
    return text.rstrip().endswith("?") or bool(_QUESTION.match(text.strip()))


def reflection(text: str, tone: int, rng: np.random.Generator) -> str | None:
    """A statement about the person said back (see the module docstring); None if ``text`` is no such statement."""
    if is_question(text) or len(text.split()) > 30:
        return None
    clauses = [c.strip(" .!,;") for c in _CLAUSE.split(text.strip()) if c and c.strip(" .!,;")]
    about_robot = re.compile(r"\b(you|your|yours|you're|u|ur|iris|robot)\b", re.I)
    ok = [c for c in clauses if not _FEELING_ONLY.match(c) and len(c.split()) >= 3 and not about_robot.search(c)]
    pick = next((c for c in ok if _FIRST_PERSON.match(c) or re.search(r"\b(my|our)\b", c, re.I)), None)
    world = False
    if pick is not None and not _FIRST_PERSON.match(pick) and _PAST_VERB.match(pick):  # "had a fight with my roommate": no I
        pick = "I " + pick
    if pick is None and ok and len(ok[0].split()) <= 8 and re.match(r"^(the|this|that|it|it's|she|he|they|there)\b", ok[0], re.I):
        pick, world = ok[0], True  # a statement about the world: "this museum is huge"
    if pick is None:
        return None
    said = reflect(pick)
    echo = said[:1].upper() + said[1:] + "?" if len(said.split()) <= 12 else None
    tone = tone if tone in REACTIONS else NEU
    reactions = WORLD_REACTIONS[tone] if world else REACTIONS[tone]
    options = WORLD_FOLLOW_UPS if world else FOLLOW_UPS[tone][tense(pick)]
    reaction = reactions[int(rng.integers(len(reactions)))]
    follow = options[int(rng.integers(len(options)))]
    return " ".join(x for x in (echo, reaction, follow) if x)


_LIKE_Q = re.compile(r"^\W*(?:do|would) you (like|love|enjoy|prefer|play|watch|read|listen to) (?P<x>[^?.!]+)\?*\W*$", re.I)
_EVER_Q = re.compile(r"^\W*(?:have|did) you (?:ever )?(?P<verb>been to|been|seen|see|tried|try|heard of|heard|hear|read|watched|watch|played|"
                     r"play|eaten|eat|visited|visit|met|meet|gone to|go to|had|have) (?P<x>[^?.!]+)\?*\W*$", re.I)
_PARTICIPLE = {"see": "seen", "try": "tried", "hear": "heard", "watch": "watched", "play": "played", "eat": "eaten", "visit": "visited",
               "meet": "met", "go to": "been to", "have": "had"}
CAN_DO = re.compile(r"\b(sing|song|hum|music|tune|dance|photo|picture|look|see|tell|answer|talk|chat|help|remember|learn|ask|joke|riddle|"
                    r"time|weather|news|map|spell|define|explain|count)\w*\b", re.I)
_CAN_Q = re.compile(r"^\W*can you (?P<x>[^?.!]+)\?*\W*$", re.I)
_THINK_Q = re.compile(r"^\W*what do you think (?:of|about) (?P<x>[^?.!]+)\?*\W*$|^\W*how do you feel about (?P<y>[^?.!]+)\?*\W*$", re.I)


def honest_answer(text: str) -> str | None:
    """A robot's honest answer to a question about its tastes or experience, naming what was asked (see the module
    docstring); None for other questions."""
    t = text.strip()
    m = _LIKE_Q.match(t)
    if m:
        x = reflect(m.group("x").strip())
        return f"Being a robot, I don't get to enjoy {x} myself, but I'm curious! Do you {m.group(1).lower()} {x}?"
    m = _EVER_Q.match(t)
    if m:
        x, verb = reflect(m.group("x").strip()), m.group("verb").lower()
        verb = _PARTICIPLE.get(verb, verb)
        return f"No, I haven't {verb} {x}. I mostly stay around my lab. Have you?"
    m = _CAN_Q.match(t)
    if m and len(m.group("x").split()) <= 8 and not CAN_DO.search(m.group("x")):
        x = reflect(m.group("x").strip())
        return f"I'm afraid I can't {x}. I can chat, answer questions, take photos, sing and dance, though!"
    m = _THINK_Q.match(t)
    if m:
        x = reflect((m.group("x") or m.group("y")).strip())
        return f"{x[:1].upper() + x[1:]}? I find it interesting, but I'd love to hear what you think."
    return None


def echoes(reply: str, text: str, share: float) -> bool:
    """Does ``reply`` mostly repeat the words of ``text``?"""
    a = {w.lower() for w in re.findall(r"[A-Za-z']+", reply)}
    b = {w.lower() for w in re.findall(r"[A-Za-z']+", text)}
    return bool(a) and len(a & b) >= share * len(a)


@dataclass
class ChatTurn:
    """One reply: its text and where it came from (``source``: guard, memory, persona, ranker, fallback)."""

    text: str
    source: str
    score: float = 0.0
    intent: str | None = None
    fact: Fact | None = None


@dataclass
class ChatSession:
    """One person's conversation: ``(speaker, text)`` turns, the memory, what was said and a seeded generator."""

    seed: int = 0
    turns: list[tuple[str, str]] = field(default_factory=list)
    memory: SessionMemory = field(default_factory=SessionMemory)
    said: set[str] = field(default_factory=set)
    last: ChatTurn | None = None
    last_intent: str | None = None  # the persona intent of one of the last few replies ("another one" repeats it)
    intent_age: int = 0
    rng: np.random.Generator | None = None

    def __post_init__(self) -> None:
        if self.rng is None:
            self.rng = np.random.default_rng(self.seed)

    def robot_last(self) -> str | None:
        return next((t for s, t in reversed(self.turns) if s == "robot"), None)

    def person_previous(self) -> str | None:
        people = [t for s, t in self.turns if s == "person"]
        return people[-2] if len(people) >= 2 else None


def guard(text: str) -> str | None:
    """The guard reply for ``text`` (see the module docstring), None when the text can be answered."""
    letters = [c for c in text if c.isalpha()]
    if not letters:
        return GUARD_NO_LETTERS
    if sum(c.isascii() for c in letters) < 0.5 * len(letters):
        return GUARD_NOT_ENGLISH
    toks = [t.lower() for t in re.findall(r"[A-Za-z]+", text)]
    known = word_list()
    long_unknown = [t for t in toks if len(t) > 3 and t not in known]
    if len(toks) >= 2 and len(long_unknown) >= 0.7 * len(toks) and not any(t in known for t in toks if len(t) > 2):
        return GUARD_NONSENSE
    if len(toks) == 1 and len(toks[0]) > 6 and toks[0] not in known and not re.search(r"[aeiou]", toks[0][1:]):
        return GUARD_NONSENSE
    return None


class ChitChat:
    """The shared chit-chat: ``reply(session, text, phrases) -> ChatTurn`` (``phrases``: the persona's placeholders)."""

    def __init__(self, ranker, persona: Persona, config: ChatConfig | None = None, memory_reader=None):
        self.ranker, self.persona, self.config = ranker, persona, config or ChatConfig()
        self.memory_reader = memory_reader  # the trained reader the memory asks where its rules find nothing
        self.encoder = ranker.encoder
        if persona._encoder is None:
            persona._encoder = self.encoder

    def _persona_reply(self, session: ChatSession, intent, phrases: Mapping[str, str], sim: float) -> ChatTurn:
        fresh = [r for r in intent.replies if fill(r, phrases) not in session.said] or list(intent.replies)
        text = fill(fresh[int(session.rng.integers(len(fresh)))], phrases)
        return ChatTurn(text, "persona", sim, intent.name)

    def _fallback(self, session: ChatSession, text: str) -> ChatTurn:
        family = FALLBACK_QUESTION if is_question(text) else FALLBACK_STATEMENT
        fresh = [r for r in family if r not in session.said] or list(family)
        return ChatTurn(fresh[int(session.rng.integers(len(fresh)))], "fallback")

    def respond(self, session: ChatSession, text: str, phrases: Mapping[str, str] | None = None, tone: int = 0) -> ChatTurn:
        """The reply to ``text`` (without adding the turn to the session: :meth:`reply` does); ``tone``: the person's
        emotion in {-1, 0, 1} as the emotion reader hears it."""
        phrases = dict(phrases or {})
        c = self.config
        g = guard(text)
        if g is not None:
            return ChatTurn(g, "guard")
        facts = session.memory.observe(text)
        recalled = session.memory.recall(text, self.memory_reader)
        if recalled is not None:
            return ChatTurn(recalled[0], "memory", 1.0, fact=recalled[1])
        prev = session.robot_last()
        if ANOTHER.search(text) and session.last_intent is not None and len(text.split()) <= 6:
            return self._persona_reply(session, self.persona.by_name[session.last_intent], phrases, 1.0)
        query = text
        if FOLLOW_UP_YOU.match(text) or (_YOU_TAIL.search(text) and len(text.split()) <= 8):
            asked = prev if prev and prev.rstrip().endswith("?") else session.person_previous() or text
            query = asked if asked.rstrip().endswith("?") else _YOU_TAIL.sub("", asked) + " what about you?"
        qv = self.encoder.encode([query])[0]
        intents = self.persona.match(qv, k=1)
        intent, sim = intents[0] if intents else (None, 0.0)
        asks = text.rstrip().endswith("?")
        told = [f for f in facts if f.slot != "note"]
        if told and not asks:
            if told[0].slot == "name" and intent is not None and sim >= c.persona_threshold and intent.name != "user_name_tell":
                pass  # "hi, i'm Ana, how are you" -> the persona answers; the name is remembered anyway
            else:
                return ChatTurn(session.memory.acknowledge(told[0]), "memory", 1.0, fact=told[0])
        short = len(text.split()) <= 3
        if intent is not None and sim >= (c.persona_short if short else c.persona_threshold):
            return self._persona_reply(session, intent, phrases, sim)
        ranked = None
        idx, scores = self.ranker.rank(query, prev, k=30)
        for i, sc in zip(idx, scores):
            reply = tidy(self.ranker.texts[int(i)])
            if reply in session.said or echoes(reply, text, c.echo):
                continue
            if sc >= c.rank_threshold:
                ranked = ChatTurn(reply, "ranker", float(sc))
            break
        if ranked is not None and ranked.score >= c.rank_confident:
            return ranked
        if is_question(query):
            honest = honest_answer(query)
            if honest is not None:
                return ChatTurn(honest, "opinion")
        else:
            mirrored = reflection(text, tone, session.rng)
            if mirrored is not None:
                return ChatTurn(mirrored, "reflection")
        if ranked is not None:
            return ranked
        if intent is not None and sim >= c.persona_fallback:
            return self._persona_reply(session, intent, phrases, sim)
        return self._fallback(session, text)

    def reply(self, session: ChatSession, text: str, phrases: Mapping[str, str] | None = None, tone: int = 0) -> ChatTurn:
        """The reply to ``text``; the turn and the reply join the session."""
        session.turns.append(("person", text))
        turn = self.respond(session, text, phrases, tone)
        session.turns.append(("robot", turn.text))
        session.said.add(turn.text)
        session.last = turn
        if turn.source == "persona":
            session.last_intent, session.intent_age = turn.intent, 0
        else:
            session.intent_age += 1
            if session.intent_age > 2:
                session.last_intent = None
        del session.turns[:-self.config.history]
        return turn
