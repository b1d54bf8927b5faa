"""A generalisation benchmark (issue 43): arms x controllers x sensor sets x model errors, on seeded draws of cases
per arm (a home posture in a stated share of each joint range, a smooth task that starts at rest there), each run
judged as an arm's driver would judge it, on the study engine.

spec (``BenchSpec``, ``load_bench_spec``) -> cases (``draw_cases`` per arm, then ``bench_cases``: each a list of
``--set`` overrides on its controller's base preset, so that ``afofc run BASE --set ...`` replays it exactly)
-> rows (bench.csv, appended as runs finish; a second call runs only what is missing) -> summary (summary.csv,
summary.md, failures.md) and the page (report.html, ``pages.bench_page``).

A run is a success (``judge``) when it finished (status ok), its worst joint's steady RMS error is within the
spec's ``tolerance``, and on every joint, over the whole run, start included (``Smoothness.run_chatter_share``,
``run_torque_rate``, ``torque_rate_limit``), its torque power above the cut-off is within ``chatter`` and the 99th
percentile of its torque rate within the joint's limit (``scenario.smoothness``: the arm's effort limit / 87 ms,
or the arm's own ``smoothness.rate_limit``, e.g. the Panda's 1000 N m/s). A row names the first criterion that
failed (``Reason``).

Throughput (issue 46.3): the runs are submitted arm by arm, and a worker keeps what the references build once per
arm in its process (``diagrams.references.reference_caches``: the arm's plant, the paths' IK, the waypoints'
trajectories; numba's kernels are loaded once per process): each row carries the worker's cache counts after its
run, and the summary says the hit share and the runs per minute.
"""


import dataclasses
import enum
import json
import math
import shlex
import time
import zlib
from pathlib import Path

import numpy as np
import yaml
from pydrake.common.yaml import yaml_dump_typed

from afofc_drake.models.plant_config import PlantConfig, TwoLinkArm
from afofc_drake.results.atomic import write_text_atomic
from afofc_drake.results.files import BENCH_CSV, BENCH_FAILURES, BENCH_SPEC, BENCH_SUMMARY_CSV, BENCH_SUMMARY_MD
from afofc_drake.scenario import Scenario, apply_overrides, check_scenario, load_scenario
from afofc_drake.simulation import Outcome, RunStatus
from afofc_drake.studies.conditions import check_conditions, check_override, sized_overrides
from afofc_drake.studies.engine import engine, one_line, prepare_workers, run_task
from afofc_drake.studies.folder import claim_folder, content_hash
from afofc_drake.studies.progress import Progress
from afofc_drake.studies.rows import Column, RowFile, read_rows
from afofc_drake.studies.spec import load_spec
from afofc_drake.validation import InputError

HALF_PI = math.pi / 2  # [rad] a cosine's phase: a sine component that starts at rest


# ---- spec ---------------------------------------------------------------------------------------

@dataclasses.dataclass
class BenchArm:
    """One arm of the bench."""

    name: str = ""  # its row label, e.g. panda
    plant: PlantConfig = dataclasses.field(default_factory=TwoLinkArm)  # !UrdfArm {file: ...}, !LibraryRobot {...}
    payload: float = 0.0  # [kg] its rated payload: a model error's `payload.mass=rated*F` is F x this
    hand: str = ""  # a frame of the arm for task-space cases (e.g. panda_hand); "" = none on this arm
    set: list[str] = dataclasses.field(default_factory=list)  # its own overrides, e.g. smoothness.rate_limit=[1000.0]


@dataclasses.dataclass
class BenchController:
    """A controller: a base preset (or scenario YAML) and overrides; ``compare`` takes a controller of the any-arm
    compare spec (studies/specs/any-arm.yaml: computed-torque, pd, slotine-li, ...) as it builds it for any arm."""

    base: str = "arm-sines-output-feedback"
    compare: str = ""  # a controller name of studies/specs/any-arm.yaml; its overrides come first
    set: list[str] = dataclasses.field(default_factory=list)


@dataclasses.dataclass
class SinesDraw:
    """Multi-sines ``!Sines``: cosines (phase pi/2, at rest at t = 0) about an offset chosen so that q_d(0) is the
    drawn home; per joint and component an amplitude, per component a frequency, each uniform in its range."""

    weight: float = 1.0  # [-] this kind's share of the cases (the weights are normalised)
    components: int = 2
    amplitude: list[float] = dataclasses.field(default_factory=lambda: [0.03, 0.12])  # [rad] |A| range, random sign
    frequency: list[float] = dataclasses.field(default_factory=lambda: [0.25, 0.5])  # [Hz] range


@dataclasses.dataclass
class WaypointsDraw:
    """Minimum-jerk moves ``!Waypoints`` from the home: each move a step per joint (uniform |step| in its range,
    random sign, kept within the limits) over a time drawn in its range; held at the last knot."""

    weight: float = 1.0  # [-]
    moves: int = 3
    step: list[float] = dataclasses.field(default_factory=lambda: [0.05, 0.25])  # [rad] |step| range
    move_time: list[float] = dataclasses.field(default_factory=lambda: [1.5, 2.5])  # [s] range


@dataclasses.dataclass
class TaskSpaceDraw:
    """Paths of the arm's ``hand`` frame through IK ``!TaskSpace`` from where the hand is at the home (its posture
    the home): a circle through it (radius and period drawn, in a plane drawn among xy, xz, yz) or a line out and
    back (length and time drawn, a uniform direction), at rest at both ends. On an arm with no ``hand``: none."""

    weight: float = 0.0  # [-]
    shapes: list[str] = dataclasses.field(default_factory=lambda: ["circle", "line"])
    radius: list[float] = dataclasses.field(default_factory=lambda: [0.03, 0.08])  # [m] a circle's, range
    length: list[float] = dataclasses.field(default_factory=lambda: [0.05, 0.15])  # [m] a line's, range
    time: list[float] = dataclasses.field(default_factory=lambda: [3.0, 5.0])  # [s] the path's duration, range
    knots: int = 17  # points along a circle (a line: 3)


SHAPES = ("circle", "line")


@dataclasses.dataclass
class CaseDraws:
    """Seeded draws of cases, per arm (its own stream: seed and the arm's name)."""

    count: int = 20  # cases per arm
    seed: int = 0
    home_share: float = 0.5  # [-] homes uniform in this middle share of each joint's range (0.5: the middle half)
    margin: float = 0.05  # [rad] every task keeps this far inside each joint's limits
    velocity_share: float = 0.5  # [-] every task's peak |q_d'| at most this share of each joint's velocity limit
    sines: SinesDraw = dataclasses.field(default_factory=SinesDraw)
    waypoints: WaypointsDraw = dataclasses.field(default_factory=WaypointsDraw)
    task_space: TaskSpaceDraw = dataclasses.field(default_factory=TaskSpaceDraw)


class Combine(str, enum.Enum):
    EACH = "each"  # every sensor set with the first model error, and every other model error with the first sensors
    PRODUCT = "product"  # every sensor set with every model error


@dataclasses.dataclass
class BenchSpec:
    """See specs/bench/default.yaml."""

    set: list[str] = dataclasses.field(default_factory=list)  # overrides for every run (after the controller's)
    duration: float = 8.0  # [s]
    steady_start: float = 4.0  # [s]
    tolerance: float = 0.01  # [rad] the worst joint's steady RMS error of a success
    chatter: float = 0.05  # [-] every joint's torque power above the cut-off, whole run, of a success
    arms: list[BenchArm] = dataclasses.field(default_factory=list)
    controllers: dict[str, BenchController] = dataclasses.field(default_factory=dict)
    sensors: dict[str, list[str]] = dataclasses.field(default_factory=lambda: {"ideal": []})
    errors: dict[str, list[str]] = dataclasses.field(default_factory=lambda: {"none": []})
    combine: str = "each"  # see Combine
    cases: CaseDraws = dataclasses.field(default_factory=CaseDraws)
    run_timeout: float = 0.0  # [s] each run's wall budget (status timeout past it); 0 = none


def _range(where: str, values: list[float], low: float = 0.0) -> None:
    if len(values) != 2 or not (low <= values[0] <= values[1]) or not all(map(math.isfinite, values)):
        raise InputError(f"{where} must be [low, high] with {low:g} <= low <= high, got {values!r}")


def validate_spec(spec: BenchSpec, where: str) -> None:
    """Every field, one line naming the first bad one (before any run)."""
    if not spec.arms:
        raise InputError(f"{where}: arms: name at least one arm")
    if not spec.controllers:
        raise InputError(f"{where}: controllers: name at least one controller")
    names = [a.name for a in spec.arms]
    for k, arm in enumerate(spec.arms):
        if not arm.name or not arm.name.replace("-", "").replace("_", "").isalnum():
            raise InputError(f"{where}: arms[{k}].name must be a word (letters, digits, - and _), got {arm.name!r}")
        if names.count(arm.name) > 1:
            raise InputError(f"{where}: arms[{k}].name {arm.name!r} is given twice")
        if not (arm.payload >= 0 and math.isfinite(arm.payload)):
            raise InputError(f"{where}: arms[{k}].payload must be >= 0 [kg], got {arm.payload!r}")
        for item in arm.set:
            check_override(item, f"{where}: arms[{k}].set")
    compare = None
    for name, c in spec.controllers.items():
        for item in c.set:
            check_override(item, f"{where}: controllers.{name}.set")
        if c.compare:
            compare = compare or _compare_controllers()
            if c.compare not in compare:
                raise InputError(f"{where}: controllers.{name}.compare: {c.compare!r} is none of the any-arm compare "
                                 f"spec's controllers ({', '.join(compare)})")
    for item in spec.set:
        check_override(item, f"{where}: set")
    if not spec.sensors:
        raise InputError(f"{where}: sensors: name at least one sensor set (ideal: [])")
    if not spec.errors:
        raise InputError(f"{where}: errors: name at least one model error (none: [])")
    check_conditions(spec.sensors, f"{where}: sensors")
    check_conditions({k: [_unrated(i) for i in v] for k, v in spec.errors.items()}, f"{where}: errors")
    if spec.combine not in {c.value for c in Combine}:
        raise InputError(f"{where}: combine must be one of {', '.join(c.value for c in Combine)}, got "
                         f"{spec.combine!r}")
    if not (spec.duration > 0 and 0 <= spec.steady_start < spec.duration):
        raise InputError(f"{where}: steady_start must be in [0, duration) and duration > 0, got "
                         f"{spec.steady_start!r}, {spec.duration!r}")
    if not spec.tolerance > 0:
        raise InputError(f"{where}: tolerance must be > 0 [rad], got {spec.tolerance!r}")
    if not (0 < spec.chatter <= 1):
        raise InputError(f"{where}: chatter must be in (0, 1], got {spec.chatter!r}")
    if not spec.run_timeout >= 0:
        raise InputError(f"{where}: run_timeout must be >= 0 [s] (0: none), got {spec.run_timeout!r}")
    d = spec.cases
    if not (isinstance(d.count, int) and d.count >= 1):
        raise InputError(f"{where}: cases.count must be >= 1, got {d.count!r}")
    if not (0 < d.home_share <= 1):
        raise InputError(f"{where}: cases.home_share must be in (0, 1], got {d.home_share!r}")
    if not d.margin >= 0:
        raise InputError(f"{where}: cases.margin must be >= 0 [rad], got {d.margin!r}")
    if not (0 < d.velocity_share <= 1):
        raise InputError(f"{where}: cases.velocity_share must be in (0, 1], got {d.velocity_share!r}")
    if not (d.sines.weight >= 0 and d.waypoints.weight >= 0 and d.sines.weight + d.waypoints.weight
            + max(d.task_space.weight, 0) > 0):
        raise InputError(f"{where}: cases.sines.weight, cases.waypoints.weight and cases.task_space.weight must be "
                         ">= 0, not all 0")
    if d.sines.components < 1:
        raise InputError(f"{where}: cases.sines.components must be >= 1, got {d.sines.components!r}")
    _range(f"{where}: cases.sines.amplitude", d.sines.amplitude)
    _range(f"{where}: cases.sines.frequency", d.sines.frequency, low=1e-9)
    if d.waypoints.moves < 1:
        raise InputError(f"{where}: cases.waypoints.moves must be >= 1, got {d.waypoints.moves!r}")
    _range(f"{where}: cases.waypoints.step", d.waypoints.step)
    _range(f"{where}: cases.waypoints.move_time", d.waypoints.move_time, low=1e-9)
    ts = d.task_space
    if not ts.weight >= 0:
        raise InputError(f"{where}: cases.task_space.weight must be >= 0, got {ts.weight!r}")
    if not ts.shapes or any(shape not in SHAPES for shape in ts.shapes):
        raise InputError(f"{where}: cases.task_space.shapes must be some of {', '.join(SHAPES)}, got {ts.shapes!r}")
    _range(f"{where}: cases.task_space.radius", ts.radius, low=1e-9)
    _range(f"{where}: cases.task_space.length", ts.length, low=1e-9)
    _range(f"{where}: cases.task_space.time", ts.time, low=1e-9)
    if ts.knots < 5:
        raise InputError(f"{where}: cases.task_space.knots must be >= 5, got {ts.knots!r}")


def load_bench_spec(path=None, text: str | None = None) -> BenchSpec:
    """A bench spec file (or its ``text``), every field checked: InputError in one line naming the field."""
    spec = load_spec(BenchSpec, "bench spec", path, text)
    validate_spec(spec, str(path) if text is None else "bench spec")
    return spec


def _compare_controllers() -> dict[str, list[str]]:
    from afofc_drake.studies.compare import ANY_ARM_SPEC, load_compare_spec

    return load_compare_spec(ANY_ARM_SPEC).controllers


# `field=rated*F`: F x the arm's rated payload [kg] (one value), the bench's own sizing beside compare's
RATED = "rated*"


def _unrated(item: str) -> str:
    key, _, value = item.partition("=")
    return f"{key}=0.0" if value.replace(" ", "").startswith(RATED) else item


def _rated(item: str, arm: BenchArm) -> str:
    key, _, value = item.partition("=")
    value = value.replace(" ", "")
    if not value.startswith(RATED):
        return item
    return f"{key.strip()}={float(value[len(RATED):]) * arm.payload!r}"


# ---- draws --------------------------------------------------------------------------------------

@dataclasses.dataclass
class Draw:
    """One drawn case of an arm: its home [rad] and its task (a reference config as its YAML flow text)."""

    case: int
    kind: str  # "sines", "waypoints" or "task_space"
    home: list[float]
    reference: str  # the `reference=` override's value
    values: dict  # the drawn numbers (JSON in the row)


def _flow(value) -> str:
    """A value as one line of YAML flow, every float as its repr (exact)."""
    return yaml.safe_dump(value, default_flow_style=True, width=math.inf).strip()


def plant_text(plant) -> str:
    """A plant config as the `plant=` override's flow text, e.g. !UrdfArm {file: ..., joints: [], gravity: 9.81}."""
    return f"!{type(plant).__name__} {_flow(dataclasses.asdict(plant))}"


def arm_limits_of(plant) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """[rad], [rad], [rad/s] the arm's position limits and velocity limits (the model file's)."""
    from afofc_drake.diagrams.references.common import loop_plant
    from afofc_drake.models.inverse_kinematics import arm_limits

    lower, upper, velocity = arm_limits(loop_plant(plant))
    return np.asarray(lower, float), np.asarray(upper, float), np.asarray(velocity, float)


def arm_rng(seed: int, arm: str) -> np.random.Generator:
    """The arm's own stream: adding an arm leaves the others' draws as they were."""
    return np.random.default_rng([seed, zlib.crc32(arm.encode())])


def draw_home(rng: np.random.Generator, lower, upper, share: float) -> np.ndarray:
    """[rad] uniform in the middle ``share`` of each joint's range [lower, upper]."""
    centre, half = (lower + upper) / 2, share * (upper - lower) / 2
    return centre + half * rng.uniform(-1.0, 1.0, size=centre.size)


def draw_sines(rng, home, lower, upper, velocity, draws: CaseDraws) -> tuple[dict, dict]:
    """(the !Sines mapping, its drawn values): q_d(0) = home, at rest; within [lower + margin, upper - margin] and
    velocity_share x the velocity limits (each joint's amplitudes scaled down together where they would not be)."""
    s, n = draws.sines, home.size
    freq = rng.uniform(*s.frequency, size=s.components)
    amp = rng.uniform(*s.amplitude, size=(s.components, n)) * rng.choice([-1.0, 1.0], size=(s.components, n))
    reach = np.abs(amp).sum(axis=0)  # q_d stays within home +- 2 x this (offset = home - sum A)
    room = np.minimum(home - lower, upper - home) - draws.margin
    speed = (2 * np.pi * freq[:, None] * np.abs(amp)).sum(axis=0)
    scale = np.minimum(1.0, np.minimum(np.maximum(room, 0.0) / (2 * reach),
                                       draws.velocity_share * velocity / np.maximum(speed, 1e-12)))
    amp = amp * scale
    offset = home - amp.sum(axis=0)
    config = {"offset": offset.tolist(), "components": [
        {"amplitude": amp[k].tolist(), "frequency": float(freq[k]), "phase": [HALF_PI] * n}
        for k in range(s.components)]}
    return config, {"frequency": freq.round(4).tolist(), "amplitude": np.abs(amp).max(axis=1).round(4).tolist()}


# the minimum-jerk move's peak speed over (step / move time): 30 s^2 (1 - s)^2 at s = 1/2
MIN_JERK_PEAK = 1.875


def draw_waypoints(rng, home, lower, upper, velocity, draws: CaseDraws) -> tuple[dict, dict]:
    """(the !Waypoints mapping, its drawn values): minimum-jerk moves from home, each knot within
    [lower + margin, upper - margin] and each move's peak speed within velocity_share x the limits."""
    w = draws.waypoints
    q, t = [home], [0.0]
    for _ in range(w.moves):
        duration = float(rng.uniform(*w.move_time))
        step = rng.uniform(*w.step, size=home.size) * rng.choice([-1.0, 1.0], size=home.size)
        fastest = draws.velocity_share * velocity * duration / MIN_JERK_PEAK
        step = np.clip(step, -fastest, fastest)
        q.append(np.clip(q[-1] + step, lower + draws.margin, upper - draws.margin))
        t.append(t[-1] + duration)
    config = {"q": [row.tolist() for row in q], "t": t, "shape": "minimum_jerk"}
    return config, {"move_time": np.diff(t).round(3).tolist(),
                    "step": np.abs(np.diff(q, axis=0)).max(axis=1).round(4).tolist()}


def draw_task_space(rng, home, arm: BenchArm, draws: CaseDraws) -> tuple[dict, dict]:
    """(the !TaskSpace mapping, its drawn values): a path of ``arm.hand`` that starts where the hand is at
    ``home`` (the IK's posture), out and back to it."""
    from afofc_drake.diagrams.references.common import loop_plant
    from afofc_drake.models.inverse_kinematics import frame_positions

    ts = draws.task_space
    start = frame_positions(loop_plant(arm.plant), arm.hand, [home])[0]
    shape = ts.shapes[int(rng.integers(len(ts.shapes)))]
    duration = float(rng.uniform(*ts.time))
    if shape == "circle":
        radius = float(rng.uniform(*ts.radius))
        a, b = [(0, 1), (0, 2), (1, 2)][int(rng.integers(3))]
        theta = np.linspace(0.0, 2 * np.pi, ts.knots)
        u, v = np.zeros(3), np.zeros(3)
        u[a], v[b] = 1.0, 1.0
        points = start + radius * (np.outer(np.cos(theta) - 1.0, u) + np.outer(np.sin(theta), v))
        t = np.linspace(0.0, duration, ts.knots)
        values = {"shape": shape, "radius": round(radius, 4), "plane": "xyz"[a] + "xyz"[b], "time": round(duration, 3)}
    else:
        length = float(rng.uniform(*ts.length))
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        points = np.array([start, start + length * direction, start])
        t = np.array([0.0, duration / 2, duration])
        values = {"shape": shape, "length": round(length, 4), "time": round(duration, 3)}
    config = {"frame": arm.hand, "points": points.tolist(), "t": t.tolist(), "orientation": "free",
              "posture": home.tolist()}
    return config, values


KINDS = {"sines": "!Sines", "waypoints": "!Waypoints", "task_space": "!TaskSpace"}


def draw_cases(arm: BenchArm, draws: CaseDraws) -> list[Draw]:
    """The arm's ``draws.count`` cases, from its own seeded stream: each a home in the middle ``home_share`` of
    every joint's range and a smooth task that starts at rest there, kind by the weights (task-space paths only on
    an arm with a ``hand``)."""
    lower, upper, velocity = arm_limits_of(arm.plant)
    if not (np.all(np.isfinite(lower)) and np.all(np.isfinite(upper))):
        raise InputError(f"arm {arm.name}: every joint needs position limits to draw homes in its range")
    rng = arm_rng(draws.seed, arm.name)
    kinds, weights = ["sines", "waypoints"], [draws.sines.weight, draws.waypoints.weight]
    if draws.task_space.weight > 0 and arm.hand:  # (a spec without them draws as before they existed)
        kinds, weights = kinds + ["task_space"], weights + [draws.task_space.weight]
    weights = np.asarray(weights, dtype=float)
    if not weights.sum() > 0:  # only task-space paths asked for, and this arm has no hand: joint tasks, evenly
        weights = np.ones(2)
    out = []
    for case in range(draws.count):
        kind = kinds[int(rng.choice(len(kinds), p=weights / weights.sum()))]
        home = draw_home(rng, lower, upper, draws.home_share)
        if kind == "sines":
            config, values = draw_sines(rng, home, lower, upper, velocity, draws)
        elif kind == "waypoints":
            config, values = draw_waypoints(rng, home, lower, upper, velocity, draws)
        else:
            config, values = draw_task_space(rng, home, arm, draws)
        out.append(Draw(case, kind, home.tolist(), f"{KINDS[kind]} {_flow(config)}", values))
    return out


# ---- cases --------------------------------------------------------------------------------------

@dataclasses.dataclass
class BenchCase:
    """One run of the bench: its names, its draw, and the overrides on ``base`` that make it (its replay)."""

    run: str  # arm/controller/sensors/error/case
    arm: str
    controller: str
    sensors: str
    error: str
    draw: Draw
    base: str
    overrides: list[str]
    scenario: Scenario | None  # None where it cannot apply to the arm (``message`` says why)
    message: str = ""

    def replay(self, out: str = "") -> str:
        """The one command that runs exactly this case: ``afofc run BASE --set ... --out OUT``."""
        sets = " ".join(f"--set {shlex.quote(item)}" for item in self.overrides)
        return f"afofc run {shlex.quote(self.base)} {sets} --out {shlex.quote(out or 'runs/' + self.run.replace('/', '-'))}"


def pairs(spec: BenchSpec) -> list[tuple[str, str]]:
    """(sensor set, model error) of every run of a case (``Combine``)."""
    sensors, errors = list(spec.sensors), list(spec.errors)
    if spec.combine == Combine.PRODUCT:
        return [(s, e) for s in sensors for e in errors]
    return [(s, errors[0]) for s in sensors] + [(sensors[0], e) for e in errors[1:]]


def bench_cases(spec: BenchSpec, draws: dict[str, list[Draw]] | None = None) -> list[BenchCase]:
    """Every run, arm by arm, each checked (a case that cannot apply is a case with its message, a row n/a)."""
    compare = _compare_controllers() if any(c.compare for c in spec.controllers.values()) else {}
    draws = draws or {arm.name: draw_cases(arm, spec.cases) for arm in spec.arms}
    out = []
    for arm in spec.arms:
        for name, controller in spec.controllers.items():
            for draw in draws[arm.name]:
                first = [f"plant={plant_text(arm.plant)}", f"reference={draw.reference}",
                         f"duration={spec.duration!r}", f"steady_start={spec.steady_start!r}"]
                for sensors, error in pairs(spec):
                    run = f"{arm.name}/{name}/{sensors}/{error}/{draw.case:03d}"
                    rest = [*(compare.get(controller.compare, []) if controller.compare else []), *controller.set,
                            *spec.set, *arm.set, *spec.sensors[sensors], *[_rated(i, arm) for i in spec.errors[error]]]
                    try:
                        start = load_scenario(controller.base, first)
                        overrides = first + sized_overrides(start, rest)
                        scenario = check_scenario(apply_overrides(start, overrides[len(first):]))
                        message = ""
                    except InputError as err:
                        overrides, scenario, message = first + rest, None, str(err)
                    out.append(BenchCase(run, arm.name, name, sensors, error, draw, controller.base, overrides,
                                         scenario, message))
    return out


# ---- the success rule ---------------------------------------------------------------------------

class Reason(str, enum.Enum):
    """Why a run is not a success: the first criterion it fails, in this order."""

    SUCCESS = "success"
    NOT_FINISHED = "not finished"  # its status is not ok (failed, lost, timeout, n/a: the status says)
    TRACKING = "tracking"  # its worst joint's steady RMS error passes the tolerance
    CHATTER = "chatter"  # some joint's torque power above the cut-off, whole run, passes the spec's share
    TORQUE_RATE = "torque rate"  # some joint's 99th-percentile torque rate, whole run, passes its limit

    def __str__(self) -> str:
        return self.value


@dataclasses.dataclass
class Judged:
    reason: Reason
    steady_rms: float  # [rad] the worst joint's
    chatter: float  # [-] the worst joint's whole-run share
    rate_ratio: float  # [-] max_j run_torque_rate_j / torque_rate_limit_j

    @property
    def success(self) -> bool:
        return self.reason == Reason.SUCCESS


def _worst(values) -> float:
    values = [float(v) for v in (values or [])]
    return max(values) if values and all(math.isfinite(v) for v in values) else math.nan


def judge(outcome: Outcome, tolerance: float, chatter: float) -> Judged:
    """The success rule (module docstring) on a run's outcome; a figure a run lacks fails its criterion."""
    m, s = outcome.metrics, outcome.metrics.smoothness
    rms = _worst(m.steady_rms_error)
    share = _worst(s.run_chatter_share if s else None)
    if s and s.run_torque_rate and s.torque_rate_limit:
        ratio = _worst([r / lim for r, lim in zip(s.run_torque_rate, s.torque_rate_limit)])
    else:
        ratio = math.nan
    if outcome.status != RunStatus.OK:
        reason = Reason.NOT_FINISHED
    elif not rms <= tolerance:
        reason = Reason.TRACKING
    elif not share <= chatter:
        reason = Reason.CHATTER
    elif not ratio <= 1.0:
        reason = Reason.TORQUE_RATE
    else:
        reason = Reason.SUCCESS
    return Judged(reason, rms, share, ratio)


# ---- rows ---------------------------------------------------------------------------------------

def _g(value) -> str:
    return f"{float(value):.6g}"


CACHE_KEYS = ("plants_hits", "plants_misses", "waypoints_hits", "waypoints_misses")

COLUMNS = [Column(name, name) for name in ("run", "arm", "controller", "sensors", "error", "case", "kind")] + [
    Column("home", "home"), Column("task", "task"), Column("status", "status"),
    Column("steady_rms", "steady_rms", _g), Column("chatter", "chatter", _g), Column("rate_ratio", "rate_ratio", _g),
    Column("success", "success"), Column("reason", "reason"), Column("wall_time_s", "wall_time_s", "{:.3g}".format),
    Column("cpu_s", "cpu_s", "{:.3g}".format), *[Column(k, k) for k in CACHE_KEYS], Column("message", "message"), Column("replay", "replay")]


def row_values(case: BenchCase, outcome: Outcome, judged: Judged, caches: dict) -> dict:
    return {"run": case.run, "arm": case.arm, "controller": case.controller, "sensors": case.sensors,
            "error": case.error, "case": case.draw.case, "kind": case.draw.kind,
            "home": json.dumps([round(v, 4) for v in case.draw.home]), "task": json.dumps(case.draw.values),
            "status": outcome.status, "steady_rms": judged.steady_rms, "chatter": judged.chatter,
            "rate_ratio": judged.rate_ratio, "success": int(judged.success), "reason": judged.reason,
            "wall_time_s": outcome.task_wall_s, **{k: caches.get(k, "") for k in ("cpu_s", *CACHE_KEYS)},
            "message": outcome.message, "replay": case.replay()}


def bench_task(scenario, run_timeout: float | None) -> tuple[Outcome, dict]:
    """On a worker: one run (``engine.run_task``), and the worker's reference cache counts after it."""
    from afofc_drake.diagrams.references import reference_caches

    cpu = time.process_time()
    outcome = run_task(scenario, run_timeout, False)
    stats = {"cpu_s": time.process_time() - cpu}  # [s] the worker's CPU time: the run's cost on an idle core
    for cache in reference_caches():
        stats.update(cache.stats())
    return outcome, stats


# ---- summary ------------------------------------------------------------------------------------

SUMMARY_HEAD = ["arm", "controller", "sensors", "error", "runs", "success", "success_rate", "steady_rms_median",
                "steady_rms_worst", "chatter_median", "chatter_worst", "rate_ratio_median", "rate_ratio_worst",
                "tracking", "chatter_fails", "torque_rate", "not_finished"]


def _f(row, key) -> float:
    try:
        return float(row[key])
    except (TypeError, ValueError):
        return math.nan


def spec_order(spec: BenchSpec) -> list[tuple[str, str, str, str]]:
    """(arm, controller, sensors, error) of every group, in the spec's order."""
    return [(a.name, c, s, e) for a in spec.arms for c in spec.controllers for s, e in pairs(spec)]


def summary_rows(rows: list[dict], order: list[tuple] | None = None) -> list[dict]:
    """One row per arm x controller x sensor set x model error: in ``order`` (``spec_order``), then any other
    group in the order its rows first appear."""
    groups: dict[tuple, list[dict]] = {key: [] for key in order or []}
    for r in rows:
        groups.setdefault((r["arm"], r["controller"], r["sensors"], r["error"]), []).append(r)
    groups = {key: group for key, group in groups.items() if group}
    out = []
    for (arm, controller, sensors, error), group in groups.items():
        def stat(key, fn, group=group):
            values = [v for v in (_f(r, key) for r in group) if math.isfinite(v)]
            return float(fn(values)) if values else math.nan

        wins = sum(int(r["success"]) for r in group)
        reasons = [r["reason"] for r in group]
        out.append({"arm": arm, "controller": controller, "sensors": sensors, "error": error, "runs": len(group),
                    "success": wins, "success_rate": wins / len(group),
                    "steady_rms_median": stat("steady_rms", np.median), "steady_rms_worst": stat("steady_rms", max),
                    "chatter_median": stat("chatter", np.median), "chatter_worst": stat("chatter", max),
                    "rate_ratio_median": stat("rate_ratio", np.median), "rate_ratio_worst": stat("rate_ratio", max),
                    "tracking": reasons.count(Reason.TRACKING.value), "chatter_fails": reasons.count(
                        Reason.CHATTER.value), "torque_rate": reasons.count(Reason.TORQUE_RATE.value),
                    "not_finished": reasons.count(Reason.NOT_FINISHED.value)})
    return out


def _cell(value) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def summary_csv(summary: list[dict]) -> str:
    return ",".join(SUMMARY_HEAD) + "\n" + "".join(",".join(_cell(s[k]) for k in SUMMARY_HEAD) + "\n"
                                                   for s in summary)


def throughput(rows: list[dict], wall_s: float | None = None) -> dict:
    """Runs per minute (of this call's wall time when given, and per worker from the runs' own wall times), and the
    most hits and misses any worker's reference caches reported (cumulative in a worker: its misses are what it
    built, its hits what it reused)."""
    walls = [v for v in (_f(r, "wall_time_s") for r in rows) if math.isfinite(v)]
    cpus = [v for v in (_f(r, "cpu_s") for r in rows) if math.isfinite(v)]

    def most(key):
        return int(max((v for v in (_f(r, key) for r in rows) if math.isfinite(v)), default=0))

    return {"runs": len(rows), "run_wall_median_s": float(np.median(walls)) if walls else math.nan,
            "runs_per_worker_minute": 60.0 / float(np.mean(walls)) if walls else math.nan,
            "runs_per_cpu_minute": 60.0 / float(np.mean(cpus)) if cpus else math.nan,
            "runs_per_minute": len(rows) / wall_s * 60.0 if wall_s else math.nan,
            **{key: most(key) for key in CACHE_KEYS}}


def summary_markdown(summary: list[dict], spec: BenchSpec, speed: dict) -> str:
    """The success table (per arm x controller x sensor set x model error), then the throughput line."""
    head = ["arm", "controller", "sensors", "error", "success", "steady RMS median / worst [rad]",
            "chatter median / worst", "rate / limit median / worst", "failed: tracking, chatter, rate, unfinished"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in summary:
        lines.append(f"| {s['arm']} | {s['controller']} | {s['sensors']} | {s['error']} | {s['success']} of "
                     f"{s['runs']} ({100 * s['success_rate']:.0f} %) | {s['steady_rms_median']:.2g} / "
                     f"{s['steady_rms_worst']:.2g} | {100 * s['chatter_median']:.1f} % / {100 * s['chatter_worst']:.1f} "
                     f"% | {s['rate_ratio_median']:.2g} / {s['rate_ratio_worst']:.2g} | {s['tracking']}, "
                     f"{s['chatter_fails']}, {s['torque_rate']}, {s['not_finished']} |")
    total = sum(s["runs"] for s in summary)
    wins = sum(s["success"] for s in summary)
    lines += ["", f"Success: {wins} of {total} runs. A success: status ok, worst steady RMS <= {spec.tolerance:g} rad, "
              f"every joint over the whole run <= {100 * spec.chatter:g} % of its torque power above the cut-off and "
              f"its 99th-percentile torque rate within its limit. Throughput: {speed['runs_per_worker_minute']:.3g} "
              f"runs per minute per worker (median run {speed['run_wall_median_s']:.3g} s), "
              f"{speed['runs_per_cpu_minute']:.3g} per minute of one core's CPU time"
              + (f", {speed['runs_per_minute']:.3g} runs per minute in the last call" if math.isfinite(
                  speed["runs_per_minute"]) else "")
              + f"; a worker's reference caches at most: {speed['waypoints_hits']} waypoint trajectories reused, "
              f"{speed['waypoints_misses']} built, {speed['plants_hits']} arm plants reused, "
              f"{speed['plants_misses']} built."]
    return "\n".join(lines) + "\n"


def failures_markdown(rows: list[dict]) -> str:
    """Every run that is not a success, with its reason and its replay command."""
    bad = [r for r in rows if r["success"] != "1"]
    lines = [f"{len(bad)} of {len(rows)} runs are not a success.", ""]
    for r in sorted(bad, key=lambda r: r["run"]):
        lines += [f"- `{r['run']}` ({r['kind']}): {r['reason']}, status {r['status']}, steady RMS "
                  f"{_f(r, 'steady_rms'):.3g} rad, chatter {100 * _f(r, 'chatter'):.1f} %, rate/limit "
                  f"{_f(r, 'rate_ratio'):.3g}" + (f"; {r['message']}" if r["message"] else ""),
                  f"  `{r['replay']}`"]
    return "\n".join(lines) + "\n"


# ---- the bench ----------------------------------------------------------------------------------

@dataclasses.dataclass
class BenchSummary:
    folder: Path
    total: int
    skipped: int  # already in bench.csv
    ran: int
    wall_s: float


def spec_digest(cases: list[BenchCase]) -> str:
    return content_hash(part for c in cases for part in (c.run, c.base, *c.overrides))


def write_results(folder: Path, spec: BenchSpec, wall_s: float | None = None) -> list[dict]:
    """summary.csv, summary.md, failures.md and report.html from bench.csv; the summary rows."""
    from afofc_drake.pages.bench_page import write_bench_page

    rows = read_rows(folder / BENCH_CSV)
    summary = summary_rows(rows, spec_order(spec))
    speed = throughput(rows, wall_s)
    write_text_atomic(folder / BENCH_SUMMARY_CSV, summary_csv(summary))
    write_text_atomic(folder / BENCH_SUMMARY_MD, summary_markdown(summary, spec, speed))
    write_text_atomic(folder / BENCH_FAILURES, failures_markdown(rows))
    write_bench_page(folder, rows, spec.tolerance, spec.chatter)
    return summary


def run_bench(spec: BenchSpec, folder, workers: int | None = None, scheduler: str | None = None, client=None,
              progress: Progress | None = None, cases: list[BenchCase] | None = None) -> BenchSummary:
    """Run every case of ``spec`` not yet in ``folder/bench.csv``, appending each row as it finishes (a case that
    cannot apply is a row at once), then write the summary and the page."""
    cases = cases if cases is not None else bench_cases(spec)
    folder = Path(folder)
    claim_folder(folder, BENCH_SPEC, spec_digest(cases), yaml_dump_typed(spec), "bench")
    rows = RowFile(folder / BENCH_CSV, COLUMNS)
    todo = [c for c in cases if c.run not in rows.done]
    if progress:
        progress.start(len(cases), len(cases) - len(todo))
    start = time.perf_counter()

    def done(case: BenchCase, outcome: Outcome, caches: dict) -> None:
        judged = judge(outcome, spec.tolerance, spec.chatter)
        rows.append(row_values(case, outcome, judged, caches))
        if progress:
            progress.update(case.run, str(outcome.status), str(judged.reason))

    for case in [c for c in todo if c.scenario is None]:
        done(case, Outcome(None, RunStatus.NOT_APPLICABLE, case.message), {})
    runnable = [c for c in todo if c.scenario is not None]
    with engine(client, workers, scheduler, needed=bool(runnable)) as running:
        if runnable:
            _run(running, runnable, spec.run_timeout or None, done)
    wall = time.perf_counter() - start
    write_results(folder, spec, wall if runnable else None)
    return BenchSummary(folder, len(cases), len(cases) - len(todo), len(todo), wall)


def _run(client, cases: list[BenchCase], run_timeout: float | None, done) -> None:
    """Submit the cases arm by arm (earlier arms first, so a worker runs one arm's cases in a row and its caches
    answer), hand each finished run to ``done`` as it completes."""
    from distributed import as_completed

    prepare_workers(client, [c.scenario for c in cases])
    futures = [client.submit(bench_task, c.scenario, run_timeout, pure=False, priority=-k)
               for k, c in enumerate(cases)]
    case_of = {f.key: c for f, c in zip(futures, cases)}
    for future in as_completed(futures):
        case = case_of[future.key]
        try:
            outcome, caches = future.result()
        except Exception as err:  # noqa: BLE001 (a lost worker: a failed row)
            outcome, caches = Outcome.failed(one_line(err)), {}
        future.release()
        done(case, outcome, caches)


__all__ = ["BenchSpec", "Reason", "bench_cases", "draw_cases", "judge", "load_bench_spec", "run_bench"]
