"""``train.py`` / ``eval.py`` run in the test process (Hydra ``compose`` + :func:`irobotics.cli.main`, as
lightning-hydra-template's tests do), or in a subprocess where the test needs the real command line.

The in-process run does what ``@hydra.main`` does before the task starts: composes ``configs/train.yaml`` or
``eval.yaml`` with the overrides, resolves the run folder (``hydra.run.dir``), checks that it is writable
(:class:`irobotics.cli.OutputCheck`) and hands Hydra's config to :class:`HydraConfig`. Its result has the
``returncode``, ``stdout`` (the log lines, as Hydra's console handler prints them) and ``stderr`` (the one-line
errors) of a :class:`subprocess.CompletedProcess`. Command-line flags (``-m``, ``--help``, ``--cfg``) and runs
asked for with ``isolated=True`` start the real script.
"""

from __future__ import annotations

import contextlib
import copy
import io
import logging
import os
import random
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def _subprocess(script: str, args: tuple[str, ...], cwd: Path, timeout: int) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONWARNINGS="ignore", HYDRA_FULL_ERROR="0")
    return subprocess.run([sys.executable, str(ROOT / script), *args], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout, env=env)


def _inprocess(script: str, args: tuple[str, ...]) -> subprocess.CompletedProcess:
    import torch
    from hydra import compose, initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from hydra.core.hydra_config import HydraConfig
    from omegaconf import open_dict, read_write

    from irobotics import cli
    from irobotics.config import register_resolvers
    from irobotics.schemas import register_all

    register_all()
    register_resolvers()
    mode = "train" if Path(script).name == "train.py" else "eval"
    out, err = io.StringIO(), io.StringIO()
    handler = logging.StreamHandler(out)
    handler.setFormatter(logging.Formatter("[%(asctime)s][%(name)s][%(levelname)s] - %(message)s"))
    root = logging.getLogger()
    level, threads = root.level, torch.get_num_threads()
    states = random.getstate(), np.random.get_state(), torch.get_rng_state()
    code = 0
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(ROOT / "configs"), version_base="1.3"), \
                contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            cfg = compose(config_name=mode, overrides=list(args), return_hydra_config=True)
            run_dir = str(cfg.hydra.run.dir)
            with open_dict(cfg):
                cfg.hydra.runtime.output_dir = run_dir
            HydraConfig.instance().set_config(cfg)
            root.addHandler(handler)
            root.setLevel(logging.INFO)
            try:
                cli._check_writable(Path(run_dir))
                task_cfg = copy.deepcopy(cfg)  # what @hydra.main hands on: the config without its hydra node
                with read_write(task_cfg), open_dict(task_cfg):
                    del task_cfg["hydra"]
                cli.main(task_cfg, mode=mode)
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else 1
    except Exception as exc:  # noqa: BLE001 - a composition error: one line and exit code 1, as Hydra's command line
        err.write(f"{type(exc).__name__}: {exc}\n")
        code = 1
    finally:
        root.removeHandler(handler)
        root.setLevel(level)
        torch.set_num_threads(threads)
        random.setstate(states[0])
        np.random.set_state(states[1])
        torch.set_rng_state(states[2])
        GlobalHydra.instance().clear()
    return subprocess.CompletedProcess([script, *args], code, out.getvalue(), err.getvalue())


def run_cli(script: str, *args: str, cwd: Path = ROOT, check: bool = True, timeout: int = 300,
            isolated: bool = False) -> subprocess.CompletedProcess:
    """Run ``script`` (``train.py`` / ``eval.py``) with ``args`` (``isolated``: in a subprocess); ``check``: a non-zero
    exit fails the test with its output."""
    real = isolated or cwd != ROOT or any(a.startswith("-") for a in args)
    proc = _subprocess(script, args, cwd, timeout) if real else _inprocess(script, args)
    if check and proc.returncode != 0:
        raise AssertionError(f"{script} {' '.join(args)} failed ({proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc
