"""Cost of one irobotics/SocialRobot-v0 step that asks or chats, with the frozen models called live (no cache) and
from the cache, against a plain Homeostatic-v0 step measured in the same run.

    python benchmarks/social_step.py [--steps 300] [--threads 1] [--out benchmarks/results/social_step.json]

One robot; the actions alternate ask / chat (every step calls the models); the median and 95th percentile of
the wall time of ``env.step`` are reported. Target: an ask or chat step without the cache costs <= 50 ms.
Run it on the project's 2-core machine (torch intra-op threads: --threads).
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np
import torch
from _common import write_result  # benchmarks/ is on sys.path when a script runs

from irobotics.agents.social import build_cache, load_social_models
from irobotics.envs.homeostatic.env import HomeostaticEnv
from irobotics.envs.social.config import SocialRobotConfig
from irobotics.envs.social.env import SocialRobotEnv, utterance_pool


def timed(env, actions) -> dict[str, np.ndarray]:
    env.reset(seed=0)
    env.step(int(actions[0]))  # warm-up
    out: dict[int, list[float]] = {}
    for a in actions:
        t0 = time.perf_counter()
        env.step(int(a))
        out.setdefault(int(a), []).append(time.perf_counter() - t0)
    return {k: np.asarray(v) for k, v in out.items()}


def summary(x: np.ndarray) -> dict[str, float]:
    return {"median_ms": float(np.median(x) * 1e3), "p95_ms": float(np.percentile(x, 95) * 1e3), "n": int(len(x))}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default="benchmarks/results/social_step.json")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    cfg = SocialRobotConfig(cache=None, episode_steps=10 * args.steps)
    actions = np.tile([4, 5], args.steps // 2)
    models = load_social_models(cfg)
    live = timed(SocialRobotEnv(cfg, models=models), actions)
    utts = utterance_pool(cfg.utterance_split)
    cache = build_cache(models, cfg, range(cfg.scene_seed, cfg.scene_seed + cfg.n_scenes), utts, progress=False)
    cached = timed(SocialRobotEnv(cfg, cache=cache), actions)
    homeo = timed(HomeostaticEnv(), actions)
    result = {
        "live": {"ask": summary(live[4]), "chat": summary(live[5])},
        "cached": {"ask": summary(cached[4]), "chat": summary(cached[5])},
        "homeostatic": {"ask": summary(homeo[4]), "chat": summary(homeo[5])},
        "ratio_live_over_homeostatic_median": float(np.median(np.r_[live[4], live[5]]) / np.median(np.r_[homeo[4], homeo[5]])),
        "targets": {"live_ask_le_50ms": float(np.median(live[4]) * 1e3) <= 50, "live_chat_le_50ms": float(np.median(live[5]) * 1e3) <= 50},
        "torch_threads": args.threads,
        "machine": {"cpus": os.cpu_count(), "processor": platform.processor() or platform.machine(), "python": platform.python_version(),
                    "torch": torch.__version__},
    }
    for mode in ("live", "cached", "homeostatic"):
        for a in ("ask", "chat"):
            r = result[mode][a]
            print(f"{mode:12s} {a:5s} median {r['median_ms']:8.3f} ms  p95 {r['p95_ms']:8.3f} ms")
    write_result(args.out, result)


if __name__ == "__main__":
    main()
