"""What a process needs to hold a 1 kHz tick on a shared machine, each asked of the system and reported as granted
or not (with why): SCHED_FIFO (``os.sched_setscheduler``), locked memory (``mlockall(MCL_CURRENT | MCL_FUTURE)``
through ctypes: no page fault in the loop), a CPU of its own (``os.sched_setaffinity``), no CPU idle state with an
exit latency (``/dev/cpu_dma_latency`` held at 0 us, the PM QoS request cyclictest makes: an idle core polls instead
of halting, which on a virtual machine leaves the hypervisor and comes back cold at every status), and Python's
garbage collector frozen and off for the loop (``gc.freeze``, ``gc.disable``: no collection pause in a tick). The
grants and the timing's histograms are typed in ``simulation.timing`` (the metrics hold them).
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import gc
import os
import sys

from afofc_drake.simulation.timing import Grant, RealtimeSetup

MCL_CURRENT, MCL_FUTURE = 1, 2  # <sys/mman.h>
CPU_DMA_LATENCY = "/dev/cpu_dma_latency"  # the kernel's PM QoS request for the CPUs' idle exit latency [us]


def request_realtime(priority: int, cpu: int | None) -> RealtimeSetup:
    """Ask for SCHED_FIFO at ``priority`` (1..99), mlockall, ``cpu`` (None: no affinity asked) and a CPU idle exit
    latency of 0 us (held until ``release_realtime``), the first three for every thread of the process (LCM's receive
    thread, started with the subscription, hands the messages over: left a time-shared thread it waits for a loaded
    machine's CPU); never raises: a refusal is a ``Grant`` with its reason."""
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
    latency_request = None
    try:  # the request holds while the file stays open (released by release_realtime)
        latency_request = os.open(CPU_DMA_LATENCY, os.O_WRONLY)
        os.write(latency_request, (0).to_bytes(4, sys.byteorder, signed=True))
        grants.append(Grant("cpu_dma_latency", True, "0 us: idle cores poll while the loop runs"))
    except OSError as err:
        if latency_request is not None:
            os.close(latency_request)
            latency_request = None
        grants.append(Grant("cpu_dma_latency", False, f"{CPU_DMA_LATENCY}: {err.strerror} (needs root, or write "
                                                      "access to it)"))
    return RealtimeSetup(grants, latency_request)


def _threads() -> list[int]:
    """The ids of this process' threads (Linux: /proc/self/task; elsewhere this thread only)."""
    try:
        return sorted(int(tid) for tid in os.listdir("/proc/self/task"))
    except OSError:
        return [0]


def release_realtime(setup: RealtimeSetup | None = None) -> None:
    """Back to SCHED_OTHER, unlocked memory and idle states (``setup``'s latency request closed): the folder's
    writing after the loop needs none of them."""
    if setup is not None and setup.latency_request is not None:
        os.close(setup.latency_request)
        setup.latency_request = None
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


@contextlib.contextmanager
def realtime_loop(setup: RealtimeSetup | None, log, who: str):
    """A process' loop under what ``request_realtime`` granted (``setup``; None: none asked, nothing done): the
    garbage collector off (``no_garbage_collection``), each grant logged as ``<who>: realtime: <grant>``, and on the
    way out, however the loop leaves, SCHED_OTHER, unlocked memory and idle states again (the result and the
    folder's writing need none of them)."""
    if setup is None:
        yield
        return
    try:
        with no_garbage_collection(setup):
            for line in setup.lines():
                log(f"{who}: realtime: {line}")
            yield
    finally:
        release_realtime(setup)
