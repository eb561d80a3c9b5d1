"""How far the RLS stiffness estimates are from the true K_e at the end of the press, on dev conditions of force
regulation under analytic_best: the loop's estimate (irobotics/control/arm/force_loop.py:StiffnessRLS, updated every
1 kHz tick) and the stiffness gate's own estimate on ``--window``-tick means of force and height
(env.residual_gate_window): the ratio per condition, and the correlation of its log with each drawn mismatch
(stiffness, damping, surface offset, payload, friction, tilt, F/T noise and bias, joint friction).

    python studies/arm_rls_bias.py --first 500100 --last 500195 --window 10

The residual's stiffness gate reads one of these estimates, so a ratio that varies from one contact to the next at the
same K_e moves contacts into or out of the gate's ramp. The per-tick F/T reading carries the stiff probe-platen
contact's ringing (about 450 Hz, zero mean over a few ticks, tens of newtons at 20 N), which the window averages out.
Seeds below 1,000,000 only.
"""

from __future__ import annotations

import argparse
import logging
from dataclasses import replace

import numpy as np

log = logging.getLogger("arm_rls_bias")


def main() -> None:
    from omegaconf import OmegaConf

    from irobotics.envs.arm import mismatch
    from irobotics.envs.arm.batch import ArmBatch
    from irobotics.envs.arm.config import ArmForceConfig

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="checkpoints/arm_residual_force/config.yaml", help="a run config (its env)")
    ap.add_argument("--first", type=int, default=500100)
    ap.add_argument("--last", type=int, default=500195)
    ap.add_argument("--window", type=int, default=10, help="ticks per update of the gate's estimate")
    args = ap.parse_args()
    if args.last >= 1_000_000:
        ap.error("--last: dev seeds only (below 1,000,000: the held-out set starts there)")
    if args.window < 2:
        ap.error("--window: at least 2 ticks (1 is the loop's own estimate, always reported)")
    env = ArmForceConfig(**OmegaConf.to_container(OmegaConf.load(args.config).env, resolve=True))
    env = replace(env, residual_gate_K=list(env.residual_gate_K) or [2000.0, 3000.0], residual_gate_window=args.window)
    seeds = list(range(args.first, args.last + 1))
    conds = mismatch.conditions_from_seeds(env, seeds)
    b = ArmBatch(env, len(conds), shadow=False)
    b.reset(conds)
    zero = np.zeros((len(conds), 3))
    while b.layer.s < 1.0:  # zero residual: analytic_best
        b.step(zero)
    K = np.array([c.stiffness for c in conds])
    drawn = {
        "log K_e": np.log(K), "damping": [c.damping for c in conds], "offset": [c.offset for c in conds],
        "payload": [c.payload for c in conds], "friction": [c.friction for c in conds],
        "tilt": [np.hypot(*c.tilt) for c in conds], "F/T noise": [c.ft_noise for c in conds],
        "F/T bias z": [c.ft_bias[2] for c in conds], "joint friction": [np.mean(c.joint_friction) for c in conds],
    }
    for name, est in (("loop RLS, per tick", b.layer.loop.rls.K), (f"gate RLS, {args.window}-tick means", b.layer.gate_K())):
        ratio = est / K
        lr = np.log(ratio)
        log.info("%s: estimate / K_e at the end of the press, %d conditions: median %.3f, 5-95 %% %.3f-%.3f, min %.3f, "
                 "max %.3f, std of the log %.3f", name, len(conds), np.median(ratio), *np.percentile(ratio, [5, 95]),
                 ratio.min(), ratio.max(), lr.std())
        log.info("  correlation of log(ratio) with %s", ", ".join(
            f"{k} {np.corrcoef(lr, np.asarray(v, float))[0, 1]:+.2f}" for k, v in drawn.items()))


if __name__ == "__main__":
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    main()
