"""Where the force error of the RA605 ``analytic_best`` controller comes from, on the dev mismatch conditions.

Runs ``analytic_best`` (the gains of ``configs/experiment/arm_residual_{force,surface}.yaml``) on the dev conditions
(seeds 500,000 + i; the held-out evaluation seeds are never used) and splits each condition's force RMSE over the
regulation window into:

* ``offset_N``: the mean force error over the window (a steady-state offset), and ``fluct_N`` the RMS about it
  (``rmse^2 = offset^2 + fluct^2``);
* ``early_N`` / ``late_N``: the RMSE over the first second of the window (settling after the press) and the rest;
* ``noise_N``: the part the F/T noise causes, ``sqrt(rmse^2 - rmse_noise_free^2)``, where ``rmse_noise_free`` is the
  same condition with the F/T noise switched off. The metric is the *true* contact force, so the sensor noise has no
  floor of its own: it reaches the force only through the controller's loops, and this is how much it does.

It also runs a scripted (not learned) rule on the residual's channel (``env.residual_on=force_ref``): the normal force
offset that the RLS stiffness and surface-height estimates predict at steady state, ramped in with the press, as a
reference for what the channel and the estimates alone give (not with ``env.fl_deficit_ff``, where analytic_best
feeds the same deficit forward, through the same gate and shield). Writes ``benchmarks/results/arm_error_budget_SCENARIO.json``.

    python studies/arm_error_budget.py --scenario force      # ~2 min on 2 cores
    python studies/arm_error_budget.py --scenario surface
    python studies/arm_error_budget.py --scenario force --set fl_deficit_ff=false fl_kp=0.6 fl_ki=160 --tag no_deficit_ff
    python studies/arm_error_budget.py --scenario force --set fl_deficit_ff=false fl_integrate_press=true fl_kp=0.3 fl_ki=0.6 \
        --tag integrate_press
    python studies/arm_error_budget.py --scenario surface --set fl_integrate_press=true fl_kp=0.3 fl_ki=0.6 --tag integrate_press
    python studies/arm_error_budget.py --scenario force --set fl_deficit_ff=false fl_goal_hold=false fl_integrate_press=true \
        fl_kp=1.0 fl_ki=0.6 --tag no_goal_hold
    python studies/arm_error_budget.py --scenario surface --set fl_goal_hold=false fl_integrate_press=true fl_kp=0.3 fl_ki=1.0 \
        --tag no_goal_hold
    python studies/arm_error_budget.py --scenario surface --set fl_plane=false fl_goal_hold=false fl_integrate_press=true \
        fl_kp=0.3 fl_ki=1.0 --tag no_plane
"""

from __future__ import annotations

import argparse
import logging
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import yaml

from irobotics.control.arm.force_loop import deficit_force
from irobotics.envs.arm import mismatch
from irobotics.envs.arm.config import ArmForceConfig, ArmSurfaceConfig
from irobotics.envs.arm.envs import OBS_DIM
from irobotics.envs.arm.rollout import rollout

log = logging.getLogger("arm_error_budget")
ROOT = Path(__file__).resolve().parents[1]
OUT = Path(__file__).parent / "results"


def experiment_env(scenario: str, overrides: dict | None = None):
    """The env config of ``arm_residual_SCENARIO`` (its env: block over the schema defaults), ``overrides`` on top."""
    env = (yaml.safe_load((ROOT / "configs" / "experiment" / f"arm_residual_{scenario}.yaml").read_text()) or {})["env"]
    return (ArmForceConfig if scenario == "force" else ArmSurfaceConfig)(**(env | (overrides or {})))


def rls_feedforward(env):
    """The scripted rule: a = the steady-state force deficit of the nominal press under the RLS estimates (K_hat,
    x_e_hat), divided by the residual's force per unit, times the press progress (extra observation, indices below)."""
    c_f = 1.0 / env.k_d if env.compliance == 0 else env.compliance
    K_nom = env.cell_stiffness if isinstance(env, ArmForceConfig) else env.surface_stiffness
    fd, scale = env.target_force, env.residual_force_N
    i_logk, i_xe, i_s = OBS_DIM + 2, OBS_DIM + 6, OBS_DIM + 9

    def act(obs):
        K = K_nom * np.exp(obs[:, i_logk].astype(float))
        x_e = obs[:, i_xe].astype(float) * 1e-3
        a = np.zeros((len(obs), 3))
        a[:, 2] = np.clip(deficit_force(K, x_e, fd, c_f, K_nom) / scale, -1.0, 1.0) * obs[:, i_s]
        return a

    return act


def budget(scenario: str, n_dev: int = 16, dev_seed: int = mismatch.DEV_SEED_BASE, overrides: dict | None = None) -> dict:
    env = experiment_env(scenario, overrides)
    conds = mismatch.conditions_from_seeds(env, range(dev_seed, dev_seed + n_dev))
    t0 = time.perf_counter()
    r = rollout(env, conds, record=True)
    quiet = rollout(env, [replace(c, ft_noise=0.0) for c in conds], record=True)
    # the scripted rule on the residual's channel, unless analytic_best already feeds the same deficit forward
    ff = rollout(env, conds, policy=rls_feedforward(env)) if env.residual_on == "force_ref" and not env.fl_deficit_ff else None
    log.info("%d dev conditions in %.0f s", n_dev, time.perf_counter() - t0)
    t = r["t"]
    t_end = env.hold_before + env.press_time if scenario == "force" else env.press_time + env.settle_time
    w = t > t_end
    e = r["force"][w] - env.target_force
    early = t[w] < t[w][0] + 1.0
    rows = []
    for i, c in enumerate(conds):
        ei = e[:, i]
        rm, rq = float(r["force_rmse_N"][i]), float(quiet["force_rmse_N"][i])
        rows.append({"seed": dev_seed + i, "stiffness": round(c.stiffness, 1), "damping": round(c.damping, 1),
                     "offset_mm": round(c.offset * 1e3, 2), "ft_noise_N": round(c.ft_noise, 3), "friction": round(c.friction, 3),
                     "payload_kg": round(c.payload, 3), "rmse_N": rm, "offset_N": float(ei.mean()), "fluct_N": float(ei.std()),
                     "early_N": float(np.sqrt(np.mean(ei[early] ** 2))), "late_N": float(np.sqrt(np.mean(ei[~early] ** 2))),
                     "noise_N": float(np.sqrt(max(rm**2 - rq**2, 0.0))), "rmse_noise_free_N": rq,
                     "peak_N": float(r["peak_force_N"][i])}
                    | ({"rls_feedforward_rmse_N": float(ff["force_rmse_N"][i])} if ff is not None else {}))
    rmse = np.array([x["rmse_N"] for x in rows])
    ms = float(np.mean(rmse**2))
    summary = {"force_rmse_N": float(rmse.mean()), "force_rmse_noise_free_N": float(quiet["force_rmse_N"].mean()),
               # shares of the mean squared error over the conditions
               "share_offset": float(np.mean([x["offset_N"] ** 2 for x in rows]) / ms),
               "share_fluct": float(np.mean([x["fluct_N"] ** 2 for x in rows]) / ms),
               "share_noise": float(np.mean([x["noise_N"] ** 2 for x in rows]) / ms),
               "force_rmse_if_offset_removed_N": float(np.mean([x["fluct_N"] for x in rows])),
               "peak_force_N": float(r["peak_force_N"].max())}
    if ff is not None:
        summary |= {"rls_feedforward_force_rmse_N": float(ff["force_rmse_N"].mean()),
                    "rls_feedforward_peak_force_N": float(ff["peak_force_N"].max()),
                    "rls_feedforward_worst_ratio": float((ff["force_rmse_N"] / rmse).max())}
        if "position_rmse_mm" in ff:
            summary |= {"rls_feedforward_position_rmse_mm": float(ff["position_rmse_mm"].mean())}
    if "position_rmse_mm" in r:
        summary["position_rmse_mm"] = float(r["position_rmse_mm"].mean())
    return {"scenario": scenario, "dev_seeds": [dev_seed, dev_seed + n_dev - 1], "overrides": overrides or {}, "summary": summary,
            "conditions": rows}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", choices=["force", "surface"], default="force")
    ap.add_argument("--dev", type=int, default=16, help="number of dev conditions (seeds 500,000 + i)")
    ap.add_argument("--set", nargs="*", metavar="KEY=VALUE", help="env fields over the experiment's (e.g. fl_goal_hold=false)")
    ap.add_argument("--tag", default="", help="suffix of the result file: arm_error_budget_SCENARIO_TAG.json")
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    from _common import parse_sets, write_result

    res = budget(args.scenario, args.dev, overrides=parse_sets(args.set))
    path = write_result(OUT / f"arm_error_budget_{args.scenario}{'_' + args.tag if args.tag else ''}.json", res)
    for k, v in res["summary"].items():
        log.info("%-36s %.4f", k, v)
    log.info("wrote %s", path)


if __name__ == "__main__":
    main()
