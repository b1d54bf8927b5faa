"""A trial's record: what the tune keeps of a trial beside Optuna's own state, value and parameters. ``TrialRecord``
is the only code that reads or writes Optuna's ``user_attrs``; ``judge`` makes a trial's record from the outcomes
of its conditions; the study's trials read back as records give the counted trials, the best, the base, and the
rows of trials.csv."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np

from afofc_drake.simulation import Outcome, RunStatus
from afofc_drake.studies.rows import Column, float_repr, per_joint, same, table_text
from afofc_drake.studies.status import StudyStatus
from afofc_drake.studies.tune.pruning import (
    AGGREGATES,
    SMOOTHNESS_CONSTRAINTS,
    condition_objective,
    smoothness_violations,
    torque_violation,
)


@dataclasses.dataclass
class TrialRecord:
    """A trial as the tune records it (Optuna's user attributes, by field name; a field an older study lacks reads
    as its default)."""

    base: bool = False  # the trial that runs the base scenario itself (the first one)
    counted: bool = True  # False: interrupted by a killed tune, not counted towards ``trials``
    status: str = ""  # a RunStatus word: ok, infeasible, failed, timeout, pruned ("" until told)
    reason: str = ""  # why it failed, is infeasible or was pruned
    pruned_at_period: int | None = None  # the reference period a mid-run prune stopped it at (None: the bound)
    pruned_against: list[int] = dataclasses.field(default_factory=list)  # the completed trials its bound came from
    conditions: dict[str, float | None] = dataclasses.field(default_factory=dict)  # condition -> objective [rad]
    wall_time_s: float = math.nan  # [s] its tasks' wall times, summed
    task_wall_s: float = math.nan  # [s] its longest task's
    steady_rms: list[float] = dataclasses.field(default_factory=list)  # [rad] per joint, the first condition's
    peak_torque: list[float] = dataclasses.field(default_factory=list)  # [N m] per joint, the first condition's
    chatter: float = math.nan  # [-] the largest chatter share over joints and conditions
    torque_rate: float = math.nan  # [N m/s] the largest torque rate over joints and conditions
    constraint: float = 0.0  # the worst constraint's violation (> 0: infeasible)

    @classmethod
    def of(cls, trial) -> TrialRecord:
        """The record of an Optuna trial (a ``Trial`` or a ``FrozenTrial``)."""
        return cls.from_dict(trial.user_attrs)

    @classmethod
    def from_dict(cls, attrs: dict) -> TrialRecord:
        names = {f.name for f in dataclasses.fields(cls)}
        return cls(**{k: v for k, v in attrs.items() if k in names})

    def to_dict(self) -> dict:
        """The JSON mapping (Optuna's user attributes): the fields that differ from their defaults."""
        default = TrialRecord()
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
                if not _same(getattr(self, f.name), getattr(default, f.name))}

    def write(self, trial) -> None:
        """Set the record on a running Optuna ``trial`` (its user attributes)."""
        for key, value in self.to_dict().items():
            trial.set_user_attr(key, value)

    @property
    def feasible(self) -> bool:
        return self.constraint <= 0

    def row(self, num_joints: int) -> dict:
        """One flat row: each scalar under its name, each per-joint list as ``name_q1 .. name_qN``, each condition's
        objective as ``objective[name]``."""
        row = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
               if not isinstance(getattr(self, f.name), (list, dict))}
        for name in ("steady_rms", "peak_torque"):
            values = (list(getattr(self, name)) + [math.nan] * num_joints)[:num_joints]
            row.update({f"{name}_q{j + 1}": v for j, v in enumerate(values)})
        row.update({f"objective[{c}]": v for c, v in self.conditions.items()})
        return row


def _same(a, b) -> bool:
    return json.dumps(a) == json.dumps(b)  # NaN equals NaN here


def judge(outcomes: dict[str, Outcome], names: list[str], spec,
          num_joints: int) -> tuple[TrialRecord, float | None, dict[str, float]]:
    """A finished trial's record from the outcome of each of its conditions (``names``, in the spec's order), its
    objective (None: it failed) and its constraints' violations (name -> value, > 0: violated; Optuna's). A trial whose every condition failed, or a spec without conditions whose run
    failed, fails; one whose runs pass a torque limit or a smoothness constraint of ``spec``, or with a condition
    that did not finish, is infeasible."""
    first = outcomes[names[0]]
    walls = [o.task_wall_s for o in outcomes.values()]
    record = TrialRecord(wall_time_s=float(sum(walls)), task_wall_s=max(walls),
                         steady_rms=first.metrics.joint("steady_rms_error", num_joints),
                         peak_torque=first.metrics.joint("peak_applied_torque", num_joints))
    objectives, broken = {}, []
    for name in names:
        outcome = outcomes[name]
        objectives[name] = max(outcome.metrics.joint("steady_rms_error", num_joints))
        if not outcome.ok or not math.isfinite(objectives[name]):
            broken.append(f"{name}: {outcome.status} ({outcome.message})" if spec.conditions else
                          (outcome.message or outcome.status))
    record.conditions = {k: v if math.isfinite(v) else None for k, v in objectives.items()}
    finished = [v for v in objectives.values() if math.isfinite(v)]
    if broken and (not spec.conditions or not finished):
        record.status = first.status.value if not spec.conditions else RunStatus.FAILED.value
        record.reason = "; ".join(broken)
        return record, None, {}
    violation = max(torque_violation(outcomes[name].metrics.peak_applied_torque or [],
                                     outcomes[name].metrics.effort_limits or [], spec.peak_torque_limit)
                    for name in names)
    window = spec.constraints.window
    per_condition = [smoothness_violations(_smoothness_figures(outcomes[name], window), spec.constraints)
                     for name in names]
    smooth = {key: max(v[key] for v in per_condition) for key in per_condition[0]}  # the worst condition's
    if broken:  # a condition that did not finish makes the trial infeasible, the condition named
        violation, reasons = max(violation, 1.0), broken
    else:
        reasons = [f"applied torque {100 * violation:.0f} % over a joint's limit"] if violation > 0 else []
        reasons += [f"{SMOOTHNESS_CONSTRAINTS[key][2]} {100 * v:.0f} % over its limit "
                    f"({getattr(spec.constraints, SMOOTHNESS_CONSTRAINTS[key][0]):g})" for key, v in smooth.items() if v > 0]
    worst = max([violation, *smooth.values()])
    record.status = (StudyStatus.INFEASIBLE if worst > 0 else RunStatus.OK).value
    record.reason = "; ".join(reasons)
    for attr, key in (("chatter", "chatter_share"), ("torque_rate", "max_torque_rate")):  # over joints, conditions
        key = WINDOW_FIGURES[window][key]
        values = np.array([outcomes[name].metrics.joint(key, num_joints) for name in names], dtype=float)
        setattr(record, attr, float(np.nanmax(values)) if np.isfinite(values).any() else math.nan)
    record.constraint = worst
    constraints = {"torque": violation, **smooth}
    return record, AGGREGATES[spec.aggregate](finished), constraints


# A constraint window -> the constraint's metric -> the Smoothness field that window reads.
WINDOW_FIGURES = {"steady": {"chatter_share": "chatter_share", "max_torque_rate": "max_torque_rate"},
                  "run": {"chatter_share": "run_chatter_share", "max_torque_rate": "run_torque_rate"}}


def _smoothness_figures(outcome: Outcome, window: str = "steady") -> dict[str, list[float]]:
    """The constraints' metric -> its per-joint figures over ``window`` (none where the run has no such figure)."""
    smooth = outcome.metrics.smoothness
    if smooth is None:
        return {}
    return {key: getattr(smooth, field) for key, field in WINDOW_FIGURES[window].items()}


def pruned_record(outcomes: dict[str, Outcome], reason: str, period: int | None, num_joints: int) -> TrialRecord:
    """A pruned trial's record: why and where it stopped, the objectives of the conditions it finished, and the
    wall time its tasks took."""
    finished = {name: condition_objective(o.metrics.joint("steady_rms_error", num_joints), o.ok)
                for name, o in outcomes.items()}
    walls = [o.task_wall_s for o in outcomes.values()]
    return TrialRecord(status=RunStatus.PRUNED.value, reason=reason, pruned_at_period=period,
                       conditions={k: v for k, v in finished.items() if v is not None},
                       wall_time_s=float(sum(w for w in walls if math.isfinite(w))))


# ---- the study's trials, read back as records ---------------------------------------------------------------------

def counted(study) -> list:
    """The trials that count towards ``trials``: finished (complete, failed, pruned), not interrupted."""
    from optuna.trial import TrialState

    return [t for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.FAIL,
                                                                TrialState.PRUNED))
            if TrialRecord.of(t).counted]


def feasible_completed(study) -> list:
    """The completed trials within every constraint, with a value."""
    from optuna.trial import TrialState

    return [t for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
            if t.value is not None and TrialRecord.of(t).feasible]


def best(study):
    """The best feasible trial (the lowest objective, then the first), None while there is none."""
    feasible = feasible_completed(study)
    return min(feasible, key=lambda t: (t.value, t.number)) if feasible else None


def base_trial(study):
    return next((t for t in study.trials if TrialRecord.of(t).base), None)


def objective_of(trial) -> float:
    """A trial's objective where it is feasible, inf otherwise (failed, infeasible), NaN for no trial."""
    if trial is None:
        return math.nan
    if trial.value is None or not TrialRecord.of(trial).feasible:
        return math.inf
    return float(trial.value)


def close_interrupted(study) -> None:
    """Trials left running by a killed tune never finished: close them as failed, not counted."""
    from optuna.trial import Trial, TrialState

    for frozen in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        TrialRecord(counted=False, reason="interrupted: the tune was stopped before this trial finished").write(
            Trial(study, frozen._trial_id))
        study.tell(frozen.number, state=TrialState.FAIL)


def completed_conditions(study) -> list[tuple[float, dict[str, float | None]]]:
    """The completed trials' (objective, condition -> objective), as ``pruning.hardest_first`` reads them."""
    from optuna.trial import TrialState

    return [(t.value, TrialRecord.of(t).conditions)
            for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))]


def trials_columns(keys: list[str], conditions: list[str], num_joints: int) -> list[Column]:
    """trials.csv's table: the trial, its parameters, its record's status and reason, its objectives, its
    per-joint figures, its smoothness and its wall time."""
    return [*same("trial"), *[Column(k, f"param[{k}]", float_repr) for k in keys],
            *same("status", "reason"), Column("pruned_at_period", "pruned_at_period", _blank_none),
            Column("objective", "objective", _blank_none_repr),
            *[Column(f"objective[{c}]", f"objective[{c}]", _blank_none_repr) for c in conditions],
            *per_joint("steady_rms", "steady_rms", num_joints), *per_joint("peak_torque", "peak_torque", num_joints),
            *[Column(k, k, float_repr) for k in ("chatter", "torque_rate", "wall_time_s")]]


def trial_row(trial, num_joints: int) -> dict:
    """A counted trial's flat row: its number, parameters, record and objective (none where it was pruned)."""
    record = TrialRecord.of(trial)
    row = record.row(num_joints)
    row.update({"trial": trial.number, "status": record.status or trial.state.name,
                "objective": trial.value if trial.value is not None and record.status != RunStatus.PRUNED else None,
                **{f"param[{k}]": v for k, v in trial.params.items()}})
    return row


def _blank_none(value) -> str:
    return "" if value is None or (isinstance(value, float) and math.isnan(value)) else str(value)


def _blank_none_repr(value) -> str:
    return "" if value is None or (isinstance(value, float) and math.isnan(value)) else repr(value)


def trials_csv(study, columns: list[Column], num_joints: int) -> str:
    """trials.csv: a row per counted trial, in the order they were asked, in the tune's ``trials_columns``."""
    return table_text(columns, [trial_row(t, num_joints) for t in counted(study)])
