"""Train the SB3 SAC residual on the batched omni env (:func:`irobotics.envs.omni.envs.make_vec_env`)."""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path

from irobotics.agents.residual.config import SACResidualConfig
from irobotics.agents.residual.policy import ResidualPolicy, build_actor
from irobotics.envs.omni.config import OmniConfig


def _callback(total: int, limit_s: float, progress: bool, desc: str, log=None, log_every: int = 10_000):
    """Progress bar, episode returns, TensorBoard scalars and a wall-clock cap; it survives several
    ``learn`` calls (resumable chunks) and a resume (:meth:`restore`)."""
    from stable_baselines3.common.callbacks import BaseCallback
    from tqdm.auto import tqdm

    class Callback(BaseCallback):
        returns: list[float]
        elapsed_before = 0.0  # wall-clock of the runs before a resume

        def restore(self, extra: dict) -> None:
            self.returns = list(extra.get("episode_returns", []))
            self.elapsed_before = float(extra.get("elapsed_s", 0.0))

        def state(self) -> dict:
            return {"episode_returns": [float(r) for r in self.returns], "elapsed_s": self.elapsed}

        def _on_training_start(self) -> None:
            if getattr(self, "bar", None) is None:  # first chunk of this process
                self.t0 = time.perf_counter() - self.elapsed_before
                self.bar = tqdm(total=total, initial=self.model.num_timesteps, desc=desc, unit="step", disable=not progress,
                                mininterval=5)
                if not hasattr(self, "returns"):
                    self.returns = []
                self.last_log = self.model.num_timesteps

        @property
        def elapsed(self) -> float:
            return time.perf_counter() - self.t0

        def _on_step(self) -> bool:
            n = self.training_env.num_envs
            self.bar.update(n)
            for info in self.locals.get("infos", []):
                if "episode" in info:
                    self.returns.append(info["episode"]["r"])
            if log is not None and self.num_timesteps - self.last_log >= log_every and self.returns:
                self.last_log = self.num_timesteps
                log(f"{desc}/episode_return", sum(self.returns[-64:]) / len(self.returns[-64:]), self.num_timesteps)
            return self.elapsed < limit_s

        def close(self) -> None:
            if getattr(self, "bar", None) is not None:
                self.bar.close()

    return Callback()


def train_sac(env_cfg: OmniConfig, agent: SACResidualConfig, seed: int, base: str = "smc", progress: bool = True,
              log=None, state_dir: Path | None = None) -> tuple[ResidualPolicy, dict]:
    """Train one SAC policy on ``base`` (smc: the residual; none: the RL policy alone). With a
    ``state_dir`` the model and replay buffer are snapshotted every ``agent.save_every`` transitions and
    a rerun on the same directory resumes (:func:`irobotics.agents.sb3_resume.learn_resumable`)."""
    import torch
    from stable_baselines3 import SAC

    from irobotics.agents.sb3_resume import learn_resumable
    from irobotics.envs.omni.envs import make_vec_env

    cfg = replace(env_cfg, base=base)
    venv = make_vec_env(cfg, agent.num_envs, seed)
    ent = agent.ent_coef if agent.ent_coef.startswith("auto") else float(agent.ent_coef)

    def make_model():
        return SAC("MlpPolicy", venv, learning_rate=agent.lr, buffer_size=agent.buffer_size,
                   learning_starts=agent.learning_starts, batch_size=agent.batch_size, gamma=agent.gamma, tau=agent.tau,
                   train_freq=agent.train_freq, gradient_steps=agent.gradient_steps, ent_coef=ent,
                   target_entropy=agent.target_entropy, policy_kwargs={"net_arch": list(agent.net_arch)}, seed=seed,
                   verbose=0, device="cpu")

    cb = _callback(agent.total_timesteps, agent.time_limit_min * 60, progress, f"sac_{base}", log)
    try:
        model, prog = learn_resumable(make_model, SAC, venv, agent.total_timesteps, state_dir, callback=cb,
                                      save_every=agent.save_every, extra_state=cb.state, on_resume=cb.restore)
    finally:
        cb.close()
    actor = build_actor(list(agent.net_arch), env_cfg.dhat_lead)
    actor.load_state_dict(model.actor.state_dict(), strict=True)
    extra = cb.state() if hasattr(cb, "t0") else prog.get("extra", {})  # a finished snapshot trains nothing
    summary = {"base": base, "timesteps": int(model.num_timesteps), "wall_s": float(extra.get("elapsed_s", 0.0)),
               "episode_returns": list(extra.get("episode_returns", [])), "torch_threads": torch.get_num_threads(),
               "resumed_at": int(prog["resumed_at"])}
    return ResidualPolicy(actor, "residual" if base != "none" else "rl_only"), summary
