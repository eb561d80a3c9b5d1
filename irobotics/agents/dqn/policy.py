"""The Dueling DQN network (torchrl ``DuelingMlpDQNet``) and the greedy policy loaded from a checkpoint.

Dueling head (Wang et al. 2016, eq. 9): Q(s, a) = V(s) + A(s, a) - mean_a' A(s, a').
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from torch import nn

from irobotics.checkpoint import Checkpoint

OBS_DIM, N_ACTIONS = 9, 7


def build_network(hidden: list[int], head_hidden: int, obs_dim: int = OBS_DIM, n_actions: int = N_ACTIONS) -> nn.Module:
    from torchrl.modules.models.models import DuelingMlpDQNet

    return DuelingMlpDQNet(
        n_actions,
        mlp_kwargs_feature={"in_features": obs_dim, "num_cells": list(hidden[:-1]), "out_features": hidden[-1],
                            "activation_class": nn.ReLU, "activate_last_layer": True},
        mlp_kwargs_output={"in_features": hidden[-1], "num_cells": [head_hidden], "activation_class": nn.ReLU},
    )


def as_batch(obs: Any, obs_dim: int) -> tuple[torch.Tensor, bool]:
    """Observation(s) as a float32 (N, obs_dim) tensor, and whether a single one was given."""
    arr = np.asarray(obs, dtype=np.float32)
    single = arr.ndim == 1
    if single:
        arr = arr[None]
    if arr.ndim != 2 or arr.shape[1] != obs_dim:
        raise ValueError(f"obs must have shape ({obs_dim},) or (N, {obs_dim}), got {np.shape(obs)}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("obs contains NaN or inf")
    return torch.from_numpy(arr), single


class DuelingDQNPolicy:
    """Greedy policy of a trained Dueling DQN: ``act(obs) -> action`` (int, or (N,) int64 array)."""

    def __init__(self, network: nn.Module, config: dict | None = None, meta: dict | None = None):
        self.network = network.eval()
        self.config = config or {}
        self.meta = meta or {}

    @torch.no_grad()
    def q_values(self, obs: Any) -> np.ndarray:
        x, single = as_batch(obs, OBS_DIM)
        q = self.network(x.to(next(self.network.parameters()).device)).cpu().numpy()
        return q[0] if single else q

    def act(self, obs: Any):
        q = self.q_values(obs)
        a = np.argmax(q, axis=-1)
        return int(a) if np.ndim(a) == 0 else a.astype(np.int64)

    @classmethod
    def from_checkpoint(cls, ckpt: Checkpoint) -> "DuelingDQNPolicy":
        from torchrl.modules.models.models import DuelingMlpDQNet  # noqa: F401 (imported before the meta device is on)

        from irobotics.agents.loading import check_shapes, config_widths

        hidden = config_widths(ckpt, "hidden", many=True)
        head_hidden = config_widths(ckpt, "head_hidden", many=False)
        # the shapes the config asks for against the file's, before anything of that size is allocated
        check_shapes(ckpt, lambda: build_network(hidden, head_hidden), f"config.yaml (agent.hidden={hidden}, agent.head_hidden={head_hidden})")
        net = build_network(hidden, head_hidden)
        net.load_state_dict(ckpt.tensors, strict=True)
        return cls(net, ckpt.config, ckpt.meta)
