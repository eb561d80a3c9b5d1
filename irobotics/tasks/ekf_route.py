"""The paper's route experiment (Cai, Kao, Lin, iRobotics 2(3), 2019, Tables III-IV, Figs. 5-8): ``ekf_paper_route``.

A simulated Pioneer-3DX drives the loop A-H of Table II in two scenes (:mod:`irobotics.estimation.route_sim`:
scene 1 open sky, scene 2 many obstructions), ``eval.episodes`` Monte Carlo runs from ``eval.seed`` /
``eval.seed_base``. Filters: ``gps_only`` (the receiver), ``imu_only`` (the paper's EKF with the IMU alone:
magnetometer heading, gyroscope rate and the accelerometer's integrated speed, Fig. 7), ``vo_imu`` (VO speed +
IMU, no GPS, Fig. 8), ``paper_ekf`` (GPS + IMU + VO, Figs. 5-6) and ``eskf`` (the 15-state filter on the same
sensors). ``metrics.json``: ``rms_m.SCENE.FILTER`` (horizontal RMS, all runs and epochs; GPS alone over its fixes),
``rms_x_m`` / ``rms_y_m`` / ``start_end_m`` (the rows of Tables III-IV) and the ratios the targets read;
``report.md`` with the twins of Tables III-IV and the plots of Figs. 5-8.
"""

from __future__ import annotations

import logging
from dataclasses import replace

import numpy as np

from irobotics.config import RunConfig
from irobotics.estimation import kitti_fusion as kf
from irobotics.estimation import metrics as M
from irobotics.estimation.degradation import VisualOdometry
from irobotics.estimation.route_sim import SCENES, simulate
from irobotics.evaluation import score_targets, targets_met
from irobotics.report import figure, markdown_table, save_figure, targets_table
from irobotics.run import Run

log = logging.getLogger(__name__)

FILTERS = ("gps_only", "imu_only", "vo_imu", "paper_ekf", "eskf")
LABEL = {"gps_only": "raw GPS", "imu_only": "EKF with IMU", "vo_imu": "EKF VO + IMU", "paper_ekf": "EKF GPS + IMU + VO",
         "eskf": "ESKF GPS + IMU + VO"}


def run_scene(env, scene: str, seeds) -> tuple:
    drive, sensors, extra = simulate(env, scene, seeds)
    paper = kf.PaperEkfParams(R_t=tuple(env.paper_R_t), gps_sigma=env.gps_sigma_filter,
                              heading_sigma=float(np.radians(env.heading_sigma_deg)), yaw_rate_sigma=max(env.gyro_sigma, 1e-3) * 3,
                              vo_sigma=max(env.vo_sigma, 1e-3) * 2)
    tracks = {"gps_only": kf.run_gps_only(drive, sensors)}
    imu_vo = VisualOdometry(sensors.vo.t, extra["acc_speed"], sensors.vo.body_v, sensors.vo.true_speed, sensors.vo.scale)
    tracks["imu_only"] = kf.run_paper_ekf(drive, replace(sensors, vo=imu_vo), replace(paper, use_gps=False))
    tracks["vo_imu"] = kf.run_paper_ekf(drive, sensors, replace(paper, use_gps=False))
    tracks["paper_ekf"] = kf.run_paper_ekf(drive, sensors, paper)
    from irobotics.estimation.eskf import ImuNoise

    eskf = kf.EskfParams(noise=ImuNoise(acc=env.acc_sigma / np.sqrt(env.imu_rate_hz) * 3, gyro=env.gyro_sigma / np.sqrt(env.imu_rate_hz) * 3,
                                        acc_bias=1e-4, gyro_bias=1e-5),
                         gps_sigma_h=env.gps_sigma_filter, gps_sigma_v=1.5 * env.gps_sigma_filter, vo_sigma=max(env.vo_sigma, 1e-3) * 2,
                         nhc_sigma=0.05, lever_sigma=0.2, heading_sigma=float(np.radians(env.heading_sigma_deg)),
                         sigma_ba0=max(env.acc_bias_sigma, 1e-3) * 2, sigma_bg0=max(env.gyro_bias_sigma, 1e-4) * 2,
                         sigma_v0=0.3, vo_scale_rw=max(env.vo_scale_rw, 1e-4), gps_bias_rw=max(env.scene2_gps_bias_rw, 1e-3))
    tracks["eskf"] = kf.run_eskf(drive, sensors, eskf)
    return drive, sensors, extra, tracks


def evaluate_route(cfg: RunConfig, run: Run) -> dict:
    env = cfg.env
    seeds = cfg.eval.episode_seeds()
    metrics: dict = {"experiment": cfg.experiment, "runs": len(seeds), "eval_seeds": [seeds[0], seeds[-1]]}
    scenes = {}
    sl = slice(kf.START, None)
    for scene in SCENES:
        drive, sensors, extra, tracks = run_scene(env, scene, seeds)
        scenes[scene] = (drive, sensors, extra, tracks)
        metrics[f"route.{scene}"] = {"duration_s": drive.duration, "length_m": drive.length_m,
                                     "gps_outliers": int(sensors.gps.outlier.sum()), "gps_outage_epochs": int(sensors.gps.outage.sum()),
                                     "vo_lost_frames": extra["vo_lost"]}
        have = np.isfinite(sensors.gps.xyz[:, sl]).all(-1)
        for name, tr in tracks.items():
            d = tr.xyz[:, sl, :2] - drive.gps_xyz[None, sl, :2]
            if name == "gps_only":
                d = np.where(have[..., None], d, np.nan)
            e = np.linalg.norm(d, axis=-1)
            metrics[f"rms_m.{scene}.{name}"] = float(M.rms(e))
            metrics[f"rms_x_m.{scene}.{name}"] = float(M.rms(d[..., 0]))
            metrics[f"rms_y_m.{scene}.{name}"] = float(M.rms(d[..., 1]))
            first = np.array([r[np.isfinite(r)][0] if np.isfinite(r).any() else np.nan for r in e])
            last = np.array([r[np.isfinite(r)][-1] if np.isfinite(r).any() else np.nan for r in e])
            metrics[f"start_end_m.{scene}.{name}"] = float(M.rms(np.concatenate([first, last])))
            metrics[f"final_error_m.{scene}.{name}"] = float(np.nanmean(last))
            if tr.rejected:
                metrics[f"rejected.{scene}.{name}"] = dict(tr.rejected)
        g = metrics[f"rms_m.{scene}.gps_only"]
        for name in ("paper_ekf", "eskf", "imu_only", "vo_imu"):
            metrics[f"rms_ratio.{scene}.{name}_over_gps_only"] = metrics[f"rms_m.{scene}.{name}"] / g
    target_rows = score_targets(metrics, cfg.eval.targets)
    metrics["targets"] = targets_met(target_rows)
    run.write_metrics(metrics)
    figs = _figures(run.dir, scenes, min(cfg.eval.plot_episode, len(seeds) - 1))
    run.write_report(_report(cfg, metrics, figs, target_rows, seeds))
    return metrics


def _figures(d, scenes, k):
    figs = []
    sl = slice(kf.START, None)
    for scene, (drive, sensors, extra, tracks) in scenes.items():
        fig, axs = figure(1, 3, figsize=(15, 5.2), dpi=100)
        for ax, names, title in ((axs[0], ("gps_only", "paper_ekf", "eskf"), "GPS + IMU + VO (cf. Figs. 5-6)"),
                                 (axs[1], ("imu_only",), "EKF with IMU (cf. Fig. 7)"),
                                 (axs[2], ("vo_imu",), "EKF with VO and IMU (cf. Fig. 8)")):
            ax.plot(extra["p"][:, 0], extra["p"][:, 1], "k-", lw=2, label="ground truth")
            if ax is axs[0]:
                z = sensors.gps.xyz[k]
                ax.plot(z[:, 0], z[:, 1], ".-", color="tab:green", ms=3, lw=0.5, label="raw GPS")
            for name in names:
                if name == "gps_only":
                    continue
                ax.plot(tracks[name].xyz[k, sl, 0], tracks[name].xyz[k, sl, 1], lw=1.3, label=LABEL[name])
            if ax is axs[2]:  # VO dead reckoning alone (yellow in the paper): integrate speed along the compass
                sp = np.nan_to_num(sensors.vo.speed[k])
                h = sensors.heading[k]
                dt = np.diff(sensors.vo.t, prepend=drive.gps_t[0])
                xy = np.cumsum(np.column_stack([sp * np.cos(h) * dt, sp * np.sin(h) * dt]), axis=0)
                ax.plot(xy[:, 0], xy[:, 1], color="gold", lw=1.2, label="visual odometry")
            ax.set_aspect("equal")
            ax.set_title(f"{scene}: {title}", fontsize=9)
            ax.set_xlabel("x (m, from A)")
            ax.legend(fontsize=7)
            ax.grid(alpha=0.3)
        axs[0].set_ylabel("y (m, from A)")
        name = f"route_{scene}.png"
        save_figure(fig, d / name)
        figs.append((name, f"{scene}: trajectories, run {k}"))
    return figs


PAPER_TABLE_III = {"X direction": (4.833333333, 2.558333333), "Y direction": (77.27333333, 1.973333333), "ALL": (79.68780111, 3.745540089)}
PAPER_TABLE_IV = {"start and end": (4.223079445, 1.893911296), "X direction": (4.48, 3.805), "Y direction": (4.26875, 1.88625)}


def _report(cfg, metrics, figs, target_rows, seeds) -> str:
    env = cfg.env
    r1 = metrics["route.scene1"]
    L = [f"# {cfg.experiment}: the paper's route A-H, GPS + IMU + VO", "",
         f"A simulated Pioneer-3DX at {env.speed} m/s on the loop A-H of Table II ({r1['length_m']:.0f} m, {r1['duration_s']:.0f} s), "
         f"{len(seeds)} Monte Carlo runs per scene, seeds {seeds[0]}..{seeds[-1]}. Scene 1: open sky (GPS {env.scene1_gps_sigma} m); "
         f"scene 2: obstructions (GPS {env.scene2_gps_sigma} m, {env.scene2_outlier_rate:.0%} multipath outliers, "
         f"{env.scene2_outages} outages of {env.scene2_outage_s:.0f} s). Errors in metres, horizontal, over all runs.", ""]
    rows = []
    for scene in SCENES:
        for name in FILTERS:
            rows.append([scene, LABEL[name], metrics[f"rms_x_m.{scene}.{name}"], metrics[f"rms_y_m.{scene}.{name}"],
                         metrics[f"rms_m.{scene}.{name}"], metrics[f"start_end_m.{scene}.{name}"], metrics[f"final_error_m.{scene}.{name}"]])
    L += ["## All filters", "", markdown_table(["scene", "filter", "RMS X", "RMS Y", "RMS all", "start and end", "final error"], rows), ""]
    for title, scene, table in (("Table III twin (scene 1)", "scene1", PAPER_TABLE_III), ("Table IV twin (scene 2)", "scene2", PAPER_TABLE_IV)):
        key = {"X direction": "rms_x_m", "Y direction": "rms_y_m", "ALL": "rms_m", "start and end": "start_end_m"}
        t_rows = [[row, table[row][0], table[row][1], metrics[f"{key[row]}.{scene}.gps_only"], metrics[f"{key[row]}.{scene}.paper_ekf"]]
                  for row in table]
        L += [f"## {title}", "", markdown_table(["error (m)", "paper GPS", "paper EKF", "measured GPS", "measured EKF"], t_rows), ""]
    L += ["The paper's tables are quoted as printed (their ALL rows are not the root-sum-square of X and Y; Table III's Y "
          "error of 77 m is a GPS fault of that run).", ""]
    L += ["## Targets", "", targets_table(target_rows), ""]
    L += ["## Figures", ""] + [f"![{c}]({f})\n" for f, c in figs]
    return "\n".join(L)
