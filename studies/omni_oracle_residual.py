"""How low can the chattering of an ISE-reducing residual go? An oracle residual on the omni robot.

    python studies/omni_oracle_residual.py [--out benchmarks/results/omni_oracle_residual.json]

The oracle knows the true disturbance d(t, v) of every condition (step + sine + Coulomb friction,
:class:`irobotics.robots.omni.plant.Disturbance`) and the true input gains b, and adds
``-alpha d / b`` to the fuzzy SMC's u (clipped to the residual bound, like the learned residual). For
``alpha`` in 0.05..1 and a residual updated every control period (``decimation=1``) or held over the
env step (``decimation=5``, what the learned residual does), it reports the ISE (31) and the
chattering (total variation of u) relative to the fuzzy SMC alone, on the dev conditions (seeds
500,000..; never the evaluation seeds). The residual targets ask for >= 30 % lower ISE and no
more chattering than the SMC: this measures whether even perfect knowledge of the disturbance allows
both.

Two more families, both with the residual ramped over the env step (``residual_hold=foh``,
``decimation=5``): the oracle cancelling the disturbance ``tau`` seconds ahead, ``-alpha (d(t) + d_t(t + tau)
- d_t(t)) / b`` (d_t the time part: step + sine; Coulomb friction as now), and a *causal* residual that sees
only what the policy sees: ``-alpha`` times the env's own disturbance prediction (observation [22:25],
``env.dhat_lead``, an alpha-beta tracker on the per-step estimate). The SMC lags the disturbance; cancelling
it ahead of time cuts the ISE and lowers the chattering together.

``prior_rows``: the env's three analytic priors alone (zero action), on 100 dev conditions (seeds
500,000..500,099, ``--prior-conditions``): ``env.residual_prior`` k (-k x the disturbance predicted 0.6 s
ahead), ``env.residual_soften`` b (the SMC's switching term blended towards a wider boundary layer Phi2,
``env.residual_soft_boundary``) and ``env.residual_kp`` (velocity-error feedback -kp (y - r)). Besides the
means, each row gives the share of 20,000 random 20-condition subsets (what one evaluation set holds) on which
the chattering is above the SMC's (``p_tv_above_smc``) and on which the ISE reduction is under 30 %
(``p_ise_under_30pct``).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from _common import write_result  # studies/ is on sys.path when a script runs

from irobotics.envs.omni import metrics as M
from irobotics.envs.omni.config import OmniConfig
from irobotics.envs.omni.scenarios import eval_conditions
from irobotics.envs.omni.sim import D_SCALE, ClosedLoop, rollout

SCENARIOS = ("regulation", "tracking")


def oracle_rollout(cfg: OmniConfig, cond, alpha: float, tau: float = 0.0) -> dict:
    """The SMC plus -alpha x the true disturbance, its time part (step + sine) taken ``tau`` s ahead."""
    loop = ClosedLoop(cfg, base="smc")
    loop.reset(cond, record=True)
    p, dist = cond.plant, cond.dist
    b = np.stack([p.b_xy, p.b_xy, p.b_phi], axis=1)
    while not loop.done:
        d = dist(loop.t, loop.S[:, 3:6])
        if tau:
            d = d + dist.time_part(loop.t + tau) - dist.time_part(loop.t)
        loop.step(np.clip(-alpha * d / b / loop.scale, -1.0, 1.0))
    return loop.traces()


def predicted_rollout(cfg: OmniConfig, cond, alpha: float) -> dict:
    """-alpha x the env's observed disturbance prediction (needs cfg.dhat_lead > 0)."""
    return rollout(cfg, cond, "smc", policy=lambda obs: np.clip(-alpha * obs[:, 22:25] * D_SCALE / cfg.residual_scale, -1.0, 1.0))


def _score(cfg, tr, e0: np.ndarray, tv0: float) -> dict:
    e = M.ise(tr["r"] - tr["v"], cfg.dt)
    tv = M.chattering(tr["u"]).mean()
    return {"ise_change": float(e.mean() / e0.mean() - 1), "worst_ratio": float((e / e0).max()), "tv_change": float(tv / tv0 - 1)}


def lead_rows(seeds) -> list[dict]:
    rows = []
    cfg = OmniConfig(residual_hold="foh")
    for sc in SCENARIOS:
        cond = eval_conditions(cfg, sc, seeds)
        base = rollout(cfg, cond, "smc")
        e0, tv0 = M.ise(base["r"] - base["v"], cfg.dt), M.chattering(base["u"]).mean()
        for alpha in (0.3, 0.5, 1.0):
            for tau in (0.0, 0.1, 0.2, 0.3):
                r = {"family": "future_oracle", "hold": "foh", "scenario": sc, "alpha": alpha, "tau": tau,
                     **_score(cfg, oracle_rollout(cfg, cond, alpha, tau), e0, tv0)}
                rows.append(r)
        for lead, gains in ((0.45, [0.3, 0.2]), (0.6, [0.3, 0.2]), (0.6, [0.4, 0.2]), (0.45, [0.3, 0.25])):
            pcfg = OmniConfig(residual_hold="foh", dhat_lead=lead, dhat_gains=gains)
            for alpha in (0.15, 0.2, 0.3):
                rows.append({"family": "causal_prediction", "hold": "foh", "scenario": sc, "alpha": alpha, "dhat_lead": lead,
                             "dhat_gains": gains, **_score(pcfg, predicted_rollout(pcfg, cond, alpha), e0, tv0)})
        for r in rows[-24:]:
            what = f"tau {r['tau']:.2f}" if "tau" in r else f"lead {r['dhat_lead']:.2f} gains {r['dhat_gains']}"
            print(f"{r['family']:17s} {sc:10s} alpha {r['alpha']:.2f} {what}: ISE {100 * r['ise_change']:+6.1f} %, "
                  f"worst {r['worst_ratio']:.2f}, chattering {100 * r['tv_change']:+5.1f} %")
    return rows


SOFTEN = [(0.0, 0.15), (0.3, 0.15), (0.5, 0.15), (0.5, 0.2), (0.7, 0.15), (0.7, 0.2), (1.0, 0.15)]  # (b, Phi2)


def prior_rows(seeds) -> list[dict]:
    rows, rng = [], np.random.default_rng(0)
    idx = rng.integers(0, len(seeds), (20_000, 20))
    base_cfg = OmniConfig(residual_hold="foh")
    zero = lambda obs: np.zeros((len(obs), 3))  # noqa: E731  the priors alone
    for sc in SCENARIOS:
        cond = eval_conditions(base_cfg, sc, seeds)
        base = rollout(base_cfg, cond, "smc")
        e0, tv0 = M.ise(base["r"] - base["v"], base_cfg.dt), M.chattering(base["u"])
        grid = [(k, b, p, kp) for k in (0.15, 0.2, 0.25) for b, p in SOFTEN for kp in (0.0, 0.3, 0.5, 0.7, 1.0)]
        for k, soften, phi2, kp in grid:
            cfg = OmniConfig(residual_hold="foh", dhat_lead=0.6, dhat_gains=[0.3, 0.2], residual_prior=k,
                             residual_soften=soften, residual_soft_boundary=phi2, residual_kp=kp)
            tr = rollout(cfg, cond, "smc", policy=zero)
            e, tv = M.ise(tr["r"] - tr["v"], cfg.dt), M.chattering(tr["u"])
            sub_tv = tv[idx].mean(1) / tv0[idx].mean(1) - 1
            sub_ise = 1 - e[idx].mean(1) / e0[idx].mean(1)
            r = {"family": "priors", "scenario": sc, "residual_prior": k, "residual_soften": soften,
                 "residual_soft_boundary": phi2, "residual_kp": kp, **_score(cfg, tr, e0, tv0.mean()),
                 "p_tv_above_smc": float((sub_tv > 0).mean()), "p_ise_under_30pct": float((sub_ise < 0.3).mean())}
            rows.append(r)
            print(f"priors {sc:10s} k {k:.2f} soften {soften:.1f} Phi2 {phi2:.2f} kp {kp:.1f}: ISE {100 * r['ise_change']:+6.1f} %, "
                  f"worst {r['worst_ratio']:.3f}, chattering {100 * r['tv_change']:+5.1f} %, "
                  f"P(TV > SMC) {r['p_tv_above_smc']:.3f}, P(ISE red. < 30 %) {r['p_ise_under_30pct']:.3f}")
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="benchmarks/results/omni_oracle_residual.json")
    ap.add_argument("--seed", type=int, default=500_000)
    ap.add_argument("--conditions", type=int, default=20)
    ap.add_argument("--prior-conditions", type=int, default=100)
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
    lead = lead_rows(seeds)
    prior_seeds = list(range(args.seed, args.seed + args.prior_conditions))
    priors = prior_rows(prior_seeds)
    path = write_result(args.out, {"seeds": [seeds[0], seeds[-1]], "rows": rows, "lead_rows": lead,
                                   "prior_seeds": [prior_seeds[0], prior_seeds[-1]], "prior_rows": priors,
                                   "wall_s": time.perf_counter() - t0})
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
