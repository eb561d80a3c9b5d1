"""Gain search of the RA605 ``analytic_best`` controller on the dev mismatch conditions (seeds 500,000 + i).

Every candidate of the grid runs on the same dev conditions in one :class:`~irobotics.envs.arm.batch.ArmBatch`;
the score is the mean force RMSE over the conditions (surface: plus the mean in-plane position RMSE in mm, one
newton weighed as one millimetre), an IK failure scores infinity. The held-out evaluation seeds are never used.
Writes ``benchmarks/results/arm_analytic_grid_{force,surface}.json`` (every candidate and its score, the best first);
the chosen gains are those of ``configs/experiment/arm_residual_*.yaml``.

    python studies/arm_analytic_grid.py --scenario force    # ~10 min on 2 cores
    python studies/arm_analytic_grid.py --scenario surface
    python studies/arm_analytic_grid.py --scenario surface --dev 6 --plane   # with the online plane fit (env.fl_plane)
    python studies/arm_analytic_grid.py --scenario surface --dev 16 --plane --goal-hold   # and env.fl_goal_hold (~2 min)
    python studies/arm_analytic_grid.py --scenario force --dev 16 --goal-hold
    python studies/arm_analytic_grid.py --scenario force --dev 16 --goal-hold --after-press   # env.fl_integrate_press=false
    python studies/arm_analytic_grid.py --scenario surface --dev 16 --plane --goal-hold --after-press
    python studies/arm_analytic_grid.py --scenario force --dev 16 --goal-hold --after-press --deficit-ff   # env.fl_deficit_ff
    python studies/arm_analytic_grid.py --scenario force --dev 16 --dev-seed 500100 --goal-hold --after-press --deficit-ff
"""

from __future__ import annotations

import argparse
import itertools
import json
import logging
import time
from pathlib import Path

import numpy as np
import yaml

from irobotics.envs.arm import mismatch
from irobotics.envs.arm.config import ArmForceConfig, ArmSurfaceConfig
from irobotics.envs.arm.rollout import rollout

log = logging.getLogger("arm_analytic_grid")
OUT = Path(__file__).parent / "results"
ROOT = Path(__file__).resolve().parents[1]
HELD_OUT_SEED = 1_000_000  # the experiments' eval.seed_base: never searched on
# env.fl_deficit_ff goes through the residual's gate and shield: --deficit-ff takes them from the experiment's yaml
GATE_FIELDS = ("residual_on", "residual_gate_K", "residual_gate_open_s", "residual_gate_hold", "residual_gate_window", "residual_shield_N")

GRIDS = {
    "force": dict(kp=[0.0, 0.3, 1.0], ki=[0.3, 0.6, 1.0, 3.0, 10.0], kd=[0.0, 0.02], adapt=[False, True], tangential=[1.0]),
    "surface": dict(kp=[0.3, 1.0], ki=[0.3, 1.0], kd=[0.0], adapt=[False], tangential=[1.0, 0.3, 0.0]),
}
# with --goal-hold: the gains around the best without it (the surface's in-plane factor settled there); the gain stays
# on the nominal stiffness (after the press the live estimate drifts)
GOAL_HOLD_GRIDS = {
    "force": dict(kp=[0.3, 1.0], ki=[0.3, 0.6, 1.0, 2.0], kd=[0.0], adapt=[False], tangential=[1.0]),
    "surface": dict(kp=[0.1, 0.3], ki=[0.3, 0.6, 1.0, 2.0], kd=[0.0], adapt=[False], tangential=[0.3]),
}

# with --after-press (the integrator runs from the end of the press only): much faster integrators
AFTER_PRESS_GRIDS = {
    "force": dict(kp=[0.3, 0.6, 1.0, 1.5], ki=[10.0, 20.0, 40.0, 80.0, 160.0, 320.0], kd=[0.0], adapt=[False], tangential=[1.0]),
    "surface": dict(kp=[0.3, 0.4, 0.5, 0.6, 0.7], ki=[5.0, 10.0, 20.0, 40.0, 80.0], kd=[0.0], adapt=[False], tangential=[0.3]),
}

# with --deficit-ff too (force): k_i 320 /s, the fastest of the --after-press grid, scored best; this grid extends it
DEFICIT_FF_GRIDS = {
    "force": dict(kp=[0.45, 0.6, 0.8], ki=[160.0, 240.0, 320.0, 480.0, 640.0], kd=[0.0], adapt=[False], tangential=[1.0]),
}


def gate_fields(scenario: str) -> dict:
    """The experiment's gate and shield fields (``--deficit-ff`` goes through them)."""
    env = (yaml.safe_load((ROOT / "configs" / "experiment" / f"arm_residual_{scenario}.yaml").read_text()) or {})["env"]
    return {k: env[k] for k in GATE_FIELDS if k in env}


def search(scenario: str, n_dev: int = 8, dev_seed: int = mismatch.DEV_SEED_BASE, plane: bool = False,
           goal_hold: bool = False, after_press: bool = False, deficit_ff: bool = False) -> list[dict]:
    extra = (({"fl_plane": True} if plane else {}) | ({"fl_goal_hold": True, "fl_adapt": False} if goal_hold else {})
             | ({"fl_integrate_press": False} if after_press else {})
             | ({"fl_deficit_ff": True} | gate_fields(scenario) if deficit_ff else {}))
    cfg = (ArmForceConfig if scenario == "force" else ArmSurfaceConfig)(base="analytic_best", **extra)
    grid = grid_of(scenario, goal_hold, after_press, deficit_ff)
    cands = [dict(zip(grid, v)) for v in itertools.product(*grid.values())]
    conds = mismatch.conditions_from_seeds(cfg, range(dev_seed, dev_seed + n_dev))
    all_conds = conds * len(cands)
    gains = {k: np.repeat([c[k] for c in cands], n_dev) for k in grid}
    t0 = time.perf_counter()
    m = rollout(cfg, all_conds, loop_gains=gains)
    log.info("%d candidates x %d dev conditions in %.0f s", len(cands), n_dev, time.perf_counter() - t0)
    rows = []
    for i, c in enumerate(cands):
        sl = slice(i * n_dev, (i + 1) * n_dev)
        failed = bool(m["ik_failed"][sl].any())
        rmse = float(m["force_rmse_N"][sl].mean())
        row = {**c, "force_rmse_N": rmse, "worst_force_rmse_N": float(m["force_rmse_N"][sl].max()),
               "peak_force_N": float(m["peak_force_N"][sl].max()), "ik_failed": failed}
        score = rmse
        if "position_rmse_mm" in m:
            row["position_rmse_mm"] = float(m["position_rmse_mm"][sl].mean())
            score += row["position_rmse_mm"]
        row["score"] = float("inf") if failed or not np.isfinite(score) else score
        rows.append(row)
    return sorted(rows, key=lambda r: r["score"])


def grid_of(scenario: str, goal_hold: bool, after_press: bool, deficit_ff: bool = False) -> dict:
    if deficit_ff and scenario in DEFICIT_FF_GRIDS:
        return DEFICIT_FF_GRIDS[scenario]
    return (AFTER_PRESS_GRIDS if after_press else GOAL_HOLD_GRIDS if goal_hold else GRIDS)[scenario]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenario", choices=sorted(GRIDS), default="force")
    ap.add_argument("--dev", type=int, default=8, help="dev conditions per candidate")
    ap.add_argument("--dev-seed", type=int, default=mismatch.DEV_SEED_BASE, help="seed of the first dev condition (dev seeds only)")
    ap.add_argument("--plane", action="store_true", help="surface: with the online plane fit of env.fl_plane")
    ap.add_argument("--goal-hold", action="store_true", help="with env.fl_goal_hold (goal depth from the press-end estimates)")
    ap.add_argument("--after-press", action="store_true", help="with env.fl_integrate_press=false (integrator from the press end)")
    ap.add_argument("--deficit-ff", action="store_true",
                    help="with env.fl_deficit_ff (the experiment's gate and shield, which it goes through)")
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    if not mismatch.DEV_SEED_BASE <= args.dev_seed <= HELD_OUT_SEED - args.dev:
        ap.error(f"--dev-seed: the dev conditions lie in [{mismatch.DEV_SEED_BASE}, {HELD_OUT_SEED}), got {args.dev_seed} + {args.dev}")
    rows = search(args.scenario, args.dev, args.dev_seed, plane=args.plane, goal_hold=args.goal_hold, after_press=args.after_press,
                  deficit_ff=args.deficit_ff)
    OUT.mkdir(exist_ok=True)
    path = OUT / (f"arm_analytic_grid_{args.scenario}{'_plane' if args.plane else ''}{'_goal' if args.goal_hold else ''}"
                  f"{'_after_press' if args.after_press else ''}{'_deficit_ff' if args.deficit_ff else ''}"
                  f"{'' if args.dev_seed == mismatch.DEV_SEED_BASE else f'_dev{args.dev_seed}'}.json")
    path.write_text(json.dumps({"scenario": args.scenario, "dev_seeds": [args.dev_seed, args.dev_seed + args.dev - 1],
                                "grid": grid_of(args.scenario, args.goal_hold, args.after_press, args.deficit_ff), "fl_plane": args.plane,
                                "fl_goal_hold": args.goal_hold, "fl_integrate_press": not args.after_press,
                                "fl_deficit_ff": args.deficit_ff} | (gate_fields(args.scenario) if args.deficit_ff else {})
                               | {"candidates": rows}, indent=1))
    for r in rows[:8]:
        log.info("%s", {k: (round(v, 4) if isinstance(v, float) else v) for k, v in r.items()})
    log.info("wrote %s", path)


if __name__ == "__main__":
    main()
