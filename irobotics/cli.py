"""What ``train.py`` and ``eval.py`` do once Hydra has composed the config."""

from __future__ import annotations

import logging
import random
import sys
from pathlib import Path

import numpy as np
import yaml
from omegaconf import DictConfig, OmegaConf

from irobotics.config import RunConfig, validate
from irobotics.errors import CheckpointError, ConfigError, DataError, DivergenceError
from irobotics.run import Run, resume_changes

log = logging.getLogger(__name__)


def seed_everything(seed: int) -> None:
    import torch

    random.seed(seed)
    np.random.seed(seed % (1 << 32))
    torch.manual_seed(seed)


def output_dir() -> Path:
    from hydra.core.hydra_config import HydraConfig

    return Path(HydraConfig.get().runtime.output_dir)


def main(cfg: DictConfig, mode: str) -> dict:
    """Validate, build the run directory, dispatch to the task (``train(cfg, run)`` or
    ``evaluate(cfg, run, checkpoint=cfg.checkpoint)``); one-line errors on stderr for bad input."""
    from irobotics.agents.common.device import resolve_device
    from irobotics.tasks import get_task

    try:
        typed: RunConfig = validate(cfg)
        task = get_task(typed.task)
        resolve_device(typed.device)  # device=cuda without CUDA: a config error before anything is written
    except ConfigError as exc:
        sys.stderr.write(f"config error: {exc}\n")
        sys.exit(2)
    import torch

    torch.set_num_threads(typed.num_threads)
    seed_everything(typed.seed)
    out = output_dir()
    if not typed.resume and (out / "config.yaml").exists():
        sys.stderr.write(f"config error: hydra.run.dir: {out} already holds a run (its config.yaml); resume it with "
                         f"resume={out} or choose another folder\n")
        sys.exit(2)
    resolved = OmegaConf.to_container(cfg, resolve=True)
    if typed.resume and (out / "config.yaml").exists():  # checked before anything of the run is written
        refused, budget = resume_changes(yaml.safe_load((out / "config.yaml").read_text()) or {}, resolved)
        if refused:
            sys.stderr.write(f"config error: resume={typed.resume}: a resumed run keeps its settings; these differ: "
                             + "; ".join(refused) + "\n")
            sys.exit(2)
        for change in budget:
            log.info("resume with another budget: %s", change)
    run = Run(out, resolved, tensorboard=typed.logger.enabled and typed.logger.name == "tensorboard", log_every=typed.logger.log_every)
    try:
        metrics = task.train(typed, run) if mode == "train" else task.evaluate(typed, run, checkpoint=typed.checkpoint)
    except (ConfigError, CheckpointError, DataError) as exc:
        sys.stderr.write(f"{type(exc).__name__}: {exc}\n")
        sys.exit(2)
    except DivergenceError as exc:  # training diverged: nothing of the diverged model was saved
        sys.stderr.write(f"{type(exc).__name__}: {exc}\n")
        sys.exit(1)
    finally:
        run.close()
    log.info("run directory: %s", run.dir)
    if (run.dir / "report.md").exists():
        log.info("report: %s", run.dir / "report.md")
    return metrics
