"""The bench's spec: arms, controllers, sensor sets, model errors and the seeded draws of cases, every field
checked before anything runs (one line naming the first bad one)."""

import dataclasses
import enum
import math

from afofc_drake.models.plant_config import PlantConfig, TwoLinkArm
from afofc_drake.studies.conditions import check_conditions, check_override
from afofc_drake.studies.spec import load_spec
from afofc_drake.validation import InputError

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
    # overrides for every run applied last, after the arm's, the sensors' and the errors' (`afofc bench --set`)
    last: list[str] = dataclasses.field(default_factory=list)
    duration: float = 8.0  # [s]
    steady_start: float = 4.0  # [s]
    tolerance: float = 0.01  # [rad] the worst joint's steady RMS error of a success
    # A run whose tracking error passes this on any joint ends "lost" (the scenario's lost_error, set on every run
    # and in its replay; 0: the base preset's own: 3 rad by default, which a paper preset's square wave needs).
    lost_error: float = 0.0  # [rad]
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
            check_override(_unrated(item), f"{where}: controllers.{name}.set")
        if c.compare:
            compare = compare or _compare_controllers()
            if c.compare not in compare:
                raise InputError(f"{where}: controllers.{name}.compare: {c.compare!r} is none of the any-arm compare "
                                 f"spec's controllers ({', '.join(compare)})")
    for item in spec.set:
        check_override(item, f"{where}: set")
    for item in spec.last:
        check_override(item, f"{where}: last")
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
    if not (spec.lost_error >= 0 and math.isfinite(spec.lost_error)):
        raise InputError(f"{where}: lost_error must be >= 0 [rad] (0: the scenario's own), got {spec.lost_error!r}")
    if 0 < spec.lost_error <= spec.tolerance:
        raise InputError(f"{where}: lost_error must be above tolerance ({spec.tolerance!r} rad), got "
                         f"{spec.lost_error!r}")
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


# `field=rated*F` in a model error or a controller: F x the arm's rated payload [kg] (one value), the bench's own
# sizing beside compare's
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


