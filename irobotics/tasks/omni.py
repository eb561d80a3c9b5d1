"""Omni-directional robot task (Yu and Chen, iRobotics 2(3), 2019): PDC by LMIs, fuzzy SMC, SAC residual.

``train``: the PDC design (bisection for alpha_max), then SB3 SAC twice with the same budget: the residual
on top of the fuzzy SMC (env.base = smc) and the RL policy alone (env.base = none); both actors go into one
checkpoint (kind ``omni_residual``), then ``evaluate`` runs on it.

``evaluate``: the held-out conditions ``S + i``, i < ``eval.episodes`` (20 by default; ``eval.seed``, or
``eval.seed_base`` when it is unset, is S), in both scenarios, for pdc, smc, smc_residual and rl_only
(the last two need the checkpoint; experiment ``omni_analytic`` takes none and scores pdc and smc only). Writes ``metrics.json``
(``ise.SCENARIO.CONTROLLER``, ``chattering.SCENARIO.CONTROLLER`` = means over the held-out conditions,
``alpha_max``; plus energy/settling/nominal figures under the same naming), ``report.md`` and the
figures of the paper's Figs. 5-13 on the nominal robot.
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, replace
from pathlib import Path

import numpy as np

from irobotics.config import RunConfig
from irobotics.envs.omni import metrics as M
from irobotics.envs.omni.config import OmniConfig
from irobotics.envs.omni.scenarios import SCENARIOS, eval_conditions
from irobotics.envs.omni.sim import obs_dim, pdc_design, rollout
from irobotics.errors import CheckpointError, ConfigError
from irobotics.evaluation import checkpoint_path, score_targets, targets_met
from irobotics.report import figure, markdown_table, save_figure, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)

CONTROLLERS = ("pdc", "smc", "smc_residual", "rl_only")
# env fields that define a policy's observation and the prior added to its action (checked against the checkpoint)
INTERFACE_FIELDS = ("dhat_lead", "dhat_gains", "residual_prior", "residual_soften", "residual_soft_boundary", "residual_kp",
                    "obs_disturbance")
KIND = "omni_residual"


def _save(fig, directory, name: str, caption: str, figs: list) -> None:
    """Save a report figure as ``directory/name`` and list it with its caption."""
    save_figure(fig, directory / name)
    figs.append((name, caption))


def _check(cfg: RunConfig, need_agent: bool) -> None:
    from irobotics.agents.residual.config import SACResidualConfig

    if not isinstance(cfg.env, OmniConfig):
        raise ConfigError("env: the omni task needs env=omni")
    if need_agent and not isinstance(cfg.agent, SACResidualConfig):
        raise ConfigError(f"agent: the omni task trains sac_residual, got {type(cfg.agent).__name__}")


# -- train ---------------------------------------------------------------------------------------
def train(cfg: RunConfig, run: Run) -> dict:
    from irobotics.agents.common.device import resolve_device
    from irobotics.agents.residual.train import train_sac
    from irobotics.checkpoint import save_checkpoint

    _check(cfg, need_agent=True)
    if cfg.resume:
        run.require_resumable()
    design = pdc_design(cfg.env)
    log.info("PDC: alpha_max = %.4f", design.alpha_max)
    t0 = time.perf_counter()
    policies, summaries = {}, {}
    members = _members(cfg)
    modes = members + ([("rl_only", "none", cfg.seed + 1, cfg.env, cfg.agent)] if cfg.agent.train_rl_only else [])
    for mode, base, seed, env, agent in modes:
        pol, summ = train_sac(env, agent, seed, base=base, progress=cfg.progress, log=run.scalar,
                              state_dir=run.state_dir / mode, device=str(resolve_device(cfg.device)),
                              log_every=cfg.logger.log_every, tb_dir=run.tb_dir(f"sac_{mode}"))
        if summ["resumed_at"]:
            log.info("%s: resumed from %s at %s steps", mode, run.state_dir / mode, summ["resumed_at"])
        policies[mode], summaries[mode] = pol, _compact(summ, agent.num_envs)
        log.info("trained %s: %d steps in %.1f min", mode, summ["timesteps"], summ["wall_s"] / 60)
    training = {"wall_s_total": time.perf_counter() - t0, **summaries}
    if len(members) > 1:  # one residual policy averaging its members' actions
        from irobotics.agents.residual.policy import ResidualPolicy

        first, *rest = (policies.pop(m[0]) for m in members)
        policies = {"residual": ResidualPolicy(first.actor, members=[p.actor for p in rest]), **policies}
    tensors = {}
    for mode, pol in policies.items():
        tensors.update(pol.state_dict(mode))
    config = {"experiment": cfg.experiment, "seed": cfg.seed, "env": asdict(cfg.env), "agent": asdict(cfg.agent)}
    save_checkpoint(run.checkpoint_dir, tensors, config, kind=KIND, experiment=cfg.experiment,
                    step=sum(s["timesteps"] for s in summaries.values()), metrics={"alpha_max": design.alpha_max},
                    extra_meta={"training": training})
    return evaluate(cfg, run, checkpoint=run.checkpoint_dir)


def _members(cfg: RunConfig) -> list[tuple]:
    """The residual's SAC runs (mode, base, seed, env, agent): one, or one per ensemble member (same seed, member k with
    env.reward_relative = agent.ensemble_reward_relative[k] and agent.ensemble_timesteps[k] transitions)."""
    a = cfg.agent
    if not a.ensemble_reward_relative:
        return [("residual", "smc", cfg.seed, cfg.env, a)]
    return [(f"residual_{k}" if k else "residual", "smc", cfg.seed, replace(cfg.env, reward_relative=rel),
             replace(a, total_timesteps=steps))
            for k, (rel, steps) in enumerate(zip(a.ensemble_reward_relative, a.ensemble_timesteps))]


def _compact(summ: dict, num_envs: int) -> dict:
    r = np.asarray(summ.pop("episode_returns"), dtype=float)
    n = len(r) // num_envs
    summ["batch_mean_returns"] = r[: n * num_envs].reshape(n, num_envs).mean(1).round(4).tolist() if n else []
    return summ


# -- evaluate ------------------------------------------------------------------------------------
def _load(cfg: RunConfig, checkpoint) -> tuple[object | None, str, dict | None]:
    from irobotics.agents.loading import load_checkpoint
    from irobotics.checkpoint import read_meta

    path = checkpoint_path(cfg, checkpoint)
    if path is None:
        return None, "none: analytic controllers only", None
    pol = load_checkpoint(path)
    # what the policies observe and what the env adds to their action must be what they were trained with
    trained_env, default = pol.config.get("env") or {}, OmniConfig()
    differ = [f"env.{k}={trained_env.get(k, getattr(default, k))!r} in training, {getattr(cfg.env, k)!r} here"
              for k in INTERFACE_FIELDS if trained_env.get(k, getattr(default, k)) != getattr(cfg.env, k)]
    if differ:
        dims = obs_dim(float(trained_env.get("dhat_lead", 0.0))), obs_dim(cfg.env.dhat_lead)
        raise CheckpointError(f"{path}: its policies do not fit this env ({'; '.join(differ)}; observation {dims[0]} vs "
                              f"{dims[1]} values): evaluate it with the env settings it was trained with")
    return pol, str(path), read_meta(path).get("training")


def _controllers(policy, env: OmniConfig) -> dict:
    out = {"pdc": ("pdc", None), "smc": ("smc", None)}
    if env.has_prior:  # the residual's analytic priors alone (the policy's correction left out)
        out["smc_prior"] = ("smc", lambda obs: np.zeros((len(obs), 3)))
    if policy is not None:
        out["smc_residual"] = ("smc", policy.act)
        if policy.rl_only is not None:
            out["rl_only"] = ("none", policy.rl_only.act)
    return out


def evaluate(cfg: RunConfig, run: Run, checkpoint=None) -> dict:
    _check(cfg, need_agent=False)
    env = cfg.env
    design = pdc_design(env)
    policy, source, training = _load(cfg, checkpoint)
    ctrls = _controllers(policy, env)
    seeds = cfg.eval.episode_seeds()
    per: dict = {}
    hardest: dict = {}  # per scenario: the ISE curves of every controller on the hardest held-out condition
    metrics: dict = {"experiment": cfg.experiment, "checkpoint": source, "conditions": len(seeds),
                     "eval_seeds": [seeds[0], seeds[-1]], "alpha_max": design.alpha_max, "alpha_design": design.alpha}
    for sc in SCENARIOS:
        cond = eval_conditions(env, sc, seeds)
        curves = {}
        for name, (base, pol) in ctrls.items():
            tr = rollout(env, cond, base, policy=pol)
            m = M.summarize(tr, env.dt)
            curves[name] = (tr["t"], M.ise_curve(tr["r"] - tr["v"], env.dt))
            per[(sc, name)] = m
            metrics[f"ise.{sc}.{name}"] = float(m["ise"].mean())
            metrics[f"chattering.{sc}.{name}"] = float(m["chattering"].mean())
        hardest[sc] = _hardest(sc, per, ctrls, curves)
        for name in ctrls:
            m = per[(sc, name)]
            metrics[f"energy.{sc}.{name}"] = float(m["energy"].mean())
            st = m["settling_time"]
            metrics[f"settling_time.{sc}.{name}"] = float(np.nanmean(st)) if np.isfinite(st).any() else float("nan")
            metrics[f"settled_share.{sc}.{name}"] = float(np.isfinite(st).mean())
    for name in CONTROLLERS:  # keys always present: NaN when a controller could not run
        for sc in SCENARIOS:
            for k in ("ise", "chattering"):
                metrics.setdefault(f"{k}.{sc}.{name}", float("nan"))
    nominal = _nominal_runs(env, ctrls)
    for (sc, name), tr in nominal.items():
        metrics[f"ise_nominal.{sc}.{name}"] = float(M.ise(tr["r"] - tr["v"], env.dt).mean())
    ratios = _derived(metrics, per, ctrls)
    target_rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(target_rows)
    metrics["lmi"] = _lmi_summary(design)
    if training:
        metrics["training_wall_min"] = float(training.get("wall_s_total", float("nan"))) / 60
    run.write_metrics(metrics)
    figs = _figures(run.dir, env, nominal, per, ctrls, hardest, seeds)
    run.write_report(_report(cfg, metrics, per, ctrls, ratios, figs, source, training, target_rows))
    return metrics


def _derived(metrics: dict, per: dict, ctrls: dict) -> dict:
    """ISE reduction against the SMC and the worst per-condition ISE ratio (into ``metrics``); returns the
    residual's per-condition ratios."""
    ratios = {}
    for name in ("smc_prior", "smc_residual"):  # the residual's prior alone is scored the same way (no targets)
        if name not in ctrls:
            continue
        for sc in SCENARIOS:
            r = per[(sc, name)]["ise"] / per[(sc, "smc")]["ise"]
            red = 1 - metrics[f"ise.{sc}.{name}"] / metrics[f"ise.{sc}.smc"]
            metrics[f"ise_reduction.{sc}.{name}"] = float(red)
            metrics[f"worst_condition_ratio.{sc}.{name}"] = float(r.max())
            if name == "smc_residual":
                ratios[sc] = r
    if "smc_prior" in ctrls and "smc_residual" in ctrls:  # the learned part against the analytic priors alone
        for sc in SCENARIOS:
            r = per[(sc, "smc_residual")]["ise"] / per[(sc, "smc_prior")]["ise"]
            metrics[f"worst_condition_ratio_vs_prior.{sc}"] = float(r.max())
            metrics[f"ise_reduction_vs_prior.{sc}"] = float(1 - metrics[f"ise.{sc}.smc_residual"] / metrics[f"ise.{sc}.smc_prior"])
    return ratios


def _hardest(sc: str, per: dict, ctrls: dict, curves: dict) -> tuple[int, str, dict]:
    """The held-out condition on which the learned residual does worst against its reference (smc_prior if the
    experiment has priors, else smc; smc if there is no residual): (index, reference, the ISE curves there)."""
    ref = "smc_prior" if "smc_prior" in ctrls else "smc"
    num = "smc_residual" if "smc_residual" in ctrls else ref
    ratio = per[(sc, num)]["ise"] / per[(sc, ref)]["ise"] if num != ref else per[(sc, ref)]["ise"]
    i = int(np.argmax(ratio))
    return i, ref, {name: (t, c[:, i]) for name, (t, c) in curves.items()}


def _lmi_summary(design) -> dict:
    v = design.verify()
    return {"alpha_max": design.alpha_max, "alpha": design.alpha, "status": design.status, "mu": design.mu,
            "phi0": design.phi0, "s": design.s, "F": [f.round(6).tolist() for f in design.F],
            "G": [g.round(6).tolist() for g in design.G], "P": design.P.round(6).tolist(),
            "verify": {k: v[k] for k in ("ok", "lmi_max_eig", "P_min_eig", "Q_min_eig", "vertex_max_real")},
            "bisection": [[a, s] for a, s in design.history]}


def _nominal_runs(env: OmniConfig, ctrls: dict) -> dict:
    """The paper's setting (nominal robot, no disturbance): regulation, circle, figure eight."""
    out = {}
    for sc, seeds in (("regulation", [0]), ("tracking", [0, 1])):
        cond = eval_conditions(env, sc, seeds, nominal_only=True)
        for name, (base, pol) in ctrls.items():
            out[(sc, name)] = rollout(env, cond, base, policy=pol)
    return out


# -- figures -------------------------------------------------------------------------------------
LABEL = {"pdc": "T-S fuzzy PDC", "smc": "T-S fuzzy SMC", "smc_prior": "fuzzy SMC + residual prior only",
         "smc_residual": "fuzzy SMC + SAC residual", "rl_only": "SAC alone"}


def _figures(d: Path, env: OmniConfig, nominal: dict, per: dict, ctrls: dict, hardest: dict,
             seeds) -> list[tuple[str, str]]:

    figs = []

    def panels(fname, title, sc, key, robot, names, ylabels, ref=True):
        fig, axs = figure(3, 1, figsize=(7, 6.5), dpi=110, sharex=True)
        for k, ax in enumerate(axs):
            for name in names:
                tr = nominal[(sc, name)]
                ax.plot(tr["t"], tr[key][:, robot, k], label=LABEL[name], lw=1.2)
            if ref:
                tr = nominal[(sc, names[0])]
                ax.plot(tr["t"], tr["r"][:, robot, k], "k--", lw=1, label="reference")
            ax.set_ylabel(ylabels[k])
            ax.grid(alpha=0.3)
        axs[0].legend(fontsize=7, loc="best")
        axs[0].set_title(title)
        axs[-1].set_xlabel("time (s)")
        _save(fig, d, fname, title, figs)

    names = list(ctrls)
    vel = ["x_dot (m/s)", "y_dot (m/s)", "phi_dot (rad/s)"]
    panels("fig05_regulation_velocity.png", "Path regulation: velocities (cf. Fig. 5)", "regulation", "v", 0, names, vel)
    panels("fig06_08_regulation_u.png", "Path regulation: u1, u2, u3 (cf. Figs. 6-8)", "regulation", "u", 0, names,
           ["u1", "u2", "u3"], ref=False)
    panels("fig09_11_tracking_velocity.png", "Path tracking, figure eight: velocities (cf. Figs. 9-11)", "tracking", "v", 1,
           names, vel)
    panels("tracking_u.png", "Path tracking, figure eight: u", "tracking", "u", 1, names, ["u1", "u2", "u3"], ref=False)
    fig, axs = figure(1, 2, figsize=(9, 4.3), dpi=110)
    for robot, ax, nm in ((0, axs[0], "circle"), (1, axs[1], "figure eight")):
        tr = nominal[("tracking", names[0])]
        ax.plot(tr["p_ref"][:, robot, 0], tr["p_ref"][:, robot, 1], "k--", lw=1, label="reference")
        for name in names:
            tr = nominal[("tracking", name)]
            ax.plot(tr["p"][:, robot, 0], tr["p"][:, robot, 1], lw=1.2, label=LABEL[name])
        ax.set_aspect("equal")
        ax.set_title(f"{nm} (cf. Fig. 12)")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=7)
    _save(fig, d, "fig12_path.png", "Path tracking: x-y paths (cf. Fig. 12)", figs)
    fig, axs = figure(1, 2, figsize=(9, 3.6), dpi=110)
    for ax, sc, robot in ((axs[0], "regulation", 0), (axs[1], "tracking", 1)):
        for name in names:
            tr = nominal[(sc, name)]
            ax.plot(tr["t"], M.ise_curve(tr["r"] - tr["v"], env.dt)[:, robot], label=LABEL[name])
        ax.set_yscale("log")
        ax.set_title(f"ISE (31), {sc}{' (figure eight)' if sc == 'tracking' else ''} (cf. Fig. 13)")
        ax.set_xlabel("time (s)")
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=7)
    _save(fig, d, "fig13_ise.png", "Integral square error (cf. Fig. 13)", figs)
    fig, axs = figure(1, 2, figsize=(10, 3.6), dpi=110)
    for ax, sc in zip(axs, SCENARIOS):
        n = len(per[(sc, "smc")]["ise"])
        w = 0.8 / len(names)
        for j, name in enumerate(names):
            ax.bar(np.arange(n) + j * w, per[(sc, name)]["ise"], w, label=LABEL[name])
        ax.set_yscale("log")
        ax.set_title(f"held-out conditions: ISE, {sc}")
        ax.set_xlabel("condition")
    axs[0].legend(fontsize=7)
    _save(fig, d, "heldout_ise.png", "ISE per held-out condition", figs)
    fig, axs = figure(1, 2, figsize=(10, 3.6), dpi=110)
    for ax, sc in zip(axs, SCENARIOS):
        i, ref, curves = hardest[sc]
        for name, (t, c) in curves.items():
            ax.plot(t, c, label=LABEL[name], lw=1.2)
        ax.set_yscale("log")
        ax.set_title(f"hardest held-out {sc} condition (seed {seeds[i]}, vs {ref})", fontsize=9)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("ISE (31) so far")
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=7)
    _save(fig, d, "heldout_hardest_ise.png", "ISE traces of the hardest held-out condition (the residual's largest ratio)", figs)
    return figs


def _report(cfg, metrics, per, ctrls, ratios, figs, source, training, target_rows) -> str:
    env = cfg.env
    L = [f"# {cfg.experiment}: omni-directional robot, T-S fuzzy PDC / fuzzy SMC / SAC residual", "",
         f"Checkpoint: `{source}`. {metrics['conditions']} held-out conditions per scenario, seeds "
         f"{metrics['eval_seeds'][0]}..{metrics['eval_seeds'][1]} (`eval.seed` / `eval.seed_base`), never used in training. "
         f"Each: plant mismatch (m, I_v +-{env.mismatch_m:.0%}, c x {env.mismatch_c[0]}-{env.mismatch_c[1]}, r +-{env.mismatch_r:.0%}) "
         f"and disturbance (step, sine, Coulomb friction); 10 s at dt = {env.dt} s, |u| <= {env.u_max}.", "",
         f"PDC: decay-rate LMIs (7)-(8), largest feasible alpha = **{metrics['alpha_max']:.4f}** "
         f"(input constraint mu = {env.lmi_mu}, phi0 = {env.lmi_phi0}); gains designed at alpha = {metrics['alpha_design']:.4f}; "
         f"numerical check: {'passed' if metrics['lmi']['verify']['ok'] else 'FAILED'}. "
         f"SMC: K = {env.smc_K}, eta = {env.smc_eta}, boundary layer Phi = {env.smc_boundary}.", ""]
    rows = []
    for sc in SCENARIOS:
        for name in ctrls:
            m = per[(sc, name)]
            rows.append([sc, name, float(m["ise"].mean()), float(m["ise"].max()), metrics[f"ise_nominal.{sc}.{name}"],
                         float(m["chattering"].mean()), float(m["energy"].mean()), metrics[f"settling_time.{sc}.{name}"],
                         metrics[f"settled_share.{sc}.{name}"]])
    L += ["## Held-out comparison (means over the conditions)", "",
          markdown_table(["scenario", "controller", "ISE (31)", "worst ISE", "ISE nominal robot", "chattering (TV of u)",
                          "energy int u'u", "settling time (s)", "settled share"], rows), ""]
    if ratios:
        names = [n for n in ("smc_prior", "smc_residual") if n in ctrls]
        L += ["## Residual vs fuzzy SMC", "", markdown_table(
            ["scenario", "controller", "mean ISE reduction", "worst condition (controller / smc)", "chattering controller / smc"],
            [[sc, n, metrics[f"ise_reduction.{sc}.{n}"], metrics[f"worst_condition_ratio.{sc}.{n}"],
              metrics[f"chattering.{sc}.{n}"] / metrics[f"chattering.{sc}.smc"]] for sc in SCENARIOS for n in names]), ""]
        if "smc_prior" in ctrls:
            e = cfg.env
            L += [f"smc_prior: the residual's analytic priors alone (-{e.residual_prior} x the disturbance predicted "
                  f"{e.dhat_lead} s ahead, env.residual_prior; the SMC's switching term softened with weight "
                  f"{e.residual_soften} towards a boundary layer of {e.residual_soft_boundary}, env.residual_soften; velocity-error "
                  f"feedback -{e.residual_kp} (y - r), env.residual_kp); "
                  "smc_residual adds SAC's learned correction. The targets are the learned residual's (smc_residual).", ""]
    L += ["## Targets", "", targets_table(target_rows), ""]
    if training:
        L += [f"Training wall time: {training.get('wall_s_total', float('nan')) / 60:.1f} min "
              f"({', '.join(str(k) + ': ' + str(v.get('timesteps')) + ' steps' for k, v in training.items() if isinstance(v, dict))}).", ""]
    L += ["## Figures (nominal robot, no disturbance: the paper's setting)", ""]
    L += [f"![{t}]({f})\n" for f, t in figs]
    L += ["The paper's figures are not in the text; its claims are qualitative: the fuzzy SMC responds faster, with less "
          "control energy in regulation, and tracks with a smaller ISE than the PDC (Figs. 5-13).", ""]
    return "\n".join(L)
