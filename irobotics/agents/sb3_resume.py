"""Resumable stable-baselines3 training: the names of :mod:`irobotics.agents.common.sb3` under this module's path
(snapshots of the model and its replay buffer, :func:`learn_resumable`)."""

from irobotics.agents.common.sb3 import BUFFER, MODEL, PROGRESS, learn_resumable, load_snapshot, save_snapshot

__all__ = ["BUFFER", "MODEL", "PROGRESS", "learn_resumable", "load_snapshot", "save_snapshot"]
