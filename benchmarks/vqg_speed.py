"""VQG generation speed: ``generate(image, n=100)`` on the published checkpoint, one image at a time.

    python benchmarks/vqg_speed.py [--checkpoint checkpoints/vqg] [--images 100] [--n 100] [--threads 1]
        [--out benchmarks/results/vqg_speed.json]

Times every call (input checks, E_I forward, 100 prior samples decoded in one batch, de-duplication)
on test-split scenes after one warm-up call, and records the machine's load average: on the shared
2-core machine it moves the figures. Target: <= 0.5 s per image for 100 samples on the CPU.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np
import torch
from _common import write_result  # benchmarks/ is on sys.path when a script runs

import irobotics
from irobotics.datasets.vqg_splits import make_split, split_seed

TARGET_S = 0.5


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--checkpoint", default="checkpoints/vqg")
    ap.add_argument("--images", type=int, default=100)
    ap.add_argument("--n", type=int, default=100)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default="benchmarks/results/vqg_speed.json")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    load_start = os.getloadavg()
    model = irobotics.load_checkpoint(args.checkpoint)
    images = make_split(args.images, split_seed("test", 0), questions=False)["images"]
    model.generate(images[0], args.n)
    times, distinct = [], []
    for img in images:
        t = time.perf_counter()
        qs = model.generate(img, args.n)
        times.append(time.perf_counter() - t)
        distinct.append(len(qs))
    ms = np.array(times) * 1000
    t = time.perf_counter()
    model.generate_batch(images, args.n)
    batch_s = time.perf_counter() - t
    result = {"checkpoint": args.checkpoint, "n": args.n, "images": args.images, "decode": model.cfg.decode,
              "ms_per_image_median": float(np.median(ms)), "ms_per_image_p95": float(np.percentile(ms, 95)),
              "ms_per_image_max": float(ms.max()), "batched_ms_per_image": batch_s * 1000 / args.images,
              "distinct_per_image": float(np.mean(distinct)),
              "targets": {"le_0.5s_per_image": bool(np.median(ms) <= TARGET_S * 1000)},
              "machine": {"cpus": os.cpu_count(), "torch_threads": args.threads, "processor": platform.processor() or platform.machine(),
                          "python": platform.python_version(), "torch": torch.__version__,
                          "load_average_start_end": [load_start[0], os.getloadavg()[0]]}}
    print(f"generate(n={args.n}): median {result['ms_per_image_median']:.1f} ms, p95 {result['ms_per_image_p95']:.1f} ms, "
          f"max {result['ms_per_image_max']:.1f} ms per image ({args.threads} thread); batched {result['batched_ms_per_image']:.1f} ms; "
          f"{result['distinct_per_image']:.1f} distinct")
    write_result(args.out, result)


if __name__ == "__main__":
    main()
