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

from irobotics.checkpoint import META, WEIGHTS, read_checkpoint, recover_dir, save_checkpoint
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
    assert read_checkpoint(path).meta["step"] == 1  # read from the old copy: a reader changes nothing
    assert sorted(p.name for p in tmp_path.iterdir()) == [".ckpt.old-4242", ".ckpt.tmp-abc"]
    recover_dir(path, owner=True)  # the process that holds the run repairs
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


# -- resume never unpickles ---------------------------------------------------------------------------
class _Payload:
    """Unpickled, it creates the file ``marker`` (a stand-in for any code a crafted file could run)."""

    def __init__(self, marker: Path):
        self.marker = str(marker)

    def __reduce__(self):
        return open, (self.marker, "w")


def _crafted_sb3_snapshot(folder: Path, marker: Path) -> None:
    """An SB3-style snapshot (model.zip + replay_buffer.pkl + progress.json) whose pickles would run code."""
    import base64
    import pickle
    import zipfile

    folder.mkdir(parents=True)
    payload = base64.b64encode(pickle.dumps(_Payload(marker))).decode()
    with zipfile.ZipFile(folder / "model.zip", "w") as z:  # SB3's "data" member: objects are base64 cloudpickles
        z.writestr("data", json.dumps({"policy_class": {":type:": "x", ":serialized:": payload}}))
        z.writestr("_stable_baselines3_version", "2.9.0")
    (folder / "replay_buffer.pkl").write_bytes(pickle.dumps(_Payload(marker)))
    (folder / "progress.json").write_text(json.dumps({"timesteps": 10, "stopped": False, "extra": {}}))


TINY_SB3 = dict(total_timesteps=300, learning_starts=100, buffer_size=1000, batch_size=16, target_update_interval=50,
                net_arch=[16], save_every=100)


def test_a_crafted_sb3_snapshot_never_runs_code(tmp_path):
    from irobotics.agents.dqn.baselines import train_sb3_dqn
    from irobotics.agents.dqn.config import SB3DQNConfig
    from irobotics.envs.homeostatic.config import HomeostaticConfig

    marker = tmp_path / "pwned"
    _crafted_sb3_snapshot(tmp_path / "sb3_dqn", marker)
    with pytest.raises(CheckpointError, match=r"pickle.*never loaded"):
        train_sb3_dqn(HomeostaticConfig(episode_steps=50), SB3DQNConfig(**TINY_SB3), 0, progress=False, state_dir=tmp_path / "sb3_dqn")
    assert not marker.exists(), "resume unpickled a file of the run folder"


def test_a_crafted_sac_snapshot_never_runs_code(tmp_path):
    from irobotics.agents.residual.config import SACResidualConfig
    from irobotics.agents.residual.train import train_sac
    from irobotics.envs.omni.config import OmniConfig

    marker = tmp_path / "pwned"
    _crafted_sb3_snapshot(tmp_path / "residual", marker)
    agent = SACResidualConfig(total_timesteps=64, learning_starts=32, num_envs=16, batch_size=16, net_arch=[8])
    with pytest.raises(CheckpointError, match=r"pickle.*never loaded"):
        train_sac(OmniConfig(duration=1.0, alpha_tol=0.05), agent, 0, progress=False, state_dir=tmp_path / "residual")
    assert not marker.exists(), "resume unpickled a file of the run folder"


@pytest.mark.slow
def test_a_crafted_run_folder_is_a_one_line_error_of_the_cli(tmp_path, cli):
    marker = tmp_path / "pwned"
    run = tmp_path / "run"
    _crafted_sb3_snapshot(run / "train_state" / "sb3_dqn", marker)
    proc = cli("train.py", "experiment=homeostatic_sb3_dqn", f"resume={run}", "progress=false", "num_threads=1",
               *[f"agent.{k}={v}".replace(" ", "") for k, v in TINY_SB3.items()], check=False)
    assert proc.returncode == 2 and "never loaded" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert not marker.exists()


def test_an_object_array_in_a_replay_buffer_file_is_refused(tmp_path):
    """The buffer arrays are read with allow_pickle=False: an object array (a pickle inside the .npz) is refused."""
    from irobotics.agents.common.sb3 import BUFFER, load_snapshot
    from irobotics.agents.dqn.baselines import make_sb3_dqn, train_sb3_dqn
    from irobotics.agents.dqn.config import SB3DQNConfig
    from irobotics.envs.homeostatic.config import HomeostaticConfig

    env, agent = HomeostaticConfig(episode_steps=50), SB3DQNConfig(**{**TINY_SB3, "total_timesteps": 120})
    train_sb3_dqn(env, agent, 0, progress=False, state_dir=tmp_path / "s")
    marker = tmp_path / "pwned"
    import numpy as np

    with np.load(tmp_path / "s" / BUFFER) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["observations"] = np.array([_Payload(marker)] * len(arrays["observations"]), dtype=object)
    with open(tmp_path / "s" / BUFFER, "wb") as f:
        np.savez(f, **arrays)
    with pytest.raises(CheckpointError, match=r"replay_buffer.npz is corrupt.*allow_pickle=False"):
        load_snapshot(make_sb3_dqn(env, agent, 0), tmp_path / "s")
    assert not marker.exists()


def _sb3_state(model) -> dict:
    """Everything a resumed SB3 model continues from: weights, optimiser states, buffer, counters."""
    import numpy as np
    from stable_baselines3.common.save_util import recursive_getattr

    names, variables = model._get_torch_save_params()
    out = {f"sd.{n}": recursive_getattr(model, n).state_dict() for n in names}
    out.update({f"var.{n}": recursive_getattr(model, n).detach().clone() for n in variables})
    buf = model.replay_buffer
    out.update({f"buf.{k}": np.array(getattr(buf, k)) for k in ("observations", "next_observations", "actions", "rewards", "dones", "timeouts")})
    out.update(pos=buf.pos, full=buf.full, **{k: getattr(model, k) for k in ("num_timesteps", "_n_updates", "_episode_num") if hasattr(model, k)})
    return out


def _assert_same(a, b, where=""):
    import numpy as np

    if isinstance(a, dict):
        assert set(a) == set(b), where
        for k in a:
            _assert_same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            _assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, torch.Tensor):
        assert torch.equal(a, b), where
    elif isinstance(a, np.ndarray):
        assert np.array_equal(a, b), where
    else:
        assert a == b, where


@pytest.mark.slow
def test_sb3_resume_restores_what_sb3_s_own_loaders_restore_and_continues_deterministically(tmp_path):
    """The pickle-free snapshot holds the same state as SB3's own model.zip + replay_buffer.pkl (weights, optimiser,
    entropy coefficient, buffer, counters), and two resumes of one snapshot train to the same weights."""
    from dataclasses import replace

    from stable_baselines3 import SAC

    from irobotics.agents.common.sb3 import load_snapshot, save_snapshot
    from irobotics.agents.residual.config import SACResidualConfig
    from irobotics.agents.residual.train import make_sac, train_sac
    from irobotics.envs.omni.config import OmniConfig

    torch.set_num_threads(1)
    env = OmniConfig(duration=1.0, alpha_tol=0.05)
    agent = SACResidualConfig(total_timesteps=96, learning_starts=32, num_envs=16, batch_size=16, net_arch=[8], save_every=48)
    model = make_sac(env, agent, 0)
    model.learn(96)
    save_snapshot(model, tmp_path / "ours", {"timesteps": 96, "stopped": False, "extra": {}})
    model.save(tmp_path / "sb3.zip")  # the oracle: SB3's own (pickling) format, loaded here from our own file
    model.save_replay_buffer(tmp_path / "sb3_buffer.pkl")
    oracle = SAC.load(tmp_path / "sb3.zip", env=make_sac(env, agent, 0).get_env(), device="cpu")
    oracle.load_replay_buffer(tmp_path / "sb3_buffer.pkl")
    ours = make_sac(env, agent, 0)
    assert load_snapshot(ours, tmp_path / "ours")["timesteps"] == 96
    _assert_same(_sb3_state(oracle), _sb3_state(ours))
    _assert_same(_sb3_state(model), _sb3_state(ours))
    assert {p.name for p in (tmp_path / "ours").iterdir()} == {"state.safetensors", "state.json", "replay_buffer.npz", "progress.json"}
    longer = replace(agent, total_timesteps=192)
    import shutil

    shutil.copytree(tmp_path / "ours", tmp_path / "again")
    a, sa = train_sac(env, longer, 0, progress=False, state_dir=tmp_path / "ours")
    b, sb = train_sac(env, longer, 0, progress=False, state_dir=tmp_path / "again")
    assert sa["resumed_at"] == sb["resumed_at"] == 96 and sa["timesteps"] == 192
    _assert_same(a.actor.state_dict(), b.actor.state_dict())
    assert not all(torch.equal(x, y) for x, y in zip(a.actor.state_dict().values(), model.actor.state_dict().values()))


def test_sb3_training_leaves_no_temporary_logger_folder(tmp_path, monkeypatch):
    """SB3's default logger makes a /tmp/SB3-<date> folder per run; the trainers give it their own logger."""
    import tempfile

    from irobotics.agents.dqn.baselines import train_sb3_dqn
    from irobotics.agents.dqn.config import SB3DQNConfig
    from irobotics.envs.homeostatic.config import HomeostaticConfig

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    monkeypatch.delenv("SB3_LOGDIR", raising=False)
    train_sb3_dqn(HomeostaticConfig(episode_steps=50), SB3DQNConfig(**{**TINY_SB3, "total_timesteps": 120}), 0, progress=False)
    train_sb3_dqn(HomeostaticConfig(episode_steps=50), SB3DQNConfig(**{**TINY_SB3, "total_timesteps": 120}), 0, progress=False,
                  state_dir=tmp_path / "state")
    assert not list(tmp_path.glob("SB3-*"))


# -- divergence -----------------------------------------------------------------------------------------
def test_the_training_loop_stops_at_a_non_finite_loss_before_saving():
    from irobotics.agents.common.training import train_loop
    from irobotics.errors import DivergenceError

    saved = []
    losses = [1.0, 0.5, float("nan"), 0.2]
    with pytest.raises(DivergenceError, match=r"^stage: non-finite loss \(nan\) at step 3; lower agent.lr"):
        train_loop("stage", 0, 4, lambda k: {"loss": losses[k]}, save=lambda step, s: saved.append(step), save_every=1, progress=False)
    assert saved == [1, 2]  # the diverged step was never saved
    net = torch.nn.Linear(2, 2)
    with torch.no_grad():
        net.weight[0, 0] = float("inf")
    with pytest.raises(DivergenceError, match=r"non-finite weights in net.weight at step 1"):
        train_loop("stage", 0, 2, lambda k: {"loss": 1.0}, save=lambda step, s: saved.append(step), save_every=1, progress=False,
                   modules={"net": net})
    assert saved == [1, 2]


def test_ddqn_that_diverges_stops_with_a_clear_error_and_saves_nothing_diverged(tmp_path):
    from irobotics.agents.dqn.config import DuelingDQNConfig
    from irobotics.agents.dqn.train import DuelingDQNTrainer
    from irobotics.envs.homeostatic.config import HomeostaticConfig
    from irobotics.errors import DivergenceError

    torch.set_num_threads(1)
    agent = DuelingDQNConfig(total_frames=4000, num_envs=8, learning_starts=200, batch_size=32, buffer_size=3000, dev_every=800,
                             checkpoint_every=400, dev_episodes=1, hidden=[16], head_hidden=8, lr=1e30, grad_clip=1e30)
    trainer = DuelingDQNTrainer(HomeostaticConfig(episode_steps=50), agent, seed=0)
    saved = []
    with pytest.raises(DivergenceError, match=r"^ddqn: non-finite (loss|gradient norm|weights)"):
        trainer.run(on_checkpoint=lambda tr: saved.append({k: v.clone() for k, v in tr.network.state_dict().items()}), progress=False)
    assert all(bool(torch.isfinite(v).all()) for s in saved for v in s.values())
    assert trainer.best_state is None or all(bool(torch.isfinite(v).all()) for v in trainer.best_state.values())


def test_sb3_dqn_that_diverges_stops_with_a_clear_error(tmp_path):
    from irobotics.agents.dqn.baselines import train_sb3_dqn
    from irobotics.agents.dqn.config import SB3DQNConfig
    from irobotics.envs.homeostatic.config import HomeostaticConfig
    from irobotics.errors import DivergenceError

    agent = SB3DQNConfig(**{**TINY_SB3, "lr": 1e30})
    with pytest.raises(DivergenceError, match=r"^sb3_dqn: non-finite (train/loss|weights)"):
        train_sb3_dqn(HomeostaticConfig(episode_steps=50), agent, 0, progress=False, state_dir=tmp_path / "s")
    if (tmp_path / "s" / "state.safetensors").exists():  # a snapshot written before the divergence holds finite weights
        from safetensors.torch import load_file

        assert all(bool(torch.isfinite(v).all()) for v in load_file(str(tmp_path / "s" / "state.safetensors")).values() if v.is_floating_point())


@pytest.mark.slow
def test_a_diverging_cli_run_is_one_line_and_leaves_no_diverged_checkpoint(tmp_path, cli):
    from tests.conftest import TINY_DDQN

    proc = cli("train.py", *TINY_DDQN, f"paths.run_root={tmp_path}", "agent.lr=1e30", "agent.grad_clip=1e30", check=False)
    assert proc.returncode == 1 and proc.stderr.startswith("DivergenceError: ddqn: non-finite"), proc.stderr[-2000:]
    assert len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    for ckpt in tmp_path.glob("*/*/checkpoint"):
        from irobotics.checkpoint import read_checkpoint

        read_checkpoint(ckpt)  # refuses non-finite weights: a saved checkpoint is a finite one


# -- logger.log_every -----------------------------------------------------------------------------------
def _tb_steps(folder: Path) -> dict[str, list[int]]:
    """{tag: steps} of the TensorBoard scalars written under ``folder``."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    out: dict[str, list[int]] = {}
    for events in sorted(folder.rglob("events.out.tfevents.*")):
        acc = EventAccumulator(str(events))
        acc.Reload()
        for tag in acc.Tags()["scalars"]:
            out.setdefault(tag, []).extend(e.step for e in acc.Scalars(tag))
    return out


def test_train_loop_writes_scalars_every_log_every_steps():
    from irobotics.agents.common.training import train_loop

    got = []
    train_loop("stage", 0, 7, lambda k: {"loss": float(k)}, scalar=lambda tag, v, step: got.append((tag, v, step)), scalar_every=3,
               progress=False)
    assert got == [("stage/loss", 1.0, 3), ("stage/loss", 4.0, 6), ("stage/loss", 6.0, 7)]


def test_style_stage_writes_scalars_at_the_run_s_log_every(tmp_path):
    from irobotics.agents.style_transfer.training import run_stage

    net = torch.nn.Linear(2, 1)
    opt = torch.optim.SGD(net.parameters(), lr=0.1)

    class Recorder(Run):
        def scalar(self, tag, value, step):
            self.got.append((tag, step))

    run = Recorder(tmp_path / "r", tensorboard=False, log_every=4)
    run.got = []
    run_stage("lm", run, {"lm": net}, {"lm": opt}, 10, lambda k: {"loss": 1.0 / (k + 1)}, save_every=100, progress=False)
    assert run.got == [("lm/loss", 4), ("lm/loss", 8), ("lm/loss", 10)]


def test_ddqn_logs_every_log_every_frames():
    from irobotics.agents.dqn.config import DuelingDQNConfig
    from irobotics.agents.dqn.train import DuelingDQNTrainer
    from irobotics.envs.homeostatic.config import HomeostaticConfig

    torch.set_num_threads(1)
    agent = DuelingDQNConfig(total_frames=2400, num_envs=8, learning_starts=400, batch_size=32, buffer_size=3000, dev_every=2400,
                             checkpoint_every=2400, dev_episodes=1, hidden=[16], head_hidden=8)
    got = []
    DuelingDQNTrainer(HomeostaticConfig(episode_steps=50), agent, seed=0).run(log=lambda t, v, s: got.append((t, s)), progress=False,
                                                                              log_every=400)
    steps = [s for t, s in got if t == "train/loss"]
    assert steps == list(range(400, 2401, 400)), steps


def test_sb3_scalars_follow_log_every(tmp_path):
    from irobotics.agents.dqn.baselines import train_sb3_dqn
    from irobotics.agents.dqn.config import SB3DQNConfig
    from irobotics.envs.homeostatic.config import HomeostaticConfig

    train_sb3_dqn(HomeostaticConfig(episode_steps=50), SB3DQNConfig(**TINY_SB3), 0, progress=False, tb_dir=str(tmp_path / "tb"),
                  log_every=60)
    steps = _tb_steps(tmp_path / "tb")
    assert steps["train/loss"] == [120, 180, 240, 300], steps  # training starts after learning_starts=100
    assert steps["rollout/exploration_rate"] == [60, 120, 180, 240, 300]


# -- device -------------------------------------------------------------------------------------------
def test_device_setting_resolves_or_fails_clearly(monkeypatch):
    from irobotics.agents.common.device import resolve_device

    assert resolve_device("cpu") == torch.device("cpu")
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    assert resolve_device("auto") == torch.device("cpu")
    for name in ("cuda", "cuda:0"):
        with pytest.raises(ConfigError, match=rf"^device: {name} requested but CUDA is not available"):
            resolve_device(name)
    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    monkeypatch.setattr(torch.cuda, "device_count", lambda: 1)
    assert resolve_device("auto") == torch.device("cuda", 0) and resolve_device("cuda") == torch.device("cuda", 0)
    with pytest.raises(ConfigError, match=r"cuda:1 requested but only 1 CUDA device"):
        resolve_device("cuda:1")


@pytest.mark.slow
@pytest.mark.skipif(torch.cuda.is_available(), reason="checks the error of a machine without CUDA")
def test_device_cuda_without_cuda_is_a_config_error_before_anything_is_written(tmp_path, cli):
    from tests.conftest import TINY_DDQN

    proc = cli("train.py", *TINY_DDQN, f"paths.run_root={tmp_path}", "device=cuda", check=False)
    assert proc.returncode == 2 and proc.stderr.strip() == (
        "config error: device: cuda requested but CUDA is not available (this torch was built without CUDA); use device=cpu or device=auto"
        if torch.version.cuda is None else
        "config error: device: cuda requested but CUDA is not available (no CUDA device is visible); use device=cpu or device=auto"), proc.stderr
    assert not list(tmp_path.glob("*/*/config.yaml")) and not list(tmp_path.glob("*/*/checkpoint"))  # the run wrote nothing


def test_the_rl_trainers_build_their_models_on_the_device():
    from irobotics.agents.dqn.baselines import make_sb3_dqn
    from irobotics.agents.dqn.config import DuelingDQNConfig, SB3DQNConfig
    from irobotics.agents.dqn.train import DuelingDQNTrainer
    from irobotics.agents.residual.config import SACResidualConfig
    from irobotics.agents.residual.train import make_sac
    from irobotics.envs.homeostatic.config import HomeostaticConfig
    from irobotics.envs.omni.config import OmniConfig

    device = "cuda" if torch.cuda.is_available() else "cpu"
    ddqn = DuelingDQNTrainer(HomeostaticConfig(episode_steps=20), DuelingDQNConfig(num_envs=2, hidden=[8], head_hidden=4), 0, device=device)
    assert {p.device.type for p in ddqn.loss.parameters()} == {device}
    assert make_sb3_dqn(HomeostaticConfig(), SB3DQNConfig(**TINY_SB3), 0, device=device).device.type == device
    sac = make_sac(OmniConfig(duration=0.3), SACResidualConfig(num_envs=2, net_arch=[8]), 0, device=device)
    assert sac.device.type == device and {p.device.type for p in sac.policy.parameters()} == {device}


# -- one-line errors ----------------------------------------------------------------------------------
@pytest.mark.slow
def test_an_unwritable_run_root_is_one_line(tmp_path, cli):
    (tmp_path / "afile").write_text("")
    proc = cli("eval.py", *SHORT_ARM, f"paths.run_root={tmp_path / 'afile' / 'runs'}", check=False)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert re.match(rf"OSError: cannot write {tmp_path}/afile/runs/arm_force_regulation/eval_\S+: a part of the path is a file", proc.stderr)


@pytest.mark.slow
def test_a_full_disk_is_one_line(tmp_path):
    """ENOSPC while the run writes its metrics (simulated by the writer) ends the run with one line naming the file."""
    code = ("import errno, runpy, sys; import irobotics.run as R\n"
            "def full(self, metrics, name='metrics.json'):\n"
            "    raise OSError(errno.ENOSPC, 'No space left on device', str(self.dir / name))\n"
            "R.Run.write_metrics = full\n"
            "sys.argv = ['eval.py', *sys.argv[1:]]\n"
            "runpy.run_path(sys.argv[0], run_name='__main__')\n")
    env = dict(os.environ, PYTHONWARNINGS="ignore", HYDRA_FULL_ERROR="0")
    proc = subprocess.run([sys.executable, "-c", code, *SHORT_ARM, f"paths.run_root={tmp_path}"], cwd=ROOT, capture_output=True, text=True,
                          timeout=300, env=env)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr[-3000:]
    assert re.match(r"OSError: cannot write \S+/metrics.json: the disk is full; free some space or choose another folder", proc.stderr)


def _tamper_meta(path: Path, **changes) -> None:
    meta = json.loads((path / META).read_text())
    meta.update(changes)
    (path / META).write_text(json.dumps(meta))


@pytest.mark.parametrize("field, value, message", [
    ("kind", 5, r"field 'kind' must be str, got int 5"),
    ("step", "ten", r"field 'step' must be int, got str 'ten'"),
    ("format_version", "1", r"field 'format_version' must be int, got str"),
    ("sha256", ["x"], r"field 'sha256' must be dict, got list"),
    ("metrics", 3.0, r"field 'metrics' must be dict, got float"),
])
def test_malformed_meta_json_types_are_named(tmp_path, field, value, message):
    path = save_checkpoint(tmp_path / "c", {"w": torch.ones(2)}, {"a": 1}, kind="fss_cnn", experiment="x", step=1)
    _tamper_meta(path, **{field: value})
    with pytest.raises(CheckpointError, match=rf"meta.json: {message}"):
        read_checkpoint(path)


def test_a_checkpoint_config_that_is_not_a_mapping_is_refused(tmp_path):
    path = save_checkpoint(tmp_path / "c", {"w": torch.ones(2)}, {"a": 1}, kind="fss_cnn", experiment="x", step=1)
    (path / "config.yaml").write_text("- 1\n- 2\n")
    _tamper_meta(path, sha256={**json.loads((path / META).read_text())["sha256"],
                               "config.yaml": hashlib.sha256((path / "config.yaml").read_bytes()).hexdigest()})
    with pytest.raises(CheckpointError, match=r"config.yaml must hold a mapping \(the run's settings\), got list"):
        read_checkpoint(path)


@pytest.mark.slow
def test_a_malformed_run_config_on_resume_is_one_line(tmp_path, cli):
    from tests.conftest import TINY_DDQN

    run = tmp_path / "run"
    (run / "train_state").mkdir(parents=True)
    (run / "train_state" / "state.json").write_text("{}")
    (run / "config.yaml").write_text("- just\n- a list\n")
    proc = cli("train.py", *TINY_DDQN, f"resume={run}", check=False)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "config.yaml is malformed: a mapping expected, got list" in proc.stderr


def test_empty_batches_give_empty_results():
    import numpy as np

    import irobotics

    ddqn = irobotics.load_checkpoint(ROOT / "checkpoints" / "homeostatic_ddqn")
    assert ddqn.act(np.zeros((0, 9), np.float32)).shape == (0,)
    fss = irobotics.load_checkpoint(ROOT / "checkpoints" / "fss_cnn_terrain")
    assert fss.predict(np.zeros((0, 19, 19), bool)).shape == (0,)
    assert fss.predict_proba(np.zeros((0, 19, 19), bool)).shape == (0, 4)
    omni = irobotics.load_checkpoint(ROOT / "checkpoints" / "omni_residual")
    assert omni.act(np.zeros((0, omni.obs_dim), np.float32)).shape == (0, 3)
    vqg = irobotics.load_checkpoint(ROOT / "checkpoints" / "vqg")
    assert vqg.generate_batch([]) == [] and vqg.generate_batch(np.zeros((0, 64, 64, 3), np.uint8)) == []


@pytest.mark.parametrize("images, error, message", [
    ("float", ValueError, r"^images: dtype must be uint8 \(0..255 RGB\), got float32$"),
    ("2d", ValueError, r"^images: expected shape \(B, H, W, 3\), got ndim 3"),
    ("4ch", ValueError, r"^images\[0\]: expected 3 channels \(RGB\), got 4"),
    ("mixed", ValueError, r"^images\[1\]: dtype must be uint8"),
    ("strings", TypeError, r"^images\[0\]: expected a numpy uint8 array"),
    ("none", TypeError, r"^images: expected a uint8 array \(B, H, W, 3\) or a list"),
])
def test_vqg_generate_batch_names_the_bad_image(images, error, message):
    import numpy as np

    import irobotics

    vqg = irobotics.load_checkpoint(ROOT / "checkpoints" / "vqg")
    bad = {"float": np.zeros((2, 64, 64, 3), np.float32), "2d": np.zeros((2, 64, 64), np.uint8), "4ch": np.zeros((2, 64, 64, 4), np.uint8),
           "mixed": [np.zeros((64, 64, 3), np.uint8), np.zeros((64, 64, 3))], "strings": ["a"], "none": None}[images]
    with pytest.raises(error, match=message):
        vqg.generate_batch(bad, n=2)


def test_vqg_generate_batch_resizes_like_generate():
    import numpy as np

    import irobotics

    vqg = irobotics.load_checkpoint(ROOT / "checkpoints" / "vqg")
    imgs = np.random.default_rng(0).integers(0, 256, (2, 40, 40, 3)).astype(np.uint8)
    assert vqg.generate_batch(imgs, n=6) == vqg.generate_batch(list(imgs), n=6)
