"""The evaluation core: targets scored from metrics.json, and the one checkpoint policy of every experiment."""

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from irobotics.config import TargetConfig, validate
from irobotics.errors import CheckpointError, ConfigError
from irobotics.evaluation import checkpoint_path, get_metric, score_targets, targets_met
from irobotics.report import targets_table
from irobotics.schemas import register_all

ROOT = Path(__file__).resolve().parents[1]
METRICS = {"rsr": {"ddqn": 0.9999, "greedy": 0.99}, "ise.tracking.smc": 0.2, "ise.tracking.pdc": 3.1, "nan": float("nan")}


def config(experiment: str, *overrides: str):
    register_all()
    with initialize_config_dir(str(ROOT / "configs"), version_base="1.3"):
        return validate(compose(config_name="eval", overrides=[f"experiment={experiment}", *overrides]))


def test_metric_paths_take_the_longest_existing_key():
    assert get_metric(METRICS, "rsr.ddqn") == 0.9999
    assert get_metric(METRICS, "ise.tracking.smc") == 0.2  # a key with dots of its own
    with pytest.raises(KeyError, match="rsr.random"):
        get_metric(METRICS, "rsr.random")


def test_targets_against_values_and_other_metrics(caplog):
    rows = score_targets(METRICS, [
        TargetConfig(name="high", metric="rsr.ddqn", op=">=", value=0.9995),
        TargetConfig(name="beats_greedy", metric="rsr.ddqn", op=">", ref="rsr.greedy"),
        TargetConfig(name="smc_below_pdc", metric="ise.tracking.pdc", op="<", ref="ise.tracking.smc"),
        TargetConfig(name="nan_never_met", metric="nan", op="<=", value=1.0),
        TargetConfig(name="optional", metric="rsr.random", op="<", value=0.9, required=False),
    ])
    assert targets_met(rows) == {"high": True, "beats_greedy": True, "smc_below_pdc": False, "nan_never_met": False}
    table = targets_table(rows)
    assert "| high | 0.9999 | >= 0.9995 | yes |" in table and "> rsr.greedy (0.99)" in table
    assert "| smc_below_pdc | 3.1 | < ise.tracking.smc (0.2) | NO |" in table
    typo = score_targets(METRICS, [TargetConfig(name="typo", metric="rsr.ddqq", value=1.0)])
    assert targets_met(typo) == {"typo": False} and "eval.targets.typo: metric 'rsr.ddqq'" in caplog.text
    with pytest.raises(ConfigError, match="exactly one of value"):
        TargetConfig(name="both", metric="rsr.ddqn", value=1.0, ref="rsr.greedy")
    with pytest.raises(ConfigError, match="op"):
        TargetConfig(name="op", metric="rsr.ddqn", op="=>", value=1.0)


ANALYTIC_TASKS = {"ekf", "ogm"}  # localization filters and mapping: nothing is learned
ANALYTIC_EXPERIMENTS = {"omni_analytic", "arm_force_regulation", "arm_surface_tracking", "arm_compliant_teaching"}


@pytest.mark.slow
def test_every_experiment_resolves_its_published_checkpoint_or_declares_none():
    for path in sorted((ROOT / "configs" / "experiment").glob("*.yaml")):
        cfg = config(path.stem)
        analytic = cfg.task in ANALYTIC_TASKS or path.stem in ANALYTIC_EXPERIMENTS
        assert (cfg.eval.checkpoint_kind is None) == (analytic or path.stem == "style_evaluators"), path.stem
        if cfg.eval.checkpoint_kind is None:  # analytic: nothing is learned, no checkpoint is looked for
            assert checkpoint_path(cfg) is None, path.stem
        elif path.stem != "style_evaluators":  # trains the two evaluators; its figures come from training
            assert checkpoint_path(cfg).resolve() == (ROOT / "checkpoints" / path.stem).resolve(), path.stem


def test_the_checkpoint_policy(tmp_path):
    ddqn = config("homeostatic_ddqn")
    with pytest.raises(CheckpointError, match="holds a vqg checkpoint of experiment vqg, but experiment homeostatic_ddqn"):
        checkpoint_path(ddqn, ROOT / "checkpoints" / "vqg")
    with pytest.raises(CheckpointError, match="experiment homeostatic_sb3_dqn, but experiment homeostatic_ddqn"):
        checkpoint_path(ddqn, ROOT / "checkpoints" / "homeostatic_sb3_dqn")
    with pytest.raises(CheckpointError, match="not found"):
        checkpoint_path(ddqn, tmp_path / "nothing")
    arm = config("arm_force_regulation")
    assert checkpoint_path(arm) is None
    with pytest.raises(CheckpointError, match="takes no checkpoint"):
        checkpoint_path(arm, ROOT / "checkpoints" / "vqg")
