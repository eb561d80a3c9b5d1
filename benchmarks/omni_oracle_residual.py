"""How low can the chattering of an ISE-reducing residual go? An oracle residual on the omni robot.

    python benchmarks/omni_oracle_residual.py [--out benchmarks/results/omni_oracle_residual.json]

The oracle knows the true disturbance d(t, v) of every condition (step + sine + Coulomb friction,
:class:`irobotics.envs.omni.plant.Disturbance`) and the true input gains b, and adds
``-alpha d / b`` to the fuzzy SMC's u (clipped to the residual bound, like the learned residual). For
``alpha`` in 0.05..1 and a residual updated every control period (``decimation=1``) or held over the
env step (``decimation=5``, what the learned residual does), it reports the ISE (31) and the
chattering (total variation of u) relative to the fuzzy SMC alone, on the dev conditions (seeds
500,000..; never the evaluation seeds). Issue 4 asks a learned residual for >= 30 % lower ISE and no
more chattering than the SMC: this measures whether even perfect knowledge of the disturbance allows
both.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from irobotics.envs.omni import metrics as M
from irobotics.envs.omni.config import OmniConfig
from irobotics.envs.omni.scenarios import eval_conditions
from irobotics.envs.omni.sim import ClosedLoop, rollout

from _common import write_result  # benchmarks/ is on sys.path when a script runs

SCENARIOS = ("regulation", "tracking")


def oracle_rollout(cfg: OmniConfig, cond, alpha: float) -> dict:
    loop = ClosedLoop(cfg, base="smc")
    loop.reset(cond, record=True)
    p = cond.plant
    b = np.stack([p.b_xy, p.b_xy, p.b_phi], axis=1)
    while not loop.done:
        d = cond.dist(loop.t, loop.S[:, 3:6])
        loop.step(np.clip(-alpha * d / b / loop.scale, -1.0, 1.0))
    return loop.traces()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="benchmarks/results/omni_oracle_residual.json")
    ap.add_argument("--seed", type=int, default=500_000)
    ap.add_argument("--conditions", type=int, default=20)
    args = ap.parse_args()
    seeds = list(range(args.seed, args.seed + args.conditions))
    rows, t0 = [], time.perf_counter()
    for decimation in (1, 5):
        cfg = OmniConfig(decimation=decimation)
        for sc in SCENARIOS:
            cond = eval_conditions(cfg, sc, seeds)
            base = rollout(cfg, cond, "smc")
            ise0, tv0 = M.ise(base["r"] - base["v"], cfg.dt).mean(), M.chattering(base["u"]).mean()
            for alpha in (0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0):
                tr = oracle_rollout(cfg, cond, alpha)
                ise, tv = M.ise(tr["r"] - tr["v"], cfg.dt).mean(), M.chattering(tr["u"]).mean()
                rows.append({"decimation": decimation, "scenario": sc, "alpha": alpha, "ise_smc": float(ise0),
                             "ise_oracle": float(ise), "ise_change": float(ise / ise0 - 1), "tv_smc": float(tv0),
                             "tv_oracle": float(tv), "tv_change": float(tv / tv0 - 1)})
                print(f"decimation {decimation} {sc:10s} alpha {alpha:.2f}: ISE {100 * (ise / ise0 - 1):+6.1f} %, "
                      f"chattering {100 * (tv / tv0 - 1):+5.1f} %")
    path = write_result(args.out, {"seeds": [seeds[0], seeds[-1]], "rows": rows, "wall_s": time.perf_counter() - t0})
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
