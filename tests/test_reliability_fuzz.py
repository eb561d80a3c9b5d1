"""Property-based fuzzing (hypothesis) of config validation and of the checkpoint and train-state readers: random or
mutated settings, random bytes, mutated ``meta.json`` / ``config.yaml`` / safetensors headers / ``state.json`` give
the project's one-line errors (``ConfigError``, ``CheckpointError``) or a valid result, never another exception.

Deterministic (``derandomize``) and bounded (``max_examples``): about a minute on two cores."""

import hashlib
import json
import shutil
import struct
import tempfile
from pathlib import Path

import pytest
import torch
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import irobotics
from irobotics.agents.dqn.config import DuelingDQNConfig, SB3DQNConfig
from irobotics.agents.dqn.policy import build_network
from irobotics.checkpoint import CONFIG, META, WEIGHTS, save_checkpoint
from irobotics.config import EvalConfig, PathsConfig, check_resume, check_train_state
from irobotics.errors import CheckpointError, ConfigError

from .conftest import ROOT

pytestmark = pytest.mark.slow

FUZZ = settings(max_examples=60, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
FAST = settings(max_examples=250, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])

# no subnormal floats: a library compiled with -ffast-math (loaded by another test in the same worker) flushes them
JSON = st.recursive(st.none() | st.booleans() | st.integers(-2**70, 2**70) | st.floats(allow_nan=False, allow_subnormal=False) | st.text(max_size=20),
                    lambda kids: st.lists(kids, max_size=4) | st.dictionaries(st.text(max_size=8), kids, max_size=4), max_leaves=12)
INTS = st.one_of(st.integers(-3, 3), st.integers(-2**40, 2**40), st.sampled_from([0, 1, 2**31, 2**63, 10**12, 10**18, 10**30]))
FLOATS = st.one_of(st.floats(-10, 10, allow_subnormal=False), st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=False),
                   st.sampled_from([0.0, 1.0, 1e-300, 1e300]))


def one_line_error(exc: BaseException) -> None:
    assert isinstance(exc, (ConfigError, CheckpointError)), f"{type(exc).__name__}: {exc}"
    assert "\n" not in str(exc) and str(exc).strip(), repr(str(exc))


# -- config validation ------------------------------------------------------------------------------
DDQN_INTS = ("total_frames", "num_envs", "steps_per_iter", "updates_per_iter", "batch_size", "buffer_size", "learning_starts",
             "head_hidden", "checkpoint_every", "dev_every", "dev_episodes", "dev_seed")
DDQN_FLOATS = ("lr", "gamma", "eps_start", "eps_end", "eps_fraction", "tau", "grad_clip")


@FAST
@given(ints=st.dictionaries(st.sampled_from(DDQN_INTS), INTS, max_size=4),
       floats=st.dictionaries(st.sampled_from(DDQN_FLOATS), FLOATS, max_size=3),
       hidden=st.lists(INTS, max_size=3))
def test_ddqn_settings_are_valid_or_one_config_error(ints, floats, hidden):
    try:
        DuelingDQNConfig(**ints, **floats, hidden=hidden)
    except Exception as exc:  # noqa: BLE001 - the property: nothing but a ConfigError
        one_line_error(exc)


@FAST
@given(ints=st.dictionaries(st.sampled_from(("total_timesteps", "buffer_size", "learning_starts", "batch_size", "train_freq",
                                             "gradient_steps", "target_update_interval", "save_every")), INTS, max_size=4),
       net_arch=st.lists(INTS, max_size=3), episodes=INTS, seed_base=INTS, run_root=st.text(max_size=5))
def test_sb3_eval_and_paths_settings_are_valid_or_one_config_error(ints, net_arch, episodes, seed_base, run_root):
    for build in (lambda: SB3DQNConfig(**ints, net_arch=net_arch), lambda: EvalConfig(episodes=episodes, seed_base=seed_base),
                  lambda: PathsConfig(run_root=run_root)):
        try:
            build()
        except Exception as exc:  # noqa: BLE001
            one_line_error(exc)


def _override(value) -> str:
    if isinstance(value, float):
        return "nan" if value != value else ("inf" if value == float("inf") else "-inf" if value == float("-inf") else repr(value))
    return str(value)


@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(ints=st.dictionaries(st.sampled_from([f"agent.{k}" for k in DDQN_INTS] + ["eval.episodes", "eval.seed_base", "seed",
                                                                                  "num_threads", "logger.log_every"]), INTS, max_size=3),
       floats=st.dictionaries(st.sampled_from([f"agent.{k}" for k in DDQN_FLOATS]), FLOATS, max_size=2),
       resume=st.sampled_from([None, "/nonexistent/run", str(ROOT / "configs"), str(ROOT / "train.py"), ""]))
def test_composed_overrides_are_valid_or_one_config_error(ints, floats, resume):
    from hydra import compose, initialize_config_dir

    from irobotics.config import validate
    from irobotics.schemas import register_all

    register_all()
    overrides = [f"{k}={_override(v)}" for k, v in {**ints, **floats}.items()]
    if resume is not None:
        overrides.append(f"resume={resume}" if resume else "resume=''")
    with initialize_config_dir(str(ROOT / "configs"), version_base="1.3"):
        cfg = compose(config_name="train", overrides=overrides)
        try:
            validate(cfg)
        except Exception as exc:  # noqa: BLE001
            one_line_error(exc)


# -- the checkpoint reader ----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def template(tmp_path_factory):
    torch.manual_seed(0)
    net = build_network([8, 8], 4)
    return save_checkpoint(tmp_path_factory.mktemp("fuzz") / "ckpt", net.state_dict(), {"agent": {"hidden": [8, 8], "head_hidden": 4}},
                           kind="homeostatic_ddqn", experiment="fuzz", step=1)


def _copy(template: Path) -> tuple[tempfile.TemporaryDirectory, Path]:
    tmp = tempfile.TemporaryDirectory()
    path = Path(tmp.name) / "ckpt"
    shutil.copytree(template, path)
    return tmp, path


def _rehash(path: Path, meta: dict | None = None) -> None:
    meta = json.loads((path / META).read_text()) if meta is None else meta
    if isinstance(meta, dict) and isinstance(meta.get("sha256"), dict):
        meta["sha256"] = {n: hashlib.sha256((path / n).read_bytes()).hexdigest() for n in (WEIGHTS, CONFIG)}
    (path / META).write_text(json.dumps(meta))


def _load_only_one_line_errors(path: Path) -> None:
    try:
        irobotics.load_checkpoint(path)
    except Exception as exc:  # noqa: BLE001 - the property: a valid object or a CheckpointError
        one_line_error(exc)


@FUZZ
@given(name=st.sampled_from([WEIGHTS, CONFIG, META]), data=st.binary(max_size=600), rehash=st.booleans())
def test_random_bytes_in_any_file_give_one_checkpoint_error(template, name, data, rehash):
    tmp, path = _copy(template)
    with tmp:
        (path / name).write_bytes(data)
        if rehash and name != META:
            _rehash(path)
        _load_only_one_line_errors(path)


@FUZZ
@given(key=st.sampled_from(["format", "format_version", "kind", "experiment", "step", "metrics", "sha256", "training", "x"]),
       value=JSON | st.sampled_from(["homeostatic_ddqn", "homeostatic_sb3_dqn", "irobotics-checkpoint", 2, -1]), drop=st.booleans())
def test_a_mutated_meta_json_gives_one_checkpoint_error(template, key, value, drop):
    tmp, path = _copy(template)
    with tmp:
        meta = json.loads((path / META).read_text())
        if drop:
            meta.pop(key, None)
        else:
            meta[key] = value
        (path / META).write_text(json.dumps(meta))
        _load_only_one_line_errors(path)


@FUZZ
@given(agent=JSON | st.fixed_dictionaries({"hidden": JSON | st.lists(INTS, max_size=3), "head_hidden": JSON | INTS}),
       text=st.none() | st.text(max_size=80))
def test_a_mutated_config_yaml_gives_one_checkpoint_error(template, agent, text):
    import yaml

    tmp, path = _copy(template)
    with tmp:
        (path / CONFIG).write_text(text if text is not None else yaml.safe_dump({"agent": agent}))
        _rehash(path)
        _load_only_one_line_errors(path)


TENSOR = st.fixed_dictionaries({"dtype": st.sampled_from(["F32", "F16", "I64", "BOOL", "U8", "F64", "X9", ""]) | st.text(max_size=4),
                                "shape": st.lists(INTS, max_size=3) | JSON, "data_offsets": st.lists(INTS, max_size=3) | JSON})


@FUZZ
@given(header=st.dictionaries(st.sampled_from(["features.0.weight", "features.0.bias", "__metadata__", "x"]), TENSOR | JSON, max_size=3),
       data=st.binary(max_size=256), length=st.none() | INTS)
def test_a_crafted_safetensors_header_gives_one_checkpoint_error(template, header, data, length):
    tmp, path = _copy(template)
    with tmp:
        raw = json.dumps(header).encode()
        n = len(raw) if length is None else length % 2**64
        (path / WEIGHTS).write_bytes(struct.pack("<Q", n) + raw + data)
        _rehash(path)
        _load_only_one_line_errors(path)


@FUZZ
@given(flips=st.lists(st.tuples(st.integers(0, 10**6), st.integers(1, 255)), min_size=1, max_size=6))
def test_flipped_bytes_in_the_weights_give_one_checkpoint_error_or_load(template, flips):
    tmp, path = _copy(template)
    with tmp:
        data = bytearray((path / WEIGHTS).read_bytes())
        for pos, mask in flips:
            data[pos % len(data)] ^= mask
        (path / WEIGHTS).write_bytes(bytes(data))
        _rehash(path)
        _load_only_one_line_errors(path)


# -- the train-state reader ---------------------------------------------------------------------------
@FUZZ
@given(skeleton=JSON | st.fixed_dictionaries({"__dict__": st.lists(st.lists(JSON, min_size=1, max_size=3), max_size=3) | JSON}),
       ref=st.none() | st.text(max_size=6) | JSON, tensors=st.none() | st.binary(max_size=64))
def test_a_crafted_train_state_gives_one_line_errors(skeleton, ref, tensors):
    from safetensors.torch import save_file

    from irobotics.run import Run

    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        state = run_dir / "train_state"
        state.mkdir(parents=True)
        if isinstance(skeleton, dict) and isinstance(skeleton.get("__dict__"), list) and ref is not None:
            skeleton["__dict__"].append(["w", {"__tensor__": ref}])
        (state / "state.json").write_text(json.dumps(skeleton))
        if tensors is None:
            save_file({"s.w": torch.ones(2)}, str(state / "state.safetensors"))
        else:
            (state / "state.safetensors").write_bytes(tensors)
        for read in (lambda: check_train_state(state), lambda: check_resume(run_dir), lambda: Run(run_dir, tensorboard=False).load_train_state()):
            try:
                read()
            except Exception as exc:  # noqa: BLE001 - the property: a state or a one-line error
                one_line_error(exc)
