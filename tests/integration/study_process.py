"""A study run as a user runs it: the ``afofc`` command in a process group of its own (the client and its Dask
workers), sent a signal once its CSV holds enough finished rows."""

import os
import signal
import subprocess
import sys
import time

from afofc_drake.studies.rows import read_rows


def signal_after_rows(arguments: list[str], csv_path, rows: int, sig: int, timeout: float = 180.0,
                      capture: bool = False) -> subprocess.Popen:
    """Start ``afofc ARGUMENTS``; once ``csv_path`` has ``rows`` complete rows (or ``timeout`` [s] has passed, or
    it ended), send ``sig`` to its whole process group, as a kill or a terminal's Ctrl-C would. Returns the
    process, for the caller to wait on (``capture``: with its stdout and stderr as text pipes)."""
    stream = subprocess.PIPE if capture else subprocess.DEVNULL
    # A process started from a terminal meets Ctrl-C with SIGINT's default action. A test runner started in the
    # background of a script ignores SIGINT, and a child would inherit that, so give the child the default.
    ignored = signal.getsignal(signal.SIGINT) == signal.SIG_IGN
    if ignored:
        signal.signal(signal.SIGINT, signal.default_int_handler)  # a handled signal is reset to default by exec
    try:
        process = subprocess.Popen([sys.executable, "-m", "afofc_drake.cli", *arguments], stdout=stream, stderr=stream,
                                   text=True, start_new_session=True)
    finally:
        if ignored:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
    deadline = time.monotonic() + timeout
    while len(read_rows(csv_path)) < rows and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.05)
    os.killpg(process.pid, sig)
    return process
