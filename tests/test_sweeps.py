"""Sweeps (``-m``): a failing point does not stop the others, the failed ones are listed at the end with a non-zero
exit, and each point's folder is named by the overrides the sweep varies."""

import os
import subprocess
import sys

import pytest

from irobotics.config import sweep_subdir

from .conftest import ROOT

SHORT_ARM = ("experiment=arm_force_regulation", "env.press_time=0.3", "env.hold_after=0.2", "env.steady_window=0.1", "progress=false")


@pytest.mark.slow
def test_a_failing_point_does_not_stop_the_sweep_and_is_reported(tmp_path):
    env = dict(os.environ, PYTHONWARNINGS="ignore", HYDRA_FULL_ERROR="0")
    proc = subprocess.run([sys.executable, str(ROOT / "eval.py"), "-m", *SHORT_ARM, f"paths.run_root={tmp_path}", "seed=0,-1,1"],
                          cwd=ROOT, capture_output=True, text=True, timeout=400, env=env)
    assert proc.returncode == 1, proc.stderr[-3000:]
    (sweep,) = (tmp_path / "arm_force_regulation").glob("multirun_eval_*")
    points = sorted(p.name for p in sweep.iterdir() if p.is_dir())
    assert points == ["0_seed=0", "1_seed=-1", "2_seed=1"]
    assert (sweep / "0_seed=0" / "metrics.json").exists() and (sweep / "2_seed=1" / "metrics.json").exists()  # the point after the failure ran
    assert not (sweep / "1_seed=-1" / "metrics.json").exists()
    error = "config error: seed: seeds must be in [0, 2**63), got -1"
    assert (sweep / "1_seed=-1" / "error.txt").read_text().strip() == error
    assert f"sweep: 1 of 3 points failed ({sweep}):\n  1_seed=-1: {error}" in proc.stderr


@pytest.mark.slow
def test_the_run_callbacks_implement_every_hook_hydra_calls(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONWARNINGS"}
    proc = subprocess.run([sys.executable, str(ROOT / "eval.py"), *SHORT_ARM, f"paths.run_root={tmp_path}"],
                          cwd=ROOT, capture_output=True, text=True, timeout=400, env=env)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "Callback" not in proc.stderr, proc.stderr[-3000:]  # Hydra warns for each hook a callback lacks


def test_sweep_folder_names():
    assert sweep_subdir(3, ["seed=1", "agent.lr=0.1"], "/nonexistent", "agent.lr=0.1,seed=1") == "3_agent.lr=0.1,seed=1"
    assert sweep_subdir(0, [], "/nonexistent", "data.path=/a/b") == "0_data.path=_a_b"  # never a nested folder
    long = ",".join(f"agent.key{i}=value{i}" for i in range(20))
    name = sweep_subdir(1, [], "/nonexistent", long)
    assert len(name) < 140 and name.startswith("1_agent.key0=value0") and name != sweep_subdir(1, [], "/nonexistent", long + "x")


def test_sweep_folder_names_keep_only_the_swept_keys(tmp_path):
    (tmp_path / "multirun.yaml").write_text("hydra:\n  overrides:\n    task: [experiment=x, 'seed=0,1', agent.lr=0.1, 'env.kappa=range(0,3)']\n")
    name = sweep_subdir(4, ["experiment=x", "seed=1", "agent.lr=0.1", "env.kappa=2"], str(tmp_path), "agent.lr=0.1,env.kappa=2,seed=1")
    assert name == "4_env.kappa=2,seed=1"
