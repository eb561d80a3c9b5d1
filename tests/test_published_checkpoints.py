"""Regression tests of every published checkpoint under ``checkpoints/``.

Each checkpoint is scored on a small fixed slice of its held-out protocol (the generators, seeds and
scoring functions its task's ``evaluate`` uses) and its headline figures must lie within a stated band
around the published figures. The bands are tight enough that a random model of the same architecture
falls outside them; ``test_random_counterpart_falls_outside_the_band`` keeps that true.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pytest
import torch
import yaml

import irobotics
from irobotics.checkpoint import read_checkpoint
from irobotics.config import EvalConfig

from .conftest import ROOT

CHECKPOINTS = ROOT / "checkpoints"


@dataclass(frozen=True)
class Band:
    """A published headline figure and the tolerance allowed around it on the test's slice."""

    published: float
    tolerance: float

    def holds(self, measured: float) -> bool:
        return abs(float(measured) - self.published) <= self.tolerance


# -- published figures and tolerances ------------------------------------------------------------
# Homeostatic robot: RSR (eq. 5, share of steps with every drive in the secure range) of `python eval.py
# experiment=homeostatic_ddqn` on 100 held-out episodes (seeds 1000000-1000099), docs/homeostatic.md "Results".
# Slice: the first 8 of those episodes. Random networks of either architecture score 0.02-0.05 there, a random
# policy 0.52 (the greedy baseline 0.9954: outside the DDQN's band, inside the SB3 DQN's).
HOMEOSTATIC_EPISODES = 8
DDQN_RSR = Band(published=0.99995, tolerance=0.004)
SB3_DQN_RSR = Band(published=0.99724, tolerance=0.004)

# Omni robot: `python eval.py experiment=omni_residual`, 20 held-out conditions per scenario (seeds 1000000-1000019),
# docs/omni.md "Results": mean ISE of the residual 61.1 % / 48.6 % below the fuzzy SMC's, chattering (TV of u)
# 4.8 % / 2.5 % below; the RL policy alone (rl_only, in the same checkpoint) ISE 0.389 / 1.058. The whole protocol
# takes 3 s, so the slice is all 20 conditions and the figures reproduce to 1e-4. SAC's learned correction moves
# the residual's figures by less than one point (the analytic priors do most of the work, docs/omni.md), so the
# band is 0.4 points: the priors alone and freshly initialised actors miss it on at least one figure.
OMNI_CONDITIONS = 20
OMNI = {
    "ise_reduction.regulation": Band(0.611, 0.004),
    "ise_reduction.tracking": Band(0.486, 0.004),
    "chattering_ratio.regulation": Band(0.952, 0.004),  # TV of u, residual / smc
    "chattering_ratio.tracking": Band(0.975, 0.004),
    "rl_only_ise.regulation": Band(0.389, 0.005),
    "rl_only_ise.tracking": Band(1.058, 0.005),
}

# Omni robot on the unmodelled-effects family: `python eval.py experiment=omni_residual_unmodelled`, 20 held-out
# conditions per scenario (seeds 1000000-1000019), docs/omni.md "Unmodelled effects": the residual (an ensemble of two
# SAC members) over its analytic priors alone (smc_prior): mean ISE 0.3729 / 0.4505 (regulation), 0.4067 / 0.5259
# (tracking); TV of u 57.76 / 60.57, 71.91 / 77.30; worst per-condition ISE ratio 0.933 / 0.884. The whole protocol is
# the slice (a few seconds); the figures reproduce to 1e-4; the priors alone (ratios 1), a fresh actor and each member
# alone fall outside the bands.
OMNI_UNMODELLED = {
    "ise_vs_prior.regulation": Band(0.8278, 0.01),
    "ise_vs_prior.tracking": Band(0.7733, 0.01),
    "chattering_vs_prior.regulation": Band(0.9536, 0.005),
    "chattering_vs_prior.tracking": Band(0.9303, 0.005),
    "worst_vs_prior.regulation": Band(0.933, 0.01),
    "worst_vs_prior.tracking": Band(0.884, 0.01),
}

# FSS-CNN: accuracy on the held-out patterns, checkpoints/fss_cnn_*/meta.json "metrics" (terrain: 2,000 patterns
# generated from seed 1000000; digits: the vendored held-out split, images 6000-7999). Slices: 300 patterns from the
# same generator and seed (0.977 measured), the first 500 held-out digits (0.908). Binomial sd on the slices is
# 0.007 / 0.013.
TERRAIN_PATTERNS = 300
DIGITS_PATTERNS = 500
FSS_TERRAIN_ACCURACY = Band(published=0.984, tolerance=0.03)
FSS_DIGITS_ACCURACY = Band(published=0.897, tolerance=0.04)

# Text style transfer: `python eval.py experiment=style_transfer` on the dev split (2,000 + 2,000 sentences),
# docs/style_transfer.md "Results": transfer accuracy by the published judge (checkpoints/style_evaluators/judge)
# and self-BLEU against the sources. Slice: the first 200 sentences of each style (data.max_test=200).
STYLE_SENTENCES_PER_STYLE = 200
STYLE_TRANSFER = {"accuracy": Band(0.9600, 0.03), "self_bleu": Band(59.7, 4.0)}
STYLE_TRANSFER_PAPER = {"accuracy": Band(0.9492, 0.03), "self_bleu": Band(3.1, 1.5)}

# VQG: `python eval.py experiment=vqg`, 500 test scenes (split seed 200023), noise seed 1000000, docs/vqg.md
# "Results": DM 1.000, RI 0.977, RS 1.000, 17.5 distinct questions per image. Slice: the first 50 test scenes
# (the split's prefix; scene i depends only on the split seed and i).
VQG_SCENES = 50
VQG = {"dm": Band(1.0, 0.01), "ri": Band(0.977, 0.02), "rs": Band(1.0, 0.01), "distinct_per_image": Band(17.5, 1.0)}

# RA605 residuals under unknown contact: `python eval.py experiment=arm_residual_force` / `arm_residual_surface`, 16
# held-out mismatch conditions (seeds 1000000-1000015), docs/arm.md. Slice: the first ARM_CONDITIONS of them (the
# published figures below are the slice's, measured by this scoring, and reproduce to rounding: the physics is
# deterministic); the bands are tighter than the distance to analytic_best alone (zero residual) and to a fresh actor.
ARM_CONDITIONS = 2
# the force residual is worse than analytic_best on the slice (analytic_best alone 0.1046 N, a fresh actor 0.1053 N)
ARM_FORCE = {"force_rmse_N": Band(0.1156, 0.005)}
# the surface residual barely acts on the slice's two contacts (3.4 and 2.8 kN/m): analytic_best alone is 0.0014 N
# and 0.0054 mm from it, a fresh actor 0.0042 N
ARM_SURFACE = {"force_rmse_N": Band(0.0587, 0.001), "position_rmse_mm": Band(1.8463, 0.002)}

HEADLINES = {
    "homeostatic_ddqn": {"rsr": DDQN_RSR},
    "homeostatic_sb3_dqn": {"rsr": SB3_DQN_RSR},
    "omni_residual": OMNI,
    "omni_residual_unmodelled": OMNI_UNMODELLED,
    "arm_residual_force": ARM_FORCE,
    "arm_residual_surface": ARM_SURFACE,
    "fss_cnn_terrain": {"accuracy": FSS_TERRAIN_ACCURACY},
    "fss_cnn_digits": {"accuracy": FSS_DIGITS_ACCURACY},
    "style_transfer": STYLE_TRANSFER,
    "style_transfer_paper": STYLE_TRANSFER_PAPER,
    "vqg": VQG,
}


pytestmark = pytest.mark.usefixtures("one_torch_thread")


def eval_seed_base(experiment: str) -> int:
    """``eval.seed`` / ``eval.seed_base`` of the experiment config (the schema default when it sets neither)."""
    ev = (yaml.safe_load((ROOT / "configs" / "experiment" / f"{experiment}.yaml").read_text()) or {}).get("eval") or {}
    if ev.get("seed") is not None:
        return int(ev["seed"])
    return int(ev.get("seed_base", EvalConfig().seed_base))


@lru_cache(maxsize=None)
def published(name: str):
    return irobotics.load_checkpoint(CHECKPOINTS / name)


def ckpt_config(name: str) -> dict:
    return read_checkpoint(CHECKPOINTS / name).config


# -- scoring on the slices (the tasks' own rollouts and metrics) ----------------------------------
def score_homeostatic(name: str, policy) -> dict:
    from irobotics.envs.homeostatic.config import HomeostaticConfig
    from irobotics.envs.homeostatic.rollout import rollout

    env = HomeostaticConfig(**ckpt_config(name)["env"])
    seeds = [eval_seed_base(name) + i for i in range(HOMEOSTATIC_EPISODES)]
    return {"rsr": rollout(policy.act, env, seeds, trace_episode=None)["rsr"]}


@lru_cache(maxsize=None)
def _omni_setup():
    from irobotics.envs.omni import metrics as M
    from irobotics.envs.omni.config import OmniConfig
    from irobotics.envs.omni.scenarios import SCENARIOS, eval_conditions
    from irobotics.envs.omni.sim import rollout

    env = OmniConfig(**ckpt_config("omni_residual")["env"])
    seeds = [eval_seed_base("omni_residual") + i for i in range(OMNI_CONDITIONS)]
    conds = {sc: eval_conditions(env, sc, seeds) for sc in SCENARIOS}
    smc = {sc: M.summarize(rollout(env, conds[sc], "smc"), env.dt) for sc in SCENARIOS}
    return env, conds, smc


def score_omni(name: str, policy) -> dict:
    from irobotics.envs.omni import metrics as M
    from irobotics.envs.omni.sim import rollout

    env, conds, smc = _omni_setup()
    out = {}
    for sc, cond in conds.items():
        res = M.summarize(rollout(env, cond, "smc", policy=policy.act), env.dt)
        rl = M.summarize(rollout(env, cond, "none", policy=policy.rl_only.act), env.dt)
        out[f"ise_reduction.{sc}"] = 1 - res["ise"].mean() / smc[sc]["ise"].mean()
        out[f"chattering_ratio.{sc}"] = res["chattering"].mean() / smc[sc]["chattering"].mean()
        out[f"rl_only_ise.{sc}"] = rl["ise"].mean()
    return out


@lru_cache(maxsize=None)
def _omni_unmodelled_setup():
    from irobotics.envs.omni import metrics as M
    from irobotics.envs.omni.config import OmniConfig
    from irobotics.envs.omni.scenarios import SCENARIOS, eval_conditions
    from irobotics.envs.omni.sim import rollout

    name = "omni_residual_unmodelled"
    env = OmniConfig(**ckpt_config(name)["env"])
    assert env.family == "unmodelled" and env.has_prior
    seeds = [eval_seed_base(name) + i for i in range(OMNI_CONDITIONS)]
    conds = {sc: eval_conditions(env, sc, seeds) for sc in SCENARIOS}
    prior = {sc: M.summarize(rollout(env, conds[sc], "smc", policy=_ZeroArm.act), env.dt) for sc in SCENARIOS}
    return env, conds, prior


def score_omni_unmodelled(name: str, policy) -> dict:
    from irobotics.envs.omni import metrics as M
    from irobotics.envs.omni.sim import rollout

    env, conds, prior = _omni_unmodelled_setup()
    out = {}
    for sc, cond in conds.items():
        res = M.summarize(rollout(env, cond, "smc", policy=policy.act), env.dt)
        out[f"ise_vs_prior.{sc}"] = res["ise"].mean() / prior[sc]["ise"].mean()
        out[f"chattering_vs_prior.{sc}"] = res["chattering"].mean() / prior[sc]["chattering"].mean()
        out[f"worst_vs_prior.{sc}"] = (res["ise"] / prior[sc]["ise"]).max()
    return out


@lru_cache(maxsize=None)
def _fss_held_out(name: str):
    if name == "fss_cnn_terrain":
        from irobotics.datasets.config import TerrainDataConfig
        from irobotics.datasets.laser_patterns import Deformation, generate

        d = TerrainDataConfig()
        dfm = Deformation(max_shift=d.max_shift, scale=(d.scale_min, d.scale_max), drop=d.drop, spurious=d.spurious)
        return generate(TERRAIN_PATTERNS, eval_seed_base(name), dfm)
    from irobotics.datasets.config import DigitsDataConfig
    from irobotics.datasets.mnist import load_vendored

    data = load_vendored(threshold=DigitsDataConfig().threshold)
    return data["test_x"][:DIGITS_PATTERNS], data["test_y"][:DIGITS_PATTERNS]


def score_fss(name: str, clf) -> dict:
    x, y = _fss_held_out(name)
    return {"accuracy": float((clf.predict(x) == y).mean())}


@lru_cache(maxsize=None)
def _style_setup():
    from irobotics.datasets.config import YelpDataConfig
    from irobotics.tasks.style_transfer import test_corpus

    d = YelpDataConfig(max_test=STYLE_SENTENCES_PER_STYLE)
    return d, test_corpus(d), irobotics.load_checkpoint(ROOT / d.judge_checkpoint), irobotics.load_checkpoint(ROOT / d.lm_checkpoint)


def score_style(name: str, translator) -> dict:
    from irobotics.tasks.style_transfer import score_outputs, transfer_corpus

    d, corpus, judge, lm = _style_setup()
    torch.manual_seed(eval_seed_base(name))  # as evaluate() does
    outputs, _ = transfer_corpus(translator, corpus, d.batch_size)
    m = score_outputs(corpus.sentences, corpus.labels, outputs, judge, lm, None)
    return {"accuracy": m["accuracy"], "self_bleu": m["self_bleu"]}


@lru_cache(maxsize=None)
def _vqg_test():
    from irobotics.datasets.config import VQGScenesConfig
    from irobotics.datasets.vqg_splits import make_split, split_seed

    d = VQGScenesConfig()
    return make_split(VQG_SCENES, split_seed("test", d.seed), d.image_size, q_min=d.q_min, q_max=d.q_max)


def score_vqg(name: str, model) -> dict:
    from irobotics.agents.vqg.metrics import score_images

    test = _vqg_test()
    gen = model.generate_batch(test["images"], model.cfg.n_samples, eval_seed_base(name))
    m = score_images(gen, test["graphs"], test["questions"])
    return {k: m[k] for k in VQG}


def score_arm(name: str, policy, conditions: int = ARM_CONDITIONS) -> dict:
    """The arm's figures of ``policy`` alone (one batched episode over the slice's conditions)."""
    return score_arm_together(name, {"policy": policy}, conditions)["policy"]


def score_arm_together(name: str, policies: dict, conditions: int = ARM_CONDITIONS) -> dict:
    """The figures of several policies in one batched episode: each policy drives its own copy of the slice's
    conditions, side by side in one :class:`ArmBatch` (the arms do not interact; a batch of one policy gives the
    same figures to the last digit, ``test_arm_policies_scored_together_score_as_alone``)."""
    from irobotics.envs.arm import mismatch
    from irobotics.envs.arm.config import ArmForceConfig, ArmSurfaceConfig
    from irobotics.envs.arm.rollout import rollout

    env_dict = dict(ckpt_config(name)["env"])
    env = (ArmForceConfig if env_dict["name"] == "arm_force" else ArmSurfaceConfig)(**env_dict)
    conds = mismatch.conditions_from_seeds(env, [eval_seed_base(name) + i for i in range(conditions)])
    labels, n = list(policies), conditions

    def act(obs):
        return np.concatenate([np.asarray(policies[k].act(obs[i * n:(i + 1) * n]), float) for i, k in enumerate(labels)])

    m = rollout(env, conds * len(labels), policy=act)
    return {k: {f: float(np.mean(m[f][i * n:(i + 1) * n])) for f in HEADLINES[name]} for i, k in enumerate(labels)}


@lru_cache(maxsize=None)
def arm_scores(name: str) -> dict:
    """The published arm residual and its counterparts (:data:`COUNTERPARTS`), scored together once per session."""
    policies = {"published": published(name)}
    policies.update({case.split("/", 1)[1]: make() for case, (exp, make) in COUNTERPARTS.items() if exp == name})
    return score_arm_together(name, policies)


SCORERS = {
    "homeostatic_ddqn": score_homeostatic,
    "homeostatic_sb3_dqn": score_homeostatic,
    "omni_residual": score_omni,
    "omni_residual_unmodelled": score_omni_unmodelled,
    "arm_residual_force": lambda name, policy: arm_scores(name)["published"],  # with its counterparts, in one episode
    "arm_residual_surface": lambda name, policy: arm_scores(name)["published"],
    "fss_cnn_terrain": score_fss,
    "fss_cnn_digits": score_fss,
    "style_transfer": score_style,
    "style_transfer_paper": score_style,
    "vqg": score_vqg,
}


def outside(name: str, measured: dict) -> dict:
    """The figures of ``measured`` outside their band: {figure: (measured, published, tolerance)}."""
    return {k: (round(float(measured[k]), 5), b.published, b.tolerance) for k, b in HEADLINES[name].items()
            if not b.holds(measured[k])}


# -- random counterparts: the same architecture with fresh weights (or a random policy) ---------
def _fresh_ddqn(seed: int = 0):
    from irobotics.agents.dqn.policy import DuelingDQNPolicy, build_network

    agent = ckpt_config("homeostatic_ddqn")["agent"]
    torch.manual_seed(seed)
    return DuelingDQNPolicy(build_network(list(agent["hidden"]), int(agent["head_hidden"])))


def _fresh_sb3(seed: int = 0):
    from irobotics.agents.dqn.baselines import SB3DQNPolicy

    torch.manual_seed(seed)
    return SB3DQNPolicy(SB3DQNPolicy.build_q_net(list(ckpt_config("homeostatic_sb3_dqn")["agent"]["net_arch"])))


def _random_homeostatic_policy():
    from irobotics.agents.dqn.baselines import RandomPolicy

    return RandomPolicy(seed=0)


def _fresh_omni(seed: int = 0):
    from irobotics.agents.residual.policy import ResidualPolicy, build_actor

    cfg = ckpt_config("omni_residual")
    arch, lead = list(cfg["agent"]["net_arch"]), float(cfg["env"]["dhat_lead"])
    torch.manual_seed(seed)
    res, rl = build_actor(arch, lead), build_actor(arch, lead)
    return ResidualPolicy(res, rl_only=ResidualPolicy(rl, "rl_only"))


def _fresh_omni_unmodelled(seed: int = 0):
    from irobotics.agents.residual.policy import ResidualPolicy, build_actor

    cfg = ckpt_config("omni_residual_unmodelled")
    torch.manual_seed(seed)
    return ResidualPolicy(build_actor(list(cfg["agent"]["net_arch"]), float(cfg["env"]["dhat_lead"])))


def _omni_unmodelled_member(j: int):
    """One member of the published ensemble residual alone."""
    from irobotics.agents.residual.policy import ResidualPolicy

    return ResidualPolicy(published("omni_residual_unmodelled").members[j])


class _UniformOmni:
    """Uniformly random actions in [-1, 1] for the residual and for the RL-alone policy."""

    def __init__(self, seed: int = 0):
        self.rng = np.random.default_rng(seed)
        self.rl_only = self

    def act(self, obs):
        return self.rng.uniform(-1.0, 1.0, (len(obs), 3))


def _zero_residual():
    """The residual's analytic priors alone (no learned correction), with the published RL-alone policy."""
    pol = published("omni_residual")

    class Zero:
        rl_only = pol.rl_only

        @staticmethod
        def act(obs):
            return np.zeros((len(obs), 3))

    return Zero()


def _fresh_fss(name: str):
    from irobotics.agents.fss_cnn.online import FSSCNNClassifier

    clf = published(name)
    return FSSCNNClassifier(clf.classes, clf.config, seed=0)


def _shuffled_labels_terrain():
    """The terrain FSS-CNN trained on its published training patterns with the labels permuted (chance level)."""
    from irobotics.agents.fss_cnn.online import FSSCNNClassifier
    from irobotics.datasets.config import TerrainDataConfig
    from irobotics.datasets.laser_patterns import CLASSES, Deformation, generate, paper_set

    clf, cfg, d = published("fss_cnn_terrain"), ckpt_config("fss_cnn_terrain"), TerrainDataConfig()
    px, py = paper_set()
    rx, ry = generate(int(cfg["presented"]) - len(px), int(cfg["seed"]),
                      Deformation(max_shift=d.max_shift, scale=(d.scale_min, d.scale_max), drop=d.drop, spurious=d.spurious))
    y = np.random.default_rng(0).permutation(np.concatenate([py, ry]))
    fresh = FSSCNNClassifier(CLASSES, clf.config, seed=0)
    fresh.fit_online(np.concatenate([px, rx]), y)
    return fresh


def _fresh_style(name: str):
    """A freshly initialised network of the checkpoint's architecture; the mask-and-infill model keeps its
    published n-gram table (its style markers and salience), so only the masked LM is random."""
    from irobotics.agents.style_transfer.translator import StyleTranslator

    tr = published(name)
    cfg, max_len = tr.model.cfg, tr.model.max_len
    torch.manual_seed(0)
    if tr.name == "mask_infill":
        from irobotics.agents.style_transfer.infill import MaskInfill

        model = MaskInfill(tr.vocab, tr.model.table, MaskInfill.build_net(len(tr.vocab), cfg, max_len), cfg, max_len)
    else:
        from irobotics.agents.style_transfer.cross_aligned import CrossAligned

        model = CrossAligned(tr.vocab, CrossAligned.build_net(len(tr.vocab), cfg), cfg, max_len)
    return StyleTranslator(tr.vocab, model)


def _fresh_vqg(verify: bool = True):
    """E_I, E_z, G (and the perception check's attribute head) of the published configuration, fresh weights."""
    from dataclasses import replace

    from irobotics.agents.vqg.generator import QuestionGenerator
    from irobotics.agents.vqg.train import attribute_head

    pub = published("vqg")
    torch.manual_seed(0)
    model = QuestionGenerator(replace(pub.cfg, verify=verify), pub.vocab.word_list(), pub.image_size)
    model.head = attribute_head(model.cfg)
    return model.eval()


def _fresh_arm(name: str):
    from irobotics.agents.residual.arm import ArmResidualPolicy, build_arm_actor

    cfg = ckpt_config(name)
    torch.manual_seed(0)
    return ArmResidualPolicy(build_arm_actor(list(cfg["agent"]["net_arch"]), int(cfg["obs_dim"])), "residual")


class _ZeroArm:
    """analytic_best alone: the residual's zero action."""

    @staticmethod
    def act(obs):
        return np.zeros((len(obs), 3))


COUNTERPARTS = {
    "homeostatic_ddqn/fresh_network": ("homeostatic_ddqn", _fresh_ddqn),
    "homeostatic_ddqn/random_policy": ("homeostatic_ddqn", _random_homeostatic_policy),
    "homeostatic_sb3_dqn/fresh_network": ("homeostatic_sb3_dqn", _fresh_sb3),
    "omni_residual/fresh_actors": ("omni_residual", _fresh_omni),
    "omni_residual/uniform_random_actions": ("omni_residual", _UniformOmni),
    "omni_residual/priors_without_learned_correction": ("omni_residual", _zero_residual),
    "omni_residual_unmodelled/fresh_actor": ("omni_residual_unmodelled", _fresh_omni_unmodelled),
    "omni_residual_unmodelled/priors_without_learned_correction": ("omni_residual_unmodelled", _ZeroArm),
    "omni_residual_unmodelled/first_member_alone": ("omni_residual_unmodelled", lambda: _omni_unmodelled_member(0)),
    "omni_residual_unmodelled/second_member_alone": ("omni_residual_unmodelled", lambda: _omni_unmodelled_member(1)),
    "arm_residual_force/fresh_actor": ("arm_residual_force", lambda: _fresh_arm("arm_residual_force")),
    "arm_residual_force/analytic_best_alone": ("arm_residual_force", _ZeroArm),
    "arm_residual_surface/fresh_actor": ("arm_residual_surface", lambda: _fresh_arm("arm_residual_surface")),
    "arm_residual_surface/analytic_best_alone": ("arm_residual_surface", _ZeroArm),
    "fss_cnn_terrain/fresh": ("fss_cnn_terrain", lambda: _fresh_fss("fss_cnn_terrain")),
    "fss_cnn_terrain/shuffled_labels": ("fss_cnn_terrain", _shuffled_labels_terrain),
    "fss_cnn_digits/fresh": ("fss_cnn_digits", lambda: _fresh_fss("fss_cnn_digits")),
    "style_transfer/fresh_masked_lm": ("style_transfer", lambda: _fresh_style("style_transfer")),
    "style_transfer_paper/fresh_network": ("style_transfer_paper", lambda: _fresh_style("style_transfer_paper")),
    "vqg/fresh_with_perception_check": ("vqg", _fresh_vqg),
    "vqg/fresh_without_perception_check": ("vqg", lambda: _fresh_vqg(verify=False)),
}


# -- the tests ------------------------------------------------------------------------------------
def _grouped(values, experiment_of=lambda v: v):
    """Parameters; the arm experiments' in one pytest-xdist group each (their published policy and counterparts are
    scored in one shared episode, :func:`arm_scores`, so they run in one worker), marked slow (that episode takes
    25-30 s on 2 cores: over the fast set's 20 s budget)."""
    return [pytest.param(v, marks=[pytest.mark.xdist_group(experiment_of(v)), pytest.mark.slow]) if experiment_of(v).startswith("arm_")
            else v for v in values]


@pytest.mark.parametrize("name", _grouped(HEADLINES))
def test_published_checkpoint_reproduces_its_headline_figures(name):
    measured = SCORERS[name](name, published(name))
    assert not outside(name, measured), f"{name}: figures outside the band (measured, published, tolerance): {outside(name, measured)}"


@pytest.mark.parametrize("case", _grouped(COUNTERPARTS, lambda case: case.split("/")[0]))
def test_random_counterpart_falls_outside_the_band(case):
    name, make = COUNTERPARTS[case]
    measured = arm_scores(name)[case.split("/", 1)[1]] if name.startswith("arm_") else SCORERS[name](name, make())
    assert outside(name, measured), f"{case} scored inside every band, so the test of {name} cannot fail: {measured}"


@pytest.mark.slow
def test_arm_policies_scored_together_score_as_alone():
    """Side by side in one batch, each arm policy's figures are those of its own episode (the force scenario's slice:
    its published policy next to a fresh actor and the zero residual, then alone)."""
    name = "arm_residual_force"
    together = score_arm_together(name, {"published": published(name), "fresh": _fresh_arm(name), "zero": _ZeroArm})
    alone = score_arm(name, published(name))
    assert together["published"] == pytest.approx(alone, rel=1e-9)  # the same to the last digits (BLAS paths differ by batch size)
    assert together["published"] != together["zero"]  # the slice's second condition tells the policies apart


# Checkpoints whose regression test lives with their system's tests (each fails for a random or untrained model).
GUARDED_ELSEWHERE = {
    "chitchat": "test_chitchat.py::test_published_checkpoint_beats_its_untrained_start",
    "chitchat_chatterbot": "test_chitchat.py::test_published_checkpoint_beats_its_untrained_start",
    "social_robot_ddqn": "test_social_robot.py::test_published_social_policy_beats_random_and_greedy_on_held_out_users",
    "dialogue_intent": "test_apps.py::test_published_classifier_meets_its_figures_and_a_random_one_does_not",
    "chitchat_ranker": "test_talk.py::test_published_ranker_beats_its_start_and_random_adapters_on_held_out_conversations",
    "person_emotion": "test_talk.py::test_published_emotion_reader_beats_vader_and_a_random_reader_on_written_utterances",
    "memory_reader": "test_memory_reader.py::test_published_reader_recalls_held_out_checks_and_a_random_one_does_not",
    "vqa_answerer_easyvqa": "test_vqa_answerer.py::test_published_answerer_meets_its_figures_and_a_random_one_does_not",
    "vqg_easyvqa": "test_vqg_easyvqa.py::test_published_generator_asks_answerable_questions_and_an_untrained_one_does_not",
}


def test_every_published_checkpoint_is_covered():
    """Every model checkpoint of a headline system is tested, here or by the test named in GUARDED_ELSEWHERE (the
    ablations and evaluators are scored by their parents' evaluations, not here)."""
    ablations = {"style_transfer_no_style_ae", "style_transfer_shen", "vqg_no_d2", "vqg_no_latent", "style_evaluators",
                 "vqg_easyvqa_no_d2", "vqg_easyvqa_no_latent"}
    present = {p.name for p in CHECKPOINTS.iterdir() if p.is_dir()}
    assert present - ablations == set(HEADLINES) | set(GUARDED_ELSEWHERE)
    for name, where in GUARDED_ELSEWHERE.items():
        file, test = where.split("::")
        tree = ast.parse((ROOT / "tests" / file).read_text())
        tests = {node.name for node in ast.walk(tree) if isinstance(node, ast.FunctionDef)}
        assert test in tests, f"{name}: its regression test {where} does not exist"


@pytest.mark.parametrize("name, band", [("fss_cnn_terrain", FSS_TERRAIN_ACCURACY), ("fss_cnn_digits", FSS_DIGITS_ACCURACY)])
def test_published_constants_agree_with_the_checkpoint_meta(name, band):
    assert read_checkpoint(CHECKPOINTS / name).meta["metrics"]["accuracy"] == pytest.approx(band.published)
