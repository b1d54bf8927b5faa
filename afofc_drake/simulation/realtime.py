"""What a process needs to hold a 1 kHz tick on a shared machine, each asked of the system and reported as granted
or not (with why): SCHED_FIFO (``os.sched_setscheduler``), locked memory (``mlockall(MCL_CURRENT | MCL_FUTURE)``
through ctypes: no page fault in the loop), a CPU of its own (``os.sched_setaffinity``), and Python's garbage
collector frozen and off for the loop (``gc.freeze``, ``gc.disable``: no collection pause in a tick). And the
timing's histograms (``TimingHistogram``): compute time and lateness per tick, with bin edges and counts.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import dataclasses
import gc
import os

import numpy as np

MCL_CURRENT, MCL_FUTURE = 1, 2  # <sys/mman.h>
# [us] the histograms' bin edges: fine below a tick (1000 us), then coarse; the last bin takes everything above.
EDGES_US = (0, 25, 50, 75, 100, 125, 150, 200, 250, 300, 400, 500, 750, 1000, 1500, 2000, 5000, 10000, float("inf"))


@dataclasses.dataclass
class Grant:
    """One thing asked of the system: whether it was granted, and what (or why not)."""

    name: str  # "sched_fifo", "mlockall", "affinity", "gc"
    granted: bool
    detail: str  # e.g. "priority 80", "CPU 1 of {0, 1}", or the refusal's reason

    def line(self) -> str:
        return f"{self.name}: {'yes' if self.granted else 'no'} ({self.detail})"


@dataclasses.dataclass
class RealtimeSetup:
    """What was asked for the loop, and what it got (``grants``, in the order asked)."""

    grants: list[Grant]

    def lines(self) -> list[str]:
        return [grant.line() for grant in self.grants]

    def to_dict(self) -> dict:
        return {grant.name: {"granted": grant.granted, "detail": grant.detail} for grant in self.grants}


def request_realtime(priority: int, cpu: int | None) -> RealtimeSetup:
    """Ask for SCHED_FIFO at ``priority`` (1..99), mlockall, and ``cpu`` (None: no affinity asked), for every thread
    of the process (LCM's receive thread, started with the subscription, hands the messages over: left a
    time-shared thread it waits for a loaded machine's CPU); never raises: a refusal is a ``Grant`` with its
    reason."""
    grants = []
    threads = _threads()
    try:
        for tid in threads:
            os.sched_setscheduler(tid, os.SCHED_FIFO, os.sched_param(priority))
        grants.append(Grant("sched_fifo", True, f"priority {priority}, {len(threads)} threads"))
    except (OSError, AttributeError) as err:
        grants.append(Grant("sched_fifo", False, f"{type(err).__name__}: {err} (needs root or CAP_SYS_NICE, or an "
                                                 "RLIMIT_RTPRIO of at least the priority)"))
    libc = ctypes.CDLL(ctypes.util.find_library("c"), use_errno=True)
    if libc.mlockall(MCL_CURRENT | MCL_FUTURE) == 0:
        grants.append(Grant("mlockall", True, "MCL_CURRENT | MCL_FUTURE"))
    else:
        errno = ctypes.get_errno()
        grants.append(Grant("mlockall", False, f"{os.strerror(errno)} (needs CAP_IPC_LOCK or an RLIMIT_MEMLOCK as "
                                               "large as the process)"))
    if cpu is None:
        grants.append(Grant("affinity", False, "not asked (--cpu)"))
    else:
        allowed = sorted(os.sched_getaffinity(0))
        try:
            for tid in threads:
                os.sched_setaffinity(tid, {cpu})
            grants.append(Grant("affinity", True, f"CPU {cpu} of {allowed}"))
        except OSError as err:
            grants.append(Grant("affinity", False, f"CPU {cpu} of {allowed}: {err}"))
    return RealtimeSetup(grants)


def _threads() -> list[int]:
    """The ids of this process' threads (Linux: /proc/self/task; elsewhere this thread only)."""
    try:
        return sorted(int(tid) for tid in os.listdir("/proc/self/task"))
    except OSError:
        return [0]


def release_realtime() -> None:
    """Back to SCHED_OTHER and unlocked memory (the folder's writing after the loop needs neither)."""
    for tid in _threads():
        with contextlib.suppress(OSError, AttributeError):
            os.sched_setscheduler(tid, os.SCHED_OTHER, os.sched_param(0))
    libc = ctypes.CDLL(ctypes.util.find_library("c"), use_errno=True)
    libc.munlockall()


@contextlib.contextmanager
def no_garbage_collection(setup: RealtimeSetup | None = None):
    """Collect once, freeze what survives (never scanned again) and keep the collector off inside; restored after.
    Adds a ``gc`` grant to ``setup``."""
    was_enabled = gc.isenabled()
    gc.collect()
    gc.freeze()
    gc.disable()
    if setup is not None:
        setup.grants.append(Grant("gc", True, f"collected, {gc.get_freeze_count()} objects frozen, collector off "
                                              "for the loop"))
    try:
        yield
    finally:
        gc.unfreeze()
        if was_enabled:
            gc.enable()


@dataclasses.dataclass
class TimingHistogram:
    """A duration's distribution over the ticks [us]: ``counts[i]`` samples in [edges_us[i], edges_us[i + 1])."""

    edges_us: list[float]
    counts: list[int]
    count: int
    p50_us: float | None
    p99_us: float | None
    max_us: float | None

    @classmethod
    def of(cls, samples_s) -> TimingHistogram:
        x = np.asarray(samples_s, dtype=float) * 1e6
        counts, _ = np.histogram(x, bins=np.asarray(EDGES_US))
        if x.size == 0:
            return cls(list(EDGES_US), counts.tolist(), 0, None, None, None)
        return cls(list(EDGES_US), counts.tolist(), int(x.size), float(np.percentile(x, 50)),
                   float(np.percentile(x, 99)), float(x.max()))

    def to_dict(self) -> dict:
        # JSON has no infinity: the last edge is written as null (no upper bound).
        return {**dataclasses.asdict(self), "edges_us": [e if np.isfinite(e) else None for e in self.edges_us]}

    def summary(self) -> str:
        if not self.count:
            return "no samples"
        return f"p50 {self.p50_us:.0f}, p99 {self.p99_us:.0f}, max {self.max_us:.0f} us ({self.count} ticks)"

    def bars(self) -> str:
        """One line: each non-empty bin as ``[lo, hi) count``."""
        cells = []
        for lo, hi, c in zip(self.edges_us, self.edges_us[1:], self.counts):
            if c:
                cells.append(f"[{lo:g}, {'inf' if not np.isfinite(hi) else f'{hi:g}'}) {c}")
        return ", ".join(cells) if cells else "empty"
