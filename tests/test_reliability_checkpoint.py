"""Robustness of checkpoints, run folders, resume and config validation (issue 40): a reader never breaks a
writer, one writer per run folder, sizes bounded before anything is allocated, one-line answers to crafted files
and settings, and a refused resume leaves the run folder as it was."""

import hashlib
import json
import os
import re
import socket
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
import torch

import irobotics
from irobotics.agents.dqn.policy import build_network
from irobotics.checkpoint import CONFIG, META, WEIGHTS, read_checkpoint, save_checkpoint
from irobotics.errors import CheckpointError, ConfigError

from .conftest import ROOT, TINY_DDQN

AGENT = {"hidden": [32, 32], "head_hidden": 16}
ENV = dict(os.environ, PYTHONWARNINGS="ignore", HYDRA_FULL_ERROR="0")


# -- helpers ------------------------------------------------------------------------------------------
def ddqn_checkpoint(path: Path, step: int = 7, fill: float | None = None) -> Path:
    torch.manual_seed(0)
    net = build_network(AGENT["hidden"], AGENT["head_hidden"])
    sd = net.state_dict() if fill is None else {k: torch.full_like(v, fill) for k, v in net.state_dict().items()}
    return save_checkpoint(path, sd, {"agent": AGENT}, kind="homeostatic_ddqn", experiment="test", step=step)


def rehash(path: Path) -> None:
    """Recompute meta.json's checksums after a file was crafted (an attacker can do that too)."""
    meta = json.loads((path / META).read_text())
    meta["sha256"] = {n: hashlib.sha256((path / n).read_bytes()).hexdigest() for n in (WEIGHTS, CONFIG)}
    (path / META).write_text(json.dumps(meta))


def tree(folder: Path) -> dict[str, tuple[str, int]]:
    """Every file and folder under ``folder`` with its content hash and modification time: what must not change."""
    out = {}
    for p in sorted(folder.rglob("*")):
        rel = str(p.relative_to(folder))
        out[rel] = (hashlib.sha256(p.read_bytes()).hexdigest() if p.is_file() else "dir", p.lstat().st_mtime_ns)
    return out


def one_line(text: str) -> str:
    lines = text.strip().splitlines()
    assert len(lines) == 1, text[-3000:]
    return lines[0]


def holder(folder: Path) -> subprocess.Popen:
    """Another process that holds ``folder``'s run lock (as a training run does) until it is killed."""
    code = ("import sys, time; from irobotics.config import claim_run; claim_run(sys.argv[1]); print('held', flush=True); "
            "time.sleep(120)")
    proc = subprocess.Popen([sys.executable, "-c", code, str(folder)], stdout=subprocess.PIPE, text=True, cwd=ROOT)
    assert proc.stdout.readline().strip() == "held"
    return proc


def crafted_run(folder: Path, state: object, tensors: dict | None = None) -> Path:
    """A run folder holding a config.yaml and a train state whose state.json is ``state``."""
    from safetensors.torch import save_file

    from irobotics.run import Run, split_state

    Run(folder, {"experiment": "homeostatic_ddqn"}, tensorboard=False).close()
    st = folder / "train_state"
    st.mkdir()
    t, skeleton = split_state({"frames": 0, "w": torch.ones(2)})
    save_file(tensors if tensors is not None else t, str(st / "state.safetensors"))
    (st / "state.json").write_text(json.dumps(skeleton if state is None else state))
    return folder


def compose_train(*overrides: str):
    from hydra import compose, initialize_config_dir

    from irobotics.config import validate
    from irobotics.schemas import register_all

    register_all()
    with initialize_config_dir(str(ROOT / "configs"), version_base="1.3"):
        return validate(compose(config_name="train", overrides=list(overrides)))


# -- 1. a reader never breaks the writer; one writer per run folder --------------------------------------
def test_loading_is_read_only_even_beside_an_interrupted_save(tmp_path):
    path = ddqn_checkpoint(tmp_path / "ckpt", step=1)
    (tmp_path / f".ckpt.tmp-{os.getpid()}@{socket.gethostname()}-live").mkdir()  # a save in progress (this process)
    (tmp_path / ".ckpt.tmp-abc").mkdir()
    before = tree(tmp_path)
    assert irobotics.load_checkpoint(path).meta["step"] == 1
    assert irobotics.load_checkpoint(tmp_path / "ckpt" / META).meta["step"] == 1
    assert tree(tmp_path) == before  # nothing deleted, nothing renamed
    # a kill between a save's two renames: the previous version is read from its copy, and left where it is
    os.replace(path, tmp_path / ".ckpt.old-999999999")
    before = tree(tmp_path)
    assert read_checkpoint(path).meta["step"] == 1
    assert tree(tmp_path) == before
    # the writer (the next save) repairs: the copy of a writer that has ended is cleaned, the live save's folder kept
    ddqn_checkpoint(tmp_path / "ckpt", step=2)
    names = sorted(p.name for p in tmp_path.iterdir())
    assert "ckpt" in names and not any(".old-" in n for n in names) and any(n.endswith("-live") for n in names)


READER = textwrap.dedent("""
    import sys, time, irobotics
    from pathlib import Path
    path, stop = sys.argv[1], Path(sys.argv[2])
    irobotics.load_checkpoint(path)
    print("ready", flush=True)
    n = 0
    while not stop.exists() or n == 0:
        try:
            p = irobotics.load_checkpoint(path)
            w = {float(v.flatten()[0]) for v in p.network.state_dict().values()}
            print("ok", p.meta["step"], "consistent" if w == {float(p.meta["step"])} else f"MIXED {w}", flush=True)
        except Exception as exc:
            print("err", type(exc).__name__, " ".join(str(exc).split()), flush=True)
        n += 1
""")


@pytest.mark.slow
def test_a_reader_in_a_loop_gets_the_last_complete_checkpoint_and_never_breaks_the_writer(tmp_path):
    """A process loads a run's checkpoint in a loop while the run saves new ones: every load gets a complete one
    (weights and meta of the same save), the steps never go back, and every save succeeds."""
    from irobotics.run import Run

    run = Run(tmp_path / "run", {"experiment": "test"}, tensorboard=False)  # the training process: it holds the run
    ddqn_checkpoint(run.checkpoint_dir, step=1, fill=1.0)
    stop = tmp_path / "stop"
    reader = subprocess.Popen([sys.executable, "-c", READER, str(run.dir), str(stop)], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, cwd=ROOT, env=ENV)
    try:
        assert reader.stdout.readline().strip() == "ready"
        for step in range(2, 62):  # every save must succeed while the reader hammers the folder
            ddqn_checkpoint(run.checkpoint_dir, step=step, fill=float(step))
            run.save_train_state({"frames": step, "w": torch.full((3,), float(step))})
    finally:
        stop.write_text("")
        out, err = reader.communicate(timeout=60)
        run.close()
    lines = out.splitlines()
    assert reader.returncode == 0, err[-2000:]
    assert len(lines) >= 20, (len(lines), err[-2000:])
    assert all(line.startswith("ok ") and line.endswith("consistent") for line in lines), [x for x in lines if "consistent" not in x][:5]
    steps = [int(line.split()[1]) for line in lines]
    assert steps == sorted(steps) and steps[-1] >= 40 and len(set(steps)) >= 10
    assert read_checkpoint(run.checkpoint_dir).meta["step"] == 61
    assert sorted(p.name for p in run.dir.iterdir()) == [".lock", "checkpoint", "config.yaml", "train_state"]


def test_a_second_writer_of_a_run_is_refused_naming_the_holder(tmp_path):
    from irobotics.config import check_resume
    from irobotics.run import Run

    folder = crafted_run(tmp_path / "run", None)
    proc = holder(folder)
    try:
        before = tree(folder)
        pattern = rf"in use by pid {proc.pid} on host {re.escape(socket.gethostname())} \(since [0-9T:-]+\)"
        with pytest.raises(CheckpointError, match=pattern):
            Run(folder, {"experiment": "homeostatic_ddqn"}, tensorboard=False)
        with pytest.raises(ConfigError, match=rf"^resume: {re.escape(str(folder))} is {pattern}"):
            check_resume(folder)
        assert tree(folder) == before  # config.yaml not rewritten, nothing of the holder's touched
    finally:
        proc.kill()
        proc.wait()
    check_resume(folder)  # the holder ended: its lock went with it
    run = Run(folder, {"experiment": "homeostatic_ddqn"}, tensorboard=False)
    run.close()


def test_a_second_resume_of_a_run_is_one_line_and_leaves_the_run_as_it_was(tmp_path, cli):
    folder = crafted_run(tmp_path / "run", None)
    proc = holder(folder)
    try:
        before = tree(folder)
        out = cli("train.py", *TINY_DDQN, f"paths.run_root={tmp_path / 'runs'}", f"resume={folder}", check=False)
        assert tree(folder) == before
    finally:
        proc.kill()
        proc.wait()
    assert out.returncode == 2
    assert re.fullmatch(rf"config error: resume: {re.escape(str(folder))} is in use by pid {proc.pid} on host \S+ \(since \S+\): "
                        r"a run folder has one writer at a time; wait for it to finish \(or stop it\), then resume", one_line(out.stderr))


@pytest.mark.slow
def test_a_live_training_run_loaded_in_a_loop_finishes_as_if_alone(tmp_path):
    """The real thing: ``train.py`` in a subprocess while this process loads its checkpoint in a loop; the run ends
    with exit code 0 and the very weights of the same run trained undisturbed."""
    args = [a for a in TINY_DDQN if not a.startswith(("agent.total_frames", "agent.checkpoint_every"))]
    args += ["agent.total_frames=9600", "agent.checkpoint_every=400", "seed=4", "logger.enabled=false"]
    runs = []
    for name in ("hammered", "alone"):
        runs.append(subprocess.Popen([sys.executable, str(ROOT / "train.py"), *args, f"paths.run_root={tmp_path / name}"],
                                     cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV))
    loads, errors = [], []
    while runs[0].poll() is None:
        found = list(tmp_path.glob("hammered/homeostatic_ddqn/*"))
        if found and (list(found[0].glob("checkpoint")) or list(found[0].glob(".checkpoint.old-*"))):
            try:
                loads.append(irobotics.load_checkpoint(found[0]).meta["step"])
            except CheckpointError as exc:
                errors.append(str(exc))
        else:
            time.sleep(0.01)
    outs = [p.communicate(timeout=600) for p in runs]
    assert [p.returncode for p in runs] == [0, 0], [e[-2000:] for _, e in outs]
    assert not errors, errors[:3]
    assert len(loads) >= 10 and loads == sorted(loads)
    finals = [next(tmp_path.glob(f"{n}/homeostatic_ddqn/*/checkpoint")) for n in ("hammered", "alone")]
    weights = [read_checkpoint(f).tensors for f in finals]  # (not the bytes: safetensors orders its header metadata at random)
    assert weights[0].keys() == weights[1].keys() and all(torch.equal(weights[0][k], weights[1][k]) for k in weights[0])
    assert json.loads((finals[0].parent / "metrics.json").read_text())["rsr"] == json.loads((finals[1].parent / "metrics.json").read_text())["rsr"]


# -- 2. sizes are bounded before anything is allocated --------------------------------------------------
MEASURE = ("import resource, subprocess, sys, time; t = time.perf_counter(); p = subprocess.run(sys.argv[1:], capture_output=True, "
           "text=True); print(p.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, time.perf_counter() - t); "
           "sys.stderr.write(p.stderr)")


def measured(*argv: str) -> tuple[int, float, float, str]:
    """(exit code, peak RSS in MiB, seconds, stderr) of a command run in a fresh process."""
    out = subprocess.run([sys.executable, "-c", MEASURE, *argv], capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=300)
    code, rss, seconds = out.stdout.split()
    return int(code), int(rss) / 1024, float(seconds), out.stderr


HUGE = [("agent.num_envs=100000000000", "agent.num_envs"), ("agent.buffer_size=1000000000000", "agent.buffer_size"),
        ("eval.episodes=1000000000000", "eval.episodes"), ("agent.hidden=[400000,400000]", "agent.hidden")]


@pytest.mark.parametrize("override, field", HUGE)
def test_sizes_beyond_the_machine_are_refused_with_the_estimate(override, field):
    start = time.perf_counter()
    with pytest.raises(ConfigError, match=rf"^{re.escape(field)}: the run would need about [0-9.]+ [KMGTP]iB of memory \(.+\), "
                                          rf"more than this machine's [0-9.]+ [KMGTP]iB; lower {re.escape(field)}$"):
        compose_train("agent.learning_starts=100", override)
    assert time.perf_counter() - start < 5
    sb3 = ["experiment=homeostatic_sb3_dqn", "agent.buffer_size=1000000000000"]
    with pytest.raises(ConfigError, match=r"^agent.buffer_size: the run would need about [0-9.]+ TiB of memory \(.*92 B a transition\)"):
        compose_train(*sb3)


@pytest.mark.slow
def test_a_huge_config_is_refused_in_seconds_within_200_mb_of_a_normal_start(tmp_path):
    base = [sys.executable, str(ROOT / "train.py"), f"paths.run_root={tmp_path}"]
    code, normal_rss, _, err = measured(*base, "agent.lr=-1")  # a normal start, stopped at the same point (validation)
    assert code == 2 and "agent.lr" in err
    for override, field in HUGE[:2]:
        code, rss, seconds, err = measured(*base, override)
        assert code == 2 and one_line(err).startswith(f"config error: {field}: the run would need about"), err[-2000:]
        assert seconds < 10 and rss - normal_rss < 200, (override, seconds, rss, normal_rss)


@pytest.mark.slow
def test_a_crafted_network_size_is_refused_from_the_file_s_shapes_before_the_network_is_built(tmp_path):
    path = ddqn_checkpoint(tmp_path / "ckpt")
    (path / CONFIG).write_text("agent: {hidden: [40000, 40000], head_hidden: 16}\n")
    rehash(path)
    with pytest.raises(CheckpointError, match=r"model.safetensors: weights and config do not fit: tensor 'features.0.weight' has shape "
                                              r"\[32, 9\], but config.yaml \(agent.hidden=\[40000, 40000\], agent.head_hidden=16\) needs \[40000, 9\]$"):
        irobotics.load_checkpoint(path)
    # in a fresh process: the peak of loading a good checkpoint, then of refusing the crafted one (6.4 GB of float32)
    code = ("import resource, sys, time, irobotics\nirobotics.load_checkpoint(sys.argv[1])\n"
            "good = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\nt = time.perf_counter()\n"
            "try:\n    irobotics.load_checkpoint(sys.argv[2])\nexcept Exception as e:\n    err = str(e)\n"
            "print(good, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, time.perf_counter() - t, '|', err)")
    out = subprocess.run([sys.executable, "-c", code, str(ddqn_checkpoint(tmp_path / "good")), str(path)], capture_output=True, text=True,
                         cwd=ROOT, env=ENV, timeout=120)
    good, bad, seconds, _, err = out.stdout.split(maxsplit=4)
    assert "needs [40000, 9]" in err, out.stderr[-2000:]
    assert float(seconds) < 5 and (int(bad) - int(good)) / 1024 < 200, out.stdout


# -- 3. one line where a traceback was ------------------------------------------------------------------
def test_a_deeply_nested_meta_json_or_config_yaml_is_one_line(tmp_path):
    path = ddqn_checkpoint(tmp_path / "ckpt")
    (path / META).write_text('{"format": "irobotics-checkpoint", "metrics": ' + "[" * 100_000 + "]" * 100_000 + "}")
    with pytest.raises(CheckpointError, match=r"meta.json is not valid JSON \(truncated or corrupt\): RecursionError"):
        irobotics.load_checkpoint(path)
    path = ddqn_checkpoint(tmp_path / "ckpt2")
    (path / CONFIG).write_text("agent: " + "[" * 100_000 + "]" * 100_000 + "\n")
    rehash(path)
    with pytest.raises(CheckpointError, match=r"config.yaml is not valid YAML: RecursionError"):
        irobotics.load_checkpoint(path)


@pytest.mark.parametrize("agent, message", [
    ("{hidden: [], head_hidden: 16}", r"agent.hidden must be a list of 1 to 64 layer widths, got \[\]"),
    ("{hidden: [32, x], head_hidden: 16}", r"agent.hidden must hold whole numbers in \[1, 1048576\], got \[32, 'x'\]"),
    ("{hidden: [32, 32], head_hidden: 0}", r"agent.head_hidden must hold whole numbers in \[1, 1048576\], got 0"),
    ("{hidden: [32, 32]}", r"agent.head_hidden is missing"),
    ("[1, 2]", r"agent.hidden is missing"),
])
def test_a_malformed_network_config_in_a_checkpoint_is_one_line(tmp_path, agent, message):
    path = ddqn_checkpoint(tmp_path / "ckpt")
    (path / CONFIG).write_text(f"agent: {agent}\n")
    rehash(path)
    with pytest.raises(CheckpointError, match=rf"ckpt/config.yaml: {message}$"):
        irobotics.load_checkpoint(path)


def test_weights_of_the_wrong_shape_are_one_line(tmp_path, monkeypatch):
    path = ddqn_checkpoint(tmp_path / "ckpt")
    torch.manual_seed(0)
    save_checkpoint(tmp_path / "other", build_network([32, 24], 16).state_dict(), {"agent": AGENT}, kind="homeostatic_ddqn", experiment="t", step=1)
    (path / WEIGHTS).write_bytes((tmp_path / "other" / WEIGHTS).read_bytes())
    rehash(path)
    with pytest.raises(CheckpointError, match=r"tensor 'features.2.weight' has shape \[24, 32\], but config.yaml \(agent.hidden=\[32, 32\]"):
        irobotics.load_checkpoint(path)
    # the SB3 baseline's loader checks the same way
    sb3 = save_checkpoint(tmp_path / "sb3", {"q_net.0.weight": torch.zeros(8, 9), "q_net.0.bias": torch.zeros(8), "q_net.2.weight": torch.zeros(7, 8),
                                             "q_net.2.bias": torch.zeros(7)}, {"agent": {"net_arch": [16]}}, kind="homeostatic_sb3_dqn", experiment="t", step=1)
    with pytest.raises(CheckpointError, match=r"tensor 'q_net.0.weight' has shape \[8, 9\], but config.yaml \(agent.net_arch=\[16\]\) needs \[16, 9\]$"):
        irobotics.load_checkpoint(sb3)
    # a loader without such a check: torch's several lines of load_state_dict become one
    from irobotics.agents import loading

    monkeypatch.setitem(loading.LOADERS, "tiny_linear", f"{__name__}:TinyLinear")
    lin = save_checkpoint(tmp_path / "lin", {"weight": torch.zeros(3, 4), "bias": torch.zeros(3)}, {}, kind="tiny_linear", experiment="t", step=1)
    with pytest.raises(CheckpointError) as err:
        irobotics.load_checkpoint(lin)
    assert re.fullmatch(r".*/lin: weights or config do not fit a tiny_linear model: size mismatch for weight: copying a param with shape "
                        r"torch.Size\(\[3, 4\]\) from checkpoint, the shape in current model is torch.Size\(\[2, 4\]\)\. \(and 1 more\)",
                        one_line(str(err.value)))


class TinyLinear:
    @classmethod
    def from_checkpoint(cls, ckpt):
        torch.nn.Linear(4, 2).load_state_dict(ckpt.tensors)


BAD_STATES = [
    ({"__dict__": [["frames", 0], ["w", {"__tensor__": "s.nope"}]], "ordered": False}, r"refers to tensor 's.nope', which \S+state.safetensors does not hold"),
    ([1, 2, 3], r"must hold a saved mapping \(as Run.save_train_state writes it\), got list \[1, 2, 3\]"),
    ({"__dict__": [["frames", -5]], "ordered": False}, r"frames must be a non-negative integer, got -5"),
    ({"__dict__": [["step", 1.5]], "ordered": False}, r"step must be a non-negative integer, got 1.5"),
]


@pytest.mark.parametrize("state, message", BAD_STATES)
def test_a_crafted_train_state_is_one_line_before_anything_is_written(tmp_path, cli, state, message):
    from irobotics.config import check_resume
    from irobotics.run import Run

    folder = crafted_run(tmp_path / "run", state)
    before = tree(folder)
    with pytest.raises(ConfigError, match=rf"^resume: \S+/train_state/state.json:? {message}"):
        check_resume(folder)
    out = cli("train.py", *TINY_DDQN, f"paths.run_root={tmp_path / 'runs'}", f"resume={folder}", check=False)
    assert out.returncode == 2 and re.match(rf"config error: resume: \S+/state.json:? {message}", one_line(out.stderr)), out.stderr
    assert tree(folder) == before  # the refused resume wrote nothing into the run
    if "frames" not in message and "step" not in message:  # the reader of the state itself answers in one line too
        with pytest.raises(CheckpointError, match=rf"^resume: \S+/state.json:? (the saved state )?{message.split(',')[0]}"):
            Run(folder, tensorboard=False).load_train_state()


def test_a_resume_of_a_missing_folder_or_of_one_without_state_is_one_line(tmp_path, cli):
    missing = tmp_path / "nope"
    out = cli("train.py", *TINY_DDQN, f"paths.run_root={tmp_path / 'runs'}", f"resume={missing}", check=False)
    assert out.returncode == 2 and one_line(out.stderr) == f"config error: resume: run directory not found: {missing}"
    assert not missing.exists()
    empty = tmp_path / "empty"
    empty.mkdir()
    out = cli("train.py", *TINY_DDQN, f"paths.run_root={tmp_path / 'runs'}", f"resume={empty}", check=False)
    assert out.returncode == 2 and one_line(out.stderr) == (f"config error: resume: {empty} has no train_state/ to resume from "
                                                            "(was it started with this version?)")
    assert list(empty.iterdir()) == []


@pytest.mark.slow
def test_a_resume_of_a_missing_folder_is_one_line_on_the_real_command_line(tmp_path):
    out = subprocess.run([sys.executable, str(ROOT / "train.py"), f"paths.run_root={tmp_path}", f"resume={tmp_path / 'nope'}"],
                         capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=300)
    assert out.returncode == 2 and one_line(out.stderr) == f"config error: resume: run directory not found: {tmp_path / 'nope'}"


# -- 4. refused where it was accepted -------------------------------------------------------------------
def test_an_empty_run_root_is_refused_before_anything_is_written():
    with pytest.raises(ConfigError, match=r"^paths.run_root: must name a folder, got ''"):
        compose_train("paths.run_root=")
    with pytest.raises(ConfigError, match=r"^paths.checkpoints: must name a folder, got ' '"):
        compose_train("paths.checkpoints=' '")
    root = sorted(os.listdir("/"))
    out = subprocess.run([sys.executable, str(ROOT / "train.py"), "paths.run_root="], capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=120)
    assert out.returncode == 2 and one_line(out.stderr).startswith("config error: paths.run_root: must name a folder, got ''")
    assert sorted(os.listdir("/")) == root  # nothing made at the file system's root


def _ddqn_trainer():
    from irobotics.agents.dqn.config import DuelingDQNConfig
    from irobotics.agents.dqn.train import DuelingDQNTrainer
    from irobotics.envs.homeostatic.config import HomeostaticConfig

    agent = DuelingDQNConfig(total_frames=64, num_envs=8, learning_starts=16, batch_size=16, buffer_size=64, dev_every=800,
                             checkpoint_every=800, dev_episodes=1, hidden=[8], head_hidden=4)
    return DuelingDQNTrainer(HomeostaticConfig(episode_steps=20), agent, 0)


def test_a_train_state_with_impossible_counters_is_refused_by_the_trainer(tmp_path):
    from irobotics.run import Run

    tr = _ddqn_trainer()
    tr.collect()
    run = Run(tmp_path / "run", {}, tensorboard=False)
    run.save_train_state(tr.state_dict())
    state = run.load_train_state()
    fresh = _ddqn_trainer()
    for key, value, message in [("frames", -5, r"frames must be a non-negative integer, got -5"),
                                ("frames", 12, r"frames \(12\) must be a multiple of agent.num_envs \(8\)"),
                                ("next_dev", "soon", r"next_dev must be a non-negative integer, got 'soon'")]:
        with pytest.raises(CheckpointError, match=rf"^resume: the ddqn training state \(train_state/state.json\): {message}"):
            fresh.load_state_dict({**state, key: value})
    with pytest.raises(CheckpointError, match=r"^resume: the ddqn training state \(train_state/state.json\) must be a mapping, got list$"):
        fresh.load_state_dict([1, 2])
    with pytest.raises(CheckpointError, match=r"lacks optim, buffer"):
        fresh.load_state_dict({k: v for k, v in state.items() if k not in ("optim", "buffer")})
    key = next(iter(state["loss_module"]))
    with pytest.raises(CheckpointError, match=rf"\): loss_module tensor '{re.escape(key)}' has shape \[1\], but agent.hidden=\[8\], "
                                              r"agent.head_hidden=4 need \[8, 9\]$"):
        fresh.load_state_dict({**state, "loss_module": {**state["loss_module"], key: torch.zeros(1)}})  # torchrl would broadcast it
    with pytest.raises(CheckpointError) as err:
        fresh.load_state_dict({**state, "optim": {"state": 5}})
    assert re.match(r"resume: the ddqn training state \(train_state/state.json\) does not fit this trainer .*: (KeyError|TypeError|ValueError)",
                    one_line(str(err.value)))
    fresh = _ddqn_trainer()
    fresh.load_state_dict(state)  # the real state still loads
    assert fresh.frames == tr.frames == 16
    run.close()


@pytest.mark.parametrize("overrides, message", [
    (("agent.batch_size=6000", "agent.buffer_size=5000"), r"^agent.batch_size: must be <= agent.buffer_size \(5000\), got 6000: a batch is drawn"),
    (("agent.learning_starts=6000", "agent.buffer_size=5000"), r"^agent.learning_starts: must be <= agent.buffer_size \(5000\), got 6000"),
    (("agent.total_frames=3200", "agent.learning_starts=4000"), r"^agent.total_frames: must reach the first update at 4000 frames .*got 3200: "
                                                                r"the run would end without a single update"),
    (("experiment=homeostatic_sb3_dqn", "agent.total_timesteps=100", "agent.learning_starts=100"), r"^agent.total_timesteps: must exceed "
                                                                                                   r"agent.learning_starts \(100\), got 100"),
])
def test_settings_that_never_update_are_refused(overrides, message):
    with pytest.raises(ConfigError, match=message):
        compose_train(*overrides)
    compose_train(*TINY_DDQN)  # the tiny test budget still passes


@pytest.mark.parametrize("name", [WEIGHTS, CONFIG, META])
def test_a_checkpoint_file_that_is_a_symbolic_link_is_refused(tmp_path, name):
    path = ddqn_checkpoint(tmp_path / "ckpt")
    outside = tmp_path / "outside"
    outside.write_bytes((path / name).read_bytes())  # the very bytes: checksums match, only the place differs
    (path / name).unlink()
    (path / name).symlink_to(outside)
    with pytest.raises(CheckpointError, match=rf"ckpt/{re.escape(name)} is a symbolic link: the files of a checkpoint must be its own regular files"):
        irobotics.load_checkpoint(path)
    ddqn_checkpoint(tmp_path / "linked_folder_target")
    (tmp_path / "linked").symlink_to(tmp_path / "linked_folder_target")  # a link to a whole checkpoint folder is fine
    assert irobotics.load_checkpoint(tmp_path / "linked").meta["step"] == 7
