"""Training end to end: artefacts, determinism, resume after a kill (trainer level and CLI level)."""

import json
import signal
import subprocess
import sys
import time

import pytest
import torch

from irobotics.agents.dqn.config import DuelingDQNConfig
from irobotics.agents.dqn.train import DuelingDQNTrainer
from irobotics.envs.homeostatic.config import HomeostaticConfig
from irobotics.run import Run

from .conftest import ROOT, TINY_DDQN, run_dir_of

ENV = HomeostaticConfig(episode_steps=50)
AGENT = DuelingDQNConfig(total_frames=2400, num_envs=8, learning_starts=400, batch_size=32, buffer_size=3000,
                         dev_every=800, checkpoint_every=800, dev_episodes=2, hidden=[32, 32], head_hidden=16)


class Killed(Exception):
    pass


@pytest.mark.slow
def test_resumed_training_equals_uninterrupted_training(tmp_path):
    torch.set_num_threads(1)
    full = DuelingDQNTrainer(ENV, AGENT, seed=3)
    full.run(progress=False)

    run = Run(tmp_path)

    def save_then_die(trainer):
        run.save_train_state(trainer.state_dict())
        raise Killed

    with pytest.raises(Killed):
        DuelingDQNTrainer(ENV, AGENT, seed=3).run(on_checkpoint=save_then_die, progress=False)
    resumed = DuelingDQNTrainer(ENV, AGENT, seed=3)
    resumed.load_state_dict(run.load_train_state())
    assert 800 <= resumed.frames < AGENT.total_frames
    resumed.run(progress=False)
    assert resumed.frames == full.frames
    for (k, a), (_, b) in zip(full.network.state_dict().items(), resumed.network.state_dict().items()):
        assert torch.equal(a, b), k
    assert full.result.episode_rewards == resumed.result.episode_rewards


@pytest.mark.slow
def test_train_writes_every_artefact_and_same_seed_gives_same_metrics(cli, tmp_path):
    """The default experiment end to end on the real command line (train, then eval of its checkpoint), and the same
    run in the test process (as the other CLI tests run) gives the same metrics."""
    runs = [run_dir_of(cli("train.py", *TINY_DDQN, f"paths.run_root={tmp_path / str(i)}", "seed=5", isolated=i == 0))
            for i in range(2)]
    d = runs[0]
    for name in ("config.yaml", "metrics.json", "report.md", "training_reward.png", "episode_drives.png",
                 "episode_mood.png", "checkpoint/model.safetensors", "checkpoint/config.yaml", "checkpoint/meta.json",
                 "train_state/state.json"):
        assert (d / name).is_file(), name
    assert any((d / "tb").iterdir()), "TensorBoard logs"
    assert d.parent.name == "homeostatic_ddqn"
    m0, m1 = (json.loads((r / "metrics.json").read_text()) for r in runs)
    assert m0 == m1
    assert set(m0["rsr"]) == {"ddqn", "greedy", "random", "sb3_dqn"}
    meta = json.loads((d / "checkpoint" / "meta.json").read_text())
    assert meta["step"] == 3200 and meta["experiment"] == "homeostatic_ddqn" and meta["git_commit"]
    ev = run_dir_of(cli("eval.py", f"checkpoint={d / 'checkpoint'}", "eval.episodes=2", "progress=false", "num_threads=1",
                        f"paths.run_root={tmp_path / 'eval'}", isolated=True))
    assert set(json.loads((ev / "metrics.json").read_text())["rsr"]) >= {"ddqn", "greedy", "random"}


@pytest.mark.slow
def test_cli_resume_after_kill(tmp_path):
    args = [a for a in TINY_DDQN if not a.startswith("agent.total_frames")] + ["agent.total_frames=40000", f"paths.run_root={tmp_path}"]
    proc = subprocess.Popen([sys.executable, str(ROOT / "train.py"), *args], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    deadline = time.time() + 240
    state = None
    while time.time() < deadline and proc.poll() is None:
        found = list(tmp_path.glob("homeostatic_ddqn/*/train_state/state.json"))
        if found:
            state = found[0]
            break
        time.sleep(0.2)
    assert state is not None, "no training state was written before the deadline"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    run_dir = state.parent.parent
    assert not (run_dir / "metrics.json").exists(), "killed before the end"
    out = subprocess.run([sys.executable, str(ROOT / "train.py"), *args[:-2], "agent.total_frames=4800",
                          f"resume={run_dir}"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    assert "resumed from" in out.stdout
    assert run_dir_of(out) == run_dir
    meta = json.loads((run_dir / "checkpoint" / "meta.json").read_text())
    assert meta["step"] == 4800


def test_resume_of_a_folder_without_state_is_a_clear_error(cli, tmp_path):
    proc = cli("train.py", *TINY_DDQN, f"resume={tmp_path}", check=False)
    assert proc.returncode != 0
    assert "train_state" in proc.stderr


@pytest.mark.slow
def test_sb3_dqn_snapshots_change_nothing_and_resume(tmp_path):
    """SB3 baseline: a run with snapshots equals one without (bitwise), and a rerun on its state
    directory continues from the saved step count with the earlier episode rewards kept."""
    from dataclasses import replace

    from irobotics.agents.dqn.baselines import train_sb3_dqn
    from irobotics.agents.dqn.config import SB3DQNConfig

    agent = SB3DQNConfig(total_timesteps=300, learning_starts=100, buffer_size=1000, batch_size=16,
                         target_update_interval=50, net_arch=[16], save_every=100)
    plain, r_plain = train_sb3_dqn(ENV, agent, 0, progress=False)
    snap, r_snap = train_sb3_dqn(ENV, agent, 0, progress=False, state_dir=tmp_path / "s")
    for a, b in zip(plain.q_net.parameters(), snap.q_net.parameters()):
        assert torch.equal(a, b)
    assert r_plain == r_snap and len(r_plain) == 6  # 300 steps of 50-step episodes
    longer, r_longer = train_sb3_dqn(ENV, replace(agent, total_timesteps=400), 0, progress=False, state_dir=tmp_path / "s")
    progress = json.loads((tmp_path / "s" / "progress.json").read_text())
    assert progress["timesteps"] == 400 and r_longer[:6] == r_plain and len(r_longer) == 8
    assert not all(torch.equal(a, b) for a, b in zip(plain.q_net.parameters(), longer.q_net.parameters()))


def test_resume_finds_the_sb3_snapshots_of_a_run_s_parts(tmp_path):
    """Runs trained by SB3 (omni: train_state/residual/, train_state/rl_only/) have no train_state/state.json:
    their snapshots' progress.json marks the folder as resumable; an empty train_state/ does not."""
    from irobotics.errors import CheckpointError
    from irobotics.run import resolve_run_dir

    (tmp_path / "train_state" / "residual").mkdir(parents=True)
    with pytest.raises(CheckpointError, match="train_state"):
        resolve_run_dir(tmp_path)
    (tmp_path / "train_state" / "residual" / "progress.json").write_text("{}")
    assert resolve_run_dir(tmp_path / "checkpoint") == tmp_path


def test_resume_without_saved_state_names_the_run_and_what_is_missing(tmp_path):
    from irobotics.errors import CheckpointError

    run = Run(tmp_path / "r", tensorboard=False)
    with pytest.raises(CheckpointError, match=r"^resume: nothing to resume in .*r$"):
        run.resume_state()
    with pytest.raises(CheckpointError, match=r"nothing to resume in .*r \(no train_state/sb3_dqn/\)$"):
        run.require_resumable(run.state_dir / "sb3_dqn")
    run.save_train_state({"step": 3, "w": torch.ones(2)})
    assert run.resume_state()["step"] == 3
    run.require_resumable()  # train_state/ exists now
