"""Localization filter speed on the KITTI drive (Cai, Kao, Lin and beyond), ratios measured in one run.

    nice -n 10 python benchmarks/ekf_speed.py [--repeats 3] [--mc-runs 100] [--mc-slice 60] [--out benchmarks/results/ekf_speed.json]

(a) The whole log (471 s: 46,967 IMU samples, 4,679 VO frames with compass, 469 GPS fixes) through the ESKF, one
seed, one thread (target <= 2 s). (b) The paper's EKF against FilterPy's ``ExtendedKalmanFilter`` (the same
model, noise and event sequence; its predict_x overridden with eq. (2)-(7)) on the same data, one seed; the
estimates are checked equal (target: ours >= 5x faster). (c) ``--mc-runs`` Monte Carlo seeds through the ESKF
batched in one call against the same seeds one after the other, on the first ``--mc-slice`` seconds of the drive
(target >= 20x). Both are compiled end to end (``eskf_compiled.run_log``: no Python per IMU block or measurement);
the batch runs over numba's threads (``mc_threads``; also timed on one thread), a single run serially; the batched
positions are checked equal to the single runs'. Times are the best of ``--repeats``, wall clock and the process's CPU time (the second is the
one-core figure when other jobs share the machine), steady state: the numba kernels of both filters
(``irobotics/estimation/*_compiled.py``, ``cache=True``) are compiled before the timing. (d) How long the first
compile takes: a fresh process with an empty numba cache (``NUMBA_CACHE_DIR``) runs both filters on a 20 s slice
twice (first call minus second call = compile), then a second fresh process on the now-filled cache (the cost of
loading the cached machine code, what every later process pays).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json
import platform
import subprocess
import sys
import tempfile
import time

import numba
import numpy as np
from _common import write_result  # benchmarks/ is on sys.path when a script runs

from irobotics.estimation import kitti_fusion as kf
from irobotics.estimation.config import EkfKittiConfig
from irobotics.estimation.paper_ekf import motion_jacobian, motion_model, speed, speed_jacobian, wrap
from irobotics.tasks.ekf import kitti_setup

CPU = {}


def best(fn, repeats: int, name: str = "") -> float:
    """Best wall time of ``repeats`` calls; the best CPU time of this process (time.process_time: what one core
    spends, less inflated than the wall time when other jobs share the cores) goes into ``CPU[name]``."""
    out, cpu = float("inf"), float("inf")
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        out, cpu = min(out, time.perf_counter() - t0), min(cpu, time.process_time() - c0)
    CPU[name] = cpu
    return out


def run_filterpy(drive, sensors, params):
    """run_paper_ekf's event loop with FilterPy's ExtendedKalmanFilter (one run)."""
    from filterpy.kalman import ExtendedKalmanFilter

    class Paper(ExtendedKalmanFilter):
        def predict_x(self, u=0):
            self.x = motion_model(self.x[:, 0], self.dt).reshape(6, 1)

    init = kf.initial_state(sensors, params.heading_sigma)
    f = Paper(dim_x=6, dim_z=1)
    f.x = np.array([init["p"][0, 0], init["p"][0, 1], init["yaw"][0], init["speed"][0] * np.cos(init["yaw"][0]),
                    init["speed"][0] * np.sin(init["yaw"][0]), 0.0]).reshape(6, 1)
    f.P = np.diag([9.0, 9.0, init["sigma_yaw"][0] ** 2, 1.0, 1.0, 0.01])
    Rt = np.diag(params.R_t)
    Hg = np.zeros((2, 6))
    Hg[0, 0] = Hg[1, 1] = 1
    Hi = np.zeros((2, 6))
    Hi[0, 2] = Hi[1, 5] = 1
    Rvi = np.diag([params.vo_sigma ** 2, params.heading_sigma ** 2, params.yaw_rate_sigma ** 2])
    Rg = np.eye(2) * params.gps_sigma ** 2

    def res3(a, b):
        r = a - b
        r[1] = wrap(r[1])
        return r

    fixes, _ = kf._screened_fixes(sensors)
    out = np.full((len(drive.gps_t), 2), np.nan)
    out[kf.START] = f.x[:2, 0]
    t_prev = drive.gps_t[kf.START]
    for t, kind, k in kf._events(drive, sensors):
        f.dt = t - t_prev
        t_prev = t
        f.F = motion_jacobian(f.x[:, 0], f.dt)
        f.Q = Rt * f.dt
        f.predict()
        if kind == 0:  # VO speed, IMU heading and yaw rate in one update, as run_paper_ekf
            z = np.array([[sensors.vo.speed[0, k]], [sensors.heading[0, k]], [sensors.yaw_rate[k]]])
            f.update(z, lambda x: np.vstack([speed_jacobian(x[:, 0])[None], Hi]),
                     lambda x: np.vstack([[[speed(x[:, 0])]], Hi @ x]), R=Rvi, residual=res3)
        else:
            z = fixes[0, k, :2]
            if np.isfinite(z).all():
                f.update(z.reshape(2, 1), lambda x: Hg, lambda x: Hg @ x, R=Rg)
            out[k] = f.x[:2, 0]
    return out


_CHILD = """
import json, time
c0, t0 = time.process_time(), time.perf_counter()
from irobotics.estimation import kitti_fusion as kf
from irobotics.estimation.config import EkfKittiConfig
from irobotics.tasks.ekf import kitti_setup
drive, sensors, eskf, paper, _ = kitti_setup(EkfKittiConfig(drive_slice_s=20), [1])
out = {}
for name, fn, p in (("paper_ekf", kf.run_paper_ekf, paper), ("eskf", kf.run_eskf, eskf)):
    w = []
    for _ in range(2):
        c, t = time.process_time(), time.perf_counter()
        fn(drive, sensors, p)
        w.append((time.perf_counter() - t, time.process_time() - c))
    out[name] = {"first_wall_s": w[0][0], "first_cpu_s": w[0][1], "second_wall_s": w[1][0], "second_cpu_s": w[1][1]}
print(json.dumps(out))
"""


def compile_times() -> dict:
    """First-compile and cached-load times of the kernels, each in a fresh process (see the module docstring)."""
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        for label in ("empty_cache", "filled_cache"):
            r = subprocess.run([sys.executable, "-c", _CHILD], env=env, capture_output=True, text=True, check=True)
            res = json.loads(r.stdout.strip().splitlines()[-1])
            out[label] = {k: {"first_call_extra_wall_s": v["first_wall_s"] - v["second_wall_s"],
                              "first_call_extra_cpu_s": v["first_cpu_s"] - v["second_cpu_s"]} for k, v in res.items()}
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--mc-runs", type=int, default=100)
    ap.add_argument("--mc-slice", type=float, default=60.0)
    ap.add_argument("--out", default="benchmarks/results/ekf_speed.json")
    args = ap.parse_args()
    env = EkfKittiConfig()
    drive, sensors, eskf, paper, _ = kitti_setup(env, [1000000])
    kf.run_paper_ekf(drive, sensors, paper)  # compile (or load) the kernels before timing: steady state
    kf.run_eskf(drive, sensors, eskf)
    t_eskf = best(lambda: kf.run_eskf(drive, sensors, eskf), args.repeats, "eskf")
    ours = kf.run_paper_ekf(drive, sensors, paper)
    ref = run_filterpy(drive, sensors, paper)
    diff = float(np.nanmax(np.abs(ours.xyz[0, kf.START:, :2] - ref[kf.START:])))
    t_paper = best(lambda: kf.run_paper_ekf(drive, sensors, paper), max(args.repeats, 5), "paper")
    t_fp = best(lambda: run_filterpy(drive, sensors, paper), args.repeats, "filterpy")
    env_mc = EkfKittiConfig(drive_slice_s=args.mc_slice)
    seeds = list(range(1000000, 1000000 + args.mc_runs))
    d_mc, s_mc, e_mc, _, _ = kitti_setup(env_mc, seeds)
    threads = numba.get_num_threads()
    batch = kf.run_eskf(d_mc, s_mc, e_mc)
    t_batched = best(lambda: kf.run_eskf(d_mc, s_mc, e_mc), args.repeats, "batched")
    numba.set_num_threads(1)
    t_batched_1 = best(lambda: kf.run_eskf(d_mc, s_mc, e_mc), args.repeats, "batched_one_thread")
    numba.set_num_threads(threads)
    singles = [kitti_setup(env_mc, [s])[1] for s in seeds]
    t0, c0 = time.perf_counter(), time.process_time()
    seq = [kf.run_eskf(d_mc, s1, e_mc) for s1 in singles]
    t_seq, CPU["sequential"] = time.perf_counter() - t0, time.process_time() - c0
    mc_diff = max(float(np.nanmax(np.abs(batch.xyz[i, kf.START:] - tr.xyz[0, kf.START:]))) for i, tr in enumerate(seq))
    compiled = compile_times()
    result = {
        "machine": {"python": platform.python_version(), "processor": platform.processor() or platform.machine(),
                    "cpus": os.cpu_count(), "load_avg_1min": os.getloadavg()[0]},
        "eskf_whole_log_s": t_eskf, "eskf_target_s": 2.0, "eskf_met": t_eskf <= 2.0,
        "paper_ekf_s": t_paper, "filterpy_ekf_s": t_fp, "paper_over_filterpy_speedup": t_fp / t_paper, "speedup_target": 5.0,
        "paper_ekf_met": t_fp / t_paper >= 5.0, "paper_vs_filterpy_max_position_diff_m": diff,
        "mc_runs": args.mc_runs, "mc_slice_s": args.mc_slice, "mc_threads": threads, "mc_batched_s": t_batched,
        "mc_batched_one_thread_s": t_batched_1, "mc_sequential_s": t_seq, "mc_batched_vs_sequential_max_diff_m": mc_diff,
        "mc_speedup": t_seq / t_batched, "mc_speedup_one_thread": t_seq / t_batched_1, "mc_target": 20.0,
        "mc_met": t_seq / t_batched >= 20.0,
        "cpu_s": dict(CPU), "eskf_cpu_met": CPU["eskf"] <= 2.0,
        "paper_over_filterpy_cpu_speedup": CPU["filterpy"] / CPU["paper"], "mc_cpu_speedup": CPU["sequential"] / CPU["batched"],
        "mc_cpu_speedup_one_thread": CPU["sequential"] / CPU["batched_one_thread"],
        "mc_cpu_met": CPU["sequential"] / CPU["batched"] >= 20.0,
        "numba_compile": compiled,
    }
    print(f"ESKF whole log: {t_eskf:.2f} s (target <= 2 s); paper EKF {t_paper:.2f} s vs FilterPy {t_fp:.2f} s: "
          f"{t_fp / t_paper:.1f}x (>= 5x; max difference {diff:.2e} m); {args.mc_runs} MC runs batched {t_batched:.2f} s "
          f"({threads} threads; {t_batched_1:.2f} s on one) vs sequential {t_seq:.2f} s: {t_seq / t_batched:.1f}x (>= 20x; "
          f"max difference {mc_diff:.1e} m); load {os.getloadavg()[0]:.1f}; CPU seconds "
          + ", ".join(f"{k} {v:.2f}" for k, v in CPU.items()))
    for label, res in compiled.items():
        print(f"numba, {label}: first call costs " + ", ".join(
            f"{k} +{v['first_call_extra_wall_s']:.2f} s wall / +{v['first_call_extra_cpu_s']:.2f} s CPU" for k, v in res.items()))
    write_result(args.out, result)


if __name__ == "__main__":
    main()
