"""Batching of the RA605 kinematics and dynamics: chunks of configurations over a small thread pool.

numpy releases the GIL inside its ufuncs, so two threads give close to 2x on large batches. The pool
size is ``IROBOTICS_ARM_THREADS`` (default ``min(2, cpu_count)``); it is local to this module and
changes no global (torch or BLAS) thread setting.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

CHUNK = 16384
_POOL: ThreadPoolExecutor | None = None


def _threads() -> int:
    return max(1, int(os.environ.get("IROBOTICS_ARM_THREADS", min(2, os.cpu_count() or 1))))


def _map_chunks(fn, n: int, threads: int | None = None):
    threads = _threads() if threads is None else threads
    bounds = [(s, min(s + CHUNK, n)) for s in range(0, n, CHUNK)]
    if threads <= 1 or len(bounds) <= 1:
        for b in bounds:
            fn(*b)
        return
    global _POOL
    if _POOL is None or _POOL._max_workers != threads:
        _POOL = ThreadPoolExecutor(max_workers=threads)
    list(_POOL.map(lambda b: fn(*b), bounds))


