"""The ``device`` setting reaches every trainer and every evaluation that runs a model.

No GPU is needed: the trainers are run with their resolved device replaced by torch's ``meta`` device (tensors
with shapes and no data). A trainer that honours the setting builds its models there, moves its batches there,
computes a forward pass there and stops at the first value it reads back (``Tensor.item()``, ``.cpu()``,
``.numpy()``: "no data"). A trainer that ignored the setting would train on the CPU and finish; one that moved
its model but not its batches (or the reverse) stops at torch's device-mismatch error instead, which these tests
tell apart. A CUDA device is never used here; the CUDA paths themselves run only where a GPU is present.
"""

import re
import sys
from pathlib import Path

import pytest
import torch
from hydra import compose, initialize_config_dir
from torch.overrides import TorchFunctionMode
from torch.utils._pytree import tree_leaves

from irobotics.config import validate
from irobotics.errors import ConfigError
from irobotics.run import Run
from irobotics.schemas import register_all
from irobotics.tasks import get_task

ROOT = Path(__file__).resolve().parents[1]
META = torch.device("meta")
# what a computation on the meta device stops at: reading a value back, or an op that has no meta kernel
NO_DATA = re.compile(r"Cannot copy out of meta tensor|cannot be called on meta tensors|can't convert meta device type tensor"
                     r"|with Meta tensors, but there was no fake impl or Meta kernel registered")
COMMON = ["progress=false", "num_threads=1", "logger=none", "eval.baseline_checkpoints={}"]

# the smallest runs of each trainer (one or two optimisation steps of tiny models)
TINY = {
    "chitchat": ["experiment=chitchat", "agent.embed=8", "agent.hidden=16", "agent.batch_size=8", "agent.steps=2", "data.dev_pairs=4",
                 "data.max_prompts=2", "data.topic_pairs=0", "data.selection_pairs=8",
                 "agent.dev_every=2", "agent.save_every=2", "agent.log_every=1", "agent.max_reply_tokens=4"],
    "style_evaluators": ["experiment=style_evaluators", "agent.judge.steps=2", "agent.judge.emb_dim=8", "agent.judge.filters=4",
                         "agent.lm.steps=2", "agent.lm.emb_dim=8", "agent.lm.hidden=8"],
    "style_transfer": ["experiment=style_transfer", "agent.steps=2", "agent.d_model=16", "agent.layers=1", "agent.heads=2",
                       "agent.batch_size=8", "agent.warmup=1", "data.max_test=4", "data.examples=1"],
    "style_transfer_paper": ["experiment=style_transfer_paper", "agent.pretrain_steps=1", "agent.ae_steps=1", "agent.steps=1",
                             "agent.emb_dim=8", "agent.dim_y=4", "agent.dim_z=8", "agent.d_filters=4", "agent.batch_size=4",
                             "agent.dev_sentences=2", "agent.dev_every=1", "data.max_test=4", "data.examples=1"],
    "vqg": ["experiment=vqg", "data.train_size=12", "data.val_size=4", "data.test_size=2", "data.examples=1",
            "agent.enc_blocks=[[4],[4],[8],[8]]", "agent.fc1=16", "agent.feature=16", "agent.hidden=16", "agent.embed=8",
            "agent.pretrain_epochs=1", "agent.steps=2", "agent.log_every=1", "agent.monitor_images=0", "agent.n_samples=2"],
    "fss_cnn_terrain": ["experiment=fss_cnn_terrain", "data.train_patterns=14", "data.held_out=8", "data.budgets=[4]",
                        "data.seeds=1", "data.active_pool=0"],
    "fss_cnn_digits": ["experiment=fss_cnn_digits", "data.train_patterns=4", "data.budgets=[4]", "data.seeds=1", "data.cnn_steps=2"],
}
TASK_MODULES = ("chitchat", "style_transfer", "vqg", "fss_cnn", "homeostatic", "social", "omni", "arm")
# their data and vocabulary take seconds to build (chitchat: 109k pairs, 23 s on 2 cores)
SLOW = {"style_evaluators", "style_transfer_paper", "chitchat", "style_transfer"}


def cases(names, slow=SLOW):
    return [pytest.param(n, marks=pytest.mark.slow) if n in slow else n for n in names]


def compose_run(name: str, *extra: str):
    register_all()
    with initialize_config_dir(str(ROOT / "configs"), version_base="1.3"):
        return validate(compose(config_name="train", overrides=[*TINY.get(name, [f"experiment={name}"]), *COMMON, *extra]))


class Witness(TorchFunctionMode):
    """Counts the torch calls whose tensors are all on the meta device and that combine the model (a parameter)
    with data (a tensor that is not a parameter), or at least two meta tensors (the FSS-CNN's cells are plain
    tensors, not parameters)."""

    def __init__(self):
        super().__init__()
        self.model_and_data = self.meta_pairs = 0

    def __torch_function__(self, func, types, args=(), kwargs=None):
        kwargs = kwargs or {}
        ts = [t for t in tree_leaves((args, kwargs)) if isinstance(t, torch.Tensor) and t.dim() > 0]
        meta = [t for t in ts if t.device.type == "meta"]
        if len(meta) == len(ts) and len(meta) >= 2:
            self.meta_pairs += 1
            if any(isinstance(t, torch.nn.Parameter) for t in meta) and any(not isinstance(t, torch.nn.Parameter) for t in meta):
                self.model_and_data += 1
        return func(*args, **kwargs)


@pytest.fixture
def on_meta(monkeypatch):
    """``resolve_device`` gives the meta device, in the module that defines it and in every task that imported it."""
    import importlib

    import torch.fx.experimental._config as fx_config

    import irobotics.agents.common.device as device

    # boolean-mask indexing on meta tensors gets a shape (all entries selected) instead of stopping there, so the
    # mask-and-infill model's masked batches reach the model
    def fake(name="cpu"):
        return META

    original = device.resolve_device
    tasks = [importlib.import_module(f"irobotics.tasks.{t}") for t in TASK_MODULES]  # before the patch: they bind the real one
    monkeypatch.setattr(device, "resolve_device", fake)
    for mod in tasks:
        if hasattr(mod, "resolve_device"):
            monkeypatch.setattr(mod, "resolve_device", fake)
    with fx_config.patch(meta_nonzero_assume_all_nonzero=True):
        yield
    # a module first imported during the test bound the fake by name; later tests (and in-process CLI runs) get the real one
    for name, mod in list(sys.modules.items()):
        if name.startswith("irobotics") and getattr(mod, "resolve_device", None) is fake:
            setattr(mod, "resolve_device", original)


def run_on_meta(fn) -> Witness:
    w = Witness()
    with pytest.raises((RuntimeError, NotImplementedError, TypeError)) as err:
        with w:
            fn()
    assert NO_DATA.search(str(err.value)), f"not the meta device's no-data error (a device mismatch?): {err.value}"
    return w


# -- device=cuda without CUDA ------------------------------------------------------------------------
@pytest.mark.parametrize("name", [*TINY, "homeostatic_ddqn", "homeostatic_sb3_dqn", "omni_residual", "arm_residual_force"])
def test_cuda_without_cuda_is_a_config_error_before_the_trainer_writes(name, tmp_path, monkeypatch):
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    cfg = compose_run(name, "device=cuda")
    run = Run(tmp_path / "run", {}, tensorboard=False)
    with pytest.raises(ConfigError, match=r"^device: cuda requested but CUDA is not available"):
        get_task(cfg.task).train(cfg, run)
    assert not run.checkpoint_dir.exists() and not run.state_dir.exists()
    assert not (run.dir / "metrics.json").exists()


@pytest.mark.slow
@pytest.mark.skipif(torch.cuda.is_available(), reason="checks the error of a machine without CUDA")
@pytest.mark.parametrize("script,name", [("train.py", "chitchat"), ("train.py", "vqg"), ("eval.py", "style_transfer"),
                                         ("train.py", "fss_cnn_terrain")])
def test_cuda_without_cuda_exits_2_with_one_line(script, name, cli, tmp_path):
    proc = cli(script, f"experiment={name}", f"paths.run_root={tmp_path}", "device=cuda", "progress=false", check=False)
    assert proc.returncode == 2, proc.stderr
    assert re.fullmatch(r"config error: device: cuda requested but CUDA is not available \([^)]*\); use device=cpu or device=auto",
                        proc.stderr.strip()), proc.stderr
    assert not list(tmp_path.glob("*/*/config.yaml")) and not list(tmp_path.glob("*/*/checkpoint"))  # the run wrote nothing


# -- the models and the batches go to the device ------------------------------------------------------
@pytest.mark.parametrize("name", cases(TINY))
def test_every_trainer_trains_on_the_resolved_device(name, tmp_path, on_meta):
    cfg = compose_run(name)
    run = Run(tmp_path / "run", {}, tensorboard=False)
    w = run_on_meta(lambda: get_task(cfg.task).train(cfg, run))
    if name.startswith("fss_cnn"):
        assert w.meta_pairs > 0  # the S/C cells' kernels met the patterns on the device
    else:
        assert w.model_and_data > 0  # a parameter met a batch on the device
    assert not run.checkpoint_dir.exists()  # nothing of a run that never finished is published


@pytest.mark.parametrize("name", cases(["chitchat", "style_transfer", "style_transfer_paper", "vqg", "fss_cnn_terrain", "fss_cnn_digits"],
                                      slow={"chitchat", "style_transfer", "style_transfer_paper", "fss_cnn_digits"}))
def test_every_evaluation_runs_its_models_on_the_resolved_device(name, tmp_path, on_meta):
    cfg = compose_run(name)  # the published checkpoint of the experiment
    w = run_on_meta(lambda: get_task(cfg.task).evaluate(cfg, Run(tmp_path / "run", {}, tensorboard=False)))
    assert (w.meta_pairs if name.startswith("fss_cnn") else w.model_and_data) > 0


# (the Dueling DQN is not among them: torchrl's replay buffer stops on the meta device (aten::is_set_to has no meta
# kernel) before the first forward pass)
@pytest.mark.slow
@pytest.mark.parametrize("name", ["homeostatic_sb3_dqn", "omni_residual", "arm_residual_force"])
def test_the_rl_trainers_train_on_the_resolved_device(name, tmp_path, on_meta):
    budget = {"homeostatic_sb3_dqn": ["agent.total_timesteps=200", "agent.learning_starts=50", "agent.batch_size=8"],
              "omni_residual": ["agent.total_timesteps=200", "agent.learning_starts=50", "agent.batch_size=8", "agent.num_envs=2"],
              "arm_residual_force": ["agent.total_timesteps=200", "agent.learning_starts=50", "agent.batch_size=8", "agent.num_envs=2"]}
    cfg = compose_run(name, *budget[name])
    w = run_on_meta(lambda: get_task(cfg.task).train(cfg, Run(tmp_path / "run", {}, tensorboard=False)))
    assert w.model_and_data > 0


# -- device=auto trains (on the CPU here); what is saved loads on the CPU ----------------------------
@pytest.mark.slow
@pytest.mark.parametrize("name", ["chitchat", "vqg", "fss_cnn_terrain"])  # (the style-transfer system tests train on the CPU)
def test_device_auto_trains_a_tiny_run_whose_checkpoint_loads_on_the_cpu(name, tmp_path):
    import irobotics

    cfg = compose_run(name, "device=auto")
    run = Run(tmp_path / "run", {}, tensorboard=False)
    metrics = get_task(cfg.task).train(cfg, run)
    assert metrics
    obj = irobotics.load_checkpoint(run.checkpoint_dir)
    nets = [m for m in vars(obj).values() if isinstance(m, torch.nn.Module)]
    assert all(p.device.type == "cpu" for m in nets for p in m.parameters())
    assert nets or obj.device.type == "cpu"  # the FSS-CNN: its cells, no torch module


def test_random_state_of_a_gpu_run_resumes_on_the_cpu(tmp_path):
    """A train state records the CUDA generator next to the CPU one; on a machine without CUDA the CPU stream is
    restored and the CUDA state is left alone (the checkpoint and the train state hold only CPU tensors)."""
    from irobotics.agents.common.device import rng_state, set_rng_state

    torch.manual_seed(7)
    state = rng_state("cpu")
    state["cuda"] = torch.zeros(16, dtype=torch.uint8)  # what a GPU run adds (torch.cuda.get_rng_state)
    run = Run(tmp_path / "run", {}, tensorboard=False)
    run.save_train_state({"rng": state, "step": 3})
    expected = torch.rand(4)
    torch.manual_seed(99)
    loaded = run.load_train_state()
    assert set(loaded["rng"]) == {"cpu", "cuda"} and loaded["rng"]["cuda"].device.type == "cpu"
    set_rng_state(loaded["rng"], "cpu")
    assert torch.equal(torch.rand(4), expected)
    set_rng_state(state["cpu"])  # the bare CPU state of older train states
    assert torch.equal(torch.rand(4), expected)
