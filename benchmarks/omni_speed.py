"""Omni robot simulation speed: batched RK4 robot-steps per second (target: >= 1,000,000).

    nice -n 10 python benchmarks/omni_speed.py [--robots 20000] [--steps 200] [--repeats 3] [--out benchmarks/results/omni_speed.json]

Measured in one run: (a) the plant alone (eqs. 9-11 + the integral state, RK4 with u held, a random
disturbance d(t) with step, sine and Coulomb parts and a sinusoidal reference r(t), per-robot mismatched
parameters); (b) the closed loop with the fuzzy SMC of eqs. (27)-(30) computing u every step; (c) the
same with the PDC; (d) the PDC design time (bisection on the LMIs). A robot-step is one RK4 step of one
robot (dt = 0.01 s). numpy, float64, whatever threads numpy uses (elementwise kernels: one).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # the LMI solver's BLAS: no spinning threads on a shared machine

import argparse
import json
import platform
import time

import numpy as np
from _common import write_result  # benchmarks/ is on sys.path when a script runs

from irobotics.envs.omni.config import OmniConfig
from irobotics.envs.omni.scenarios import train_conditions
from irobotics.envs.omni.sim import ClosedLoop, pdc_design
from irobotics.robots.omni.plant import rk4_step

TARGET = 1_000_000


def bench(fn, steps: int, robots: int, repeats: int) -> float:
    fn(5)
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(steps)
        best = min(best, time.perf_counter() - t0)
    return steps * robots / best


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--robots", type=int, default=20_000)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default="benchmarks/results/omni_speed.json")
    args = ap.parse_args()
    cfg = OmniConfig()
    t0 = time.perf_counter()
    design = pdc_design(cfg)
    t_design = time.perf_counter() - t0
    cond = train_conditions(cfg, np.random.default_rng(0), args.robots)
    S0 = np.zeros((args.robots, 9))
    S0[:, 3:6] = cond.x0
    u = np.random.default_rng(1).uniform(-1, 1, (args.robots, 3))

    def plant(n):
        S, cache = S0, {}
        for k in range(n):
            S = rk4_step(S, u, k * cfg.dt, cfg.dt, cond.plant, cond.dist, cond.ref, cache)
        assert np.isfinite(S).all()

    def closed(base):
        loop = ClosedLoop(cfg, base=base)
        zero = np.zeros((args.robots, 3))

        def run(n):
            loop.reset(cond)
            for _ in range(max(1, n // cfg.decimation)):
                loop.step(zero)
        return run

    res = {"machine": platform.processor() or platform.machine(), "cpu_count": os.cpu_count(),
           "load_avg_1min": os.getloadavg()[0], "robots": args.robots, "steps": args.steps, "dt": cfg.dt,
           "numpy": np.__version__, "pdc_design_s": t_design, "alpha_max": design.alpha_max}
    res["plant_robot_steps_per_s"] = bench(plant, args.steps, args.robots, args.repeats)
    res["smc_closed_loop_robot_steps_per_s"] = bench(closed("smc"), args.steps, args.robots, args.repeats)
    res["pdc_closed_loop_robot_steps_per_s"] = bench(closed("pdc"), args.steps, args.robots, args.repeats)
    res["targets"] = {"plant_ge_1e6_robot_steps_per_s": res["plant_robot_steps_per_s"] >= TARGET,
                      "smc_closed_loop_ge_1e6_robot_steps_per_s": res["smc_closed_loop_robot_steps_per_s"] >= TARGET}
    write_result(args.out, res)
    print(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
