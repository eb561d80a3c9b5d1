"""Train the SB3 SAC residual on the batched omni env (:func:`irobotics.envs.omni.envs.make_vec_env`)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from irobotics.agents.residual.config import SACResidualConfig
from irobotics.agents.residual.policy import ResidualPolicy, build_actor
from irobotics.envs.omni.config import OmniConfig


def make_sac(env_cfg: OmniConfig, agent: SACResidualConfig, seed: int, base: str = "smc", device: str = "cpu"):
    """A fresh SB3 SAC of ``agent``'s settings on ``agent.num_envs`` robots of ``env_cfg`` with ``env.base = base``."""
    from irobotics.envs.omni.envs import make_vec_env

    return sac_on(make_vec_env(replace(env_cfg, base=base), agent.num_envs, seed), agent, seed, device)


def sac_on(venv, agent: SACResidualConfig, seed: int, device: str = "cpu"):
    """A fresh SB3 SAC of ``agent``'s settings on the batched ``venv`` (the omni robots or the RA605 arms)."""
    from stable_baselines3 import SAC

    ent = agent.ent_coef if agent.ent_coef.startswith("auto") else float(agent.ent_coef)
    return SAC("MlpPolicy", venv, learning_rate=agent.lr, buffer_size=agent.buffer_size,
               learning_starts=agent.learning_starts, batch_size=agent.batch_size, gamma=agent.gamma, tau=agent.tau,
               train_freq=agent.train_freq, gradient_steps=agent.gradient_steps, ent_coef=ent,
               target_entropy=agent.target_entropy, policy_kwargs={"net_arch": list(agent.net_arch)}, seed=seed,
               verbose=0, device=device)


def train_sac(env_cfg: OmniConfig, agent: SACResidualConfig, seed: int, base: str = "smc", progress: bool = True,
              log=None, state_dir: Path | None = None, device: str = "cpu", log_every: int = 1000,
              tb_dir: str | Path | None = None) -> tuple[ResidualPolicy, dict]:
    """Train one SAC policy on ``base`` (smc: the residual; none: the RL policy alone) on ``device``. With a
    ``state_dir`` the model and replay buffer are snapshotted (without pickle) every ``agent.save_every``
    transitions and a rerun on the same directory resumes (:func:`irobotics.agents.common.sb3.learn_resumable`).
    Scalars every ``log_every`` transitions: ``log(tag, value, step)`` and SB3's own into ``tb_dir``."""
    import torch

    from irobotics.agents.common.sb3 import learn_resumable, progress_callback

    cb = progress_callback(agent.total_timesteps, f"sac_{base}", progress, time_limit_s=agent.time_limit_min * 60, log=log,
                           log_every=log_every)
    try:
        model, prog = learn_resumable(lambda: make_sac(env_cfg, agent, seed, base, device), agent.total_timesteps, state_dir,
                                      callback=cb, save_every=agent.save_every, extra_state=cb.state, on_resume=cb.restore,
                                      tb_dir=tb_dir)
    finally:
        cb.close()
    actor = build_actor(list(agent.net_arch), env_cfg.dhat_lead)
    actor.load_state_dict({k: v.cpu() for k, v in model.actor.state_dict().items()}, strict=True)
    extra = cb.state() if hasattr(cb, "t0") else prog.get("extra", {})  # a finished snapshot trains nothing
    summary = {"base": base, "timesteps": int(model.num_timesteps), "wall_s": float(extra.get("elapsed_s", 0.0)),
               "episode_returns": list(extra.get("episode_returns", [])), "torch_threads": torch.get_num_threads(),
               "resumed_at": int(prog["resumed_at"])}
    return ResidualPolicy(actor, "residual" if base != "none" else "rl_only"), summary
