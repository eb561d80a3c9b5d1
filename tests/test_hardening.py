"""Run machinery under crafted files, kills, parallel launches and odd overrides."""

import hashlib
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from hydra import compose, initialize_config_dir

from irobotics.checkpoint import META, WEIGHTS, read_checkpoint, save_checkpoint
from irobotics.config import validate
from irobotics.errors import CheckpointError, ConfigError
from irobotics.run import Run
from irobotics.schemas import register_all
from tests.conftest import run_dir_of

ROOT = Path(__file__).resolve().parents[1]
SHORT_ARM = ("experiment=arm_force_regulation", "env.press_time=0.3", "env.hold_after=0.2", "env.steady_window=0.1", "progress=false")


def compose_train(*overrides: str):
    register_all()
    with initialize_config_dir(str(ROOT / "configs"), version_base="1.3"):
        return validate(compose(config_name="train", overrides=list(overrides)))


# -- checkpoints ------------------------------------------------------------------------------------
def test_non_finite_weights_are_refused_at_save_and_at_load(tmp_path):
    good = {"w": torch.ones(3)}
    for bad in (float("nan"), float("inf")):
        with pytest.raises(CheckpointError, match=r"tensor 'w' holds non-finite values"):
            save_checkpoint(tmp_path / "c", {"w": torch.tensor([1.0, bad])}, {}, kind="fss_cnn", experiment="x", step=0)
        assert not (tmp_path / "c").exists()
    # a crafted checkpoint whose checksums match but whose weights are NaN
    from safetensors.torch import save_file

    path = save_checkpoint(tmp_path / "d", good, {}, kind="fss_cnn", experiment="x", step=0)
    save_file({"w": torch.tensor([float("nan"), 1.0, 1.0])}, str(path / WEIGHTS))
    meta = json.loads((path / META).read_text())
    meta["sha256"][WEIGHTS] = hashlib.sha256((path / WEIGHTS).read_bytes()).hexdigest()
    (path / META).write_text(json.dumps(meta))
    with pytest.raises(CheckpointError, match=r"model.safetensors: tensor 'w' holds non-finite values"):
        read_checkpoint(path)


def test_a_kill_between_the_two_renames_is_recovered_and_leftovers_cleaned(tmp_path):
    path = save_checkpoint(tmp_path / "ckpt", {"w": torch.ones(2)}, {}, kind="fss_cnn", experiment="x", step=1)
    os.replace(path, tmp_path / ".ckpt.old-4242")  # the first rename happened, the second did not
    (tmp_path / ".ckpt.tmp-abc").mkdir()  # and a half-written new copy
    assert not path.exists()
    assert read_checkpoint(path).meta["step"] == 1  # the old copy is put back
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ckpt"]
    # the same for a run's train state, found by resume
    run = Run(tmp_path / "run", {"seed": 0}, tensorboard=False)
    run.save_train_state({"step": 7, "t": torch.zeros(2)})
    os.replace(run.state_dir, run.dir / ".train_state.old-99")
    assert Run(run.dir, tensorboard=False).load_train_state()["step"] == 7
    assert not list(run.dir.glob(".train_state*"))


def test_saved_files_are_readable_by_the_group(tmp_path):
    old = os.umask(0o022)
    try:
        path = save_checkpoint(tmp_path / "ckpt", {"w": torch.ones(2)}, {}, kind="fss_cnn", experiment="x", step=1)
    finally:
        os.umask(old)
    assert path.stat().st_mode & 0o050 == 0o050  # the folder: group read + search
    for f in path.iterdir():
        assert f.stat().st_mode & 0o040, f"{f.name} is not group-readable"


# -- run folders --------------------------------------------------------------------------------------
@pytest.mark.slow
def test_parallel_launches_get_their_own_folders_and_a_used_folder_is_refused(tmp_path, cli):
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    procs = [subprocess.Popen([sys.executable, str(ROOT / "eval.py"), *SHORT_ARM, f"paths.run_root={tmp_path}"], cwd=ROOT,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env) for _ in range(2)]
    outs = [p.communicate(timeout=300) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], outs
    dirs = [run_dir_of(subprocess.CompletedProcess([], 0, out, err)) for out, err in outs]
    assert dirs[0] != dirs[1] and all((d / "metrics.json").exists() for d in dirs)
    again = cli("eval.py", *SHORT_ARM, f"hydra.run.dir={dirs[0]}", check=False)
    assert again.returncode == 2 and "already holds a run" in again.stderr and "resume=" in again.stderr


# -- settings -----------------------------------------------------------------------------------------
def test_added_keys_and_non_finite_numbers_are_refused():
    with pytest.raises(ConfigError, match=r"^agent.learning_rate: not a field of its schema"):
        compose_train("+agent.learning_rate=0.1")
    with pytest.raises(ConfigError, match=r"^env.unknown_knob: not a field"):
        compose_train("+env.unknown_knob=1")
    with pytest.raises(ConfigError, match=r"^agent.lr: must be a finite number, got inf"):
        compose_train("agent.lr=inf")
    with pytest.raises(ConfigError, match=r"env.mood_eta: must lie inside the range of the mood value"):
        compose_train("env.mood_eta=5.0")
    assert compose_train("agent.lr=0.001").agent.lr == 0.001


def test_seeds_are_checked_against_one_range():
    for override, field in (("seed=-1", "seed"), (f"seed={2**63}", "seed"), ("eval.seed=-5", "eval.seed"),
                            (f"eval.seed_base={2**63 - 10}", "eval.seed_base")):
        with pytest.raises(ConfigError, match=rf"^{field}: seeds must be in \[0, 2\*\*63\)"):
            compose_train(override)
    assert compose_train(f"seed={2**63 - 1}").seed == 2**63 - 1


@pytest.mark.slow
def test_resume_refuses_changed_settings_before_writing_and_allows_another_budget(tmp_path, cli):
    from tests.conftest import TINY_DDQN

    run = run_dir_of(cli("train.py", *TINY_DDQN, f"paths.run_root={tmp_path}"))
    saved = (run / "config.yaml").read_text()
    bad = cli("train.py", *TINY_DDQN, f"paths.run_root={tmp_path}", f"resume={run}", "agent.lr=0.5", "seed=9", check=False)
    assert bad.returncode == 2 and "a resumed run keeps its settings" in bad.stderr
    assert re.search(r"agent\.lr: [0-9.e-]+ in the run, 0\.5 now", bad.stderr) and "seed: 0 in the run, 9 now" in bad.stderr, bad.stderr
    assert (run / "config.yaml").read_text() == saved  # nothing of the run was written
    frames = next(a for a in TINY_DDQN if a.startswith("agent.total_frames=")).split("=")[1]
    longer = [a for a in TINY_DDQN if not a.startswith("agent.total_frames=")] + [f"agent.total_frames={2 * int(frames)}"]
    ok = cli("train.py", *longer, f"paths.run_root={tmp_path}", f"resume={run}")
    assert f"resume with another budget: agent.total_frames {frames} -> {2 * int(frames)}" in ok.stdout


def test_resume_changes_lists_what_differs():
    from irobotics.run import resume_changes

    saved = {"seed": 0, "agent": {"lr": 0.001, "total_frames": 100}, "progress": True, "env": {"kappa": 0.2}}
    assert resume_changes(saved, {**saved, "progress": False}) == ([], [])
    assert resume_changes(saved, {**saved, "agent": {"lr": 0.001, "total_frames": 300}}) == ([], ["agent.total_frames 100 -> 300"])
    refused, budget = resume_changes(saved, {**saved, "seed": 1, "agent": {"lr": 0.01, "total_frames": 50}, "env": {"kappa": 0.3}})
    assert refused == ["agent.lr: 0.001 in the run, 0.01 now", "env.kappa: 0.2 in the run, 0.3 now", "seed: 0 in the run, 1 now"]
    assert budget == ["agent.total_frames 100 -> 50"]
