"""Train the SB3 SAC residual on the batched omni env (:func:`irobotics.envs.omni.envs.make_vec_env`)."""

from __future__ import annotations

import time
from dataclasses import replace

from irobotics.agents.residual.config import SACResidualConfig
from irobotics.agents.residual.policy import ResidualPolicy, build_actor
from irobotics.envs.omni.config import OmniConfig


def _callback(total: int, limit_s: float, progress: bool, desc: str, log=None, log_every: int = 10_000):
    from stable_baselines3.common.callbacks import BaseCallback
    from tqdm.auto import tqdm

    class Callback(BaseCallback):
        def _on_training_start(self) -> None:
            self.t0 = time.perf_counter()
            self.bar = tqdm(total=total, desc=desc, unit="step", disable=not progress, mininterval=5)
            self.returns: list[float] = []
            self.last_log = 0

        def _on_step(self) -> bool:
            n = self.training_env.num_envs
            self.bar.update(n)
            for info in self.locals.get("infos", []):
                if "episode" in info:
                    self.returns.append(info["episode"]["r"])
            if log is not None and self.num_timesteps - self.last_log >= log_every and self.returns:
                self.last_log = self.num_timesteps
                log(f"{desc}/episode_return", sum(self.returns[-64:]) / len(self.returns[-64:]), self.num_timesteps)
            return time.perf_counter() - self.t0 < limit_s

        def _on_training_end(self) -> None:
            self.bar.close()
            self.elapsed = time.perf_counter() - self.t0

    return Callback()


def train_sac(env_cfg: OmniConfig, agent: SACResidualConfig, seed: int, base: str = "smc", progress: bool = True,
              log=None) -> tuple[ResidualPolicy, dict]:
    """Train one SAC policy on ``base`` (smc: the residual; none: the RL policy alone)."""
    import torch
    from stable_baselines3 import SAC

    from irobotics.envs.omni.envs import make_vec_env

    cfg = replace(env_cfg, base=base)
    venv = make_vec_env(cfg, agent.num_envs, seed)
    ent = agent.ent_coef if agent.ent_coef.startswith("auto") else float(agent.ent_coef)
    model = SAC("MlpPolicy", venv, learning_rate=agent.lr, buffer_size=agent.buffer_size,
                learning_starts=agent.learning_starts, batch_size=agent.batch_size, gamma=agent.gamma, tau=agent.tau,
                train_freq=agent.train_freq, gradient_steps=agent.gradient_steps, ent_coef=ent,
                target_entropy=agent.target_entropy, policy_kwargs={"net_arch": list(agent.net_arch)}, seed=seed,
                verbose=0, device="cpu")
    cb = _callback(agent.total_timesteps, agent.time_limit_min * 60, progress, f"sac_{base}", log)
    model.learn(total_timesteps=agent.total_timesteps, callback=cb)
    actor = build_actor(list(agent.net_arch))
    actor.load_state_dict(model.actor.state_dict(), strict=True)
    summary = {"base": base, "timesteps": int(model.num_timesteps), "wall_s": float(cb.elapsed),
               "episode_returns": [float(r) for r in cb.returns], "torch_threads": torch.get_num_threads()}
    return ResidualPolicy(actor, "residual" if base != "none" else "rl_only"), summary
