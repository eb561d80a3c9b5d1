"""The SB3 SAC actor as a deterministic policy, rebuilt from safetensors weights (nothing unpickled).

A checkpoint of kind ``omni_residual`` holds ``residual.*`` (the residual actor, env.base = smc) and,
when trained, ``rl_only.*`` (the same SAC on env.base = none). A residual trained as an ensemble
(``agent.ensemble_reward_relative``) holds its further members as ``residual_1.*``, ``residual_2.*``, ...; its action is
the mean of the members' actions. ``irobotics.load_checkpoint`` returns the residual :class:`ResidualPolicy`; its
``rl_only`` attribute is the RL-alone policy (or None).
``act(obs)``: obs (D,) -> action (3,) in [-1, 1], or (N, D) -> (N, 3), the mean action tanh(mu(obs)); D = 22,
or 25 for a policy trained with ``env.dhat_lead > 0`` (read from the checkpoint's config).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from irobotics.checkpoint import Checkpoint

KIND = "omni_residual"


def build_actor(net_arch: list[int], dhat_lead: float = 0.0):
    """The SAC actor for the observation of an env with ``env.dhat_lead`` (22 values, 25 with the prediction)."""
    import torch
    from stable_baselines3.sac.policies import SACPolicy

    from irobotics.envs.omni.envs import ACTION_SPACE, observation_space

    policy = SACPolicy(observation_space(dhat_lead), ACTION_SPACE, lr_schedule=lambda _: 0.0, net_arch=list(net_arch))
    return policy.actor.to(torch.device("cpu")).eval()


class ResidualPolicy:
    kind = KIND

    def __init__(self, actor, mode: str = "residual", config: dict | None = None, meta: dict | None = None,
                 rl_only: "ResidualPolicy | None" = None, members: list | None = None):
        self.actor = actor.eval()
        self.members = [self.actor] + [m.eval() for m in (members or [])]  # an ensemble averages their actions
        self.mode = mode  # residual: on top of the fuzzy SMC; rl_only: the whole u (env.base=none)
        self.config = config or {}
        self.meta = meta or {}
        self.rl_only = rl_only

    def act(self, obs: Any) -> np.ndarray:
        import torch

        dim = self.obs_dim
        o = np.asarray(obs, dtype=np.float32)
        single = o.ndim == 1
        if o.shape[-1:] != (dim,) or o.ndim > 2:
            raise ValueError(f"obs: expected shape ({dim},) or (N, {dim}), got {o.shape}")
        if not np.all(np.isfinite(o)):
            raise ValueError("obs: contains NaN or inf")
        x = torch.as_tensor(o.reshape(-1, dim))
        with torch.no_grad():
            a = np.mean([np.clip(m(x, deterministic=True).numpy(), -1.0, 1.0) for m in self.members], axis=0)
        return a[0] if single else a

    @property
    def obs_dim(self) -> int:
        return int(self.actor.observation_space.shape[0])

    def __call__(self, obs):
        return self.act(obs)

    def state_dict(self, prefix: str) -> dict:
        """The members' weights: ``prefix.*`` (the first), ``prefix_1.*``, ``prefix_2.*``, ... (the further ones)."""
        out = {}
        for j, m in enumerate(self.members):
            out.update({f"{prefix if j == 0 else f'{prefix}_{j}'}.{k}": v for k, v in m.state_dict().items()})
        return out

    @classmethod
    def from_checkpoint(cls, ckpt: Checkpoint) -> "ResidualPolicy":
        net_arch = (ckpt.config.get("agent") or {}).get("net_arch")
        if net_arch is None:
            raise ValueError("config.yaml lacks agent.net_arch")
        dhat_lead = float((ckpt.config.get("env") or {}).get("dhat_lead", 0.0))
        prefixes = {k.split(".", 1)[0] for k in ckpt.tensors}
        n_members = 1 + sum(1 for p in prefixes if p.startswith("residual_"))
        modes = ["residual", *(f"residual_{j}" for j in range(1, n_members)), "rl_only"]
        unknown = prefixes - set(modes)
        if unknown:
            raise ValueError(f"checkpoint holds unknown weights {sorted(unknown)} (members must be residual_1 ... "
                             f"residual_{n_members - 1} without gaps)")
        policies = {}
        for mode in modes:
            sd = {k[len(mode) + 1:]: v for k, v in ckpt.tensors.items() if k.startswith(mode + ".")}
            if sd:
                actor = build_actor(list(net_arch), dhat_lead)
                actor.load_state_dict(sd, strict=True)
                policies[mode] = actor
        if "residual" not in policies:
            raise ValueError("checkpoint holds no residual.* weights")
        rl = cls(policies["rl_only"], "rl_only", ckpt.config, ckpt.meta) if "rl_only" in policies else None
        return cls(policies["residual"], "residual", ckpt.config, ckpt.meta, rl_only=rl,
                   members=[policies[f"residual_{j}"] for j in range(1, n_members)])
