"""Style-transfer inference speed: batched ``transfer`` on the CPU with the published checkpoints.

    python benchmarks/style_transfer_speed.py [--out benchmarks/results/style_transfer_speed.json]
        [--sentences 2000] [--batch 500] [--threads 1 2]

For each published translator (``checkpoints/style_transfer``: mask-and-infill, ``checkpoints/style_transfer_paper``:
the paper's cross-aligned model) the script transfers the first ``--sentences`` dev sentences of each style to
the other style (so 2 x ``--sentences`` sentences), in batches of ``--batch``, with each torch thread count of
``--threads``, best of ``--repeats``. The load average at start and end is recorded: on the shared 2-core machine it
moves the figures a lot. Target: >= 500 sentences/s batched on the CPU.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

import torch
from _common import write_result  # benchmarks/ is on sys.path when a script runs

import irobotics
from irobotics.datasets.yelp import load_vendored

ROOT = Path(__file__).resolve().parents[1]
CHECKPOINTS = {"style_transfer": ROOT / "checkpoints/style_transfer", "style_transfer_paper": ROOT / "checkpoints/style_transfer_paper"}


def bench(tr, neg, pos, batch: int, threads: int, repeats: int) -> float:
    torch.set_num_threads(threads)
    tr.batch_size = batch
    tr.transfer(neg[:50], "positive")  # warm-up
    best = float("inf")
    for _ in range(repeats):
        t = time.perf_counter()
        tr.transfer(neg, "positive")
        tr.transfer(pos, "negative")
        best = min(best, time.perf_counter() - t)
    return (len(neg) + len(pos)) / best


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="benchmarks/results/style_transfer_speed.json")
    ap.add_argument("--sentences", type=int, default=2000)
    ap.add_argument("--batch", type=int, default=500)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args()
    dev = load_vendored()["dev"]
    neg, pos = dev.of_style(0)[: args.sentences], dev.of_style(1)[: args.sentences]
    result = {"sentences": len(neg) + len(pos), "batch": args.batch, "cpu": platform.processor() or platform.machine(),
              "cpu_count": os.cpu_count(), "load_average_start": os.getloadavg(), "models": {}, "target_sentences_per_s": 500}
    for name, path in CHECKPOINTS.items():
        if not (path / "meta.json").exists():
            result["models"][name] = "not published"
            continue
        tr = irobotics.load_checkpoint(path)
        result["models"][name] = {f"sentences_per_s_{t}_threads": bench(tr, neg, pos, args.batch, t, args.repeats) for t in args.threads}
        print(name, result["models"][name], flush=True)
    result["load_average_end"] = os.getloadavg()
    write_result(args.out, result)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
