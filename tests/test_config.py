"""Config validation: wrong keys, types and values fail before any work, naming the field."""

import pytest
from hydra import compose, initialize_config_dir

from irobotics.config import validate
from irobotics.errors import ConfigError
from irobotics.schemas import register_all

from .conftest import ROOT

register_all()


def composed(*overrides, config="train"):
    with initialize_config_dir(str(ROOT / "configs"), version_base="1.3"):
        return compose(config_name=config, overrides=list(overrides))


def test_default_config_is_valid_and_typed():
    cfg = validate(composed())
    assert cfg.experiment == "homeostatic_ddqn" and cfg.task == "homeostatic"
    assert type(cfg.env).__name__ == "HomeostaticConfig" and type(cfg.agent).__name__ == "DuelingDQNConfig"
    assert cfg.eval.episodes == 100 and len(cfg.eval.episode_seeds()) == 100


@pytest.mark.parametrize("config", ["train", "eval"])
@pytest.mark.parametrize("experiment", ["homeostatic_ddqn", "homeostatic_sb3_dqn"])
def test_every_experiment_composes(config, experiment):
    cfg = validate(composed(f"experiment={experiment}", config=config))
    assert cfg.experiment == experiment


def test_unknown_key_fails_at_compose_time_naming_it():
    with pytest.raises(Exception, match="not_a_field"):
        composed("env.not_a_field=1")


def test_wrong_type_fails_naming_the_key():
    with pytest.raises(Exception, match="kappa"):
        composed("env.kappa=abc")


@pytest.mark.parametrize(
    "override, field",
    [
        ("env.kappa=1.5", "env.kappa"),
        ("env.kappa=0", "env.kappa"),
        ("env.lam=0.0", "env.lam"),
        ("env.lam=0.3", "env.lam"),
        ("env.desired_lower=[0.7,0.2,0.2,0.2,0.2,0.2]", "env.desired_lower[0]/desired_upper[0]"),
        ("env.growth=[0.01,-0.01,0.01,0.01,0.01,0.01]", "env.growth[1]"),
        ("env.satisfy=[0.2,0.2,0.2]", "env.satisfy"),
        ("env.nu=6", "env.nu"),
        ("env.episode_steps=0", "env.episode_steps"),
        ("agent.gamma=1.0", "agent.gamma"),
        ("agent.lr=-1", "agent.lr"),
        ("eval.episodes=0", "eval.episodes"),
        ("eval.seeds=[1,2]", "eval.seeds"),
    ],
)
def test_invalid_values_fail_validation_naming_the_field(override, field):
    with pytest.raises(ConfigError) as err:
        validate(composed(override))
    assert str(err.value).startswith(field), str(err.value)


def test_cli_config_error_exits_before_work_with_a_message(cli, tmp_path):
    proc = cli("train.py", "env.kappa=2.0", f"paths.run_root={tmp_path}", check=False)
    assert proc.returncode != 0
    assert "env.kappa" in proc.stderr and "(0, 1)" in proc.stderr
    assert not any(tmp_path.rglob("checkpoint")), "no work may start on an invalid config"


@pytest.mark.slow
def test_cli_help_lists_the_groups(cli):
    out = cli("train.py", "--help").stdout
    for group in ("env:", "agent:", "logger:", "experiment:"):
        assert group in out
    assert "homeostatic_ddqn" in out and "homeostatic_sb3_dqn" in out
