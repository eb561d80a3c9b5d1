"""What ``train.py`` and ``eval.py`` do once Hydra has composed the config."""

from __future__ import annotations

import logging
import os
import random
import sys
from pathlib import Path

import numpy as np
import yaml
from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from irobotics.config import RunConfig, run_lock_holder, validate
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


class Failure(Exception):
    """A user-facing failure: one line on stderr and an exit code (2: bad input or files, 1: training diverged or the
    machine failed us)."""

    def __init__(self, message: str, code: int = 2):
        super().__init__(message)
        self.code = code


ERROR_FILE = "error.txt"  # a failed sweep point's one-line error, in its folder (read by SweepReport)


def _multirun() -> bool:
    from hydra.core.hydra_config import HydraConfig
    from hydra.types import RunMode

    try:
        return HydraConfig.get().mode == RunMode.MULTIRUN
    except ValueError:  # no Hydra (called from Python)
        return False


def _os_error(exc: OSError, where: Path) -> Failure:
    import errno

    full = exc.errno in (errno.ENOSPC, errno.EDQUOT)
    what = {errno.ENOSPC: "the disk is full", errno.EDQUOT: "the disk quota is exceeded", errno.EACCES: "permission denied",
            errno.EPERM: "permission denied", errno.EROFS: "the file system is read-only",
            errno.ENOTDIR: "a part of the path is a file, not a folder"}.get(exc.errno, exc.strerror or str(exc))
    name = exc.filename or where
    advice = "free some space or choose another folder" if full else "choose a writable folder"
    return Failure(f"OSError: cannot write {name}: {what}; {advice} with paths.run_root=...")


def main(cfg: DictConfig, mode: str) -> dict | None:
    """Validate, build the run directory, dispatch to the task (``train(cfg, run)`` or
    ``evaluate(cfg, run, checkpoint=cfg.checkpoint)``); one-line errors on stderr for bad input. In a sweep
    (``-m``) a failing point writes its error into its folder (``error.txt``) and the sweep goes on;
    :class:`SweepReport` lists the failed points at the end and exits non-zero."""
    sweep = _multirun()
    try:
        return _main(cfg, mode)
    except Failure as exc:
        message, code = str(exc), exc.code
    except Exception as exc:  # in a sweep, a bug in one point must not stop the others: logged with its traceback
        if not sweep:
            raise
        log.exception("this sweep point failed")
        message, code = f"{type(exc).__name__}: {' '.join(str(exc).split())}", 1
    sys.stderr.write(message + "\n")
    if not sweep:
        sys.exit(code)
    try:
        out = output_dir()
        out.mkdir(parents=True, exist_ok=True)
        (out / ERROR_FILE).write_text(message + "\n")
    except OSError:
        log.error("could not write %s into the sweep point's folder", ERROR_FILE)
    return None


def _main(cfg: DictConfig, mode: str) -> dict:
    from irobotics.agents.common.device import resolve_device
    from irobotics.tasks import get_task

    try:
        typed: RunConfig = validate(cfg)
        task = get_task(typed.task)
        resolve_device(typed.device)  # device=cuda without CUDA: a config error before anything is written
    except ConfigError as exc:
        raise Failure(f"config error: {exc}") from exc
    import torch

    torch.set_num_threads(typed.num_threads)
    seed_everything(typed.seed)
    out = output_dir()
    if not typed.resume and (out / "config.yaml").exists():
        raise Failure(f"config error: hydra.run.dir: {out} already holds a run (its config.yaml); resume it with "
                      f"resume={out} or choose another folder")
    resolved = OmegaConf.to_container(cfg, resolve=True)
    if typed.resume and (out / "config.yaml").exists():  # checked before anything of the run is written
        try:
            saved = yaml.safe_load((out / "config.yaml").read_text()) or {}
            if not isinstance(saved, dict):
                raise ValueError(f"a mapping expected, got {type(saved).__name__}")
        except (OSError, ValueError, yaml.YAMLError) as exc:
            raise Failure(f"CheckpointError: resume={typed.resume}: {out / 'config.yaml'} is malformed: {' '.join(str(exc).split())}") from exc
        refused, budget = resume_changes(saved, resolved)
        if refused:
            raise Failure(f"config error: resume={typed.resume}: a resumed run keeps its settings; these differ: " + "; ".join(refused))
        for change in budget:
            log.info("resume with another budget: %s", change)
    try:
        run = Run(out, resolved, tensorboard=typed.logger.enabled and typed.logger.name == "tensorboard", log_every=typed.logger.log_every)
    except CheckpointError as exc:  # the folder's lock: another process writes this run (nothing of it was touched)
        raise Failure(f"config error: {'resume' if typed.resume else 'hydra.run.dir'}: {exc}") from exc
    except OSError as exc:
        raise _os_error(exc, out) from exc
    try:
        metrics = task.train(typed, run) if mode == "train" else task.evaluate(typed, run, checkpoint=typed.checkpoint)
    except (ConfigError, CheckpointError, DataError) as exc:
        raise Failure(f"{type(exc).__name__}: {exc}") from exc
    except DivergenceError as exc:  # training diverged: nothing of the diverged model was saved
        raise Failure(f"{type(exc).__name__}: {exc}", code=1) from exc
    except OSError as exc:  # the disk filled up, the folder became unwritable: nothing half-written is kept as done
        raise _os_error(exc, out) from exc
    finally:
        run.close()
    log.info("run directory: %s", run.dir)
    if (run.dir / "report.md").exists():
        log.info("report: %s", run.dir / "report.md")
    return metrics


def _check_writable(folder: Path) -> None:
    """Create ``folder`` and a file in it, or fail with one line naming it (before Hydra writes its own files)."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        failure = _os_error(exc, folder)
        sys.stderr.write(f"{failure}\n")
        sys.exit(failure.code)


def _check_free(folder: Path) -> None:
    """A run folder that another process writes (it holds the folder's lock, :func:`irobotics.config.claim_run`):
    one line naming the holder, before Hydra writes its ``.hydra/`` files and log into that process's folder."""
    holder = run_lock_holder(folder)
    if holder is not None:
        sys.stderr.write(f"config error: hydra.run.dir: {folder} is in use by {holder}: a run folder has one writer at a time; "
                         "wait for it to finish (or stop it), then resume\n")
        sys.exit(2)


class OutputCheck(Callback):
    """Hydra callback: the run folder (or the sweep folder) must be writable and no other process's run; one line
    naming it otherwise, before Hydra's own traceback would."""

    def __init__(self, **_):
        pass

    def on_run_start(self, config: DictConfig, **kwargs) -> None:
        folder = Path(str(config.hydra.run.dir))
        _check_free(folder)
        _check_writable(folder)

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        _check_writable(Path(str(config.hydra.sweep.dir)))


class SweepReport(Callback):
    """Hydra callback of ``train.py -m`` / ``eval.py -m``: at the end of a sweep, the points that failed (their
    folders hold ``error.txt``), with their errors, and a non-zero exit when any did."""

    def __init__(self, **_):
        pass

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        root = Path(str(config.hydra.sweep.dir))
        points = sorted(p.parent.parent for p in root.glob("**/.hydra/overrides.yaml"))
        failed = [(p, (p / ERROR_FILE).read_text().strip()) for p in points if (p / ERROR_FILE).exists()]
        if not failed:
            log.info("sweep: all %d points finished (%s)", len(points), root)
            return
        lines = [f"sweep: {len(failed)} of {len(points)} points failed ({root}):"]
        lines += [f"  {p.relative_to(root)}: {err}" for p, err in failed]
        sys.stderr.write("\n".join(lines) + "\n")
        sys.exit(1)
