"""Chit-chat of the social robot (Wu et al. 2019, Section III-C: "chatting" answers the user with a
sequence-to-sequence model with attention, their ref. [43]), in import order:

* :mod:`~irobotics.agents.chitchat.config`: the hyper-parameters (``configs/agent/chitchat.yaml``);
* :mod:`~irobotics.agents.chitchat.model`: the LSTM encoder-decoder with attention;
* :mod:`~irobotics.agents.chitchat.retrieval`: the nearest-neighbour baseline over the training prompts;
* :mod:`~irobotics.agents.chitchat.metrics`: BLEU, distinct-n and the acceptability proxy;
* :mod:`~irobotics.agents.chitchat.bot`: :class:`ChitChat`, what ``irobotics.load_checkpoint("checkpoints/chitchat")``
  returns (``.reply(list[str]) -> list[str]``);
* :mod:`~irobotics.agents.chitchat.train`: the resumable cross-entropy trainer.
"""
