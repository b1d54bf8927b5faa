"""What the arm and controller processes share: ticks from utime, the URL check, the timing summary."""

from __future__ import annotations

import sys
import urllib.parse

import numpy as np
from pydrake.lcm import DrakeLcm

from afofc_drake.validation import InputError

DEFAULT_URL = "udpm://239.255.76.67:7667?ttl=0"


def tick_of(utime: int, period: float) -> int:
    """The tick a message's utime [us] names: rounded, as int(t 1e6) lands 1 us short on some ticks."""
    return round(utime * 1e-6 / period)


def utime_of(tick: int, period: float) -> int:
    """[us] the utime Drake's status senders stamp at ``tick`` (int(t 1e6), t = tick ``period`` [s]); ``tick_of``
    reads it back."""
    return int(tick * period * 1e6)


def url_ttl(url: str) -> int:
    """The ttl of a udpm URL (0 when absent: LCM's own default keeps the traffic on the host)."""
    query = urllib.parse.parse_qs(urllib.parse.urlparse(url).query)
    try:
        return int(query.get("ttl", ["0"])[0])
    except ValueError as err:
        raise InputError(f"--lcm {url!r}: ttl must be an integer") from err


def open_lcm(url: str) -> DrakeLcm:
    """DrakeLcm on ``url``; warns on stderr when ttl > 0 (LCM has no authentication: anyone on the LAN could command
    the arm)."""
    if not (url.startswith(("udpm://", "memq://"))):
        raise InputError(f"--lcm {url!r}: expected udpm://GROUP:PORT?ttl=0 or memq://")
    if url.startswith("udpm://") and url_ttl(url) > 0:
        print(f"afofc: warning: --lcm {url} has ttl={url_ttl(url)}: the messages leave this host, and LCM has no "
              "authentication: anyone on the LAN can read the status and command the arm", file=sys.stderr)
    return DrakeLcm(url)


def percentiles_us(samples_s) -> dict:
    """p50, p99 and max [us] of durations [s] (empty: None)."""
    x = np.asarray(samples_s, dtype=float) * 1e6
    if x.size == 0:
        return {"p50_us": None, "p99_us": None, "max_us": None, "count": 0}
    return {"p50_us": float(np.percentile(x, 50)), "p99_us": float(np.percentile(x, 99)), "max_us": float(x.max()),
            "count": int(x.size)}
