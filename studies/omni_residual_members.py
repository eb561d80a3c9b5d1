"""The members of the omni robot's ensemble residual, alone and averaged, against the analytic priors alone.

    python studies/omni_residual_members.py [--checkpoint checkpoints/omni_residual_unmodelled]
        [--seed 500000] [--conditions 200] [--family unmodelled] [--out benchmarks/results/omni_residual_members.json]

For each member of the checkpoint's residual (``residual.*``, ``residual_1.*``, ...; the training reward of each in
``agent.ensemble_reward_relative``) and for the ensemble (the mean of the members' actions, the published policy) it
rolls out both scenarios on the conditions ``seed + i``, i < ``conditions`` (by default the dev seeds 500,000-500,199,
never the evaluation seeds), and reports against the priors alone (``smc_prior``, zero action): the mean ISE reduction,
the chattering ratio, the worst per-condition ISE ratio, the share of conditions more than 5 % worse, the correlation
of the per-condition ratio with the priors' ISE and with each unmodelled effect's draw (where a member errs), and the share of 5,000 random 20-condition
subsets (what one evaluation set holds) on which no condition is more than 5 % worse (``p_worst20_le_1.05``).
"""

from __future__ import annotations

import argparse
import logging
import time

import numpy as np
from _common import write_result  # studies/ is on sys.path when a script runs

from irobotics.agents.loading import load_checkpoint
from irobotics.agents.residual.policy import ResidualPolicy
from irobotics.envs.omni import metrics as M
from irobotics.envs.omni.config import OmniConfig
from irobotics.envs.omni.scenarios import SCENARIOS, eval_conditions
from irobotics.envs.omni.sim import rollout

log = logging.getLogger("omni_residual_members")


def _effect_corr(r: np.ndarray, cond) -> dict:
    """Correlation of the per-condition ratio with each unmodelled effect's draw (empty on the nominal family)."""
    e = cond.effects
    if e is None:
        return {}
    draws = {"delay": e.delay, "slip": e.slip, "payload": e.payload, "com": np.hypot(*e.com.T),
             "viscous": e.viscous.sum(1), "coulomb": e.coulomb.sum(1)}
    return {k: float(np.corrcoef(r, x)[0, 1]) for k, x in draws.items()}


def score(env: OmniConfig, conds: dict, prior: dict, act, rng_seed: int = 0) -> dict:
    out = {}
    for sc in SCENARIOS:
        res = M.summarize(rollout(env, conds[sc], "smc", policy=act), env.dt)
        r = res["ise"] / prior[sc]["ise"]
        rng = np.random.default_rng(rng_seed)
        worst20 = np.array([r[rng.choice(len(r), 20, replace=False)].max() for _ in range(5000)])
        out[sc] = {"ise_reduction_vs_prior": float(1 - res["ise"].mean() / prior[sc]["ise"].mean()),
                   "chattering_vs_prior": float(res["chattering"].mean() / prior[sc]["chattering"].mean()),
                   "worst_condition_ratio_vs_prior": float(r.max()), "share_over_1.05": float((r > 1.05).mean()),
                   "corr_ratio_prior_ise": float(np.corrcoef(r, prior[sc]["ise"])[0, 1]),
                   "corr_ratio_effects": _effect_corr(r, conds[sc]),
                   "p_worst20_le_1.05": float((worst20 <= 1.05).mean())}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--checkpoint", default="checkpoints/omni_residual_unmodelled")
    ap.add_argument("--seed", type=int, default=500_000)
    ap.add_argument("--conditions", type=int, default=200)
    ap.add_argument("--family", default=None, help="env.family to score on (default: the checkpoint's)")
    ap.add_argument("--out", default="benchmarks/results/omni_residual_members.json")
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    import torch

    torch.set_num_threads(1)
    pol = load_checkpoint(args.checkpoint)
    env_d = dict(pol.config["env"])
    if args.family:
        env_d["family"] = args.family
    env = OmniConfig(**env_d)
    seeds = [args.seed + i for i in range(args.conditions)]
    conds = {sc: eval_conditions(env, sc, seeds) for sc in SCENARIOS}
    t0 = time.perf_counter()
    prior = {sc: M.summarize(rollout(env, conds[sc], "smc", policy=lambda o: np.zeros((len(o), 3))), env.dt)
             for sc in SCENARIOS}
    rel = list((pol.config.get("agent") or {}).get("ensemble_reward_relative") or [env.reward_relative])
    rows = {}
    for j, actor in enumerate(pol.members):
        name = f"member_{j} (reward_relative {rel[j] if j < len(rel) else '?'})"
        rows[name] = score(env, conds, prior, ResidualPolicy(actor).act)
        log.info("%s: %s", name, rows[name])
    rows["ensemble"] = score(env, conds, prior, pol.act)
    log.info("ensemble: %s", rows["ensemble"])
    write_result(args.out, {"checkpoint": args.checkpoint, "family": env.family, "seeds": [seeds[0], seeds[-1]],
                            "conditions": args.conditions, "rows": rows, "wall_s": time.perf_counter() - t0})
    log.info("wrote %s", args.out)


if __name__ == "__main__":
    main()
