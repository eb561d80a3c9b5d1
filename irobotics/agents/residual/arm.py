"""SB3 SAC residual on the RA605 impedance controller under unknown contact, trained on the batched arm env.

Paper: Tsai et al., iRobotics 2(3), 2019, Sections V and VIII (the PI kinematic impedance controller the
residual rides on, here wrapped by the analytic_best force loop of :mod:`irobotics.control.arm.force_loop`).

The policy sees the env's observation with the controller's internals (``env.observe_controller``: 26 values, 33
with ``env.residual_on=force_ref``) and outputs, in [-1, 1], an offset of the impedance output x_d
(``env.action_scale`` metres per unit) or, with ``env.residual_on=force_ref``, a force added to the force the
impedance filter sees (``env.residual_force_N`` normal / ``env.residual_force_xy_N`` in-plane per unit, low-passed
over ``env.residual_tau``); a zero action is the analytic controller exactly. :func:`train_sac_arm` trains it with SB3 SAC over
:func:`irobotics.envs.arm.batch.make_vec_env` (every arm draws a new mismatch condition per episode from the run
seed's generator), resumable through :func:`irobotics.agents.common.sb3.learn_resumable`.

A checkpoint of kind ``arm_residual`` holds ``residual.*`` (the SAC actor); ``irobotics.load_checkpoint`` returns an
:class:`ArmResidualPolicy`: ``act(obs (D,) or (N, D)) -> action (3,) or (N, 3)`` in [-1, 1] (the mean action).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from irobotics.agents.residual.config import SACResidualConfig
from irobotics.agents.residual.policy import ResidualPolicy
from irobotics.agents.residual.train import sac_on
from irobotics.checkpoint import Checkpoint

KIND = "arm_residual"


def spaces_for(obs_dim: int):
    from gymnasium import spaces

    return spaces.Box(-np.inf, np.inf, (obs_dim,), np.float32), spaces.Box(-1.0, 1.0, (3,), np.float32)


def build_arm_actor(net_arch: list[int], obs_dim: int):
    import torch
    from stable_baselines3.sac.policies import SACPolicy

    obs_space, act_space = spaces_for(obs_dim)
    policy = SACPolicy(obs_space, act_space, lr_schedule=lambda _: 0.0, net_arch=list(net_arch))
    return policy.actor.to(torch.device("cpu")).eval()


class ArmResidualPolicy(ResidualPolicy):
    """The SAC actor of the arm residual as a deterministic policy (safetensors weights, nothing unpickled)."""

    kind = KIND

    @classmethod
    def from_checkpoint(cls, ckpt: Checkpoint) -> "ArmResidualPolicy":
        agent = ckpt.config.get("agent") or {}
        env = ckpt.config.get("env") or {}
        if agent.get("net_arch") is None or "obs_dim" not in ckpt.config:
            raise ValueError("config.yaml lacks agent.net_arch or obs_dim")
        sd = {k[len("residual."):]: v for k, v in ckpt.tensors.items() if k.startswith("residual.")}
        if not sd:
            raise ValueError("checkpoint holds no residual.* weights")
        actor = build_arm_actor(list(agent["net_arch"]), int(ckpt.config["obs_dim"]))
        actor.load_state_dict(sd, strict=True)
        pol = cls(actor, "residual", ckpt.config, ckpt.meta)
        pol.env_config = env
        return pol


def make_sac(env_cfg, agent: SACResidualConfig, seed: int, device: str = "cpu"):
    """A fresh SB3 SAC of ``agent``'s settings on ``agent.num_envs`` arms of ``env_cfg`` (an ArmBatch VecEnv)."""
    from irobotics.envs.arm.batch import make_vec_env

    return sac_on(make_vec_env(env_cfg, agent.num_envs, seed), agent, seed, device)


def train_sac_arm(env_cfg, agent: SACResidualConfig, seed: int, progress: bool = True, log=None,
                  state_dir: Path | None = None, log_every: int = 1000, tb_dir=None, device: str = "cpu") -> tuple[ArmResidualPolicy, dict]:
    """Train the residual on ``device``; snapshots every ``agent.save_every`` transitions in ``state_dir`` (resumable)."""
    import torch

    from irobotics.agents.common.sb3 import learn_resumable, progress_callback
    from irobotics.envs.arm.batch import ArmBatch

    obs_dim = ArmBatch.obs_dim_of(env_cfg)
    cb = progress_callback(agent.total_timesteps, "sac_arm_residual", progress, time_limit_s=agent.time_limit_min * 60, log=log,
                           log_every=log_every)
    try:
        model, prog = learn_resumable(lambda: make_sac(env_cfg, agent, seed, device), agent.total_timesteps, state_dir, callback=cb,
                                      save_every=agent.save_every, extra_state=cb.state, on_resume=cb.restore, tb_dir=tb_dir)
    finally:
        cb.close()
    actor = build_arm_actor(list(agent.net_arch), obs_dim)
    actor.load_state_dict({k: v.cpu() for k, v in model.actor.state_dict().items()}, strict=True)
    extra = cb.state() if hasattr(cb, "t0") else prog.get("extra", {})
    summary = {"timesteps": int(model.num_timesteps), "wall_s": float(extra.get("elapsed_s", 0.0)),
               "episode_returns": list(extra.get("episode_returns", [])), "torch_threads": torch.get_num_threads(),
               "resumed_at": int(prog["resumed_at"])}
    return ArmResidualPolicy(actor, "residual"), summary
