"""Hydra entry points: local multirun (joblib) and the SLURM launcher config (submitit)."""

import json

import pytest

from .conftest import TINY_DDQN


@pytest.mark.slow
def test_joblib_multirun_runs_every_seed(cli, tmp_path):
    proc = cli("train.py", "-m", "seed=0,1", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", *TINY_DDQN,
               f"paths.run_root={tmp_path}", timeout=600)
    runs = sorted(tmp_path.glob("homeostatic_ddqn/multirun_*/*_seed*"))
    assert [r.name for r in runs] == ["0_seed=0", "1_seed=1"], proc.stdout[-2000:]  # named by the swept override
    metrics = [json.loads((r / "metrics.json").read_text()) for r in runs]
    assert all((r / "checkpoint" / "model.safetensors").is_file() for r in runs)
    assert metrics[0]["rsr"] != metrics[1]["rsr"] or metrics[0]["mean_reward"] != metrics[1]["mean_reward"]


def test_submitit_slurm_launcher_composes(cli):
    out = cli("train.py", "hydra/launcher=submitit_slurm", "hydra.launcher.partition=gpu", "--cfg", "hydra").stdout
    assert "submitit_slurm" in out and "partition: gpu" in out
