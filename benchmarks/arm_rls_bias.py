"""How far the RLS stiffness estimate (irobotics/control/arm/force_loop.py:StiffnessRLS) is from the true K_e at the
end of the press, on dev conditions of force regulation under analytic_best: the ratio per condition, and its
correlation (of the log ratio) with each drawn mismatch (stiffness, damping, surface offset, payload, friction, tilt,
F/T noise and bias, joint friction). It then asks where the bias comes from: over the press (true contact force above
1 N), the least-squares slope of the sensed normal force (F/T, tared) on the true contact force (the platen spring's),
per condition, with the same correlations. A slope below 1 is a stiffness estimate biased low before any regression.

    python benchmarks/arm_rls_bias.py --first 500100 --last 500195

The residual's stiffness gate reads this estimate, so a ratio that varies from one contact to the next at the same
K_e moves contacts into or out of the gate's ramp. Seeds below 1,000,000 only.
"""

from __future__ import annotations

import argparse
import logging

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
    args = ap.parse_args()
    if args.last >= 1_000_000:
        ap.error("--last: dev seeds only (below 1,000,000: the held-out set starts there)")
    env = ArmForceConfig(**OmegaConf.to_container(OmegaConf.load(args.config).env, resolve=True))
    seeds = list(range(args.first, args.last + 1))
    conds = mismatch.conditions_from_seeds(env, seeds)
    b = ArmBatch(env, len(conds), shadow=False)
    b.reset(conds)
    zero = np.zeros((len(conds), 3))
    done, K_press, sensed, true = False, None, [], []
    while not done:
        _, _, done, info = b.step(zero)
        if K_press is None:
            sensed.append(info["ft_force_N"] + b.layer.tare.bias[:, 2])
            true.append(info["load_cell_N"])
            if b.layer.s >= 1.0:
                K_press = b.layer.loop.rls.K.copy()
    K = np.array([c.stiffness for c in conds])
    ratio = K_press / K
    log.info("RLS estimate / K_e at the end of the press, %d conditions: median %.3f, 5-95 %% %.3f-%.3f, min %.3f",
             len(conds), np.median(ratio), *np.percentile(ratio, [5, 95]), ratio.min())
    drawn = {
        "log K_e": np.log(K), "damping": [c.damping for c in conds], "offset": [c.offset for c in conds],
        "payload": [c.payload for c in conds], "friction": [c.friction for c in conds],
        "tilt": [np.hypot(*c.tilt) for c in conds], "F/T noise": [c.ft_noise for c in conds],
        "F/T bias z": [c.ft_bias[2] for c in conds], "joint friction": [np.mean(c.joint_friction) for c in conds],
    }
    for name, v in drawn.items():
        log.info("correlation of log(ratio) with %-14s %+.2f", name, np.corrcoef(np.log(ratio), np.asarray(v, float))[0, 1])
    sensed, true = np.array(sensed), np.array(true)  # (steps of the press, N)
    slope = np.empty(len(conds))
    for i in range(len(conds)):
        m = true[:, i] > 1.0
        slope[i] = np.polyfit(true[m, i], sensed[m, i], 1)[0]
    log.info("slope of the sensed normal force on the true contact force over the press: median %.3f, 5-95 %% %.3f-%.3f,"
             " min %.3f; correlation with log(ratio) %+.2f", np.median(slope), *np.percentile(slope, [5, 95]), slope.min(),
             np.corrcoef(np.log(ratio), slope)[0, 1])
    for name, v in drawn.items():
        log.info("correlation of the slope with %-14s %+.2f", name, np.corrcoef(slope, np.asarray(v, float))[0, 1])


if __name__ == "__main__":
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    main()
