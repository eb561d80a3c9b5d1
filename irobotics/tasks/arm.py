"""HIWIN RA605 task (Tsai et al., iRobotics 2(3), 2019): evaluate the analytic controllers in MuJoCo.

The controllers are analytic (PI kinematic impedance control, eqs. 23-31; compliance teaching, Section
VI), so there is nothing to train: ``train`` runs ``evaluate``, and ``evaluate`` takes no
checkpoints (``eval.checkpoint_kind: null``: giving one is an error). One deterministic episode per scenario (``cfg.eval.episodes`` is accepted but the
physics has no randomness). Each run writes ``metrics.json``, ``report.md`` and PNG figures next to the
paper's numbers (its figures are not in the text; Figs. 6, 7, 9 and 10-11 are described, and
Section VII-A / VIII-A give the numbers quoted here).
"""

from __future__ import annotations

import numpy as np

from irobotics.config import RunConfig
from irobotics.envs.arm.config import ArmForceConfig, ArmSurfaceConfig, ArmTeachingConfig
from irobotics.errors import ConfigError
from irobotics.evaluation import NO_CHECKPOINT, checkpoint_path, score_targets, targets_met
from irobotics.report import figure, line_plot, markdown_table, save_figure, targets_table
from irobotics.run import Run


def train(cfg: RunConfig, run: Run) -> dict:
    return evaluate(cfg, run)


def evaluate(cfg: RunConfig, run: Run, checkpoint=None) -> dict:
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
