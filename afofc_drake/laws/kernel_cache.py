"""Where the compiled kernels come from: numba's cache on disk (``cache=True``: next to ``laws/`` or in
``NUMBA_CACHE_DIR``), loaded only where a block calls them, or compiled there once after an install, which the
terminal is told with its duration.

A cached kernel is loaded as numba's dispatcher loads it on a cache hit, less the set-up of numba's whole compiler
target that numba's cache makes first (every typing and lowering registry, about 0.3 s of imports in a fresh process:
what compiling needs, not machine code read from disk, which needs numba's runtime alone). Only a miss sets the
target up, to compile.

A block loads its kernel when it is built (``load``, with arguments of the types it passes), so that a loop's first
evaluation finds it ready; ``warm_kernels`` loads every kernel the systems call, for a process that ticks a
controller in real time. Every caller passes the same types (float64 arrays, int64 index arrays, a bool mask,
Python ints and floats, a bool), so each kernel has one signature whatever the arm, rule base or form.
"""

import sys
import time

import numba

from afofc_drake.laws import driver_kernel, kernel_records


def _warm_calls() -> tuple:
    """(kernel, arguments of the types its system passes) for every kernel the systems call."""
    return (*kernel_records.warm_calls(), driver_kernel.warm_call())


# What the systems call: the fused fuzzy controller (``ControllerLaw``, ``ObservedControllerLaw``), the unfused blocks'
# two laws (their parts are compiled into them), and the driver's tick (``DriverTick``).
HOT = tuple(kernel for kernel, _ in _warm_calls())
_loaded: set = set()  # the kernels loaded in this process
_started = False
_spent = 0.0  # [s] in ``load`` in this process


def seconds_spent() -> float:
    """The seconds this process spent in ``load``, loading kernels from the cache or compiling them."""
    return _spent


def _start_numba() -> None:
    """Set up numba's compiler target (once a process, about 0.3 s; only to compile) without importing scipy.

    numba's CPU target, set up at its first compile (and by numba's own cache load, which ``_load_cached`` skips),
    imports scipy.linalg only to decide whether
    ``np.convolve``/``np.correlate`` may use BLAS (``numba.np.arraymath._HAVE_BLAS``); that import took 0.6 to
    0.7 s of a fresh process's first run here, and no kernel uses those. numba's linear algebra still finds
    scipy where it is used (``numba.np.linalg.ensure_blas`` imports it when such a kernel compiles)."""
    from numba.core.registry import cpu_target

    hide = "scipy.linalg" not in sys.modules
    if hide:
        sys.modules["scipy.linalg"] = None  # an import of scipy.linalg now raises ImportError
    try:
        cpu_target.target_context.refresh()
    finally:
        if hide:
            del sys.modules["scipy.linalg"]


def _load_cached(kernel, args) -> bool:
    """Add ``kernel``'s machine code for the types of ``args`` from numba's cache, as ``Dispatcher.compile`` does on a
    cache hit (numba 0.68), without its ``target_context.refresh()``: the code needs only numba's runtime (NRT,
    initialised here; without it the first allocation crashes). False on a miss, or where this numba's internals
    differ from those (the caller then goes numba's documented way: a call, which loads or compiles)."""
    cache = getattr(kernel, "_cache", None)  # a FunctionCache where cache=True; absent with NUMBA_DISABLE_JIT
    if not numba.__version__.startswith(_FAST_LOAD_NUMBA) or not hasattr(cache, "_load_overload"):
        return False
    from numba.core.compiler_lock import global_compiler_lock
    from numba.core.runtime import rtsys

    signature = tuple(numba.typeof(a) for a in args)
    with global_compiler_lock:
        rtsys.initialize(kernel.targetctx)
        compiled = cache._load_overload(signature, kernel.targetctx)
        if compiled is None or compiled.objectmode:
            return False
        kernel._cache_hits[signature] += 1
        kernel.targetctx.insert_user_function(compiled.entry_point, compiled.fndesc, [compiled.library])
        kernel.add_overload(compiled)
    return True


_FAST_LOAD_NUMBA = "0.68."  # the numba whose dispatcher ``_load_cached`` follows (elsewhere: numba's own load)


def warm_call(kernel) -> tuple:
    """(``kernel``, arguments of the types its system passes), for ``load``: one of ``HOT``."""
    return next(call for call in _warm_calls() if call[0] is kernel)


def load(*calls) -> float:
    """Load kernels from numba's cache (``_load_cached``), or compile them (the first time after an install, or after
    the kernels change) and say so on stderr with the duration: each of ``calls`` is (kernel, arguments of the types
    its system passes), called once; none: every kernel of ``HOT``. Only what a block calls is loaded, once a
    process; returns the seconds it took (0 once loaded)."""
    global _started, _spent
    todo = [(kernel, args) for kernel, args in (calls or _warm_calls()) if kernel not in _loaded]
    if not todo:
        return 0.0
    start = time.perf_counter()
    missing = [kernel for kernel, args in todo if not _load_cached(kernel, args)]
    if missing and not _started:
        _start_numba()
        _started = True
    misses = sum(sum(kernel.stats.cache_misses.values()) for kernel, _ in todo)
    for kernel, args in todo:
        kernel(*args)  # a loaded kernel runs at once; a missing one is loaded or compiled by numba here
        _loaded.add(kernel)
    seconds = time.perf_counter() - start
    _spent += seconds
    compiled = sum(sum(kernel.stats.cache_misses.values()) for kernel, _ in todo) - misses
    if compiled:
        print(f"afofc: compiled the controller kernels ({compiled} of {len(todo)} not in numba's cache) in "
              f"{seconds:.1f} s; later processes load them", file=sys.stderr, flush=True)
    return seconds


def warm_kernels() -> float:
    """Everything a controller's first tick would otherwise wait for: every kernel the systems call, loaded (or
    compiled once, announced). For a process that ticks a controller in real time, before its first tick (the
    kernels' signatures are the same for every scenario). Returns the seconds it took."""
    return load()


def compiled(kernel):
    """The compiled function of ``kernel``'s one signature (loaded first with ``load``), called without the
    dispatcher's type checks: for a block whose arguments' types are fixed when it is built (C-contiguous float64
    and int64 arrays, a bool mask, floats, ints, bools, as its warm-up call passes them)."""
    if len(kernel.signatures) != 1:
        raise RuntimeError(f"{kernel.__name__} has {len(kernel.signatures)} signatures: load it once first")
    return kernel.overloads[kernel.signatures[0]].entry_point
