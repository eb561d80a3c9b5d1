"""HIWIN RA605 task (Tsai et al., iRobotics 2(3), 2019): evaluate the analytic controllers in MuJoCo.

The paper's controllers are analytic (PI kinematic impedance control, eqs. 23-31; compliance teaching, Section
VI): for those experiments ``train`` runs ``evaluate``, which takes no checkpoint (``eval.checkpoint_kind: null``:
giving one is an error). The residual experiments (``arm_residual_force`` / ``arm_residual_surface``, agent
``sac_residual``, ``eval.checkpoint_kind: arm_residual``) train an SB3 SAC residual on the batched env under the
mismatch protocol and evaluate it against the paper's controller and ``analytic_best`` on held-out conditions
(:func:`evaluate_residual`). One deterministic episode per scenario (``cfg.eval.episodes`` is accepted but the
physics has no randomness). Each run writes ``metrics.json``, ``report.md`` and PNG figures next to the
paper's numbers (its figures are not in the text; Figs. 6, 7, 9 and 10-11 are described, and
Section VII-A / VIII-A give the numbers quoted here).
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, fields, replace

import numpy as np

from irobotics.config import RunConfig
from irobotics.envs.arm.config import ArmForceConfig, ArmSurfaceConfig, ArmTeachingConfig
from irobotics.errors import ConfigError
from irobotics.evaluation import NO_CHECKPOINT, checkpoint_path, score_targets, targets_met
from irobotics.report import figure, line_plot, markdown_table, save_figure, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)
RESIDUAL_KIND = "arm_residual"
CONTROLLERS = ("paper", "analytic_best", "residual")
# env fields that define the residual's observation and what its action adds to (checked against the checkpoint)
INTERFACE_FIELDS = ("base", "observe_controller", "action_scale", "decimation", "fl_kp", "fl_ki", "fl_kd", "fl_adapt",
                    "fl_forget", "fl_tare", "fl_tangential", "fl_deriv_tau", "fl_plane", "fl_plane_forget", "fl_plane_window",
                    "fl_goal_hold", "fl_integrate_press", "fl_deficit_ff",
                    "tare_time", "target_force", "residual_on",
                    "residual_force_N", "residual_force_xy_N", "residual_tau", "residual_gate_K")


def _is_residual(cfg: RunConfig) -> bool:
    return cfg.eval.checkpoint_kind == RESIDUAL_KIND


def train(cfg: RunConfig, run: Run) -> dict:
    if _is_residual(cfg):
        return train_residual(cfg, run)
    return evaluate(cfg, run)


def evaluate(cfg: RunConfig, run: Run, checkpoint=None) -> dict:
    if _is_residual(cfg):
        return evaluate_residual(cfg, run, checkpoint)
    checkpoint_path(cfg, checkpoint)  # analytic: refuses a checkpoint
    env = cfg.env
    if isinstance(env, ArmForceConfig):
        metrics, report = _force(cfg, run)
    elif isinstance(env, ArmSurfaceConfig):
        metrics, report = _surface(cfg, run)
    elif isinstance(env, ArmTeachingConfig):
        metrics, report = _teaching(cfg, run)
    else:
        raise ConfigError(f"env: the arm task needs env=arm_force, arm_surface or arm_teaching, got {type(env).__name__}")
    metrics = {"experiment": cfg.experiment, "checkpoint": NO_CHECKPOINT, **metrics}
    run.write_metrics(metrics)
    run.write_report(report)
    return metrics


def _episode(env_cls, config):
    env = env_cls(config, record=True)
    env.reset(seed=0)
    zero = np.zeros(env.action_space.shape, np.float32)
    while not env.step(zero)[3]:
        pass
    return env, {k: np.asarray(v) for k, v in env.trace.items()}


def ik_check(n: int = 20000, seed: int = 0) -> dict:
    """Fig. 6 counterpart: random in-limit configurations away from singularities -> fk -> ik -> fk."""
    from irobotics.robots import ra605

    rng = np.random.default_rng(seed)
    P = ra605.DEFAULT
    q = rng.uniform(P.lower, P.upper, (n, 6))
    q = q[np.abs(np.sin(q[:, 4])) > 0.05]
    T = ra605.fk(q)
    qb, valid = ra605.ik(T)
    Tb = ra605.fk(qb, check_limits=False)
    err = np.linalg.norm(Tb[..., :3, 3] - T[:, None, :3, 3], axis=-1)[valid] * 1e3
    return {"poses": int(len(q)), "valid_branches": int(valid.sum()), "mean_mm": float(err.mean()), "max_mm": float(err.max())}


def _force(cfg: RunConfig, run: Run):
    from irobotics.envs.arm.envs import ArmForceRegulationEnv

    c = cfg.env
    env, tr = _episode(ArmForceRegulationEnv, c)
    t, f, ft = tr["t"], tr["load_cell"], tr["ft_z"]
    ss = t > t[-1] - c.steady_window
    steady = float(f[ss].mean())
    m = {
        "steady_state_force_N": steady,
        "force_error_pct": 100.0 * (steady - c.target_force) / c.target_force,
        "max_force_N": float(f.max()),
        "overshoot_ratio": float(f.max() / c.target_force),
        "steady_state_std_N": float(f[ss].std()),
        "steady_state_ft_force_N": float(ft[ss].mean()),
        "target_force_N": c.target_force,
        "impedance_error_final_mm": float(np.linalg.norm(tr["xi"][-1]) * 1e3),
        "ik_check": ik_check(),
        "paper": dict(cfg.eval.paper),
    }
    m["force_abs_error_pct"] = abs(m["force_error_pct"])
    target_rows = score_targets(m, cfg.eval.targets)
    m["targets"] = targets_met(target_rows)
    paper = cfg.eval.paper
    line_plot(run.dir / "force.png", t, {"load cell": f, "F/T sensor": ft}, title="Force regulation (cf. paper Fig. 9(b))",
              xlabel="time (s)", ylabel="force (N)", hlines={f"target {c.target_force} N": c.target_force,
                                                            f"paper mean {paper['force_measured_N']} N": paper["force_measured_N"]})
    line_plot(run.dir / "z.png", t, {"x_r (reference)": tr["x_r"][:, 2], "x (TCP)": tr["x"][:, 2], "x_d (impedance output)": tr["x_d"][:, 2]},
              title="TCP height", xlabel="time (s)", ylabel="z (m)")
    rows = [["steady-state force (N)", steady, paper["force_measured_N"], c.target_force],
            ["error vs target (%)", m["force_error_pct"], paper["force_error_pct"], 0.0],
            ["max force (N)", m["max_force_N"], float("nan"), 1.5 * c.target_force],
            ["IK round trip mean (mm)", f"{m['ik_check']['mean_mm']:.3g}", f"{paper['ik_mean_error_mm']:.2g}", "<= 1e-9"],
            ["IK round trip max (mm)", f"{m['ik_check']['max_mm']:.3g}", "n/a", "<= 1e-6"]]
    report = [f"# {cfg.experiment}: RA605 force regulation on a load cell", "",
              f"PI kinematic impedance control (eqs. 23-29; m_d={c.m_d}, b_d={c.b_d}, k_d={c.k_d}, K_P={c.K_p}, K_I={c.K_i}), "
              f"analytic IK in the loop, joint PID with prefilter (eqs. 30-31), {1 / c.dt:.0f} Hz, MuJoCo. Load cell: "
              f"spring {c.cell_stiffness} N/m, damping {c.cell_damping} N s/m. Steady state: mean of the last {c.steady_window} s.", "",
              markdown_table(["quantity", "measured", "paper (experiment)", "target"], rows), "",
              "## Targets", "", targets_table(target_rows), "",
              "![force](force.png)", "", "![z](z.png)", "",
              "The paper's Fig. 9(b) is not in the text; its caption and Section VIII-A give the 20.74 N average on a "
              "real scale (5.8 % above target). Here the environment is exactly known, so the steady state is set by the "
              "impedance relation x_r - x = F(D) f_e that the integral drives to hold.", ""]
    return m, "\n".join(report)


def _surface(cfg: RunConfig, run: Run):

    from irobotics.envs.arm.envs import ArmSurfaceTrackingEnv

    c = cfg.env
    env, tr = _episode(ArmSurfaceTrackingEnv, c)
    t, circ = tr["t"], tr["circling"] > 0.5
    exy = np.linalg.norm((tr["x"] - tr["x_r"])[:, :2], axis=1)
    xt = np.linalg.norm(tr["x_d"] - tr["x"], axis=1)
    xi = np.linalg.norm(tr["xi"], axis=1)
    f = tr["force"]
    m = {
        "position_rmse_mm": float(np.sqrt(np.mean(exy[circ] ** 2)) * 1e3),
        "position_max_mm": float(exy[circ].max() * 1e3),
        "force_rmse_N": float(np.sqrt(np.mean((f[circ] - c.target_force) ** 2))),
        "force_mean_N": float(f[circ].mean()),
        "position_error_eq29_rmse_mm": float(np.sqrt(np.mean(xt[circ] ** 2)) * 1e3),
        "impedance_error_rmse_mm": float(np.sqrt(np.mean(xi[circ] ** 2)) * 1e3),
        "target_force_N": c.target_force,
        "kept_contact": bool((f[circ] > 0).all()),
    }
    m["impedance_error_below_position_error"] = m["impedance_error_rmse_mm"] < m["position_error_eq29_rmse_mm"]
    fig, ax = figure(figsize=(4.5, 4.5), dpi=110)
    ax.plot(tr["x_r"][circ, 0], tr["x_r"][circ, 1], "--", label="reference x_r")
    ax.plot(tr["x"][circ, 0], tr["x"][circ, 1], label="TCP x")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Circular trajectory on the surface (cf. Fig. 7(a))")
    ax.legend(fontsize=8)
    save_figure(fig, run.dir / "circle.png")
    line_plot(run.dir / "errors.png", t[circ], {"|x_d - x| (eq. 29)": xt[circ] * 1e3, "|xi| impedance error": xi[circ] * 1e3,
                                                "|x - x_r| in the plane": exy[circ] * 1e3},
              title="Position and impedance errors (cf. Fig. 7(b))", xlabel="time (s)", ylabel="mm")
    line_plot(run.dir / "contact_force.png", t, {"surface force": f}, title="Contact force", xlabel="time (s)",
              ylabel="N", hlines={f"target {c.target_force} N": c.target_force})
    report = [f"# {cfg.experiment}: RA605 circular trajectory on a compliant surface", "",
              f"Circle of radius {c.radius} m, {c.period} s per lap, {c.laps} laps, on a surface of {c.surface_stiffness} N/m "
              f"(the paper prints 0.5 N/m, see docs/arm.md), pressing {c.target_force} N. Metrics over the circle phase.", "",
              markdown_table(["metric", "value"], [[k, v] for k, v in m.items() if not isinstance(v, dict)]), "",
              "![circle](circle.png)", "", "![errors](errors.png)", "", "![force](contact_force.png)", "",
              "Paper (Fig. 7(b), not in the text): 'the position errors were small ... and the impedance errors were smaller "
              "than the position errors' - here |xi| < |x_d - x| holds: "
              f"{'yes' if m['impedance_error_below_position_error'] else 'NO'} (eq. 29: xi = (I + K_P)^-1 x~ with the P term alone).", ""]
    return m, "\n".join(report)


def _teaching(cfg: RunConfig, run: Run):
    from irobotics.datasets import lerobot_io
    from irobotics.envs.arm.envs import ArmCompliantTeachingEnv
    from irobotics.envs.arm.replay import replay

    c = cfg.env
    env, tr = _episode(ArmCompliantTeachingEnv, c)
    t = tr["t"]
    moving = t < env._cum[-1] / c.hand_speed
    holding = tr["holding"] > 0.5
    F = np.linalg.norm(tr["hand"], axis=1)
    err = np.linalg.norm(tr["p"] - tr["target"], axis=1)
    rel = int(np.argmax(~holding))
    m = {
        "push_force_mean_N": float(F[moving].mean()),
        "push_force_max_N": float(F.max()),
        "path_rmse_mm": float(np.sqrt(np.mean(err[moving] ** 2)) * 1e3),
        "drift_after_release_mm": float(np.linalg.norm(tr["p"][-1] - tr["p"][rel]) * 1e3),
        "release_window_s": float(t[-1] - t[rel]),
        "path_length_m": c.path_length,
    }
    root = run.dir / "lerobot_teaching"
    frames = lerobot_io.frames_from_trace(env.trace, c.dt, c.record_fps)
    lerobot_io.record_demonstrations([frames], root, c.record_fps)
    ep = lerobot_io.load_demonstrations(root)[0]
    rep = replay(ep["action"], c.record_fps, q0=ep["observation.state"][0], dt=c.dt, wn=c.wn, zeta=c.zeta)
    m["dataset_frames"] = int(len(ep["action"]))
    m["dataset_root"] = str(root)
    m["replay_rmse_mm"] = float(np.sqrt(np.mean(np.sum((rep["tcp"] - ep["observation.tcp"]) ** 2, axis=1))) * 1e3)
    m["replay_final_error_mm"] = float(np.linalg.norm(rep["final_tcp"] - ep["observation.tcp"][-1]) * 1e3)
    p0 = env.p0
    line_plot(run.dir / "teaching_path.png", t, {f"TCP {a} - start": (tr["p"][:, i] - p0[i]) * 1e3 for i, a in enumerate("xyz")} |
              {f"hand {a}": (tr["target"][:, i] - p0[i]) * 1e3 for i, a in enumerate("xyz")},
              title="Taught path (cf. Fig. 8): TCP follows the hand", xlabel="time (s)", ylabel="mm")
    line_plot(run.dir / "hand_force.png", t, {"|hand force|": F}, title="Hand push force (cf. Figs. 10-11: 'one finger')",
              xlabel="time (s)", ylabel="N")
    report = [f"# {cfg.experiment}: RA605 force-compliance teaching", "",
              "Torque mode: gravity + friction compensation + inward dynamics (eqs. 37-40) of the F/T reading, "
              f"hand gain {c.hand_gain}. A simulated hand (spring {c.hand_stiffness} N/m) pulls the probe along a "
              f"{c.path_length:.2f} m path at {c.hand_speed} m/s, holds {c.hold_time} s, then lets go for {c.release_time} s.", "",
              markdown_table(["metric", "value"], [[k, v] for k, v in m.items() if k != "dataset_root"]), "",
              "![path](teaching_path.png)", "", "![force](hand_force.png)", "",
              f"The demonstration is a LeRobotDataset (lerobot 0.4.4, local root `{root.name}/` in this run folder, "
              "features observation.state/velocity/tcp/wrench and action = next joint target), replayed by the joint PID.", "",
              "Paper: Figs. 10-11 show the real arm moved 'by one finger' / 'by hand with very light force'; no numbers.", ""]
    return m, "\n".join(report)


# -- learned residual under the mismatch protocol ----------------------------------------------------
def _check_residual(cfg: RunConfig, need_agent: bool) -> None:
    from irobotics.agents.residual.config import SACResidualConfig

    if not isinstance(cfg.env, (ArmForceConfig, ArmSurfaceConfig)):
        raise ConfigError(f"env: the arm residual needs env=arm_force or arm_surface, got {type(cfg.env).__name__}")
    if need_agent and not isinstance(cfg.agent, SACResidualConfig):
        raise ConfigError(f"agent: the arm residual trains sac_residual, got {type(cfg.agent).__name__}")
    if cfg.env.base != "analytic_best" or not cfg.env.observe_controller:
        raise ConfigError("env.base / env.observe_controller: the arm residual rides on analytic_best and observes it "
                          f"(got base={cfg.env.base!r}, observe_controller={cfg.env.observe_controller})")


def training_env(env):
    """The env config a residual trains in: mismatch on; the deployment guards off, the sign shield
    (``env.residual_shield_N``) and the gate's estimate window (``env.residual_gate_window``: the gate reads the
    loop's per-tick estimate); the stiffness gate, its open time and its hold stay on. With ``env.fl_deficit_ff`` the
    guards stay on too: analytic_best's deficit feed-forward goes through them, so they are part of the base the
    residual is trained on."""
    if env.fl_deficit_ff:
        return replace(env, mismatch=True)
    return replace(env, mismatch=True, residual_shield_N=[], residual_gate_window=1)


def train_residual(cfg: RunConfig, run: Run) -> dict:
    """SB3 SAC residual on ``agent.num_envs`` batched arms under random training conditions (run seed < 1e6), in
    :func:`training_env`; the checkpoint's config keeps the deployment guards, as the evaluation applies them."""
    from irobotics.agents.common.device import resolve_device
    from irobotics.agents.residual.arm import train_sac_arm
    from irobotics.checkpoint import save_checkpoint
    from irobotics.envs.arm.batch import ArmBatch

    _check_residual(cfg, need_agent=True)
    if cfg.resume:
        run.require_resumable()
    env = training_env(cfg.env)
    t0 = time.perf_counter()
    pol, summ = train_sac_arm(env, cfg.agent, cfg.seed, progress=cfg.progress, log=run.scalar, state_dir=run.state_dir / "residual",
                              log_every=cfg.logger.log_every, tb_dir=run.tb_dir("sac_residual"), device=str(resolve_device(cfg.device)))
    r = np.asarray(summ.pop("episode_returns"), float)
    n = len(r) // cfg.agent.num_envs
    summ["batch_mean_returns"] = r[: n * cfg.agent.num_envs].reshape(n, cfg.agent.num_envs).mean(1).round(4).tolist() if n else []
    training = {"wall_s_total": time.perf_counter() - t0, "residual": summ}
    log.info("trained the arm residual: %d steps in %.1f min", summ["timesteps"], summ["wall_s"] / 60)
    config = {"experiment": cfg.experiment, "seed": cfg.seed, "env": asdict(cfg.env), "agent": asdict(cfg.agent),
              "obs_dim": ArmBatch.obs_dim_of(cfg.env)}
    save_checkpoint(run.checkpoint_dir, pol.state_dict("residual"), config, kind=RESIDUAL_KIND, experiment=cfg.experiment,
                    step=summ["timesteps"], metrics={}, extra_meta={"training": training})
    return evaluate_residual(cfg, run, checkpoint=run.checkpoint_dir)


def _load_residual(cfg: RunConfig, checkpoint):
    from irobotics.agents.loading import load_checkpoint
    from irobotics.checkpoint import read_meta
    from irobotics.errors import CheckpointError

    path = checkpoint_path(cfg, checkpoint)
    pol = load_checkpoint(path)
    if pol.kind != RESIDUAL_KIND:
        raise CheckpointError(f"{path}: a {pol.kind} checkpoint, this experiment evaluates {RESIDUAL_KIND}")
    trained = pol.config.get("env") or {}
    defaults = {f.name: f.default for f in fields(type(cfg.env))}  # a field newer than the checkpoint: its default
    differ = [f"env.{k}={trained.get(k, defaults.get(k))!r} in training, {getattr(cfg.env, k)!r} here" for k in INTERFACE_FIELDS
              if trained.get(k, defaults.get(k)) != getattr(cfg.env, k)]
    if trained.get("name") != cfg.env.name:
        differ.insert(0, f"env {trained.get('name')!r} in training, {cfg.env.name!r} here")
    if differ:
        raise CheckpointError(f"{path}: the residual does not fit this env ({'; '.join(differ)}): evaluate it with the "
                              "env settings it was trained with")
    return pol, str(path), read_meta(path).get("training")


def controller_runs(env_cfg, conditions, policy=None, record: bool = False) -> dict:
    """Per-condition metrics of the paper's controller, analytic_best and (with a policy) the residual."""
    from irobotics.envs.arm.rollout import rollout

    runs = {"paper": rollout(replace(env_cfg, base="paper"), conditions, record=record),
            "analytic_best": rollout(replace(env_cfg, base="analytic_best"), conditions, record=record)}
    if policy is not None:
        runs["residual"] = rollout(replace(env_cfg, base="analytic_best"), conditions, policy=policy.act, record=record)
    return runs


def evaluate_residual(cfg: RunConfig, run: Run, checkpoint=None) -> dict:
    """Held-out conditions ``eval.seed`` (or ``eval.seed_base``) + i, i < ``eval.episodes``, for the three controllers."""
    from irobotics.envs.arm import mismatch

    _check_residual(cfg, need_agent=False)
    policy, source, training = _load_residual(cfg, checkpoint)
    seeds = cfg.eval.episode_seeds()
    conds = mismatch.conditions_from_seeds(cfg.env, seeds)
    t0 = time.perf_counter()
    runs = controller_runs(cfg.env, conds, policy, record=True)
    log.info("held-out evaluation: %d conditions x %d controllers in %.0f s", len(conds), len(runs), time.perf_counter() - t0)
    surface = isinstance(cfg.env, ArmSurfaceConfig)
    m: dict = {"experiment": cfg.experiment, "checkpoint": source, "conditions": len(seeds), "eval_seeds": [seeds[0], seeds[-1]]}
    for name, r in runs.items():
        failed = r["ik_failed"]
        rmse = np.where(failed, np.inf, r["force_rmse_N"])
        m[f"force_rmse_N.{name}"] = float(rmse.mean())
        m[f"force_rmse_worst_N.{name}"] = float(rmse.max())
        m[f"peak_force_N.{name}"] = float(r["peak_force_N"].max())
        m[f"peak_force_mean_N.{name}"] = float(r["peak_force_N"].mean())
        m[f"ik_failures.{name}"] = int(failed.sum())
        if surface:
            m[f"position_rmse_mm.{name}"] = float(np.where(failed, np.inf, r["position_rmse_mm"]).mean())
    best = np.where(runs["analytic_best"]["ik_failed"], np.inf, runs["analytic_best"]["force_rmse_N"])
    for name in ("analytic_best", "residual"):
        m[f"force_rmse_reduction_vs_paper.{name}"] = 1.0 - m[f"force_rmse_N.{name}"] / m["force_rmse_N.paper"]
    m["force_rmse_reduction_vs_analytic_best.residual"] = 1.0 - m["force_rmse_N.residual"] / m["force_rmse_N.analytic_best"]
    ratio = np.where(runs["residual"]["ik_failed"], np.inf, runs["residual"]["force_rmse_N"]) / best
    m["worst_condition_ratio.residual"] = float(ratio.max())
    m["worst_condition_ratio.analytic_best_vs_paper"] = float((best / runs["paper"]["force_rmse_N"]).max())
    if training:
        m["training_wall_min"] = float(training.get("wall_s_total", float("nan"))) / 60
        m["training_timesteps"] = int((training.get("residual") or {}).get("timesteps", 0))
    rows = score_targets(m, cfg.eval.targets)
    m["targets"] = targets_met(rows)
    m["per_condition"] = {name: {k: np.asarray(r[k]).round(6).tolist() for k in ("force_rmse_N", "peak_force_N", "position_rmse_mm")
                                 if k in r} for name, r in runs.items()}
    m["condition_list"] = [c.as_dict() for c in conds]
    run.write_metrics(m)
    hardest = int(np.argmax(best))
    _residual_figures(run.dir, cfg, runs, conds, hardest, surface)
    run.write_report(_residual_report(cfg, m, runs, conds, hardest, rows, source, training, surface))
    return m


def _residual_figures(d, cfg, runs, conds, hardest: int, surface: bool) -> None:
    names = list(runs)
    keys = ["force_rmse_N", "peak_force_N"] + (["position_rmse_mm"] if surface else [])
    fig, axs = figure(len(keys), 1, figsize=(10, 2.8 * len(keys)), dpi=110, sharex=True)
    n = len(conds)
    w = 0.8 / len(names)
    for ax, k in zip(axs, keys):
        for j, name in enumerate(names):
            ax.bar(np.arange(n) + j * w, runs[name][k], w, label=name)
        ax.set_ylabel(k)
        ax.set_yscale("log" if k == "force_rmse_N" else "linear")
        ax.grid(alpha=0.3, axis="y")
    axs[0].legend(fontsize=8)
    axs[0].set_title("held-out conditions: per-condition figures")
    axs[-1].set_xlabel("held-out condition")
    save_figure(fig, d / "per_condition.png")
    t = runs["paper"]["t"]
    series = {name: runs[name]["force"][:, hardest] for name in names}
    c = conds[hardest]
    line_plot(d / "hardest_force.png", t, series, title=f"hardest held-out condition {hardest}: K_e {c.stiffness:.0f} N/m, "
              f"damping {c.damping:.0f} N s/m", xlabel="time (s)", ylabel="true contact force (N)",
              hlines={f"target {cfg.env.target_force} N": cfg.env.target_force})
    if surface:
        line_plot(d / "hardest_position.png", t, {name: runs[name]["xy_error_mm"][:, hardest] for name in names},
                  title=f"hardest held-out condition {hardest}: in-plane error", xlabel="time (s)", ylabel="mm")


def _residual_report(cfg, m, runs, conds, hardest, rows, source, training, surface) -> str:
    e = cfg.env
    scen = "surface tracking" if surface else "force regulation"
    L = [f"# {cfg.experiment}: RA605 {scen} under unknown contact: paper vs analytic_best vs learned residual", "",
         f"Checkpoint: `{source}`. {m['conditions']} held-out mismatch conditions, seeds {m['eval_seeds'][0]}..{m['eval_seeds'][1]} "
         f"(`eval.seed` / `eval.seed_base`), never used in training or in the gain search (dev seeds 500,000+). Each draws "
         f"stiffness {e.mm_stiffness[0]:.0f}-{e.mm_stiffness[1]:.0f} N/m (log-uniform), damping x{e.mm_damping[0]}-{e.mm_damping[1]}, "
         f"tilt <= {e.mm_tilt_deg} deg, offset +-{e.mm_offset_mm} mm, friction {e.mm_friction}, payload {e.mm_payload_kg} kg, "
         f"F/T bias +-{e.mm_ft_bias_N} N and noise {e.mm_ft_noise_N} N, joint friction x{e.mm_joint_friction}. "
         "The controllers are given the nominal values.", "",
         "* paper: the PI kinematic impedance controller (eqs. 23-31) with the nominal model.",
         f"* analytic_best: plus F/T tare in free air, RLS stiffness / surface estimate (adapt={e.fl_adapt}, forgetting "
         f"{e.fl_forget} s) and a PID force loop on the impedance set-point (k_p={e.fl_kp}, k_i={e.fl_ki} /s, k_d={e.fl_kd} s, "
         f"in-plane impedance factor {e.fl_tangential})"
         + (f", and the surface's tilt fed forward from an online plane fit (forgetting {e.fl_plane_forget} s, "
            f"{e.fl_plane_window}-tick samples)" if e.fl_plane else "")
         + (", the press's goal depth from the RLS estimates held at the end of the press" if e.fl_goal_hold else "")
         + (", the loop integrating from the end of the press" if not e.fl_integrate_press else "")
         + (", the press's steady-state force deficit under the RLS estimates fed forward on the impedance's force input "
            f"(gate {list(e.residual_gate_K)} N/m, shield {list(e.residual_shield_N)} N)" if e.fl_deficit_ff else "")
         + "; gains from the dev-seed grid of `studies/arm_analytic_grid.py`.",
         (f"* residual: analytic_best plus the SAC residual on the force the impedance filter sees (<= {e.residual_force_N:.2g} N "
          f"normal, {e.residual_force_xy_N:.2g} N in-plane, low-passed over {e.residual_tau:.2g} s)." if e.residual_on == "force_ref" else
          f"* residual: analytic_best plus the SAC residual on x_d (|offset| <= {e.action_scale * 1e3:.2g} mm per axis)."), ""]
    hdr = (["controller", "force RMSE (N)", "worst-condition RMSE (N)", "peak force (N)", "mean peak (N)"]
           + (["position RMSE (mm)"] if surface else []) + ["IK failures"])
    tab = [[n, m[f"force_rmse_N.{n}"], m[f"force_rmse_worst_N.{n}"], m[f"peak_force_N.{n}"], m[f"peak_force_mean_N.{n}"]]
           + ([m[f"position_rmse_mm.{n}"]] if surface else []) + [m[f"ik_failures.{n}"]] for n in runs]
    L += ["## Held-out comparison (means over the conditions)", "", markdown_table(hdr, tab), "",
          f"Residual vs analytic_best: force RMSE reduction {m['force_rmse_reduction_vs_analytic_best.residual']:.1%}, worst "
          f"condition ratio {m['worst_condition_ratio.residual']:.3f}; vs paper: {m['force_rmse_reduction_vs_paper.residual']:.1%} "
          f"(analytic_best vs paper: {m['force_rmse_reduction_vs_paper.analytic_best']:.1%}).", "",
          "## Targets", "", targets_table(rows), ""]
    if training:
        L += [f"Training: {training.get('wall_s_total', float('nan')) / 60:.1f} min, "
              f"{(training.get('residual') or {}).get('timesteps')} transitions.", ""]
    c = conds[hardest]
    L += ["## Figures", "", "![per condition](per_condition.png)", "",
          f"Hardest held-out condition (largest analytic_best force RMSE): {hardest}, stiffness {c.stiffness:.0f} N/m, damping "
          f"{c.damping:.0f} N s/m, offset {c.offset * 1e3:.2f} mm, payload {c.payload:.2f} kg, F/T noise {c.ft_noise:.2f} N.", "",
          "![hardest force](hardest_force.png)", ""]
    if surface:
        L += ["![hardest position](hardest_position.png)", ""]
    return "\n".join(L)
