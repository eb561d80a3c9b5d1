"""The social robot's talk as one system (Wu et al. 2019, Fig. 2, the chatting branch): the person's emotion is read
(eq. 4's beta), the chit-chat answers in context (:mod:`irobotics.dialogue.chat`) and the mood's style is added by
edits that keep the meaning (:mod:`irobotics.dialogue.style`).

:class:`Talk` holds the shared models; ``Talk.load()`` reads the published checkpoints
(``checkpoints/chitchat_ranker``, ``checkpoints/person_emotion``) and the persona. :meth:`Talk.turn` answers one
utterance of a :class:`~irobotics.dialogue.chat.ChatSession` in a given style and returns a :class:`TalkTurn` with
the raw reply, the styled reply and where each came from.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

from irobotics.checkpoint import repo_path
from irobotics.dialogue.chat import ChatConfig, ChatSession, ChatTurn, ChitChat, is_question
from irobotics.dialogue.persona import DEFAULT_PATH, Persona
from irobotics.dialogue.style import Styled, StyleEditor

RANKER = "checkpoints/chitchat_ranker"
EMOTION = "checkpoints/person_emotion"
MEMORY_READER = "checkpoints/memory_reader"


@dataclass
class TalkTurn:
    raw: ChatTurn
    styled: Styled | None  # None when no style was asked for
    emotion: int  # the person's emotion read from their utterance: -1, 0, +1

    @property
    def text(self) -> str:
        return self.styled.text if self.styled is not None else self.raw.text


class Talk:
    """``turn(session, text, style, phrases) -> TalkTurn``; ``emotion(texts)`` reads the person's emotion."""

    def __init__(self, chitchat: ChitChat, reader, editor: StyleEditor | None = None):
        self.chitchat, self.reader = chitchat, reader
        self.editor = editor or StyleEditor(reader.proba)

    @classmethod
    def load(cls, ranker: str = RANKER, emotion: str = EMOTION, persona: str = DEFAULT_PATH, config: ChatConfig | None = None,
             device: Any = "cpu", memory: str | None = MEMORY_READER) -> "Talk":
        from irobotics.agents.loading import load_checkpoint

        r = load_checkpoint(repo_path(ranker)).to(device)
        e = load_checkpoint(repo_path(emotion)).to(device)
        e._encoder = r.encoder
        m = None
        if memory is not None:
            m = load_checkpoint(repo_path(memory))
            m._encoder = r.encoder
        return cls(ChitChat(r, Persona.load(persona, r.encoder), config, memory_reader=m), e)

    def emotion(self, text: str) -> int:
        return int(self.reader.read([text])[0])

    def turn(self, session: ChatSession, text: str, style: str | None = None, phrases: Mapping[str, str] | None = None) -> TalkTurn:
        emotion = self.emotion(text)
        raw = self.chitchat.reply(session, text, phrases, tone=emotion)
        styled = None
        if style is not None and raw.source != "guard":
            # after bad news the cheerful style comforts ("I hope things get better soon!"), it does not cheer ("Yay, ...");
            # a question read as negative ("do you ever get bored?") is no news to comfort
            styled = self.editor(raw.text, style, session.rng, person=0 if is_question(text) else emotion)
            if styled.applied:  # the conversation goes on with what the person heard
                session.turns[-1] = ("robot", styled.text)
        return TalkTurn(raw, styled, emotion)
