"""FSS-CNN prediction: torch's intra-op threads (what ``predict`` does) against Python threads over the batches.

    python benchmarks/fss_cnn_threads.py [--out benchmarks/results/fss_cnn_threads.json] [--patterns 10000] [--repeats 3]

On the published checkpoints, in one process and on the same patterns, with 2 torch threads:

* ``intra_op``: the classifier's own ``predict`` (batches one after the other, torch's intra-op threads);
* ``python_threads_one_torch_thread``: the batches spread over 2 Python threads while the process's torch
  thread count is set to 1 (a global change, which other threads of a caller's process would see);
* ``python_threads_untouched``: the same Python threads with the torch thread count left alone.

Each mode is timed ``--repeats`` times, interleaved, after one warm-up call; patterns per second.
"""

from __future__ import annotations

import argparse
import os
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import torch
from _common import write_result  # benchmarks/ is on sys.path when a script runs

import irobotics
from irobotics.agents.fss_cnn.online import check_patterns
from irobotics.datasets.laser_patterns import Deformation, generate
from irobotics.datasets.mnist import load_vendored


def threaded_scores(clf, x: np.ndarray, one_torch_thread: bool, batch: int = 256) -> np.ndarray:
    """The C3 responses of ``clf`` computed batch-wise on Python threads (float32 top stage)."""
    proto, _, _ = clf._prototypes()
    on = torch.from_numpy(clf._prototypes_on())
    total = torch.from_numpy(clf._pn_sum[: len(proto)])
    out = np.zeros((len(x), len(clf.classes)), np.float32)

    def run(lo: int) -> None:
        for i, f in clf.net.iter_features(x[lo: lo + batch], batch):
            out[lo + i: lo + i + len(f)] = clf._c3(f, on, total, proto.shape[1], None)

    workers = torch.get_num_threads()
    if one_torch_thread:
        torch.set_num_threads(1)
    try:
        with ThreadPoolExecutor(workers) as pool:
            list(pool.map(run, range(0, len(x), batch)))
    finally:
        torch.set_num_threads(workers)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="benchmarks/results/fss_cnn_threads.json")
    ap.add_argument("--patterns", type=int, default=10_000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    torch.set_num_threads(2)
    result = {"machine": {"cpus": os.cpu_count(), "torch_threads": 2, "load_average_start": os.getloadavg()[0]}, "checkpoints": {}}
    for name in ("fss_cnn_digits", "fss_cnn_terrain"):
        clf = irobotics.load_checkpoint(f"checkpoints/{name}")
        x = load_vendored()["test_x"] if name.endswith("digits") else generate(4000, 5, Deformation())[0]
        x = np.concatenate([x] * (args.patterns // len(x) + 1))[: args.patterns]
        def threaded(one: bool):
            return clf._winners(threaded_scores(clf, clf._prepare(check_patterns(x)[0]), one))

        modes = {"intra_op": lambda: clf.predict(x),
                 "python_threads_one_torch_thread": lambda: threaded(True),
                 "python_threads_untouched": lambda: threaded(False)}
        rates: dict[str, list[float]] = {m: [] for m in modes}
        for fn in modes.values():
            fn()  # warm-up
        for _ in range(args.repeats):
            for m, fn in modes.items():
                t = time.perf_counter()
                fn()
                rates[m].append(len(x) / (time.perf_counter() - t))
        result["checkpoints"][name] = {m: {"min": min(v), "max": max(v)} for m, v in rates.items()}
        print(name, ", ".join(f"{m} {min(v):,.0f}-{max(v):,.0f} patterns/s" for m, v in rates.items()))
    result["machine"]["load_average_end"] = os.getloadavg()[0]
    write_result(args.out, result)


if __name__ == "__main__":
    main()
