"""What the arm and controller processes share: ticks from utime, the URL check, an inbox that loses no message."""

from __future__ import annotations

import ctypes
import ipaddress
import os
import select
import sys
import tempfile
import time
import urllib.parse
from pathlib import Path

import pydrake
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


UDPM_OPTIONS = ("ttl", "recv_buf_size", "transmit_only")


def check_url(url: str) -> None:
    """InputError (one line naming --lcm) unless ``url`` is one LCM opens: memq://, or udpm://GROUP[:PORT][?ttl=N]
    with a multicast IPv4 group, a port in 1..65535 and LCM's own options. Then LCM itself is asked (its
    ``lcm_create``, quietly): DrakeLcm, given a URL LCM cannot open, prints LCM's complaint and falls back to memq
    without a word, and the two processes would never hear each other."""
    expected = "expected udpm://GROUP:PORT?ttl=0 (a multicast group, e.g. 239.255.76.67:7667) or memq://"
    if url.startswith("memq://"):
        return
    if not url.startswith("udpm://"):
        raise InputError(f"--lcm {url!r}: {expected}")
    parts = urllib.parse.urlsplit(url)
    address, _, port = parts.netloc.partition(":")
    if address:
        try:
            if not ipaddress.IPv4Address(address).is_multicast:
                raise InputError(f"--lcm {url!r}: {address} is not a multicast group (224.0.0.0/4); {expected}")
        except ipaddress.AddressValueError as err:
            raise InputError(f"--lcm {url!r}: {address!r} is not an IPv4 address; {expected}") from err
    if port and not (port.isdigit() and 0 < int(port) < 65536):
        raise InputError(f"--lcm {url!r}: port {port!r} is not in 1..65535; {expected}")
    unknown = set(urllib.parse.parse_qs(parts.query)) - set(UDPM_OPTIONS)
    if unknown:
        raise InputError(f"--lcm {url!r}: unknown option {', '.join(sorted(unknown))} (udpm takes "
                         f"{', '.join(UDPM_OPTIONS)})")
    if not 0 <= url_ttl(url) <= 255:
        raise InputError(f"--lcm {url!r}: ttl must be in 0..255")
    said = _quietly(lambda: _vendor_lcm_opens(url))
    if said is not None:
        raise InputError(f"--lcm {url!r}: LCM cannot open it ({said or 'no reason given'}); for udpm on one host "
                         "the multicast group needs a route: `ip route get 239.255.76.67` must name an interface")


def _quietly(call):
    """``call()``'s result, with what C code writes on stderr meanwhile: None if it returns True, else that text."""
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            ok = call()
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        sink.seek(0)
        text = " ".join(sink.read().decode(errors="replace").replace("Error:", "").split())
    return None if ok else text


def _vendor_lcm_opens(url: str) -> bool:
    lib = vendor_lcm()
    instance = lib.drake_vendor_lcm_create(url.encode())
    if not instance:
        return False
    lib.drake_vendor_lcm_destroy(instance)
    return True


class _RecvBuf(ctypes.Structure):  # lcm_recv_buf_t
    _fields_ = [("data", ctypes.c_void_p), ("data_size", ctypes.c_uint32), ("recv_utime", ctypes.c_int64),
                ("lcm", ctypes.c_void_p)]


_HANDLER = ctypes.CFUNCTYPE(None, ctypes.POINTER(_RecvBuf), ctypes.c_char_p, ctypes.c_void_p)


def vendor_lcm() -> ctypes.CDLL:
    """The LCM C library that Drake's wheel ships (its symbols prefixed ``drake_vendor_``), typed for ctypes."""
    lib = ctypes.CDLL(str(Path(pydrake.__file__).parent / "lib" / "libdrake_vendor_lcm.so"))
    lib.drake_vendor_lcm_create.restype = ctypes.c_void_p
    lib.drake_vendor_lcm_create.argtypes = [ctypes.c_char_p]
    lib.drake_vendor_lcm_destroy.argtypes = [ctypes.c_void_p]
    lib.drake_vendor_lcm_subscribe.restype = ctypes.c_void_p
    lib.drake_vendor_lcm_subscribe.argtypes = [ctypes.c_void_p, ctypes.c_char_p, _HANDLER, ctypes.c_void_p]
    lib.drake_vendor_lcm_subscription_set_queue_capacity.argtypes = [ctypes.c_void_p, ctypes.c_int]
    lib.drake_vendor_lcm_handle_timeout.argtypes = [ctypes.c_void_p, ctypes.c_int]
    lib.drake_vendor_lcm_get_fileno.argtypes = [ctypes.c_void_p]
    lib.drake_vendor_lcm_publish.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_void_p, ctypes.c_uint]
    return lib


class Inbox:
    """The messages of one channel, handed to ``handler(data: bytes)`` as ``handle`` runs: every one in order, or
    (``latest_only``) the newest of those that came since the last ``handle``; and ``publish`` on the same bus.

    DrakeLcm's subscription queues one message: on udpm, one that comes while another waits is dropped, so a stream
    of malformed commands would push out the valid one before the handler could judge it, and a controller a tick
    behind would answer the older status. On udpm the inbox is its own LCM
    instance (the same C library, Drake's wheel's) with a queue of ``capacity`` messages, and it publishes a
    preallocated buffer as it is; on memq (one process, the test form) it subscribes on ``lcm`` itself, which
    delivers every message at once (``latest_only`` does not apply: each is handled as it comes)."""

    def __init__(self, lcm: DrakeLcm, channel: str, handler, capacity: int = 100_000, latest_only: bool = False):
        self.lcm, self.handler, self.latest_only = lcm, handler, latest_only
        url = lcm.get_lcm_url()
        self.native = None
        self.latest: bytes | None = None
        if url.startswith("memq://"):
            lcm.Subscribe(channel, handler)
            return
        self.lib = vendor_lcm()
        self.native = self.lib.drake_vendor_lcm_create(url.encode())
        if not self.native:
            raise InputError(f"--lcm {url!r}: LCM cannot open it")

        def receive(buffer, _channel, _user):
            message = buffer.contents
            data = ctypes.string_at(message.data, message.data_size)
            if latest_only:
                self.latest = data
            else:
                handler(data)

        self._receive = _HANDLER(receive)  # kept: the C library holds only its address
        subscription = self.lib.drake_vendor_lcm_subscribe(self.native, channel.encode(), self._receive, None)
        self.lib.drake_vendor_lcm_subscription_set_queue_capacity(subscription, capacity)
        self.fileno = [self.lib.drake_vendor_lcm_get_fileno(self.native)]  # readable when a message is queued

    def handle(self, timeout_s: float, most: int = 10_000) -> int:
        """Wait up to ``timeout_s`` [s] for a message (woken by it: on udpm to the microsecond, on memq to the
        millisecond), then take those queued (``most`` at a time: a flood cannot hold the caller for ever); how many
        came."""
        if self.native is None:
            count = self.lcm.HandleSubscriptions(max(0, int(timeout_s * 1e3)))
            if not count and 0 < timeout_s < 1e-3:
                time.sleep(min(timeout_s, 2e-4))  # no sub-millisecond wait on memq: no spinning either
            return count
        ready, _, _ = select.select(self.fileno, (), (), max(0.0, timeout_s))
        count = 0
        while ready and count < most and self.lib.drake_vendor_lcm_handle_timeout(self.native, 0) > 0:
            count += 1
        if self.latest is not None:
            data, self.latest = self.latest, None
            self.handler(data)
        return count

    def publish(self, channel: str, buffer) -> None:
        """``buffer`` (bytes, or a ctypes array sent in place) on ``channel``."""
        if self.native is None:
            self.lcm.Publish(channel, bytes(buffer))
        else:
            self.lib.drake_vendor_lcm_publish(self.native, channel.encode(), buffer, len(buffer))


def open_lcm(url: str) -> DrakeLcm:
    """DrakeLcm on ``url`` (``check_url`` first: one line naming --lcm if LCM cannot open it); warns on stderr when
    ttl > 0 (LCM has no authentication: anyone on the LAN could command the arm)."""
    check_url(url)
    if url.startswith("udpm://") and url_ttl(url) > 0:
        print(f"afofc: warning: --lcm {url} has ttl={url_ttl(url)}: the messages leave this host, and LCM has no "
              "authentication: anyone on the LAN can read the status and command the arm", file=sys.stderr)
    return DrakeLcm(url)

