"""FSS-CNN speed: one online update (``learn``) and batched prediction, on the published checkpoints.

    python benchmarks/fss_cnn_speed.py [--out benchmarks/results/fss_cnn_speed.json] [--updates 200]

For each published checkpoint (terrain, digits; a fresh 300-digit classifier if none is published)
the script times ``learn(pattern, label)`` on new patterns one at a time (the steady state after the
SOS's lower stages stopped growing; every update is timed, whether it recognized the pattern or
trained; with one torch thread) and ``predict`` on 10,000 patterns in one batch (``--threads``), with the
top stage's product in bfloat16 (certified, see ``FSSCNNClassifier._c3``) and in float32, interleaved;
``predict_patterns_per_s`` is the mode ``predict`` picks on this CPU.
The machine's load average at start and end is recorded: on a shared 2-core machine it moves the
figures by several times. Targets: one update <= 5 ms (the median over the stream, and
separately over the updates that entered the training phase), prediction >= 10,000 patterns/s.
"""

from __future__ import annotations

import argparse
import copy
import os
import platform
import time
from pathlib import Path

import numpy as np
import torch
from _common import write_result  # benchmarks/ is on sys.path when a script runs

import irobotics
from irobotics.agents.fss_cnn import FSSCNNClassifier


def bench(clf, stream_x, stream_y, pred_x, updates: int, threads: int) -> dict:
    clf = copy.deepcopy(clf)
    times, trained = [], []
    torch.set_num_threads(1)  # one pattern at a time: intra-op threads only add scheduling overhead
    for i in range(updates):
        t = time.perf_counter()
        r = clf.learn(stream_x[i], int(stream_y[i]))
        times.append(time.perf_counter() - t)
        trained.append(r["trained"])
    torch.set_num_threads(threads)
    reps = {True: [], False: []}  # bfloat16 top stage (certified) and its float32 peer, interleaved
    for _ in range(3):
        for bf16 in (True, False):
            clf.bf16_top = bf16
            clf.predict(pred_x[:100])  # warm-up
            t = time.perf_counter()
            clf.predict(pred_x)
            reps[bf16].append(time.perf_counter() - t)
    clf.bf16_top = None
    used = clf.uses_bf16_top()
    ms = np.array(times) * 1000
    ms_trained = ms[np.asarray(trained, bool)]
    return {"clusters": list(clf.n_clusters), "updates": updates, "updates_that_trained": int(len(ms_trained)),
            "update_ms_median": float(np.median(ms)), "update_ms_p95": float(np.percentile(ms, 95)),
            "training_phase_update_ms_median": float(np.median(ms_trained)) if len(ms_trained) else None,
            "update_ms_mean": float(ms.mean()), "update_ms_max": float(ms.max()),
            "predict_patterns_per_s": float(len(pred_x) / min(reps[used])), "bf16_top_used": used,
            "predict_bf16_top_patterns_per_s": float(len(pred_x) / min(reps[True])),
            "predict_fp32_top_patterns_per_s": float(len(pred_x) / min(reps[False]))}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="benchmarks/results/fss_cnn_speed.json")
    ap.add_argument("--updates", type=int, default=200)
    ap.add_argument("--threads", type=int, default=2, help="torch threads for batched prediction (updates use 1)")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    from irobotics.datasets.laser_patterns import generate
    from irobotics.datasets.mnist import load_vendored

    rows = {}
    load_start = os.getloadavg()
    d = load_vendored()
    stream = np.random.default_rng(7).permutation(6000)[5000: 5000 + args.updates]
    pred = np.concatenate([d["test_x"]] * 5)
    if Path("checkpoints/fss_cnn_digits").exists():
        digits = irobotics.load_checkpoint("checkpoints/fss_cnn_digits")
    else:
        digits = FSSCNNClassifier([str(i) for i in range(10)], {"center": False}, seed=0)
        digits.fit_online(d["train_x"][:300], d["train_y"][:300])
    rows["digits"] = bench(digits, d["train_x"][stream], d["train_y"][stream], pred, args.updates, args.threads)
    tx, ty = generate(args.updates, 4242)
    px, _ = generate(10_000, 4343)
    if Path("checkpoints/fss_cnn_terrain").exists():
        rows["terrain"] = bench(irobotics.load_checkpoint("checkpoints/fss_cnn_terrain"), tx, ty, px, args.updates, args.threads)
    worst_update = max(r["update_ms_median"] for r in rows.values())
    worst_training = max(r["training_phase_update_ms_median"] or 0.0 for r in rows.values())
    worst_pred = min(r["predict_patterns_per_s"] for r in rows.values())
    result = {"results": rows,
              "targets": {"update_median_le_5ms": worst_update <= 5.0, "training_phase_update_median_le_5ms": worst_training <= 5.0,
                          "predict_ge_10000_per_s": worst_pred >= 10_000},
              "machine": {"cpus": os.cpu_count(), "torch_threads": args.threads, "processor": platform.processor() or platform.machine(),
                          "python": platform.python_version(), "torch": torch.__version__,
                          "load_average_start_end": [load_start[0], os.getloadavg()[0]]}}
    for k, r in rows.items():
        print(f"{k:8s} clusters {r['clusters']}: update median {r['update_ms_median']:.2f} ms (p95 {r['update_ms_p95']:.2f}, "
              f"max {r['update_ms_max']:.2f}; the {r['updates_that_trained']} training-phase ones: median "
              f"{r['training_phase_update_ms_median'] or float('nan'):.2f}), predict {r['predict_patterns_per_s']:,.0f} patterns/s "
              f"(bf16 top stage {r['predict_bf16_top_patterns_per_s']:,.0f}, float32 {r['predict_fp32_top_patterns_per_s']:,.0f})")
    write_result(args.out, result)


if __name__ == "__main__":
    main()
