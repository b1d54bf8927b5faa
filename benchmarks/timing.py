"""Timing helper shared by the benchmarks (run them as scripts: this folder is then on sys.path)."""

import time


def per_call_us(fn, min_time: float = 0.3) -> float:
    """Mean wall time of ``fn()`` [us] over as many calls as fit in ``min_time`` seconds (after one warm-up)."""
    fn()
    calls, start = 0, time.perf_counter()
    while time.perf_counter() - start < min_time:
        fn()
        calls += 1
    return (time.perf_counter() - start) / calls * 1e6
