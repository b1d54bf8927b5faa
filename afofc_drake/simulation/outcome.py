"""What a run gives back, typed: its ``Metrics`` (per-joint figures, with the optional sections a run may have) and
its ``Outcome`` (status, message, metrics, arrays, wall times), which ``simulate`` returns and a study's task
carries back unchanged.

Each has one JSON form (``to_dict``/``from_dict``, the mapping of ``metrics.json``, in the order it has always had,
so that a file of any age reads back) and one flat row (``row``: a per-joint list ``name`` becomes the columns
``name_q1 .. name_qN``), from which every study's CSV takes its columns (``studies.rows``).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from afofc_drake.diagrams.drivers import DriverCounts
from afofc_drake.scenario import Scenario, dump_scenario, scenario_record
from afofc_drake.simulation.status import RunStatus
from afofc_drake.simulation.timing import ArmTiming, ControllerTiming, timing_from_dict, timing_to_dict


@dataclasses.dataclass
class ThetaRange:
    """The fuzzy law's parameters over the run (``compute_metrics``): the adaptive theta's extremes [N m] and the
    robust term's theta_s at the end."""

    theta_min: float
    theta_max: float
    theta_s_final: float


@dataclasses.dataclass
class TaskSpaceMetrics:
    """A task-space reference's figures (``task_metrics.task_space_metrics``): the frame's position error [m] and
    the inverse kinematics' residual per knot [m]."""

    frame: str
    frame_error_rms: float
    frame_error_steady_rms: float
    frame_error_steady_max: float
    ik_residual_max: float
    ik_residual: list[float]


@dataclasses.dataclass
class Smoothness:
    """The torque's smoothness (``metrics.smoothness_metrics``), per joint: over the steady window, and over the
    whole run, start included (None in a file older than that)."""

    chatter_share: list[float]  # [-] its power above chatter_cutoff, steady window
    max_torque_rate: list[float]  # [N m/s] steady window
    torque_tv_per_s: list[float]  # [N m/s] total variation per second, steady window
    torque_sample_period: float  # [s]
    chatter_cutoff: float  # [Hz]
    run_chatter_share: list[float] | None = None  # [-] its power above chatter_cutoff, whole run
    run_torque_rate: list[float] | None = None  # [N m/s] the rate_share quantile of its rate, whole run
    torque_rate_limit: list[float] | None = None  # [N m/s] what run_torque_rate is held to
    rate_share: float | None = None  # [-]

    def rough_joints(self, warn_share: float) -> list[str]:
        """One phrase per joint that is not smooth over the run: chatter above ``warn_share``, or its rate
        quantile past its limit (none where the file has no whole-run figures)."""
        if self.run_chatter_share is None:
            return []
        rough = []
        for j, (share, rate, limit) in enumerate(zip(self.run_chatter_share, self.run_torque_rate,
                                                     self.torque_rate_limit)):
            if share > warn_share:
                rough.append(f"joint {j + 1} chatters ({100 * share:.0f} % above {self.chatter_cutoff:g} Hz)")
            if rate > limit:
                rough.append(f"joint {j + 1}'s torque rate {rate:.3g} > {limit:.3g} N m/s")
        return rough


@dataclasses.dataclass
class ArmFault:
    """How the LCM arm's run ended (``afofc arm``): its fault (None: none; a key of
    ``arm_process.FAULT_EXIT_CODES``), the tick it latched at, and the tick of the last command applied. Written
    whole, None included."""

    fault: str | None
    fault_tick: int | None
    last_command_tick: int | None


@dataclasses.dataclass
class Metrics:
    """A run's figures. Per joint [rad, N m]: the tracking errors over the run and over the steady window (t >=
    steady_start), the torque's peaks (the controller's, and the one the plant receives). A figure a run does not
    have (it stopped first, an older file, a process that keeps none) is None. An LCM process adds its own: which
    it is, its pace, the arm's fault and its timing (``simulation.timing``). ``extra`` holds what the type does not
    know (an older file's), as read."""

    rms_error: list[float] | None = None
    max_error: list[float] | None = None
    steady_rms_error: list[float] | None = None
    steady_max_error: list[float] | None = None
    peak_torque: list[float] | None = None
    peak_applied_torque: list[float] | None = None
    theta: ThetaRange | None = None  # the fuzzy controller's only
    task_space: TaskSpaceMetrics | None = None  # a task-space reference's only
    t_end: float | None = None  # [s] the time reached
    feedback: str | None = None  # "state" or "output"
    torque_bound: float | None = None  # [N m] the controller's S
    joint_torque_bound: list[float] | None = None  # [N m] its budget per joint
    effort_limits: list[float] | None = None  # [N m] the model file's (inf: none)
    real_time_factor: float | None = None
    integrator: dict | None = None  # Drake's integrator statistics
    steady_rms_lower_bound: float | None = None  # [rad] where a SteadyBound stopped the run
    time_at_bound: list[float] | None = None  # [-] share of the steady window at joint_torque_bound
    warnings: list[str] = dataclasses.field(default_factory=list)
    smoothness: Smoothness | None = None
    driver: DriverCounts | None = None  # the ticks each of the driver's limiters acted (a run with a driver)
    arm: ArmFault | None = None  # the LCM arm's only
    process: str | None = None  # "arm" or "control": a run over LCM (None: in one process)
    pace: str | None = None  # the arm's: "lockstep" or "realtime"
    timing: ArmTiming | ControllerTiming | None = None  # the LCM process' (a nested mapping in the JSON)
    extra: dict = dataclasses.field(default_factory=dict)

    def to_dict(self) -> dict:
        """The JSON mapping: every figure the run has, by name (a section's fields flat), then ``extra``'s."""
        flat = {k: v for k, v in _flat_fields(self).items() if v is not None or k in _WRITTEN_NONE}
        if not self.warnings and "time_at_bound" not in flat and "chatter_share" not in flat:
            flat.pop("warnings")  # a run with no window figures has no warnings entry (as written before)
        return {**{k: flat[k] for k in _JSON_ORDER if k in flat}, **self.extra}

    @classmethod
    def from_dict(cls, data: dict) -> Metrics:
        """Read back ``to_dict``'s mapping, or an older one: what it lacks is None, a key it does not know goes to
        ``extra`` (as does a section that lacks some of its fields)."""
        data = dict(data)
        sections = {}
        for name, section in _SECTIONS.items():
            fields = dataclasses.fields(section)
            required = [f.name for f in fields if f.default is dataclasses.MISSING]
            if all(k in data for k in required):
                sections[name] = section(**{f.name: data.pop(f.name) for f in fields if f.name in data})
        known = {f.name for f in dataclasses.fields(cls)} - set(_SECTIONS) - {"extra"}
        if isinstance(data.get("driver"), dict) and set(data["driver"]) == set(_DRIVER_FIELDS):
            data["driver"] = DriverCounts(**data["driver"])  # a nested mapping in the JSON
        timing = timing_from_dict(data.get("timing"))
        if timing is not None:
            data["timing"] = timing
        elif "timing" in data:
            known.discard("timing")  # an older process' mapping: kept as read
        return cls(**{k: data.pop(k) for k in list(data) if k in known}, **sections, extra=data)

    def joint(self, name: str, n: int) -> list[float]:
        """The per-joint figure ``name`` (a field, or a field of a section) as ``n`` floats, NaN where the run has
        none."""
        values = self._figure(name)
        values = list(values) if isinstance(values, (list, tuple, np.ndarray)) else []
        return [float(v) for v in (values + [math.nan] * n)[:n]]

    def worst(self, name: str = "steady_rms_error") -> float:
        """The worst joint's ``name`` among its finite values; NaN where there is none."""
        values = [float(v) for v in (self._figure(name) or []) if math.isfinite(float(v))]
        return max(values) if values else math.nan

    def _figure(self, name: str):
        """A figure by its JSON name: a field, a section's field, or one ``extra`` holds (an older file's section
        that lacks some of its fields)."""
        flat = _flat_fields(self)
        return flat[name] if name in flat else self.extra.get(name)

    def row(self, num_joints: int) -> dict:
        """One flat row: each scalar under its name, each per-joint list as ``name_q1 .. name_qN`` (``num_joints``,
        NaN where missing); sections flattened, warnings and ``extra`` left to the JSON."""
        row = {}
        for name, value in _flat_fields(self).items():
            if name in PER_JOINT:
                row.update({f"{name}_q{j + 1}": v for j, v in enumerate(self.joint(name, num_joints))})
            elif name == "driver":
                row.update({f"driver_{k}": v for k, v in (value or {}).items()})
            elif name not in _JSON_ONLY:
                row[name] = math.nan if value is None else value
        return row


# The per-joint figures (a list a joint), each ``name_q1 .. name_qN`` in a row.
PER_JOINT = ("rms_error", "max_error", "steady_rms_error", "steady_max_error", "peak_torque", "peak_applied_torque",
             "joint_torque_bound", "effort_limits", "time_at_bound", "chatter_share", "max_torque_rate",
             "torque_tv_per_s", "run_chatter_share", "run_torque_rate", "torque_rate_limit")


_DRIVER_FIELDS = tuple(f.name for f in dataclasses.fields(DriverCounts))

# The sections' fields, flat in the JSON mapping (the driver's counts are one nested mapping, "driver", and so is
# an LCM process' "timing").
_SECTIONS = {"theta": ThetaRange, "task_space": TaskSpaceMetrics, "smoothness": Smoothness, "arm": ArmFault}
# Written even when None (the arm's fault: null is no fault), where their section is there.
_WRITTEN_NONE = tuple(f.name for f in dataclasses.fields(ArmFault))
# Left to the JSON: no column of a row (an LCM process' own, the arm's fault among them: a study runs in process).
_JSON_ONLY = ("warnings", "integrator", "frame", "ik_residual", "process", "pace", "timing", *_WRITTEN_NONE)


def _flat_fields(metrics: Metrics) -> dict:
    """Every field by its JSON name, the sections' fields in the place of their section."""
    flat = {}
    for field in dataclasses.fields(metrics):
        value = getattr(metrics, field.name)
        if field.name in _SECTIONS:
            if value is not None:
                flat.update(dataclasses.asdict(value))
        elif field.name == "driver":
            flat["driver"] = None if value is None else dataclasses.asdict(value)
        elif field.name == "timing":
            flat["timing"] = None if value is None else timing_to_dict(value)
        elif field.name != "extra":
            flat[field.name] = value
    return flat


# The JSON mapping's order (simulate's, as metrics.json files have always been written): the outcome's status,
# message and wall time among the metrics.
_JSON_ORDER = ("rms_error", "max_error", "steady_rms_error", "steady_max_error", "peak_torque", "peak_applied_torque",
               "theta_min", "theta_max", "theta_s_final", "frame", "frame_error_rms", "frame_error_steady_rms",
               "frame_error_steady_max", "ik_residual_max", "ik_residual", "status", "message", "t_end", "feedback",
               "torque_bound", "joint_torque_bound", "effort_limits", "wall_time_s", "real_time_factor", "integrator",
               "steady_rms_lower_bound", "time_at_bound", "warnings", "chatter_share", "max_torque_rate",
               "torque_tv_per_s", "torque_sample_period", "chatter_cutoff", "run_chatter_share", "run_torque_rate",
               "torque_rate_limit", "rate_share", "driver", "task_wall_s", "fault", "fault_tick",
               "last_command_tick", "process", "pace", "timing")


@dataclasses.dataclass
class Outcome:
    """One run's outcome: ``simulate``'s (and the LCM processes') return, a study task's answer. A run that failed
    is an outcome, not an exception: ``status`` says how it ended (``RunStatus``; a study's own outcome of a run it
    never let finish or could not apply carries the study's word, a ``str`` enum too), ``message`` when and why. Its
    ``arrays`` are the logs (``logs.ARRAY_DOC``), empty where a study did not keep them; ``scenario`` is the one it
    ran (None for a task that never started one)."""

    scenario: Scenario | None
    status: RunStatus
    message: str = ""
    metrics: Metrics = dataclasses.field(default_factory=Metrics)
    arrays: dict[str, np.ndarray] = dataclasses.field(default_factory=dict)
    wall_time_s: float = math.nan  # [s] the simulation's wall time
    task_wall_s: float = math.nan  # [s] the study task's, on its worker (NaN: not run as a task, or lost)

    @property
    def ok(self) -> bool:
        return self.status == RunStatus.OK

    @classmethod
    def failed(cls, message: str, status: RunStatus = RunStatus.FAILED, task_wall_s: float = math.nan) -> Outcome:
        """A task that gave no run (an exception before it, a lost worker, a cancelled one)."""
        return cls(None, status, message, task_wall_s=task_wall_s)

    def without_arrays(self) -> Outcome:
        return dataclasses.replace(self, arrays={})

    def to_dict(self) -> dict:
        """The JSON mapping (metrics.json): the metrics' (``Metrics.to_dict``) with the status, the message and the
        wall times in their places (``_JSON_ORDER``)."""
        metrics = self.metrics.to_dict()
        known = {k: metrics.pop(k) for k in list(metrics) if k in _JSON_ORDER}
        known.update({"status": self.status.value, "message": self.message, "wall_time_s": self.wall_time_s})
        if math.isfinite(self.task_wall_s):
            known["task_wall_s"] = self.task_wall_s
        if math.isnan(self.wall_time_s) and "t_end" not in known:
            known.pop("wall_time_s")  # no run at all
        return {**{k: known[k] for k in _JSON_ORDER if k in known}, **metrics}

    @classmethod
    def from_dict(cls, data: dict, scenario: Scenario | None = None, arrays: dict | None = None) -> Outcome:
        """Read back ``to_dict``'s mapping (or an older metrics.json, see ``Metrics.from_dict``). A mapping without
        a status is no finished run: failed."""
        data = dict(data)
        status = RunStatus(data.pop("status", RunStatus.FAILED))
        message = data.pop("message", "")
        wall = float(data.pop("wall_time_s", math.nan))
        task_wall = float(data.pop("task_wall_s", math.nan))
        return cls(scenario, status, message, Metrics.from_dict(data), arrays or {}, wall, task_wall)

    def row(self, num_joints: int) -> dict:
        """One flat row: status, message, the wall times, then ``Metrics.row``."""
        return {"status": self.status, "message": self.message, "wall_time_s": self.wall_time_s,
                "task_wall_s": self.task_wall_s, **self.metrics.row(num_joints)}

    # Pickled through the scenario's YAML (Drake's SimulatorConfig does not pickle), so that an outcome travels
    # from a study's worker to its client.
    def __getstate__(self):
        state = dict(self.__dict__)
        state["scenario"] = None if self.scenario is None else dump_scenario(self.scenario)
        return state

    def __setstate__(self, state):
        text = state.pop("scenario")
        self.__dict__.update(state)
        self.scenario = None if text is None else scenario_record(text)  # a record of what ran
