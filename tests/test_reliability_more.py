"""Robustness of the run folder, continued (issue 40): eval's and the sweeps' folders checked like train's before
Hydra creates anything, a locked run folder refused in one line by the command line, and the SAC residual's sizes
bounded by the machine's memory like the DQN agents'."""

import os
import re
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from irobotics.errors import ConfigError

from .conftest import ROOT, TINY_DDQN
from .test_reliability_checkpoint import ENV, compose_train, holder, one_line, tree

EMPTY_ROOT = "config error: paths.run_root: must name a folder, got '' (an empty one would put the runs at the file system's root)"


def _fs_root_unchanged(before: list[str], experiment: str) -> bool:
    """Whether the file system's root is as it was; what a run made there (``/EXPERIMENT``) is removed again."""
    after = sorted(os.listdir("/"))
    if after == before:
        return True
    made = Path("/") / experiment
    if experiment not in before and made.is_dir():
        shutil.rmtree(made)
    return False


# -- 1. eval's run folder, and the sweep folders, go through the run_dir resolver ----------------------------------
@pytest.mark.parametrize("argv", [
    ("eval.py", "experiment=homeostatic_ddqn"),
    ("eval.py", "experiment=omni_residual"),
    ("eval.py", "-m", "experiment=homeostatic_ddqn", "seed=0,1"),
    ("train.py", "-m", "experiment=homeostatic_ddqn", "seed=0,1"),
], ids=["eval", "eval_omni", "eval_sweep", "train_sweep"])
def test_an_empty_run_root_creates_nothing_at_the_file_system_root(argv):
    script, *args = argv
    experiment = next(a.split("=", 1)[1] for a in args if a.startswith("experiment="))
    before = sorted(os.listdir("/"))
    out = subprocess.run([sys.executable, str(ROOT / script), *args, "paths.run_root="], capture_output=True, text=True,
                         cwd=ROOT, env=ENV, timeout=120)
    assert _fs_root_unchanged(before, experiment), f"{script} {args} made /{experiment}"
    assert out.returncode == 2 and one_line(out.stderr) == EMPTY_ROOT


@pytest.mark.parametrize("name, prefix", [("train", ""), ("eval", "eval_")])
def test_a_run_root_is_passed_through_to_the_run_and_sweep_folders(name, prefix):
    """``<run_root>/<experiment>/<date>_<tag>`` (eval: ``eval_<date>_<tag>``), sweeps ``multirun_...``, as before."""
    from hydra import compose, initialize_config_dir

    from irobotics.schemas import register_all

    register_all()
    with initialize_config_dir(str(ROOT / "configs"), version_base="1.3"):
        cfg = compose(config_name=name, overrides=["experiment=omni_residual", "paths.run_root=somewhere"], return_hydra_config=True)
    date = r"\d{4}-\d\d-\d\d_\d\d-\d\d-\d\d\.\d{6}_[0-9a-f]{6}"
    assert re.fullmatch(rf"somewhere/omni_residual/{prefix}{date}", cfg.hydra.run.dir), cfg.hydra.run.dir
    assert re.fullmatch(rf"somewhere/omni_residual/multirun_{prefix}{date}", cfg.hydra.sweep.dir), cfg.hydra.sweep.dir


# -- 2. a run folder another process writes: one line from the command line, nothing of it touched -------------------
@pytest.mark.parametrize("script", ["train.py", "eval.py"])
def test_a_run_folder_another_process_writes_is_one_line_and_left_as_it_was(tmp_path, script):
    folder = tmp_path / "run"
    folder.mkdir()
    proc = holder(folder)
    try:
        before = tree(folder)
        out = subprocess.run([sys.executable, str(ROOT / script), *TINY_DDQN, "logger.enabled=false", f"hydra.run.dir={folder}"],
                             capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=120)
        assert tree(folder) == before  # no .hydra/, no log, no config.yaml written into the holder's folder
    finally:
        proc.kill()
        proc.wait()
    assert out.returncode == 2
    assert re.fullmatch(rf"config error: hydra.run.dir: {re.escape(str(folder))} is in use by pid {proc.pid} on host "
                        rf"{re.escape(socket.gethostname())} \(since \S+\): a run folder has one writer at a time; "
                        r"wait for it to finish \(or stop it\), then resume", one_line(out.stderr))


def test_a_lock_taken_after_the_checks_is_one_line_with_the_config_error_code(tmp_path, monkeypatch, capsys):
    """The lock taken by Run() itself (another process claimed the folder between Hydra's check and the run's start)."""
    import torch

    from irobotics import cli

    monkeypatch.setattr(cli, "seed_everything", lambda seed: None)  # (the run's seeding and threads: not this process's)
    monkeypatch.setattr(torch, "set_num_threads", lambda n: None)
    cfg = _composed("paths.run_root=" + str(tmp_path / "runs"), *TINY_DDQN, "logger.enabled=false")
    folder = tmp_path / "run"
    folder.mkdir()
    monkeypatch.setattr(cli, "output_dir", lambda: folder)
    proc = holder(folder)
    try:
        with pytest.raises(SystemExit) as exit_:
            cli.main(cfg, mode="train")
    finally:
        proc.kill()
        proc.wait()
    assert exit_.value.code == 2
    line = one_line(capsys.readouterr().err)
    assert line.startswith(f"config error: hydra.run.dir: {folder} is in use by pid {proc.pid} on host "), line
    assert sorted(p.name for p in folder.iterdir()) == [".lock"]  # config.yaml not written


def _composed(*overrides: str):
    from hydra import compose, initialize_config_dir

    from irobotics.schemas import register_all

    register_all()
    with initialize_config_dir(str(ROOT / "configs"), version_base="1.3"):
        return compose(config_name="train", overrides=list(overrides))


# -- 3. the SAC residual's sizes are bounded by the machine's memory ------------------------------------------------
RESIDUAL = ["omni_residual", "omni_residual_unmodelled", "arm_residual_force", "arm_residual_surface"]
HUGE = [("agent.num_envs=100000000000", "agent.num_envs", "robots, about 1024 B each"),
        ("agent.buffer_size=1000000000000", "agent.buffer_size", "the replay buffer, 184 B a transition"),
        ("agent.net_arch=[400000,400000]", "agent.net_arch", "the actor and twin critics of 480032000008 weights, 5 copies"),
        ("agent.batch_size=100000000000", "agent.batch_size", "each batch's samples and activations")]


@pytest.mark.parametrize("experiment", RESIDUAL)
@pytest.mark.parametrize("override, field, what", HUGE, ids=[h[1] for h in HUGE])
def test_residual_sizes_beyond_the_machine_are_refused_with_the_estimate(experiment, override, field, what):
    with pytest.raises(ConfigError, match=rf"^{re.escape(field)}: the run would need about [0-9.]+ [KMGTP]iB of memory "
                                          rf"\([0-9.]+ [KMGTP]iB for .*{re.escape(what)}\), more than this machine's "
                                          rf"[0-9.]+ [KMGTP]iB; lower {re.escape(field)}$"):
        compose_train(f"experiment={experiment}", override)


@pytest.mark.parametrize("experiment", RESIDUAL)
def test_the_published_residual_configs_fit_the_machine(experiment):
    from irobotics.agents.residual.config import SACResidualConfig

    assert isinstance(compose_train(f"experiment={experiment}").agent, SACResidualConfig)
