"""The stiffness gate (env.residual_gate_K), its open time (env.residual_gate_open_s), its estimate's window
(env.residual_gate_window, 1 unless given) and the sign shield (env.residual_shield_N) applied to a trained
force-reference residual without retraining, on dev conditions: force RMSE of analytic_best and of the gated /
shielded residual, worst per-condition ratio, conditions more than 5 % worse, peak force.

    python studies/arm_gate_probe.py --checkpoint checkpoints/arm_residual_force --first 500016 --last 500047 \
        --gates none 2000,4000 1500,3000 2000,3000 1800,2500
    python studies/arm_gate_probe.py --first 500100 --last 500195 --gates 2000,3000 --shields none 0.25,0.5 0.1,0.3 0.5,1.0
    python studies/arm_gate_probe.py --first 500100 --last 500195 --gates 2000,3000 --shields 0.1,0.3 --opens 0 0.1 0.25 0.5 1 2
    python studies/arm_gate_probe.py --first 500100 --last 500195 --gates 2000,3000 2200,3300 --shields 0.1,0.3 --opens 0.25 \
        --windows 10 1

(docs/arm.md quotes it for the gate's corners, on the ungated residual published before the gate, for the shield's
and the open time's, on the residual trained with the gate alone, each with --checkpoint DIR holding the files of
that residual, and for the published residual's dev figure; seeds below 1,000,000 only.)
"""

from __future__ import annotations

import argparse
import itertools
import logging
from dataclasses import replace

import numpy as np

log = logging.getLogger("arm_gate_probe")


def main() -> None:
    import irobotics
    from irobotics.envs.arm import mismatch
    from irobotics.envs.arm.config import ArmForceConfig
    from irobotics.envs.arm.rollout import rollout

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--checkpoint", default="checkpoints/arm_residual_force")
    ap.add_argument("--first", type=int, default=500016)
    ap.add_argument("--last", type=int, default=500047)
    ap.add_argument("--gates", nargs="+", default=["none", "2000,3000"], help="K_full,K_zero in N/m, or none")
    ap.add_argument("--shields", nargs="+", default=["none"], help="e_full,e_zero in N, or none")
    ap.add_argument("--opens", nargs="+", type=float, default=[0.0], help="gate open times in s (0: at once)")
    ap.add_argument("--windows", nargs="+", type=int, default=[1], help="env.residual_gate_window values (ticks)")
    args = ap.parse_args()
    if args.last >= 1_000_000:
        ap.error("--last: dev seeds only (below 1,000,000: the held-out set starts there)")
    pol = irobotics.load_checkpoint(args.checkpoint)
    env = ArmForceConfig(**pol.config["env"])
    conds = mismatch.conditions_from_seeds(env, list(range(args.first, args.last + 1)))
    K = np.array([c.stiffness for c in conds])
    ab = rollout(env, conds)
    log.info("analytic_best: force RMSE %.4f N, peak %.2f N", ab["force_rmse_N"].mean(), ab["peak_force_N"].max())
    for g, sh, t_open, w in itertools.product(args.gates, args.shields, args.opens, args.windows):
        gate = [] if g == "none" else [float(v) for v in g.split(",")]
        shield = [] if sh == "none" else [float(v) for v in sh.split(",")]
        if (t_open or w > 1) and not gate:
            continue  # an open time or a window needs a gate
        r = rollout(replace(env, residual_gate_K=gate, residual_gate_open_s=t_open, residual_shield_N=shield,
                            residual_gate_window=w), conds, policy=pol.act)
        ratio = r["force_rmse_N"] / ab["force_rmse_N"]
        log.info("gate %s, open %g s, window %d, shield %s: force RMSE %.4f N (%+.1f %%), worst ratio %.3f (K_e %.0f N/m), %d of %d "
                 "more than 5 %% worse, peak %.2f N", gate or "none", t_open, w, shield or "none", r["force_rmse_N"].mean(),
                 100 * (r["force_rmse_N"].mean() / ab["force_rmse_N"].mean() - 1), ratio.max(), K[ratio.argmax()],
                 int((ratio > 1.05).sum()), len(conds), r["peak_force_N"].max())


if __name__ == "__main__":
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    main()
