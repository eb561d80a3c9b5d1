"""Throughput of the batched homeostatic env against gymnasium's SyncVectorEnv over the single env.

    python benchmarks/homeostatic_env.py [--seconds 3] [--out benchmarks/results/homeostatic_env.json]

Both are measured in the same run, on the same machine, with pre-drawn random actions; the ratio is
robot-steps/s of the batched env over robot-steps/s of SyncVectorEnv. Targets:
>= 2,000,000 robot-steps/s and >= 50x SyncVectorEnv.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import gymnasium
import numpy as np
from _common import write_result  # benchmarks/ is on sys.path when a script runs

import irobotics.envs  # noqa: F401
from irobotics.envs.homeostatic.env import HomeostaticVectorEnv


def throughput(env, n: int, seconds: float) -> float:
    env.reset(seed=0)
    actions = np.random.default_rng(0).integers(0, 7, size=(64, n))
    env.step(actions[0])  # warm-up
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        env.step(actions[steps % 64])
        steps += 1
    return steps * n / (time.perf_counter() - start)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--out", default="benchmarks/results/homeostatic_env.json")
    args = ap.parse_args()
    rows = {}
    for n in (4096, 16384, 65536):
        rows[f"batched_n{n}"] = throughput(HomeostaticVectorEnv(n), n, args.seconds)
    sync_n = 64
    sync = gymnasium.make_vec("irobotics/Homeostatic-v0", num_envs=sync_n, vectorization_mode="sync")
    rows[f"sync_vector_env_n{sync_n}"] = throughput(sync, sync_n, args.seconds)
    best = max(v for k, v in rows.items() if k.startswith("batched"))
    ratio = best / rows[f"sync_vector_env_n{sync_n}"]
    result = {
        "robot_steps_per_s": rows,
        "best_batched": best,
        "ratio_vs_sync_vector_env": ratio,
        "targets": {"batched_ge_2e6": best >= 2e6, "ratio_ge_50": ratio >= 50},
        "machine": {"cpus": os.cpu_count(), "processor": platform.processor() or platform.machine(), "python": platform.python_version(),
                    "numpy": np.__version__},
    }
    for k, v in rows.items():
        print(f"{k:28s} {v:14,.0f} robot-steps/s")
    print(f"ratio best batched / SyncVectorEnv: {ratio:.1f}x")
    write_result(args.out, result)


if __name__ == "__main__":
    main()
