"""Counter-based random numbers (SplitMix64 finaliser, Steele et al. 2014).

A batched environment that must be *exactly* equivalent to N single environments cannot share one
sequential generator: robot i's draws would depend on how many robots come before it. Instead each
robot owns a 64-bit key and every draw is a pure function ``hash(key, step, slot)``, so the stream of
a robot is the same whether it is simulated alone or inside a batch of any size.
"""

from __future__ import annotations

import numpy as np

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_STEP = np.uint64(0xD1B54A32D192ED03)  # odd multiplier separating step counters
_S30, _S27, _S31, _S11 = (np.uint64(s) for s in (30, 27, 31, 11))
_INV_2_24 = np.float32(1.0 / float(1 << 24))
_S40 = np.uint64(40)


def mix64(x: np.ndarray) -> np.ndarray:
    """SplitMix64 finaliser: a bijective avalanche of uint64 values (wrapping arithmetic)."""
    with np.errstate(over="ignore"):
        x = (x ^ (x >> _S30)) * _M1
        x = (x ^ (x >> _S27)) * _M2
        return x ^ (x >> _S31)


def seed_to_key(seed: int | np.ndarray) -> np.ndarray:
    """Map integer seeds (any size, negative allowed) to well-mixed uint64 keys."""
    seeds = np.asarray(seed, dtype=object) if not isinstance(seed, np.ndarray) else seed
    as_u64 = np.asarray(np.vectorize(lambda s: int(s) & 0xFFFFFFFFFFFFFFFF, otypes=[np.uint64])(seeds))
    with np.errstate(over="ignore"):
        return mix64(as_u64 * _GOLDEN + _GOLDEN)


def uniforms(keys: np.ndarray, counters: np.ndarray, n_slots: int) -> np.ndarray:
    """Uniform [0, 1) draws of shape ``(n_slots, N)`` for per-robot ``(key, counter)`` of shape ``(N,)``.

    Slot-major, so that each slot (one kind of random event) is a contiguous row.
    """
    slots = np.arange(1, n_slots + 1, dtype=np.uint64) * _GOLDEN
    with np.errstate(over="ignore"):
        base = mix64(keys ^ (counters.astype(np.uint64) * _STEP))
        bits = mix64(base[None, :] + slots[:, None])
    return (bits >> _S40).astype(np.float32) * _INV_2_24  # 24 random bits: exact in float32
