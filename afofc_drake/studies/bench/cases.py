"""The bench's cases: per arm, seeded draws of homes and smooth tasks that start at rest there (``draw_cases``),
then every run as overrides on its controller's base preset (``bench_cases``), so that ``afofc run BASE --set ...``
replays it exactly."""

import dataclasses
import math
import shlex
import zlib

import numpy as np
import yaml

from afofc_drake.scenario import Scenario, apply_overrides, check_scenario, read_scenario
from afofc_drake.studies.bench.spec import (
    BenchArm,
    BenchSpec,
    CaseDraws,
    Combine,
    _compare_controllers,
    _rated,
)
from afofc_drake.studies.conditions import sized_overrides
from afofc_drake.validation import InputError

HALF_PI = math.pi / 2  # [rad] a cosine's phase: a sine component that starts at rest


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
    bases = {}  # each controller's base preset, read once (its YAML parse was most of this function's time)
    out = []
    for arm in spec.arms:
        for name, controller in spec.controllers.items():
            for draw in draws[arm.name]:
                first = [f"plant={plant_text(arm.plant)}", f"reference={draw.reference}",
                         f"duration={spec.duration!r}", f"steady_start={spec.steady_start!r}",
                         *([f"lost_error={spec.lost_error!r}"] if spec.lost_error else [])]
                for sensors, error in pairs(spec):
                    run = f"{arm.name}/{name}/{sensors}/{error}/{draw.case:03d}"
                    rest = [*(compare.get(controller.compare, []) if controller.compare else []), *[_rated(i, arm) for i in controller.set],
                            *spec.set, *arm.set, *spec.sensors[sensors], *[_rated(i, arm) for i in spec.errors[error]],
                            *spec.last]
                    try:
                        if controller.base not in bases:
                            bases[controller.base] = read_scenario(controller.base)
                        start = check_scenario(apply_overrides(bases[controller.base], first))
                        overrides = first + sized_overrides(start, rest)
                        scenario = check_scenario(apply_overrides(start, overrides[len(first):]))
                        message = ""
                    except InputError as err:
                        overrides, scenario, message = first + rest, None, str(err)
                    out.append(BenchCase(run, arm.name, name, sensors, error, draw, controller.base, overrides,
                                         scenario, message))
    return out


