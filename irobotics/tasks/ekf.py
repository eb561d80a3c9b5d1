"""Outdoor localization task (Cai, Kao, Lin, iRobotics 2(3), 2019): GPS + IMU + VO fusion, evaluated analytically.

``evaluate`` (``train`` is the same: nothing is learned) runs one of two experiments, chosen by the env:

* ``env=ekf_kitti`` (experiment ``ekf_kitti``): the KITTI drive of the gtsam wheel; ``eval.episodes`` Monte Carlo
  runs with the sensor degradation seeded by ``eval.seed`` (or ``eval.seed_base``) + i. Filters: ``gps_only``,
  ``paper_ekf`` (Table I, eqs. (2)-(14)), ``eskf`` (15 states + VO scale + GPS bias + compass offset, all runs batched) and
  ``isam2`` (the smoother, on the first ``env.isam2_runs`` runs). ``metrics.json``: ``rms_m.FILTER``,
  ``max_outage_error_m.FILTER``, ``nees_in_bounds.FILTER``, ``ape_rmse_m.FILTER``, ``rpe_per_100m.FILTER``, the
  ratios the targets read (``rms_ratio.eskf_over_gps_only``, ``rms_ratio.eskf_over_isam2`` on the iSAM2 runs) and
  the rejected measurements; ``trajectory_FILTER.txt`` and ``groundtruth.txt`` (TUM) of run ``eval.plot_episode``;
  ``report.md`` with the trajectory, error and NEES plots.
* ``env=ekf_route`` (experiment ``ekf_paper_route``): the paper's route A-H, scenes 1 and 2 (Tables III-IV,
  Figs. 5-8); see :mod:`irobotics.tasks.ekf_route`.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from irobotics.config import RunConfig
from irobotics.errors import ConfigError
from irobotics.estimation.config import EkfKittiConfig, EkfRouteConfig
from irobotics.evaluation import checkpoint_path, score_targets, targets_met
from irobotics.report import figure, markdown_table, save_figure, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)

FILTERS = ("gps_only", "paper_ekf", "eskf", "isam2")
LABEL = {"gps_only": "GPS alone", "paper_ekf": "paper's EKF (6-D)", "eskf": "ESKF (15 + 5 states)", "isam2": "iSAM2 smoother",
         "imu_only": "EKF with IMU", "vo_imu": "EKF VO + IMU"}


def train(cfg: RunConfig, run: Run) -> dict:
    return evaluate(cfg, run)


def evaluate(cfg: RunConfig, run: Run, checkpoint=None) -> dict:
    checkpoint_path(cfg, checkpoint)  # analytic: refuses a checkpoint
    if isinstance(cfg.env, EkfKittiConfig):
        return _kitti(cfg, run)
    if isinstance(cfg.env, EkfRouteConfig):
        from irobotics.tasks.ekf_route import evaluate_route

        return evaluate_route(cfg, run)
    raise ConfigError("env: the ekf task needs env=ekf_kitti or env=ekf_route")


def _progress(cfg: RunConfig, desc: str):
    if not cfg.progress:
        return None
    from tqdm import tqdm

    return lambda it: tqdm(it, desc=desc, leave=False)


def kitti_setup(env: EkfKittiConfig, seeds):
    """The drive, the degraded sensors of ``seeds`` and the filter parameters of ``env``."""
    from irobotics.datasets.kitti import load_kitti
    from irobotics.estimation import kitti_fusion as kf
    from irobotics.estimation.degradation import GpsModel, VoModel
    from irobotics.estimation.eskf import ImuNoise
    from irobotics.estimation.isam2 import Isam2Params

    drive = load_kitti()
    if env.drive_slice_s is not None:
        drive = drive.slice(drive.gps_t[0], drive.gps_t[0] + env.drive_slice_s)
    gps = GpsModel(env.gps_sigma_h, env.gps_sigma_v, env.gps_bias_rw, env.gps_outlier_rate, env.gps_outlier_min,
                   env.gps_outlier_max, env.gps_outages, env.gps_outage_s, env.gps_clean_start_s, env.gps_outage_after_s)
    vo = VoModel(env.vo_rate_hz, env.vo_sigma, env.vo_scale_rw, env.vo_sigma_lateral)
    sensors = kf.make_sensors(drive, seeds, gps, vo, np.radians(env.compass_sigma_deg), np.radians(env.compass_offset_deg),
                              env.map_margin_m)
    noise = ImuNoise(env.eskf_acc_noise, env.eskf_gyro_noise, env.eskf_acc_bias_rw, env.eskf_gyro_bias_rw, env.eskf_gyro_scale)
    hs = None if env.eskf_heading_sigma_deg is None else float(np.radians(env.eskf_heading_sigma_deg))
    eskf = kf.EskfParams(noise=noise, gps_sigma_h=env.eskf_gps_sigma_h, gps_sigma_v=env.eskf_gps_sigma_v,
                         gps_gate=env.eskf_gps_gate, vo_sigma=env.eskf_vo_sigma, nhc_sigma=env.eskf_nhc_sigma,
                         lever_sigma=env.eskf_lever_sigma, heading_sigma=hs, gps_reacquire=env.eskf_gps_reacquire,
                         vo_scale_rw=env.eskf_vo_scale_rw, gps_bias_rw=env.eskf_gps_bias_rw, sigma_gb0=env.eskf_sigma_gps_bias0)
    paper = kf.PaperEkfParams(R_t=tuple(env.paper_R_t), gps_sigma=env.paper_gps_sigma,
                              heading_sigma=float(np.radians(env.paper_heading_sigma_deg)),
                              yaw_rate_sigma=env.paper_yaw_rate_sigma, vo_sigma=env.paper_vo_sigma, gate=env.paper_gate)
    isam = Isam2Params(acc_noise=env.eskf_acc_noise, gyro_noise=env.isam2_gyro_noise, acc_bias_rw=env.eskf_acc_bias_rw,
                       gyro_bias_rw=env.eskf_gyro_bias_rw, gps_sigma_h=env.eskf_gps_sigma_h, gps_sigma_v=env.eskf_gps_sigma_v,
                       vo_sigma=env.eskf_vo_sigma, heading_sigma=hs if hs is not None else float(np.radians(3.0)),
                       gps_bias_rw=env.isam2_gps_bias_rw, sigma_gb0=env.eskf_sigma_gps_bias0,
                       compass_all_frames=env.isam2_compass_all_frames)
    return drive, sensors, eskf, paper, isam


def compile_kernels() -> None:
    """Runs a 40 s slice of the drive through both compiled filters once, so that numba writes its cache
    (``cache=True``, next to the sources) at install time (``make setup``) instead of in the first run or test."""
    from irobotics.estimation import kitti_fusion as kf

    drive, sensors, eskf, paper, _ = kitti_setup(EkfKittiConfig(drive_slice_s=40, gps_outages=0), [0])
    kf.run_eskf(drive, sensors, eskf)
    kf.run_paper_ekf(drive, sensors, paper)


def _kitti(cfg: RunConfig, run: Run) -> dict:
    from irobotics.estimation import kitti_fusion as kf
    from irobotics.estimation import metrics as M
    from irobotics.estimation.eskf import rot_zyx
    from irobotics.estimation.isam2 import run_isam2

    env = cfg.env
    seeds = cfg.eval.episode_seeds()
    drive, sensors, eskf_p, paper_p, isam_p = kitti_setup(env, seeds)
    log.info("KITTI drive: %.0f s, %.0f m, %d IMU rows, %d epochs; %d runs (seeds %d..%d)", drive.duration, drive.length_m,
             len(drive.imu_t), len(drive.gps_t), len(seeds), seeds[0], seeds[-1])
    tracks, wall = {}, {}
    t0 = time.perf_counter()
    tracks["gps_only"] = kf.run_gps_only(drive, sensors)
    wall["gps_only"] = time.perf_counter() - t0
    for name, fn, p in (("paper_ekf", kf.run_paper_ekf, paper_p), ("eskf", kf.run_eskf, eskf_p)):
        t0 = time.perf_counter()
        tracks[name] = fn(drive, sensors, p, progress=_progress(cfg, name))
        wall[name] = time.perf_counter() - t0
        log.info("%s: %d runs in %.1f s", name, len(seeds), wall[name])
    n_isam = min(env.isam2_runs, len(seeds)) if env.isam2 else 0
    if n_isam:
        t0 = time.perf_counter()
        parts = [run_isam2(drive, sensors, r, isam_p, progress=_progress(cfg, f"isam2 run {r}")) for r in range(n_isam)]
        wall["isam2"] = time.perf_counter() - t0
        tracks["isam2"] = kf.Track(drive.gps_t, np.concatenate([p.xyz for p in parts]), np.concatenate([p.R for p in parts]),
                                   np.concatenate([p.cov_xy for p in parts]), {"outside_map": sum(p.rejected["outside_map"] for p in parts)})
        log.info("isam2: %d runs in %.1f s", n_isam, wall["isam2"])
    truth = drive.gps_xyz
    heading = kf.true_heading(kf.truth_spline(drive), drive.gps_t)
    truth_R = rot_zyx(heading, np.zeros_like(heading), np.zeros_like(heading))
    sl = slice(kf.START, None)
    outage = sensors.gps.outage[:, sl]
    have_fix = np.isfinite(sensors.gps.xyz[:, sl]).all(-1)
    metrics: dict = {"experiment": cfg.experiment, "runs": len(seeds), "eval_seeds": [seeds[0], seeds[-1]], "isam2_runs": n_isam,
                     "drive": {"duration_s": drive.duration, "length_m": drive.length_m, "epochs": len(drive.gps_t)},
                     "gps_degraded": {"outliers": int(sensors.gps.outlier.sum()), "outage_epochs": int(sensors.gps.outage.sum())}}
    per_run = {}
    for name, tr in tracks.items():
        n = tr.xyz.shape[0]
        e = M.horizontal_errors(tr.xyz[:, sl], truth[sl])
        if name == "gps_only":  # the receiver's error: the epochs it has a fix
            e_rms = np.where(have_fix[:n], e, np.nan)
        else:
            e_rms = e
        per_run[name] = {"rms": M.rms(e_rms, axis=1), "err": e}
        metrics[f"rms_m.{name}"] = float(M.rms(e_rms))
        om = np.where(outage[:n], e, np.nan)
        metrics[f"max_outage_error_m.{name}"] = float(np.nanmax(om)) if np.isfinite(om).any() else float("nan")
        per_run[name]["outage_max"] = np.array([np.nanmax(r) if np.isfinite(r).any() else np.nan for r in om])
        nees = M.nees(tr.xyz[:, sl], tr.cov_xy[:, sl], truth[sl])
        per_run[name]["nees"] = nees
        metrics[f"nees_in_bounds.{name}"] = M.nees_in_bounds(nees)
        metrics[f"anees.{name}"] = float(np.nanmean(nees))
        for size in (8, 20):  # robustness across seed banks: the NEES share of each bank of `size` consecutive runs
            if n >= 2 * size:
                shares = np.array([M.nees_in_bounds(nees[i:i + size]) for i in range(0, n - size + 1, size)])
                metrics[f"nees_in_bounds_banks{size}.{name}"] = {
                    "banks": len(shares), "mean": float(shares.mean()), "min": float(shares.min()),
                    "share_of_banks_ge_0.9": float((shares >= 0.9).mean())}
        if n >= 20:
            om_run = per_run[name]["outage_max"]
            metrics[f"outage_max_runs.{name}"] = {"runs_over_10m": int((om_run > 10).sum()), "runs_over_8m": int((om_run > 8).sum()),
                                                  "p99_m": float(np.nanpercentile(om_run, 99))}
        ape = [M.ape_rmse(drive.gps_t[sl], tr.xyz[i, sl], tr.R[i, sl], truth[sl], truth_R[sl]) for i in range(n)]
        rpe = [M.rpe_per_100m(drive.gps_t[sl], tr.xyz[i, sl], tr.R[i, sl], truth[sl], truth_R[sl]) for i in range(n)]
        metrics[f"ape_rmse_m.{name}"] = float(np.mean(ape))
        metrics[f"rpe_per_100m.{name}"] = float(np.mean(rpe))
        metrics[f"rejected.{name}"] = dict(tr.rejected)
        metrics[f"wall_s.{name}"] = wall.get(name, float("nan"))
    for name in FILTERS:  # every key present: NaN when a filter did not run
        for k in ("rms_m", "max_outage_error_m", "nees_in_bounds", "ape_rmse_m", "rpe_per_100m"):
            metrics.setdefault(f"{k}.{name}", float("nan"))
    metrics["rms_ratio.eskf_over_gps_only"] = metrics["rms_m.eskf"] / metrics["rms_m.gps_only"]
    metrics["rms_ratio.paper_ekf_over_gps_only"] = metrics["rms_m.paper_ekf"] / metrics["rms_m.gps_only"]
    if n_isam:
        e_same = M.rms(per_run["eskf"]["err"][:n_isam])
        metrics["rms_m.eskf_on_isam2_runs"] = float(e_same)
        metrics["rms_ratio.eskf_over_isam2"] = float(e_same) / metrics["rms_m.isam2"]
    else:
        metrics["rms_ratio.eskf_over_isam2"] = float("nan")
    metrics["eskf_bias_final"] = {"acc": tracks["eskf"].extra["bias"][:, -1, :3].mean(0).tolist(),
                                  "gyro": tracks["eskf"].extra["bias"][:, -1, 3:].mean(0).tolist()}
    target_rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(target_rows)
    run.write_metrics(metrics)
    k = min(cfg.eval.plot_episode, len(seeds) - 1)
    for name, tr in tracks.items():
        if k < tr.xyz.shape[0]:
            M.write_tum(run.dir / f"trajectory_{name}.txt", drive.gps_t[sl], tr.xyz[k, sl], tr.R[k, sl])
    M.write_tum(run.dir / "groundtruth.txt", drive.gps_t[sl], truth[sl], truth_R[sl])
    figs = _kitti_figures(run.dir, drive, sensors, tracks, per_run, k)
    run.write_report(_kitti_report(cfg, metrics, per_run, figs, target_rows, seeds, n_isam, wall))
    return metrics


def _kitti_figures(d, drive, sensors, tracks, per_run, k):
    from irobotics.estimation.kitti_fusion import START
    from irobotics.estimation.metrics import nees_bounds

    figs = []
    sl = slice(START, None)
    fig, ax = figure(figsize=(8, 7), dpi=110)
    ax.plot(drive.gps_xyz[:, 0], drive.gps_xyz[:, 1], "k-", lw=2, label="OXTS truth")
    z = sensors.gps.xyz[k]
    ax.plot(z[:, 0], z[:, 1], ".", color="tab:green", ms=3, label="degraded GPS")
    ol = sensors.gps.outlier[k]
    ax.plot(z[ol, 0], z[ol, 1], "x", color="tab:red", ms=6, label="multipath outliers")
    for name in ("paper_ekf", "eskf", "isam2"):
        if name in tracks and k < tracks[name].xyz.shape[0]:
            ax.plot(tracks[name].xyz[k, sl, 0], tracks[name].xyz[k, sl, 1], lw=1.2, label=LABEL[name])
    out = sensors.gps.outage[k]
    ax.plot(drive.gps_xyz[out, 0], drive.gps_xyz[out, 1], "o", mfc="none", color="grey", ms=5, label="truth during outages")
    ax.set_aspect("equal")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.legend(fontsize=7)
    ax.set_title(f"KITTI drive, run {k}: trajectories")
    save_figure(fig, d / "kitti_trajectory.png")
    figs.append(("kitti_trajectory.png", "Trajectories on the KITTI drive (one run)"))
    fig, ax = figure(figsize=(9, 3.8), dpi=110)
    t = drive.gps_t[sl] - drive.gps_t[0]
    for name in tracks:
        if k < per_run[name]["err"].shape[0]:
            ax.plot(t, per_run[name]["err"][k], lw=1, label=LABEL[name])
    for w0, w1 in sensors.gps.windows[k]:
        if np.isfinite(w0):
            ax.axvspan(w0 - drive.gps_t[0], w1 - drive.gps_t[0], color="grey", alpha=0.2)
    ax.set_yscale("log")
    ax.set_ylim(0.05, None)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("horizontal error (m)")
    ax.set_title("Horizontal error (grey: GPS outages)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    save_figure(fig, d / "kitti_error.png")
    figs.append(("kitti_error.png", "Horizontal error against the OXTS positions"))
    fig, ax = figure(figsize=(9, 3.8), dpi=110)
    for name in ("paper_ekf", "eskf", "isam2"):
        if name in per_run:
            nees = per_run[name]["nees"]
            ax.plot(t, np.nanmean(nees, axis=0), lw=1, label=f"{LABEL[name]} ({nees.shape[0]} runs)")
            lo, hi = nees_bounds(nees.shape[0])
            ax.axhline(lo, ls="--", lw=0.8, color=ax.lines[-1].get_color())
            ax.axhline(hi, ls="--", lw=0.8, color=ax.lines[-1].get_color())
    ax.set_yscale("log")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("average NEES (2 dof)")
    ax.set_title("Horizontal NEES averaged over the runs, with its 95 % bounds (dashed)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    save_figure(fig, d / "kitti_nees.png")
    figs.append(("kitti_nees.png", "Consistency: run-averaged NEES against its chi-square bounds"))
    return figs


def _kitti_report(cfg, metrics, per_run, figs, target_rows, seeds, n_isam, wall) -> str:
    env = cfg.env
    L = [f"# {cfg.experiment}: GPS + IMU + VO fusion on the KITTI drive", "",
         f"The drive of the gtsam wheel ({metrics['drive']['duration_s']:.0f} s, {metrics['drive']['length_m']:.0f} m, "
         f"{metrics['drive']['epochs']} OXTS epochs = ground truth), {len(seeds)} Monte Carlo runs of the sensor "
         f"degradation, seeds {seeds[0]}..{seeds[-1]} (`eval.seed` / `eval.seed_base`, `eval.episodes`). GPS: "
         f"{env.gps_sigma_h} m noise per axis, random-walk bias {env.gps_bias_rw} m/sqrt(s), {env.gps_outlier_rate:.0%} "
         f"multipath outliers of {env.gps_outlier_min:.0f}-{env.gps_outlier_max:.0f} m, {env.gps_outages} outages of "
         f"{env.gps_outage_s:.0f} s; VO {env.vo_rate_hz:.0f} Hz with scale drift {env.vo_scale_rw}/sqrt(s); compass "
         f"{env.compass_sigma_deg} deg. iSAM2 on the first {n_isam} runs. Errors are horizontal, in metres, at the "
         f"epochs after the start (GPS alone: the epochs it has a fix; its trajectory holds the last fix in outages).", ""]
    rows = []
    for name in FILTERS:
        if f"rejected.{name}" not in metrics:
            continue
        pr = per_run[name]["rms"]
        rows.append([LABEL[name], metrics[f"rms_m.{name}"], float(np.nanmin(pr)), float(np.nanmax(pr)),
                     metrics[f"max_outage_error_m.{name}"], metrics[f"nees_in_bounds.{name}"], metrics[f"anees.{name}"],
                     metrics[f"ape_rmse_m.{name}"], metrics[f"rpe_per_100m.{name}"], metrics[f"wall_s.{name}"]])
    L += ["## Filters", "", markdown_table(["filter", "RMS (m)", "best run", "worst run", "max error in outages (m)",
                                            "NEES in 95 % bounds", "average NEES (2 = consistent)", "evo APE RMSE (m)",
                                            "evo RPE (m / 100 m)", "wall (s)"], rows), ""]
    L += [f"Ratios: ESKF / GPS alone {metrics['rms_ratio.eskf_over_gps_only']:.3f}; ESKF / iSAM2 on the same runs "
          f"{metrics['rms_ratio.eskf_over_isam2']:.3f}; paper's EKF / GPS alone {metrics['rms_ratio.paper_ekf_over_gps_only']:.3f}.", ""]
    for size in (8, 20):
        b = metrics.get(f"nees_in_bounds_banks{size}.eskf")
        if b:
            L += [f"ESKF NEES share by bank of {size} consecutive runs ({b['banks']} banks, the 95 % bounds of {size} runs): "
                  f"mean {b['mean']:.3f}, worst {b['min']:.3f}, banks >= 0.9: {b['share_of_banks_ge_0.9']:.0%}.", ""]
    if "outage_max_runs.eskf" in metrics:
        o = metrics["outage_max_runs.eskf"]
        L += [f"ESKF runs whose largest error inside an outage exceeds 10 m: {o['runs_over_10m']} of {metrics['runs']} "
              f"(over 8 m: {o['runs_over_8m']}; 99th percentile {o['p99_m']:.1f} m).", ""]
    rej = [[LABEL[n], str(metrics[f"rejected.{n}"])] for n in FILTERS if f"rejected.{n}" in metrics]
    L += ["Measurements not applied (gate: chi-square gate; nonfinite: NaN rows; outside_map: fixes outside the map; "
          "reacquired: fixes taken after a run of rejections):", "", markdown_table(["filter", "counts"], rej), ""]
    L += ["## Targets", "", targets_table(target_rows), ""]
    L += ["## Figures", ""] + [f"![{c}]({f})\n" for f, c in figs]
    return "\n".join(L)
