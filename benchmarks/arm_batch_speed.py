"""RA605 batched contact env speed: ArmBatch (N arms, controllers vectorized) vs the single env, same run.

    python benchmarks/arm_batch_speed.py [--arms 128] [--seconds 1.0] [--out benchmarks/results/arm_batch_speed.json]

Physics steps per second (1 kHz MuJoCo steps, each with the full control loop: impedance filter, PI loop, IK,
joint PID with gravity feed-forward, and the analytic_best force loop) of the force-regulation scenario under
held-out-style mismatch conditions, on a zero residual. Target: the batch >= 20,000 physics steps/s; the single
env (the scalar implementation, ``irobotics/ArmForceRegulation-v0``) is measured in the same run for the ratio.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np
from _common import write_result  # benchmarks/ is on sys.path when a script runs

from irobotics.envs.arm import mismatch
from irobotics.envs.arm.batch import ArmBatch
from irobotics.envs.arm.config import ArmForceConfig
from irobotics.envs.arm.envs import ArmForceRegulationEnv


def single_rate(cfg, env_steps: int, repeats: int) -> float:
    env = ArmForceRegulationEnv(cfg)
    cond = mismatch.conditions_from_seeds(cfg, [mismatch.DEV_SEED_BASE])[0]
    best = 0.0
    for _ in range(repeats):
        env.reset(options={"condition": cond})
        t0 = time.perf_counter()
        for _ in range(env_steps):
            env.step(np.zeros(3))
        best = max(best, env_steps * cfg.decimation / (time.perf_counter() - t0))
    return best


def batch_rate(cfg, n: int, env_steps: int, repeats: int) -> float:
    b = ArmBatch(cfg, n)
    conds = mismatch.conditions_from_seeds(cfg, range(mismatch.DEV_SEED_BASE, mismatch.DEV_SEED_BASE + n))
    best = 0.0
    for _ in range(repeats):
        b.reset(conds)
        t0 = time.perf_counter()
        for _ in range(env_steps):
            b.step(np.zeros((n, 3)))
        best = max(best, n * env_steps * cfg.decimation / (time.perf_counter() - t0))
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--arms", type=int, default=128)
    ap.add_argument("--seconds", type=float, default=1.0, help="simulated seconds per measurement (from the start of the press)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", default="benchmarks/results/arm_batch_speed.json")
    args = ap.parse_args()
    out = {}
    for base in ("paper", "analytic_best"):
        cfg = ArmForceConfig(base=base, observe_controller=True)
        steps = int(round(args.seconds / (cfg.dt * cfg.decimation)))
        s = single_rate(cfg, steps, args.repeats)
        b = batch_rate(cfg, args.arms, steps, args.repeats)
        out[base] = {"single_env_steps_per_s": s, "batch_steps_per_s": b, "ratio": b / s}
        print(f"{base:14s} single env {s:9.0f} physics steps/s   ArmBatch({args.arms}) {b:9.0f} /s   x{b / s:.1f}")
    result = {"arms": args.arms, "simulated_seconds": args.seconds, "repeats": args.repeats, **out,
              "target_batch_steps_per_s": 20000,
              "met": bool(min(v["batch_steps_per_s"] for v in out.values()) >= 20000),
              "machine": {"cpu_count": os.cpu_count(), "platform": platform.platform(), "python": platform.python_version()}}
    print("wrote", write_result(args.out, result))


if __name__ == "__main__":
    main()
