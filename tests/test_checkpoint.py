"""Checkpoints: round trip in a fresh process, atomic writes, clear errors on damage, no pickles."""

import json
import subprocess
import sys

import numpy as np
import pytest
import torch

import irobotics
from irobotics.agents.dqn.policy import DuelingDQNPolicy, build_network
from irobotics.checkpoint import read_checkpoint, save_checkpoint
from irobotics.errors import CheckpointError

AGENT = {"hidden": [32, 32], "head_hidden": 16}


@pytest.fixture
def saved(tmp_path):
    torch.manual_seed(0)
    net = build_network(AGENT["hidden"], AGENT["head_hidden"])
    path = save_checkpoint(tmp_path / "ckpt", net.state_dict(), {"agent": AGENT}, kind="homeostatic_ddqn",
                           experiment="test", step=7, metrics={"rsr": 1.0})
    return path, DuelingDQNPolicy(net)


@pytest.mark.slow
def test_round_trip_in_a_fresh_process_gives_the_same_actions(saved, tmp_path):
    path, policy = saved
    obs = np.random.default_rng(0).random((64, 9)).astype(np.float32)
    np.save(tmp_path / "obs.npy", obs)
    code = ("import sys, numpy as np, irobotics; p = irobotics.load_checkpoint(sys.argv[1]); "
            "np.save(sys.argv[3], p.act(np.load(sys.argv[2]))); assert 'hydra' not in sys.modules, 'Hydra was imported'; "
            "print(p.act(np.load(sys.argv[2])[0]))")
    out = subprocess.run([sys.executable, "-c", code, str(path), str(tmp_path / "obs.npy"), str(tmp_path / "a.npy")],
                         capture_output=True, text=True, check=True)
    np.testing.assert_array_equal(np.load(tmp_path / "a.npy"), policy.act(obs))
    assert int(out.stdout.strip().splitlines()[-1]) == policy.act(obs[0])


def test_single_and_batched_act(saved):
    path, _ = saved
    policy = irobotics.load_checkpoint(path)
    obs = np.zeros((3, 9), np.float32)
    assert isinstance(policy.act(obs[0]), int)
    assert policy.act(obs).shape == (3,)
    with pytest.raises(ValueError, match=r"shape \(9,\)"):
        policy.act(np.zeros(5))


def test_meta_records_provenance(saved):
    path, _ = saved
    meta = json.loads((path / "meta.json").read_text())
    assert meta["kind"] == "homeostatic_ddqn" and meta["step"] == 7 and meta["experiment"] == "test"
    assert meta["versions"]["torch"].startswith("2.10")
    assert set(meta["sha256"]) == {"model.safetensors", "config.yaml"}
    assert sorted(p.name for p in path.iterdir()) == ["config.yaml", "meta.json", "model.safetensors"]


def test_overwrite_is_atomic_and_leaves_no_temporaries(saved):
    path, _ = saved
    net = build_network(AGENT["hidden"], AGENT["head_hidden"])
    save_checkpoint(path, net.state_dict(), {"agent": AGENT}, kind="homeostatic_ddqn", experiment="test", step=8)
    assert read_checkpoint(path).meta["step"] == 8
    assert [p.name for p in path.parent.iterdir()] == ["ckpt"]


def test_missing_checkpoint(tmp_path):
    with pytest.raises(CheckpointError, match="not found"):
        irobotics.load_checkpoint(tmp_path / "nope")


def test_truncated_weights(saved):
    path, _ = saved
    data = (path / "model.safetensors").read_bytes()
    (path / "model.safetensors").write_bytes(data[: len(data) // 2])
    with pytest.raises(CheckpointError, match="model.safetensors"):
        irobotics.load_checkpoint(path)


def test_tampered_weights_are_detected_by_checksum(saved):
    path, _ = saved
    data = bytearray((path / "model.safetensors").read_bytes())
    data[-1] ^= 0xFF
    (path / "model.safetensors").write_bytes(bytes(data))
    with pytest.raises(CheckpointError, match="SHA-256"):
        irobotics.load_checkpoint(path)


def test_corrupt_meta_and_missing_file(saved):
    path, _ = saved
    (path / "meta.json").write_text("{not json")
    with pytest.raises(CheckpointError, match="meta.json is not valid JSON"):
        irobotics.load_checkpoint(path)
    (path / "config.yaml").unlink()
    with pytest.raises(CheckpointError, match="config.yaml is missing"):
        irobotics.load_checkpoint(path)


def test_weights_that_do_not_fit_the_config(saved):
    path, _ = saved
    (path / "config.yaml").write_text("agent: {hidden: [64, 64], head_hidden: 16}\n")
    meta = json.loads((path / "meta.json").read_text())
    from irobotics.checkpoint import sha256_file

    meta["sha256"]["config.yaml"] = sha256_file(path / "config.yaml")
    (path / "meta.json").write_text(json.dumps(meta))
    with pytest.raises(CheckpointError, match="do not fit"):
        irobotics.load_checkpoint(path)


def test_a_pickle_is_never_loaded(saved):
    """A pickle disguised as the weights file must be refused, not executed."""
    import pickle

    path, _ = saved
    (path / "model.safetensors").write_bytes(pickle.dumps({"x": 1}))
    with pytest.raises(CheckpointError):
        irobotics.load_checkpoint(path)


def test_published_checkpoints_load():
    from .conftest import ROOT

    for name in ("homeostatic_ddqn", "homeostatic_sb3_dqn"):
        policy = irobotics.load_checkpoint(ROOT / "checkpoints" / name)
        assert policy.act(np.full(9, 0.5, np.float32)) in range(7)


@pytest.mark.slow
def test_every_published_checkpoint_verifies_and_builds():
    from .conftest import ROOT

    # checkpoints/EXPERIMENT/ holds one checkpoint, or several in named sub-folders (checkpoints/EXPERIMENT/PART/)
    published = sorted((p, p.name) for p in (ROOT / "checkpoints").iterdir() if (p / "meta.json").exists())
    published += sorted((p, p.parent.name) for p in (ROOT / "checkpoints").glob("*/*") if (p / "meta.json").exists())
    assert len(published) >= 5
    for path, experiment in published:
        obj = irobotics.load_checkpoint(path)
        assert obj is not None and read_checkpoint(path).meta["experiment"] == TRAINED_BY.get(experiment, experiment), path


# Published folders whose model an experiment of another name trained: the seq2seq that experiment=chitchat trained on
# chatterbot-corpus, kept as the chit-chat of SocialRobot-v0's published cache and Dueling DQN.
TRAINED_BY = {"chitchat_chatterbot": "chitchat"}
