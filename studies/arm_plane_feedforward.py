"""What the online plane fit (``env.fl_plane``) adds to the RA605 surface ``analytic_best`` on dev conditions.

Runs ``analytic_best`` with the gains of ``configs/experiment/arm_residual_surface.yaml`` on the dev mismatch
conditions (seeds ``--first`` .. ``--last``; the held-out evaluation seeds are never used) without the plane fit and
with it for each forgetting time of ``--forgets`` and sample window of ``--windows`` (control ticks), and reports force RMSE over the circle (mean), the worst
per-condition ratio to the run without the plane, the peak force and the in-plane position RMSE, plus the error of
the fitted slope at the end of the episode against the true gradient of the drawn tilt. Writes
``benchmarks/results/arm_plane_feedforward.json``.

    python studies/arm_plane_feedforward.py --first 500000 --last 500015 --forgets 10,30   # ~4 min on 2 cores
    python studies/arm_plane_feedforward.py --first 500000 --last 500015 --windows 20,1    # per-tick samples
    python studies/arm_plane_feedforward.py --first 500000 --last 500015 --forgets 10,30 --set fl_kp=0.3 fl_ki=1.0 fl_goal_hold=false \
        fl_integrate_press=true
"""

from __future__ import annotations

import argparse
import itertools
import json
import logging
from dataclasses import replace
from pathlib import Path

import numpy as np
from arm_error_budget import experiment_env

from irobotics.envs.arm import mismatch
from irobotics.envs.arm.batch import ArmBatch
from irobotics.envs.arm.rollout import rollout

log = logging.getLogger("arm_plane_feedforward")
OUT = Path(__file__).parent / "results"


def true_gradient(conditions) -> np.ndarray:
    """(N, 2) the height gradient of each condition's platen, tilted about base x by tilt[0] and about y by tilt[1]."""
    return np.array([[-np.tan(c.tilt[1]), np.tan(c.tilt[0])] for c in conditions])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--first", type=int, default=mismatch.DEV_SEED_BASE)
    ap.add_argument("--last", type=int, default=mismatch.DEV_SEED_BASE + 15)
    ap.add_argument("--forgets", default="10", help="comma-separated forgetting times (s) of the plane fit")
    ap.add_argument("--windows", default="20", help="comma-separated sample windows (control ticks) of the plane fit")
    ap.add_argument("--set", nargs="*", metavar="KEY=VALUE", help="env fields over the experiment's (e.g. fl_goal_hold=false)")
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    from _common import parse_sets

    env = replace(experiment_env("surface", parse_sets(args.set)), fl_plane=False)
    seeds = list(range(args.first, args.last + 1))
    conds = mismatch.conditions_from_seeds(env, seeds)
    base = rollout(env, conds)
    rows = [{"fl_plane": False, "force_rmse_N": float(base["force_rmse_N"].mean()),
             "peak_force_N": float(base["peak_force_N"].max()), "position_rmse_mm": float(base["position_rmse_mm"].mean())}]
    g_true = true_gradient(conds)
    for forget, window in itertools.product((float(v) for v in args.forgets.split(",")), (int(v) for v in args.windows.split(","))):
        cfg = replace(env, fl_plane=True, fl_plane_forget=forget, fl_plane_window=window)
        b = ArmBatch(cfg, len(conds), shadow=False)
        r = rollout(cfg, conds, batch=b)
        slope_err = np.linalg.norm(b.layer.plane.slope - g_true, axis=1) / np.maximum(np.linalg.norm(g_true, axis=1), 1e-9)
        rows.append({"fl_plane": True, "fl_plane_forget": forget, "fl_plane_window": window,
                     "force_rmse_N": float(r["force_rmse_N"].mean()),
                     "reduction": float(1 - r["force_rmse_N"].mean() / base["force_rmse_N"].mean()),
                     "worst_ratio": float((r["force_rmse_N"] / base["force_rmse_N"]).max()),
                     "peak_force_N": float(r["peak_force_N"].max()), "position_rmse_mm": float(r["position_rmse_mm"].mean()),
                     "slope_error_median": float(np.median(slope_err)), "slope_error_max": float(slope_err.max())})
    for row in rows:
        log.info("%s", {k: round(v, 4) if isinstance(v, float) else v for k, v in row.items()})
    OUT.mkdir(exist_ok=True)
    out = OUT / f"arm_plane_feedforward{'' if args.windows == '20' else '_windows'}.json"
    out.write_text(json.dumps({"dev_seeds": [args.first, args.last], "overrides": parse_sets(args.set), "rows": rows}, indent=1) + "\n")
    log.info("wrote %s", out)


if __name__ == "__main__":
    main()
