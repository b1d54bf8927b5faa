"""What every reference variant shares: the ports it gives the loop, the envelope other parts size from, the
C2 spline of joint knots, the time-based source (exact at any time, held on the controller's tick), the CSV
reader and the joint-limit check."""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder, OutputPort
from pydrake.systems.primitives import MatrixGain, ZeroOrderHold
from pydrake.trajectories import PiecewisePolynomial

from afofc_drake.models.inverse_kinematics import arm_joint_names, arm_limits
from afofc_drake.models.keyed_cache import KeyedCache
from afofc_drake.models.plant_config import make_loop_plant
from afofc_drake.models.robots import payload_body
from afofc_drake.validation import InputError

HOLD_AFTER_END = 1e6  # [s] a trajectory holds its last knot at rest this long after its end (past any run)
ENVELOPE_STEP = 0.002  # [s] the envelope of a spline: its values at this step and at its breaks


@dataclasses.dataclass
class ReferencePorts:
    """What a reference gives the loop. The controller reads ``x_desired`` and ``a_desired`` (held on its tick
    where the loop is sampled); the loggers read ``q_desired`` and ``v_desired`` (the reference at the log's
    time). ``held_initial_values``: ZeroOrderHold name -> its value before its first sample."""

    q_desired: OutputPort  # (n) [rad]
    v_desired: OutputPort  # (n) [rad/s]
    x_desired: OutputPort  # (2n) [rad, rad/s] (q_d, q_d')
    a_desired: OutputPort  # (n) [rad/s^2]
    held_initial_values: dict = dataclasses.field(default_factory=dict)


@dataclasses.dataclass
class Envelope:
    """Per joint, where a reference goes: what the controllers' sizing and the limit checks read."""

    q_min: np.ndarray  # (n) [rad]
    q_max: np.ndarray  # (n) [rad]
    peak_velocity: np.ndarray  # (n) [rad/s] max |q_d'|
    peak_acceleration: np.ndarray  # (n) [rad/s^2] max |q_d''|


PLANTS = KeyedCache("plants")  # plant config text -> its continuous MultibodyPlant (limits, IK, envelopes)


def loop_plant(plant_config):
    """The scenario's arm as a continuous MultibodyPlant, built once per plant config (``PLANTS``)."""
    return PLANTS.get(repr(plant_config), lambda: make_loop_plant(plant_config))


def check_payload_link(field: str, plant_config, name: str) -> None:
    """InputError naming ``field`` where the arm of ``plant_config`` has no link ``name``
    (``models.robots.payload_body``, whose message lists its links)."""
    try:
        payload_body(loop_plant(plant_config), name)
    except InputError as error:
        raise InputError(f"{field}: {error}") from None


def clamped_spline(t, q) -> PiecewisePolynomial:
    """The C2 cubic through knots ``q`` (K, n) at times ``t`` (K) [s], at rest at the first and the last knot,
    then held at rest (a constant segment): q_d' and q_d'' are the derivatives of q_d everywhere."""
    t, q = np.asarray(t, dtype=float), np.asarray(q, dtype=float)
    n = q.shape[1]
    if len(t) == 2:  # one segment: the cubic with zero end velocities
        spline = PiecewisePolynomial.CubicHermite(t, q.T, np.zeros((n, 2)))
    else:
        spline = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(t, q.T, np.zeros((n, 1)), np.zeros((n, 1)))
    return with_rest_after(spline)


def with_rest_after(trajectory: PiecewisePolynomial) -> PiecewisePolynomial:
    """``trajectory`` followed by a constant segment at its last value (zero derivatives): PiecewisePolynomial
    evaluates past its end at the end, where a cubic's q_d'' need not vanish."""
    end = trajectory.end_time()
    last = trajectory.value(end)
    rest = PiecewisePolynomial.ZeroOrderHold([end, end + HOLD_AFTER_END], np.hstack([last, last]))
    trajectory.ConcatenateInTime(rest)  # in place: every caller's trajectory is its own
    return trajectory


def spline_envelope(trajectory: PiecewisePolynomial, end: float) -> Envelope:
    """The envelope of ``trajectory`` over [start, end]: its values at ENVELOPE_STEP and at its breaks."""
    start = trajectory.start_time()
    times = np.union1d(np.arange(start, end, ENVELOPE_STEP), [b for b in trajectory.get_segment_times() if b <= end])
    q = trajectory.vector_values(times)
    v = trajectory.derivative(1).vector_values(times)
    a = trajectory.derivative(2).vector_values(times)
    return Envelope(q.min(axis=1), q.max(axis=1), np.abs(v).max(axis=1), np.abs(a).max(axis=1))


def check_knot_times(where: str, t) -> np.ndarray:
    """Knot times [s]: at least two, finite and increasing."""
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise InputError(f"{where} must hold at least two times [s], got {t.size}")
    if not np.all(np.isfinite(t)):
        raise InputError(f"{where} must be finite")
    steps = np.diff(t)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0)) + 1
        raise InputError(f"{where} must increase: entry {k + 1} ({t[k]:g} s) does not come after {t[k - 1]:g} s")
    return t


def check_within_limits(where: str, plant_config, q_knots, envelope: Envelope, names=None) -> None:
    """A knot beyond a joint's position limit, or a q_d' beyond its velocity limit (from the model file).
    ``names``: what each row of ``q_knots`` is, for the message (default: knot 1, knot 2, ...)."""
    lower, upper, velocity = arm_limits(loop_plant(plant_config))
    q_knots = np.asarray(q_knots, dtype=float)
    for k, q in enumerate(q_knots):
        outside = np.flatnonzero((q < lower - 1e-9) | (q > upper + 1e-9))
        if outside.size:
            j = int(outside[0])
            name = names[k] if names is not None else f"knot {k + 1}"
            raise InputError(f"{where}: {name} takes joint {j + 1} to {q[j]:.4g} rad, beyond its position "
                             f"limits [{lower[j]:.4g}, {upper[j]:.4g}] rad")
    fast = np.flatnonzero(envelope.peak_velocity > velocity)
    if fast.size:
        j = int(fast[0])
        raise InputError(f"{where}: q_d' of joint {j + 1} reaches {envelope.peak_velocity[j]:.4g} rad/s, beyond its "
                         f"velocity limit {velocity[j]:.4g} rad/s")


def read_csv(where: str, file: str, columns_for) -> tuple[np.ndarray, np.ndarray]:
    """(t (K) [s], values (K, m)) from a CSV file with a header: a column ``t`` and the columns that
    ``columns_for(header)`` picks (a list of names, or raises InputError). Each bad cell names its line."""
    path = Path(file)
    if not path.is_file():
        raise InputError(f"{where}.file {file!r}: no such file")
    with path.open(newline="") as stream:
        rows = list(csv.reader(stream))
    if not rows:
        raise InputError(f"{where}.file {file!r}: empty file")
    header = [name.strip() for name in rows[0]]
    if "t" not in header:
        raise InputError(f"{where}.file {file!r}: no column 't' (the time [s]) in its header {header}")
    names = columns_for(header)
    index = [header.index(name) for name in ["t", *names]]
    values = []
    for line, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue
        try:
            values.append([float(row[i]) for i in index])
        except (ValueError, IndexError):
            raise InputError(f"{where}.file {file}:{line}: expected numbers in columns {['t', *names]}, got {row}") \
                from None
    data = np.array(values, dtype=float).reshape(-1, len(index))
    check_knot_times(f"{where}.file {file!r}: column t", data[:, 0])
    return data[:, 0], data[:, 1:]


def joint_columns(where: str, file: str, plant_config, num_joints: int):
    """The columns of the arm's joints in a CSV header: the arm's joint names, or q1..qn."""
    names = arm_joint_names(loop_plant(plant_config))

    def pick(header):
        others = [h for h in header if h != "t"]
        for choice in (names, [f"q{j + 1}" for j in range(num_joints)]):
            if all(c in header for c in choice):
                return choice
        raise InputError(f"{where}.file {file!r}: the arm has {num_joints} joints ({', '.join(names)}); give one "
                         f"column per joint named so or q1..q{num_joints}, got {len(others)} ({', '.join(others)})")
    return pick


def add_time_based(*, source, builder: DiagramBuilder, num_joints: int, sample_period: float,
                   read_before_update: bool) -> ReferencePorts:
    """The ports of a source of time alone whose one output is (q_d, q_d', q_d'') (3n): a Diagram "reference"
    of the source and MatrixGains picking the parts.

    Exact at any time, so the loggers read it directly. A sampled controller (``sample_period`` > 0 before a
    continuous plant) reads it through ZeroOrderHolds (``x_desired_hold``, ``a_desired_hold``) sampled at
    every tick: at the tick's updates it reads the value of the last tick, as it reads the square wave's
    held filter. Before a discrete plant (``read_before_update``) it reads the source itself: the value at
    the tick, before the tick's updates."""
    n = num_joints
    inner = DiagramBuilder()
    block = inner.AddNamedSystem("source", source)

    def pick(name, first, size):
        selector = np.zeros((size, 3 * n))
        selector[:, first:first + size] = np.eye(size)
        gain = inner.AddNamedSystem(name, MatrixGain(selector))
        inner.Connect(block.get_output_port(), gain.get_input_port())
        inner.ExportOutput(gain.get_output_port(), name)

    for name, first, size in (("q_desired", 0, n), ("v_desired", n, n), ("x_desired", 0, 2 * n),
                              ("a_desired", 2 * n, n)):
        pick(name, first, size)
    diagram = Diagram()
    inner.BuildInto(diagram)
    reference = builder.AddNamedSystem("reference", diagram)
    ports = ReferencePorts(**{name: reference.GetOutputPort(name) for name in ("q_desired", "v_desired", "x_desired",
                                                                              "a_desired")})
    if sample_period > 0 and not read_before_update:
        context = reference.CreateDefaultContext()
        for name in ("x_desired", "a_desired"):
            port = getattr(ports, name)
            hold = builder.AddNamedSystem(f"{name}_hold", ZeroOrderHold(sample_period, port.size()))
            builder.Connect(port, hold.get_input_port())
            ports.held_initial_values[hold.get_name()] = port.Eval(context)
            setattr(ports, name, hold.get_output_port())
    return ports
