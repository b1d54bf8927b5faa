"""The controller's messages read and written in place: the status' q (and q') copied from its bytes into
preallocated vectors, the command's utime and torque written into a preallocated message. The LCM types' own
``decode``/``encode`` build a Python object and lists of floats every tick (about 30 us of a tick); these read and
write the same big-endian doubles at the same offsets, so the numbers are the same to the last bit (each writer
checks itself against the type's own ``encode`` when it is built).

A message whose length or fingerprint is not the one expected goes through the type's own ``decode`` (which then
says what is wrong with it): the fast path only takes what that path would have accepted.
"""

from __future__ import annotations

import ctypes
import struct

import numpy as np

SIZES = {"int64_t": 8, "int32_t": 4, "int16_t": 2, "int8_t": 1, "double": 8, "float": 4, "boolean": 1, "byte": 1}
# The message type -> (the field of the measured q, of q') in a status; (the torque, the echoed q or None) in a command.
STATUS_FIELDS = {"lcmt_panda_status": ("joint_position", "joint_velocity"),
                 "lcmt_iiwa_status": ("joint_position_measured", "joint_velocity_estimated")}
COMMAND_FIELDS = {"lcmt_panda_command": ("joint_torque", None), "lcmt_iiwa_command": ("joint_torque", "joint_position")}


def layout(message_type, sizes: dict[str, int]) -> tuple[dict[str, int], int]:
    """(field -> its byte offset, the message's length) of an LCM type of primitives whose arrays have the lengths
    ``sizes`` (dimension field -> value), the 8-byte fingerprint first."""
    offsets, at = {}, 8
    for name, typename, dims in zip(message_type.__slots__, message_type.__typenames__, message_type.__dimensions__):
        if typename not in SIZES:
            raise TypeError(f"{message_type.__name__}.{name}: {typename} is not a primitive")
        count = 1
        for dim in dims or ():
            count *= dim if isinstance(dim, int) else sizes[dim]
        offsets[name] = at
        at += count * SIZES[typename]
    return offsets, at


def size_fields(message_type) -> list[str]:
    """The fields of ``message_type`` that size its arrays (e.g. num_joints), each once, in order."""
    return list(dict.fromkeys(d for dims in message_type.__dimensions__ for d in dims or () if isinstance(d, str)))


def command_template(driver, num_joints: int) -> bytes:
    """A valid command's bytes (utime 0, zero torque) of the driver's command type for ``num_joints``."""
    return driver.command(0, np.zeros(num_joints), np.zeros(num_joints)).encode()


def command_layout(command_type, template: bytes) -> tuple[dict[str, int], dict[str, int]]:
    """(field -> its byte offset, size field -> its value) of a command of ``command_type`` of primitives laid out
    as ``template`` (``command_template``)."""
    message = command_type.decode(template)
    sizes = {d: getattr(message, d) for d in size_fields(command_type)}
    offsets, length = layout(command_type, sizes)
    assert length == len(template), (command_type.__name__, length, len(template))
    return offsets, sizes


class BadMessage(ValueError):
    """A message the controller ignores; ``reason`` is its count's name."""

    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


class StatusReader:
    """``read(data)`` -> the status' utime [us], with its q in ``q`` and q' in ``v`` (both (n), preallocated);
    ``BadMessage("undecodable" | "wrong_num_joints")`` otherwise."""

    def __init__(self, driver, num_joints: int):
        self.driver, self.n = driver, num_joints
        self.q, self.v = np.zeros(num_joints), np.zeros(num_joints)
        self.fast = driver.STATUS_TYPE.__name__ in STATUS_FIELDS
        if self.fast:
            status_type = driver.STATUS_TYPE
            q_field, v_field = STATUS_FIELDS[status_type.__name__]
            offsets, self.length = layout(status_type, dict.fromkeys(size_fields(status_type), num_joints))
            self.fingerprint = status_type._get_packed_fingerprint()
            self.num_joints_at = offsets["num_joints"]
            self.utime_at, self.q_at, self.v_at = offsets["utime"], offsets[q_field], offsets[v_field]

    def read(self, data: bytes) -> int:
        if self.fast and len(data) == self.length and data.startswith(self.fingerprint) \
                and struct.unpack_from(">i", data, self.num_joints_at)[0] == self.n:
            self.q[:] = np.frombuffer(data, ">f8", self.n, self.q_at)
            self.v[:] = np.frombuffer(data, ">f8", self.n, self.v_at)
            return struct.unpack_from(">q", data, self.utime_at)[0]
        try:
            message = self.driver.STATUS_TYPE.decode(data)
        except Exception as err:  # any bytes may arrive: the type says what is wrong
            raise BadMessage("undecodable") from err
        q, v, num_joints = self.driver.status_fields(message)
        if num_joints != self.n or q.size != self.n:
            raise BadMessage("wrong_num_joints")
        self.q[:] = q
        self.v[:] = v if v.size == self.n else 0.0
        return message.utime


class CommandWriter:
    """One preallocated command message (``buffer``, a ctypes array: C code can send it as it is):
    ``write(utime, q, tau)`` puts the status' utime, the torque and, where the type carries it, the measured q in it."""

    def __init__(self, driver, num_joints: int):
        self.driver, n = driver, num_joints
        template = command_template(driver, n)
        self.buffer = (ctypes.c_char * len(template)).from_buffer_copy(template)
        self.fast = driver.COMMAND_TYPE.__name__ in COMMAND_FIELDS
        if self.fast:
            tau_field, q_field = COMMAND_FIELDS[driver.COMMAND_TYPE.__name__]
            offsets, _ = command_layout(driver.COMMAND_TYPE, template)
            self.utime_at = offsets["utime"]
            self.tau = np.frombuffer(self.buffer, ">f8", n, offsets[tau_field])
            self.q = None if q_field is None else np.frombuffer(self.buffer, ">f8", n, offsets[q_field])
            # Itself against the type's own encode, once.
            rng = np.random.default_rng(0)
            q, tau = rng.normal(size=n), rng.normal(size=n)
            self.write(123_456_789, q, tau)
            if bytes(self.buffer) != driver.command(123_456_789, q, tau).encode():
                self.fast = False

    def write(self, utime: int, q: np.ndarray, tau: np.ndarray) -> None:
        if not self.fast:
            data = self.driver.command(utime, q, tau).encode()
            self.buffer = (ctypes.c_char * len(data)).from_buffer_copy(data)
            return
        struct.pack_into(">q", self.buffer, self.utime_at, utime)
        self.tau[:] = tau
        if self.q is not None:
            self.q[:] = q


class CommandScreen:
    """The arm's first look at a command, cheap enough for a flood: ``fingerprint`` (a message without it does not
    decode), and ``read(data)`` -> (utime, torque (n)) for a message of the one length and sizes a valid command has
    (then it decodes, and its sizes fit, as the type's own ``decode`` and the driver's ``command_fields`` would
    say), None for any other (which the caller judges with them)."""

    def __init__(self, driver, num_joints: int):
        self.n = num_joints
        template = command_template(driver, num_joints)
        self.fingerprint, self.length = template[:8], len(template)
        self.fast = driver.COMMAND_TYPE.__name__ in COMMAND_FIELDS
        if self.fast:
            offsets, sizes = command_layout(driver.COMMAND_TYPE, template)
            self.sizes = [(offsets[d], size) for d, size in sizes.items()]  # (offset, the valid size)
            self.utime_at, self.tau_at = offsets["utime"], offsets[COMMAND_FIELDS[driver.COMMAND_TYPE.__name__][0]]

    def read(self, data: bytes) -> tuple[int, np.ndarray] | None:
        if not self.fast or len(data) != self.length or not data.startswith(self.fingerprint):
            return None
        for at, size in self.sizes:
            if struct.unpack_from(">i", data, at)[0] != size:
                return None
        return (struct.unpack_from(">q", data, self.utime_at)[0],
                np.frombuffer(data, ">f8", self.n, self.tau_at).astype(float))
