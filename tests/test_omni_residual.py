"""Residual policy checkpoint round trip (fresh process, no pickles) and the train/eval CLI end to end."""

import json
import subprocess
import sys

import numpy as np
import pytest
import torch

import irobotics
from irobotics.agents.residual.policy import ResidualPolicy, build_actor
from irobotics.checkpoint import save_checkpoint

from .conftest import run_dir_of


@pytest.fixture
def saved(tmp_path):
    torch.manual_seed(0)
    res, rl = ResidualPolicy(build_actor([32, 32])), ResidualPolicy(build_actor([32, 32]), "rl_only")
    tensors = {**res.state_dict("residual"), **rl.state_dict("rl_only")}
    path = save_checkpoint(tmp_path / "ckpt", tensors, {"agent": {"net_arch": [32, 32]}}, kind="omni_residual",
                           experiment="test", step=1)
    return path, res, rl


@pytest.mark.slow
def test_round_trip_in_a_fresh_process(saved, tmp_path):
    path, res, rl = saved
    obs = np.random.default_rng(0).normal(size=(16, 22)).astype(np.float32)
    np.save(tmp_path / "obs.npy", obs)
    code = ("import sys, numpy as np, irobotics; p = irobotics.load_checkpoint(sys.argv[1]); o = np.load(sys.argv[2]); "
            "np.save(sys.argv[3], p.act(o)); np.save(sys.argv[4], p.rl_only.act(o))")
    subprocess.run([sys.executable, "-c", code, str(path), str(tmp_path / "obs.npy"), str(tmp_path / "a.npy"),
                    str(tmp_path / "b.npy")], check=True, capture_output=True, text=True)
    np.testing.assert_allclose(np.load(tmp_path / "a.npy"), res.act(obs), atol=1e-6)
    np.testing.assert_allclose(np.load(tmp_path / "b.npy"), rl.act(obs), atol=1e-6)
    assert not np.allclose(res.act(obs), rl.act(obs))  # two different networks


def test_act_shapes_bounds_and_bad_obs(saved):
    path, _, _ = saved
    p = irobotics.load_checkpoint(path)
    assert p.mode == "residual" and p.rl_only.mode == "rl_only"
    a = p.act(np.full(22, 50.0, np.float32))
    assert a.shape == (3,) and np.all(np.abs(a) <= 1.0)
    assert p.act(np.zeros((5, 22))).shape == (5, 3)
    with pytest.raises(ValueError, match=r"\(22,\)"):
        p.act(np.zeros(21))
    with pytest.raises(ValueError, match="NaN"):
        p.act(np.full(22, np.nan))


@pytest.mark.slow
def test_train_and_eval_cli_tiny(cli, tmp_path):
    args = ["experiment=omni_residual", f"paths.run_root={tmp_path}", "progress=false", "logger.enabled=false",
            "env.duration=1.0", "env.alpha_tol=0.05", "agent.total_timesteps=320", "agent.learning_starts=160",
            "agent.num_envs=16", "agent.batch_size=32", "agent.net_arch=[16,16]", "eval.episodes=2"]
    run = run_dir_of(cli("train.py", *args, timeout=400))
    m = json.loads((run / "metrics.json").read_text())
    for sc in ("regulation", "tracking"):
        for c in ("pdc", "smc", "smc_residual", "rl_only"):
            assert np.isfinite(m[f"ise.{sc}.{c}"]) and np.isfinite(m[f"chattering.{sc}.{c}"])
    assert m["alpha_max"] > 0 and (run / "fig12_path.png").exists()
    ev = run_dir_of(cli("eval.py", *args[:-1], "eval.episodes=2", "eval.seed=2000000", f"checkpoint={run / 'checkpoint'}"))
    m2 = json.loads((ev / "metrics.json").read_text())
    assert m2["eval_seeds"] == [2000000, 2000001] and m2["ise.regulation.smc_residual"] != m["ise.regulation.smc_residual"]


@pytest.mark.slow
def test_ensemble_train_cli_tiny(cli, tmp_path):
    """experiment=omni_residual_unmodelled trains one SAC member per agent.ensemble_* entry (each with its own reward
    and budget) into one checkpoint whose policy averages them; the evaluation scores it against smc_prior."""
    args = ["experiment=omni_residual_unmodelled", f"paths.run_root={tmp_path}", "progress=false", "logger.enabled=false",
            "env.duration=1.0", "env.alpha_tol=0.05", "agent.ensemble_timesteps=[160,320]", "agent.learning_starts=64",
            "agent.num_envs=16", "agent.batch_size=32", "agent.net_arch=[16,16]", "eval.episodes=2"]
    run = run_dir_of(cli("train.py", *args, timeout=400))
    meta = json.loads((run / "checkpoint" / "meta.json").read_text())
    assert {k: v["timesteps"] for k, v in meta["training"].items() if isinstance(v, dict)} == {"residual": 160, "residual_1": 320}
    p = irobotics.load_checkpoint(run / "checkpoint")
    assert len(p.members) == 2 and p.rl_only is None
    m = json.loads((run / "metrics.json").read_text())
    assert np.isfinite(m["ise_reduction_vs_prior.regulation"]) and np.isfinite(m["worst_condition_ratio_vs_prior.tracking"])


@pytest.mark.slow
def test_sac_training_resumes_from_its_snapshot(tmp_path):
    """A run stopped after its first snapshot continues from it: same weights at the resume point, the
    replay buffer kept, only the remaining transitions trained; a corrupt snapshot is a clear error."""
    from dataclasses import replace

    from irobotics.agents.common.sb3 import load_snapshot
    from irobotics.agents.residual.config import SACResidualConfig
    from irobotics.agents.residual.train import make_sac, train_sac
    from irobotics.envs.omni.config import OmniConfig
    from irobotics.errors import CheckpointError

    env = OmniConfig(duration=1.0, alpha_tol=0.05)
    agent = SACResidualConfig(total_timesteps=192, learning_starts=64, num_envs=16, batch_size=32, net_arch=[16, 16],
                              save_every=96)
    state = tmp_path / "state"
    first, s1 = train_sac(env, replace(agent, total_timesteps=96), 0, progress=False, state_dir=state)
    assert s1["resumed_at"] == 0 and s1["timesteps"] == 96
    snap = make_sac(env, agent, 0)
    progress = load_snapshot(snap, state)
    assert progress["timesteps"] == 96 and snap.replay_buffer.size() == 96 // 16
    for a, b in zip(snap.actor.parameters(), first.actor.parameters()):
        torch.testing.assert_close(a, b)
    _, s2 = train_sac(env, agent, 0, progress=False, state_dir=state)  # the "killed" run, rerun on its state
    assert s2["resumed_at"] == 96 and s2["timesteps"] == 192
    snap2 = make_sac(env, agent, 0)
    load_snapshot(snap2, state)
    assert snap2.replay_buffer.size() == 192 // 16  # the old transitions are still in the buffer
    _, s3 = train_sac(env, agent, 0, progress=False, state_dir=state)  # finished: nothing left to train
    assert s3["resumed_at"] == 192 and s3["timesteps"] == 192
    (state / "state.safetensors").write_bytes(b"not a safetensors file")
    with pytest.raises(CheckpointError, match="corrupt"):
        train_sac(env, agent, 0, progress=False, state_dir=state)


def test_policy_trained_with_the_disturbance_prediction_takes_25_values(tmp_path):
    """A checkpoint whose env had dhat_lead > 0 rebuilds actors for 25 observation values; evaluating it
    under a config without the prediction is a clear error naming env.dhat_lead."""
    from pathlib import Path

    from hydra import compose, initialize_config_dir

    from irobotics.config import validate
    from irobotics.errors import CheckpointError
    from irobotics.schemas import register_all
    from irobotics.tasks.omni import _load

    torch.manual_seed(1)
    res = ResidualPolicy(build_actor([16, 16], dhat_lead=0.6))
    path = save_checkpoint(tmp_path / "ckpt", res.state_dict("residual"),
                           {"agent": {"net_arch": [16, 16]}, "env": {"dhat_lead": 0.6}}, kind="omni_residual",
                           experiment="omni_residual", step=1)
    p = irobotics.load_checkpoint(path)
    obs = np.random.default_rng(2).normal(size=(4, 25)).astype(np.float32)
    np.testing.assert_allclose(p.act(obs), res.act(obs), atol=1e-6)
    with pytest.raises(ValueError, match=r"\(25,\)"):
        p.act(np.zeros(22))
    register_all()
    with initialize_config_dir(str(Path(__file__).resolve().parents[1] / "configs"), version_base="1.3"):
        cfg = validate(compose(config_name="eval", overrides=["experiment=omni_residual", "env.dhat_lead=0.0",
                                                                     "env.residual_prior=0.0", "env.obs_disturbance=raw"]))
    with pytest.raises(CheckpointError, match="dhat_lead"):
        _load(cfg, path)
    # the published checkpoint: a different prior is named too, the trained settings load
    published = Path(__file__).resolve().parents[1] / "checkpoints/omni_residual"
    with initialize_config_dir(str(Path(__file__).resolve().parents[1] / "configs"), version_base="1.3"):
        same = validate(compose(config_name="eval", overrides=["experiment=omni_residual"]))
        other = validate(compose(config_name="eval", overrides=["experiment=omni_residual", "env.residual_prior=0.3"]))
        no_fb = validate(compose(config_name="eval", overrides=["experiment=omni_residual", "env.residual_kp=0.0",
                                                                "env.residual_soften=0.0"]))
    assert _load(same, published)[0].obs_dim == 25
    with pytest.raises(CheckpointError, match="residual_prior"):
        _load(other, published)
    with pytest.raises(CheckpointError, match=r"residual_soften.*residual_kp"):
        _load(no_fb, published)


def test_ensemble_round_trip_averages_its_members(tmp_path):
    """An ensemble residual (agent.ensemble_reward_relative) saves its members as residual.*, residual_1.*, ...;
    loaded back, its action is the mean of the members' actions; a gap in the members or an unknown prefix is a
    clear error; one member is the plain policy."""
    from safetensors.torch import load_file

    torch.manual_seed(3)
    a, b, c = (build_actor([16, 16]) for _ in range(3))
    ens = ResidualPolicy(a, members=[b, c])
    tensors = ens.state_dict("residual")
    assert {k.split(".")[0] for k in tensors} == {"residual", "residual_1", "residual_2"}
    path = save_checkpoint(tmp_path / "ckpt", tensors, {"agent": {"net_arch": [16, 16]}}, kind="omni_residual",
                           experiment="test", step=1)
    p = irobotics.load_checkpoint(path)
    obs = np.random.default_rng(4).normal(size=(8, 22)).astype(np.float32)
    singles = [ResidualPolicy(m).act(obs) for m in (a, b, c)]
    np.testing.assert_allclose(p.act(obs), np.mean(singles, axis=0), atol=1e-6)
    assert len(p.members) == 3 and not np.allclose(singles[0], singles[1])
    np.testing.assert_allclose(p.act(obs[0]), p.act(obs)[0], atol=1e-6)
    assert np.all(np.abs(p.act(np.full((2, 22), 80.0, np.float32))) <= 1.0)
    # a gap (residual_2 without residual_1) and an unknown prefix are rejected
    for drop, add in (("residual_1", None), (None, "residual_x")):
        bad = {k: v for k, v in load_file(str(path / "model.safetensors")).items() if not (drop and k.startswith(drop + "."))}
        if add:
            bad.update({f"{add}.{k}": v for k, v in a.state_dict().items()})
        q = save_checkpoint(tmp_path / f"bad_{drop}_{add}", bad, {"agent": {"net_arch": [16, 16]}}, kind="omni_residual",
                            experiment="test", step=1)
        with pytest.raises(Exception, match="residual_"):
            irobotics.load_checkpoint(q)


def test_ensemble_settings_are_checked():
    from irobotics.agents.residual.config import SACResidualConfig
    from irobotics.errors import ConfigError

    with pytest.raises(ConfigError, match="agent.ensemble_timesteps"):
        SACResidualConfig(ensemble_reward_relative=[0.0, 0.4], ensemble_timesteps=[1000])
    with pytest.raises(ConfigError, match="agent.ensemble_reward_relative"):
        SACResidualConfig(ensemble_reward_relative=[-1.0], ensemble_timesteps=[1000])
    with pytest.raises(ConfigError, match="agent.ensemble_timesteps"):
        SACResidualConfig(ensemble_reward_relative=[0.0], ensemble_timesteps=[0])
