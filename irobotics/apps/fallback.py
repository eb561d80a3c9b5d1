"""The chit-chat the robot falls back to when no trained chit-chat checkpoint (``checkpoints/chitchat``) is present:
the project's retrieval baseline (:class:`irobotics.agents.chitchat.retrieval.RetrievalBot`, TF-IDF nearest
prompt) over every pair of the vendored, checksummed ChatterBot corpus (:func:`irobotics.datasets.dialogue.read_pairs`).

It is not the paper's model (Wu et al. 2019, Section III-C: a sequence-to-sequence chat-bot with attention), but
it has the same interface, ``reply(list[str]) -> list[str]``, so the robot uses either.
"""

from __future__ import annotations

NAME = "retrieval over the ChatterBot corpus (fallback)"


def fallback_chitchat():
    """A :class:`~irobotics.agents.chitchat.retrieval.RetrievalBot` over all corpus pairs (train, dev and test)."""
    from irobotics.agents.chitchat.retrieval import RetrievalBot
    from irobotics.datasets.dialogue import read_pairs

    pairs = read_pairs()
    return RetrievalBot([p.prompt for p in pairs], [p.reply for p in pairs])
