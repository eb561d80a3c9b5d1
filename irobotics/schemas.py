"""Every system's config schemas, registered with :func:`irobotics.config.register_schema`, and
:func:`register_all`, which stores them in Hydra's ConfigStore (``train.py`` / ``eval.py`` call it once)."""

from __future__ import annotations

import secrets
from typing import Optional

from hydra.core.config_store import ConfigStore
from omegaconf import OmegaConf

from irobotics.agents.chitchat.config import ChitChatConfig, EmotionConfig, RankerConfig
from irobotics.agents.dqn.config import DuelingDQNConfig, SB3DQNConfig
from irobotics.agents.fss_cnn.config import FSSCNNConfig
from irobotics.agents.residual.config import SACResidualConfig
from irobotics.agents.social.config import SocialDDQNConfig
from irobotics.agents.style_transfer.config import CrossAlignedConfig, MaskInfillConfig, StyleEvaluatorsConfig
from irobotics.agents.vqg.config import VQGConfig
from irobotics.config import SCHEMAS, RunConfig, check_resume, claim_run, no_resume, register_schema
from irobotics.datasets.chitchat_corpus import ChitChatCorpusConfig
from irobotics.datasets.config import DigitsDataConfig, EasyVQAConfig, TerrainDataConfig, VQGScenesConfig, YelpDataConfig
from irobotics.datasets.dialogue import DialogueDataConfig
from irobotics.envs.arm.config import ArmForceConfig, ArmSurfaceConfig, ArmTeachingConfig
from irobotics.envs.homeostatic.config import HomeostaticConfig
from irobotics.envs.house.config import HouseConfig
from irobotics.envs.omni.config import OmniConfig
from irobotics.envs.social.config import SocialRobotConfig
from irobotics.errors import CheckpointError, ConfigError
from irobotics.estimation.config import EkfKittiConfig, EkfRouteConfig

for _group, _name, _node in [
    ("env", "homeostatic", HomeostaticConfig),
    ("env", "social_robot", SocialRobotConfig),
    ("env", "arm_force", ArmForceConfig),
    ("env", "arm_surface", ArmSurfaceConfig),
    ("env", "arm_teaching", ArmTeachingConfig),
    ("env", "omni", OmniConfig),
    ("env", "house", HouseConfig),
    ("env", "ekf_kitti", EkfKittiConfig),
    ("env", "ekf_route", EkfRouteConfig),
    ("agent", "ddqn", DuelingDQNConfig),
    ("agent", "sb3_dqn", SB3DQNConfig),
    ("agent", "fss_cnn", FSSCNNConfig),
    ("agent", "sac_residual", SACResidualConfig),
    ("agent", "style_evaluators", StyleEvaluatorsConfig),
    ("agent", "cross_aligned", CrossAlignedConfig),
    ("agent", "mask_infill", MaskInfillConfig),
    ("agent", "vqg", VQGConfig),
    ("agent", "chitchat", ChitChatConfig),
    ("agent", "chitchat_ranker", RankerConfig),
    ("agent", "person_emotion", EmotionConfig),
    ("agent", "social_ddqn", SocialDDQNConfig),
    ("dataset", "digits", DigitsDataConfig),
    ("dataset", "terrain", TerrainDataConfig),
    ("dataset", "yelp", YelpDataConfig),
    ("dataset", "vqg_scenes", VQGScenesConfig),
    ("dataset", "easy_vqa", EasyVQAConfig),
    ("dataset", "dialogue", DialogueDataConfig),
    ("dataset", "chitchat_corpus", ChitChatCorpusConfig),
]:
    register_schema(_group, _name, _node)


def register_all() -> None:
    """Store every schema in Hydra's ConfigStore (idempotent) and register the resolvers: ``run_dir`` (a resumed
    run's own folder) and ``run_tag`` (a random suffix that keeps runs started in the same microsecond apart)."""
    cs = ConfigStore.instance()
    cs.store(name="run_schema", node=RunConfig)
    for (group, name), node in SCHEMAS.items():
        cs.store(group=group, name=f"{name}_schema", node=node)
    if not OmegaConf.has_resolver("run_dir"):
        OmegaConf.register_new_resolver("run_dir", _run_dir)
    if not OmegaConf.has_resolver("run_tag"):  # resolved once per run (cached), like Hydra's ${now:}
        OmegaConf.register_new_resolver("run_tag", lambda: secrets.token_hex(3), use_cache=True)


def _run_dir(resume: Optional[str], default: str, *, _root_=None) -> str:
    """Hydra's run dir: the resumed run's own folder when ``resume`` is given, else ``default``.

    The resumed folder is checked (:func:`irobotics.config.check_resume`, read-only) and claimed for this process here
    (:func:`irobotics.config.claim_run`), before Hydra writes its ``.hydra/`` files into it. A ``resume`` that cannot
    be resumed (no such folder, no train state or a damaged one, another process writing it) gives ``default``, a
    fresh folder, so that nothing is written into the one named; :func:`irobotics.config.validate` then stops the
    run with the one-line reason. An empty ``paths.run_root`` would put the run at the file system's root, where
    Hydra creates it before any validation: refused here in one line (exit code 2). Every run and sweep folder of
    ``configs/train.yaml`` and ``configs/eval.yaml`` goes through here (``${run_dir:null,...}`` where nothing is
    resumed: eval, sweeps)."""
    import sys

    paths = getattr(_root_, "paths", None) if _root_ is not None else None
    run_root = getattr(paths, "run_root", None) if paths is not None else None
    if run_root is not None and not str(run_root).strip():
        sys.stderr.write(f"config error: paths.run_root: must name a folder, got {str(run_root)!r} (an empty one would put the runs "
                         "at the file system's root)\n")
        sys.exit(2)
    if no_resume(resume):
        return default
    try:
        d = check_resume(resume)  # read-only: a resume that will be refused leaves the folder untouched, its lock too
        claim_run(d, pending=True)
    except (ConfigError, CheckpointError):
        return default
    return str(d)
