"""The timing harness of the Python benchmarks (bench/bench_python.py, bench_ik.py, …) and of `screwkit bench`.

Every operation is a zero-argument callable timed with ``timeit.Timer(fn).timeit(number)``;
``number`` is calibrated so that a batch lasts about ``batch_ms``. The batches of all operations are
interleaved in a freshly shuffled order in each of ``rounds`` rounds, so machine drift hits every
operation alike. Results are per-call times in µs (divided by ``per`` for callables that do
``per`` units of work), summarised as median [25th–75th percentile].
"""

from __future__ import annotations

import itertools
import os
import random
import timeit
from dataclasses import dataclass, field
from typing import Callable, List, Optional, Sequence

import numpy as np


def cycler(items):
    """A zero-argument callable returning the pool's items in turn (cheap: a C-level iterator)."""
    return itertools.cycle(items).__next__


@dataclass
class Op:
    row: str
    lib: str
    fn: Callable[[], object]
    per: int = 1                 # units of work per call (poses of a batch call)
    cpus: Optional[Sequence[int]] = None  # CPU affinity while this op runs (None: leave as is)
    number: int = 1
    results: List[float] = field(default_factory=list)  # µs per unit, one per round


def _set_affinity(cpus):
    if cpus is not None and hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, cpus)


def run_interleaved(ops: List[Op], rounds: int, batch_ms: float, seed: int = 7) -> None:
    """Calibrates ``number`` per op, then runs ``rounds`` interleaved rounds (fills ``op.results``).

    Threads created by an op inherit the affinity set for it, so an op may be given all CPUs while
    the single-threaded ones stay pinned to one."""
    timers = []
    for op in ops:
        _set_affinity(op.cpus)
        t = timeit.Timer(op.fn)
        number = 1
        while True:
            el = t.timeit(number)
            if el >= 0.2 * batch_ms * 1e-3:
                break
            number *= 2
        op.number = max(1, int(number * batch_ms * 1e-3 / el))
        timers.append(t)
    order = list(range(len(ops)))
    shuf = random.Random(seed)
    for _ in range(rounds):
        shuf.shuffle(order)
        for k in order:
            op = ops[k]
            _set_affinity(op.cpus)
            op.results.append(timers[k].timeit(op.number) / (op.number * op.per) * 1e6)


def stat(res):
    """(median, 25th, 75th percentile)."""
    return float(np.median(res)), float(np.percentile(res, 25)), float(np.percentile(res, 75))


def fmt_stat(res) -> str:
    m, lo, hi = stat(res)
    digits = 4 if m < 0.1 else 3
    return f"{m:.{digits}f} [{lo:.{digits}f}–{hi:.{digits}f}]"


def splitmix64_uniform(seed: int, n: int, lo: float, hi: float) -> np.ndarray:
    """n doubles uniform in [lo, hi) from SplitMix64, bit for bit as bench::SplitMix64 in harness.hpp."""
    mask = (1 << 64) - 1
    state = seed & mask
    out = np.empty(n)
    for i in range(n):
        state = (state + 0x9E3779B97F4A7C15) & mask
        z = state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
        z ^= z >> 31
        out[i] = (z >> 11) * 2.0 ** -53
    return lo + (hi - lo) * out
