"""Tuning: a scenario's gains found by Optuna, trials run on the Dask engine, resumable from the folder.

A tune spec (YAML, ``TuneSpec``) is a base scenario, overrides for every trial, and a search space over
dotted scenario fields. Trials run as tasks on the study engine, as many in flight as there are workers
(Optuna's ask and tell), each with a wall budget derived from the base run's wall time.

- Objective: the worst joint's steady RMS error [rad], minimised.
- A trial that fails or times out is recorded as failed, with its reason. A trial whose applied torque
  exceeds a joint's effort limit (or the spec's ``peak_torque_limit``), or that passes one of the spec's
  ``constraints`` (the torque's chatter share, its largest rate), is completed but infeasible (Optuna's
  constraints: the samplers prefer feasible trials). Neither stops the tune.
- With a ``pruner``, each run reports its running objective after each reference period and a hopeless trial
  stops mid-run (``TrialRuns``: the pruner runs here, the workers report through the scheduler); a trial also
  stops once its finished conditions bound its objective above the completed trials' (``pruner.bound``).
- The study lives in ``FOLDER/study.journal`` (Optuna's journal storage). A killed tune keeps every finished
  trial; the same command resumes up to ``trials``; a different spec into the same folder is refused.
- Outputs: ``trials.csv``, ``best.yaml`` (the best feasible trial's complete scenario: ``afofc run best.yaml``
  gives its metrics again) and ``report.html`` with the optimisation history and the objective against
  each parameter.
"""

# No `from __future__ import annotations`: pydrake's YAML reader needs real types in TuneSpec.

import csv
import dataclasses
import io
import json
import math
import time
import typing
import uuid
import warnings
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed

from afofc_drake.results.atomic import write_text_atomic
from afofc_drake.results.files import (
    REPORT_FILE,
    TUNE_BEST,
    TUNE_CALLS,
    TUNE_CSV,
    TUNE_HISTORY,
    TUNE_SLICE,
    TUNE_SPEC,
    TUNE_STUDY,
)
from afofc_drake.scenario import Scenario, apply_overrides, check_scenario, dump_scenario, load_scenario
from afofc_drake.scenario.loading import OLD_CONTROLLER_SECTIONS
from afofc_drake.simulation.status import RunStatus
from afofc_drake.studies.conditions import check_conditions, sized_overrides
from afofc_drake.studies.engine import (
    Progress,
    content_hash,
    engine,
    joint_values,
    load_spec,
    outcome_of,
    prepare_workers,
    submit,
    wall_budget,
)
from afofc_drake.validation import InputError

SAMPLERS = ("tpe", "random", "cmaes")
STUDY_NAME = "afofc-tune"


@dataclasses.dataclass
class SearchRange:
    """One searched field: ``low``/``high`` (with ``log``) or ``choices``. For a list field, ``entries`` names the
    indices the one searched value is written to (empty: every entry)."""

    low: typing.Optional[float] = None  # noqa: UP045 (pydrake's YAML reads typing.Optional)
    high: typing.Optional[float] = None  # noqa: UP045
    log: bool = False
    choices: list[float] = dataclasses.field(default_factory=list)
    entries: list[int] = dataclasses.field(default_factory=list)


PRUNERS = ("none", "median", "percentile")


@dataclasses.dataclass
class PrunerConfig:
    """Optuna's pruner on the reference periods: after each period a run reports the worst joint's RMS error over
    the period's last ``window`` share, and a trial whose report is worse than the completed trials' at the same
    condition and period (their median, or ``percentile``) stops there, as ``pruned``. ``bound`` stops a trial whose
    finished conditions, or the steady window of the one running so far, already put it above that share of the
    completed trials' objectives."""

    kind: str = "none"  # "none", "median" (Optuna's MedianPruner) or "percentile" (PercentilePruner)
    percentile: float = 50.0  # [%] for "percentile", in (0, 100): lower prunes more
    warmup_trials: int = 5  # completed trials (the base is the first) before any trial may be pruned
    # [-] in (0, 1]: the share of each period, up to its end, that a report covers. 1 is the whole period, whose
    # first half holds the start from rest; 0.5 its second half, which begins at a jump of the reference as each
    # half of the steady window does.
    window: float = 1.0
    mid_run: bool = True  # ask Optuna's pruner at each period's report; False: the bound below alone
    # Also stop a trial once the conditions it has finished, or the steady window a running one has logged so far,
    # put its objective (the aggregate, whatever the rest gives) above the same median or percentile of the completed
    # trials' objectives. Exact: such a trial cannot end better than that share of the trials, so it never loses a
    # best. Its conditions run the hardest first.
    bound: bool = True

    def validate(self, prefix: str = "pruner") -> None:
        if self.kind not in PRUNERS:
            raise InputError(f"{prefix}.kind must be one of {PRUNERS}, got {self.kind!r}")
        if not 0.0 < self.percentile < 100.0:
            raise InputError(f"{prefix}.percentile must be in (0, 100), got {self.percentile!r}")
        if not 0.0 < self.window <= 1.0:
            raise InputError(f"{prefix}.window is a share of the reference period, in (0, 1], got {self.window!r}")
        if self.warmup_trials < 1:
            raise InputError(f"{prefix}.warmup_trials must be >= 1 (a trial is compared with completed ones), got "
                             f"{self.warmup_trials!r}")

    def make(self):
        import optuna

        if self.kind == "median":
            return optuna.pruners.MedianPruner(n_startup_trials=self.warmup_trials)
        return optuna.pruners.PercentilePruner(self.percentile, n_startup_trials=self.warmup_trials)


@dataclasses.dataclass
class TuneConstraints:
    """Smoothness a trial must keep to be feasible, over every joint and condition (each optional; the torque the
    plant receives, as ``simulation.metrics.smoothness_metrics`` measures it over the steady window)."""

    chatter: typing.Optional[float] = None  # noqa: UP045 ([-] the largest chatter_share; e.g. 0.05)
    torque_rate: typing.Optional[float] = None  # noqa: UP045 ([N m/s] the largest max_torque_rate; e.g. 1000)

    def validate(self, prefix: str = "constraints") -> None:
        if self.chatter is not None and not (0 < self.chatter <= 1):
            raise InputError(f"{prefix}.chatter must be a share in (0, 1], got {self.chatter!r}")
        if self.torque_rate is not None and not (self.torque_rate > 0 and math.isfinite(self.torque_rate)):
            raise InputError(f"{prefix}.torque_rate must be a rate > 0 [N m/s], got {self.torque_rate!r}")


@dataclasses.dataclass
class TuneSpec:
    base: str = "arm-output-feedback"  # a preset name or a scenario YAML path (relative to the spec)
    set: list[str] = dataclasses.field(default_factory=list)  # overrides for every trial, as --set
    space: dict[str, SearchRange] = dataclasses.field(default_factory=dict)  # dotted field -> its range
    trials: int = 40  # finished trials to reach (failed ones count; interrupted ones do not)
    seed: int = 0  # the sampler's seed
    sampler: str = "tpe"  # tpe, random or cmaes
    wall_budget_factor: float = 8.0  # [-] a trial's wall budget = this x the base run's wall time
    min_wall_budget: float = 20.0  # [s] ... and at least this
    peak_torque_limit: typing.Optional[float] = None  # noqa: UP045 ([N m] on every joint; None: effort limits only)
    constraints: TuneConstraints = dataclasses.field(default_factory=TuneConstraints)  # smoothness, as the above
    # name -> overrides on top of a trial's scenario, as a compare spec's (effort*F, inertia*F, mass*F sizing);
    # empty: the nominal case alone. Each condition of a trial is a task of its own.
    conditions: dict[str, list[str]] = dataclasses.field(default_factory=dict)
    aggregate: str = "worst"  # the trial's objective over its conditions: "worst" (max) or "mean"
    pruner: PrunerConfig = dataclasses.field(default_factory=PrunerConfig)  # stops hopeless trials mid-run


@dataclasses.dataclass
class TuneSummary:
    folder: Path
    finished: int  # trials finished in the study (this call and earlier ones)
    ran: int  # trials this call ran
    best_value: float  # [rad] the best feasible objective (inf when none)
    best_trial: int | None
    wall_s: float
    trial_budget_s: float
    base_value: float = math.nan  # [rad] the base trial's objective (inf when it failed or was infeasible)


def load_tune_spec(path=None, text: str | None = None) -> TuneSpec:
    """A tune spec file (or its ``text``), every key checked (``check_spec``)."""
    spec = load_spec(TuneSpec, "tune spec", path, text, prepare=_no_empty_conditions)
    check_spec(spec)
    return spec


def _no_empty_conditions(raw: dict) -> dict:
    if "conditions" in raw and not raw["conditions"]:
        raise InputError("conditions is empty: name at least one (nominal: [] is the trial's scenario itself), "
                         "or leave the key out to tune for the nominal case alone")
    return raw


def tune_spec_from_text(text: str) -> TuneSpec:
    return load_tune_spec(text=text)


def _field_value(scenario: Scenario, key: str):
    node = scenario
    for part in key.split("."):
        if not dataclasses.is_dataclass(node) or not hasattr(node, part):
            moved = OLD_CONTROLLER_SECTIONS.get(key.split(".")[0])
            hint = f" (it is inside the controller now: controller.{key})" if moved else ""
            raise InputError(f"space.{key}: unknown scenario field{hint}")
        node = getattr(node, part)
    return node


def check_spec(spec: TuneSpec) -> Scenario:
    """Every key of the spec checked, each error naming its key; returns the base scenario."""
    if spec.sampler not in SAMPLERS:
        raise InputError(f"sampler must be one of {SAMPLERS}, got {spec.sampler!r}")
    if spec.trials < 1:
        raise InputError(f"trials must be >= 1, got {spec.trials}")
    if not spec.space:
        raise InputError("space is empty: name at least one field to search")
    if not (spec.wall_budget_factor > 0 and spec.min_wall_budget > 0):
        raise InputError("wall_budget_factor and min_wall_budget must be > 0")
    if spec.aggregate not in AGGREGATES:
        raise InputError(f"aggregate must be one of {tuple(AGGREGATES)}, got {spec.aggregate!r}")
    check_conditions(spec.conditions, "conditions")
    spec.pruner.validate()
    spec.constraints.validate()
    base = load_scenario(spec.base, spec.set)
    for name in spec.conditions:
        try:
            condition_scenario(base, spec, name)
        except InputError as err:
            raise InputError(f"conditions.{name}: {err}") from err
    for key, r in spec.space.items():
        if r.choices:
            if r.low is not None or r.high is not None or r.log:
                raise InputError(f"space.{key}: give either choices or low/high, not both")
        else:
            if r.low is None or r.high is None:
                raise InputError(f"space.{key}: give low and high (or choices)")
            if not r.low < r.high:
                raise InputError(f"space.{key}: low must be < high, got low {r.low} and high {r.high}")
            if r.log and r.low <= 0:
                raise InputError(f"space.{key}: log needs low > 0, got {r.low}")
        value = _field_value(base, key)
        if isinstance(value, list):
            bad = [i for i in r.entries if not 0 <= i < len(value)]
            if bad:
                raise InputError(f"space.{key}.entries: {bad} out of range for a list of {len(value)}")
        elif r.entries:
            raise InputError(f"space.{key}.entries: {key} is not a list field")
        elif not isinstance(value, (int, float)) or isinstance(value, bool):
            raise InputError(f"space.{key}: not a number field (it is {type(value).__name__})")
        for probe in (r.choices or [r.low, r.high]):  # each end of the range is a valid scenario
            try:
                check_scenario(apply_overrides(base, overrides_for(base, spec, {key: probe})))
            except InputError as err:
                raise InputError(f"space.{key} = {probe}: {err}") from err
    return base


AGGREGATES = {"worst": max, "mean": lambda values: sum(values) / len(values)}
NOMINAL = "nominal"  # the condition name of a spec without conditions: the trial's scenario itself


def aggregate_lower_bound(aggregate: str, finished: list[float], total: int) -> float:
    """The least the aggregate over ``total`` conditions can be once ``finished`` of them are known: each
    condition still to run gives an RMS error >= 0, and every aggregate grows with each condition's value."""
    return AGGREGATES[aggregate]([*finished, *[0.0] * (total - len(finished))])


def condition_stop_above(aggregate: str, threshold: float, total: int) -> float:
    """The value of one condition above which the aggregate over ``total`` conditions exceeds ``threshold`` whatever
    the others give (each >= 0): the threshold itself for the worst, ``total`` times it for the mean."""
    return {"worst": threshold, "mean": threshold * total}[aggregate]


def condition_objective(metrics: dict, num_joints: int) -> float | None:
    """A finished condition's objective, its worst joint's steady RMS error [rad]; None unless it ended ok with a
    finite one."""
    value = max(joint_values(metrics, "steady_rms_error", num_joints))
    return value if metrics.get("status") == RunStatus.OK and math.isfinite(value) else None


def condition_names(spec: TuneSpec) -> list[str]:
    return list(spec.conditions) or [NOMINAL]


def condition_scenario(scenario: Scenario, spec: TuneSpec, name: str) -> Scenario:
    """A trial's scenario under the named condition (its arm-sized overrides on top), checked."""
    if not spec.conditions:
        return scenario
    return check_scenario(apply_overrides(scenario, sized_overrides(scenario, spec.conditions[name])))


def overrides_for(base: Scenario, spec: TuneSpec, params: dict[str, float]) -> list[str]:
    """``--set`` strings that write a trial's parameters into the scenario."""
    out = []
    for key, value in params.items():
        current = _field_value(base, key)
        if isinstance(current, list):
            entries = spec.space[key].entries or range(len(current))
            new = list(current)
            for i in entries:
                new[i] = float(value)
            out.append(f"{key}={new!r}")
        else:
            out.append(f"{key}={value!r}")
    return out


def spec_hash(spec: TuneSpec, base: Scenario) -> str:
    """What the trials compute: the spec (less its trial count, which a resumed tune may raise) and the
    expanded base scenario (so an edited preset counts as another spec)."""
    return content_hash([yaml_dump_typed(dataclasses.replace(spec, trials=0)), dump_scenario(base)])


BASE_ATTR = "base"  # user attribute of the trial that runs the base scenario itself (the first one)


def base_params(base: Scenario, spec: TuneSpec) -> dict[str, float]:
    """The base's own value of every searched field (a list field's first searched entry), for its trial."""
    params = {}
    for key, r in spec.space.items():
        value = _field_value(base, key)
        params[key] = float(value[(r.entries or [0])[0]] if isinstance(value, list) else value)
    return params


def _base_trial(study):
    return next((t for t in study.trials if t.user_attrs.get(BASE_ATTR)), None)


def _distributions(spec: TuneSpec) -> dict:
    from optuna.distributions import CategoricalDistribution, FloatDistribution

    return {key: CategoricalDistribution(r.choices) if r.choices else FloatDistribution(r.low, r.high, log=r.log)
            for key, r in spec.space.items()}


def _sampler(spec: TuneSpec, seed: int):
    """The spec's sampler. ``seed`` is the spec's seed plus the trials already in the study, so that a resumed
    tune does not draw its first trials again."""
    import optuna

    if spec.sampler == "random":
        return optuna.samplers.RandomSampler(seed=seed)
    if spec.sampler == "cmaes":
        try:
            import cmaes  # noqa: F401 (Optuna's CmaEsSampler needs it)
        except ImportError as err:
            raise InputError("sampler: cmaes needs the cmaes package (pip install cmaes)") from err
        return optuna.samplers.CmaEsSampler(seed=seed)
    return optuna.samplers.TPESampler(seed=seed)  # it reads the trials' constraints (Trial.set_constraint)


def torque_violation(metrics: dict, limit: float | None) -> float:
    """max_j |tau_j| / limit_j - 1 over the joints with a finite limit (<= 0: within them)."""
    peaks = np.asarray(metrics.get("peak_applied_torque", []), dtype=float)
    limits = np.asarray(metrics.get("effort_limits", [math.inf] * peaks.size), dtype=float)
    if limit is not None:
        limits = np.minimum(limits, limit)
    finite = np.isfinite(limits)
    return float(np.max(peaks[finite] / limits[finite]) - 1.0) if finite.any() else -1.0


# constraint name -> (its limit in TuneConstraints, the per-joint metric it bounds, how a reason names it)
SMOOTHNESS_CONSTRAINTS = {"chatter": ("chatter", "chatter_share", "chatter share"),
                          "torque_rate": ("torque_rate", "max_torque_rate", "torque rate")}


def smoothness_violations(metrics: dict, constraints: TuneConstraints) -> dict[str, float]:
    """Constraint name -> max_j value_j / limit - 1 (<= 0: within it), for each constraint the spec sets; a
    figure that could not be measured (NaN) counts as 1 (infeasible)."""
    violations = {}
    for name, (field, key, _) in SMOOTHNESS_CONSTRAINTS.items():
        limit = getattr(constraints, field)
        if limit is None:
            continue
        values = np.asarray(metrics.get(key, [math.nan]), dtype=float)
        violations[name] = float(values.max() / limit - 1.0) if values.size and np.all(np.isfinite(values)) else 1.0
    return violations


def _open_study(folder: Path, spec: TuneSpec, digest: str):
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    folder.mkdir(parents=True, exist_ok=True)
    storage = JournalStorage(JournalFileBackend(str(folder / TUNE_STUDY)))
    study = optuna.create_study(study_name=STUDY_NAME, storage=storage, direction="minimize",
                                sampler=_sampler(spec, spec.seed), load_if_exists=True)
    study.sampler = _sampler(spec, spec.seed + len(study.trials))
    held = study.user_attrs.get("spec_hash")
    if held is None:
        study.set_user_attr("spec_hash", digest)
    elif held != digest:
        raise InputError(f"{folder} holds another tune (spec hash {held}); this spec has hash {digest}: "
                         "use another --out")
    return study


def _close_interrupted(study) -> None:
    """Trials left running by a killed tune never finished: close them as failed, not counted."""
    from optuna.trial import Trial, TrialState

    for frozen in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        trial = Trial(study, frozen._trial_id)
        trial.set_user_attr("reason", "interrupted: the tune was stopped before this trial finished")
        trial.set_user_attr("counted", False)
        study.tell(frozen.number, state=TrialState.FAIL)


def _counted(study) -> list:
    from optuna.trial import TrialState

    return [t for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.FAIL,
                                                                TrialState.PRUNED))
            if t.user_attrs.get("counted", True)]


def _best(study):
    from optuna.trial import TrialState

    feasible = [t for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
                if t.user_attrs.get("constraint", 0.0) <= 0 and t.value is not None]
    return min(feasible, key=lambda t: (t.value, t.number)) if feasible else None


def trials_csv(study, spec: TuneSpec, num_joints: int) -> str:
    keys, conditions = list(spec.space), list(spec.conditions)
    head = ["trial", *keys, "status", "reason", "pruned_at_period", "objective",
            *[f"objective[{c}]" for c in conditions],
            *[f"steady_rms_q{j + 1}" for j in range(num_joints)], *[f"peak_torque_q{j + 1}" for j in range(num_joints)],
            "chatter", "torque_rate", "wall_time_s"]
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(head)
    for t in _counted(study):
        a = t.user_attrs
        per_condition = a.get("conditions", {})
        writer.writerow([t.number, *[repr(t.params.get(k, float("nan"))) for k in keys], a.get("status", t.state.name),
                         a.get("reason", ""), a.get("pruned_at_period", ""),
                         repr(t.value) if t.value is not None and a.get("status") != RunStatus.PRUNED else "",
                         *[repr(per_condition[c]) if per_condition.get(c) is not None else "" for c in conditions],
                         *[repr(v) for v in a.get("steady_rms", [float("nan")] * num_joints)],
                         *[repr(v) for v in a.get("peak_torque", [float("nan")] * num_joints)],
                         repr(a.get("chatter", float("nan"))), repr(a.get("torque_rate", float("nan"))),
                         repr(a.get("wall_time_s", float("nan")))])
    return buffer.getvalue()


def run_tune(spec: TuneSpec, folder, workers: int | None = None, scheduler: str | None = None,
             run_timeout: float | None = None, client=None, progress: Progress | None = None) -> TuneSummary:
    """Run the spec's trials not yet in ``folder``'s study, on the engine; write trials.csv, best.yaml and
    report.html."""
    base = check_spec(spec)  # every key checked before any trial starts
    folder = Path(folder)
    digest = spec_hash(spec, base)
    study = _open_study(folder, spec, digest)
    write_text_atomic(folder / TUNE_SPEC, f"# spec hash {digest}\n" + yaml_dump_typed(spec))
    _close_interrupted(study)
    distributions = _distributions(spec)
    n = base.num_joints
    start = time.perf_counter()
    ran = 0
    budget = run_timeout
    todo = spec.trials - len(_counted(study))
    todo_at_start, slots = todo > 0, 0
    with engine(client, workers, scheduler, needed=todo > 0) as running:
        if todo > 0:
            prepare_workers(running, [base])
        if progress and todo > 0:
            progress.start(spec.trials, spec.trials - todo)
        runs = TrialRuns(running, study, spec, base) if todo > 0 else None
        if todo > 0 and _base_trial(study) is None:
            # The base scenario is the first trial, so that best.yaml is never worse than where the user started;
            # its wall time sets each trial's budget (gains that track badly are also the stiff ones).
            study.enqueue_trial(base_params(base, spec), user_attrs={BASE_ATTR: True})
            with warnings.catch_warnings():
                warnings.filterwarnings("ignore", "Fixed parameter")  # the base's own value may lie outside the space
                trial = study.ask(distributions)
            runs.submit(trial, base, run_timeout)
            while runs.in_flight:
                for done in runs.finished():
                    status = _tell(study, done, spec, n)
                    if progress:
                        progress.update(f"trial {trial.number} (the base)", status)
            todo, ran = todo - 1, ran + 1
            write_text_atomic(folder / TUNE_CSV, trials_csv(study, spec, n))
        base_trial = _base_trial(study)
        if todo > 0 and budget is None:
            wall = base_trial.user_attrs["task_wall_s"]
            budget = wall_budget(wall, spec.wall_budget_factor, spec.min_wall_budget)
            if progress:
                progress.say(f"base trial: {base_trial.user_attrs.get('status')}, its longest run {wall:.1f} s; run "
                             f"wall budget {budget:.0f} s")
        slots = max(1, len(running.scheduler_info().get("workers", {}))) if todo > 0 else 1
        while todo > 0 or (runs is not None and runs.in_flight):  # as many runs in flight as workers
            while todo > 0 and len(runs.in_flight) < slots:  # Optuna asks with what it was told
                trial = study.ask(distributions)
                runs.submit(trial, check_scenario(apply_overrides(base, overrides_for(base, spec, trial.params))),
                            budget)
                todo -= 1
            for done in runs.finished():
                status = _tell(study, done, spec, n)
                ran += 1
                best = _best(study)
                if progress:
                    progress.update(f"trial {done.trial.number}", status,
                                    f"best {best.value if best else math.inf:.3g} rad")
                write_text_atomic(folder / TUNE_CSV, trials_csv(study, spec, n))
    best = _best(study)
    write_text_atomic(folder / TUNE_CSV, trials_csv(study, spec, n))
    if best is not None:
        scenario = base if best.user_attrs.get(BASE_ATTR) else apply_overrides(base, overrides_for(base, spec, best.params))
        scenario = dataclasses.replace(scenario, description=f"{scenario.description} (afofc tune: trial "
                                                             f"{best.number}, {best.value:.4g} rad)")
        write_text_atomic(folder / TUNE_BEST, dump_scenario(scenario))
    write_tune_page(study, spec, folder, best)
    calls = json.loads((folder / TUNE_CALLS).read_text()) if (folder / TUNE_CALLS).is_file() else []
    calls.append({"trials_run": ran, "wall_s": time.perf_counter() - start, "workers": slots if todo_at_start else 0,
                  "trial_budget_s": budget, "finished_after": len(_counted(study))})
    write_text_atomic(folder / TUNE_CALLS, json.dumps(calls, indent=2) + "\n")  # how long each call took
    return TuneSummary(folder, len(_counted(study)), ran, best.value if best else math.inf,
                       best.number if best else None, time.perf_counter() - start, budget or float("nan"),
                       _objective_of(_base_trial(study)))


def _objective_of(trial) -> float:
    """A trial's objective where it is feasible, inf otherwise (failed, infeasible), NaN for no trial."""
    if trial is None:
        return math.nan
    if trial.value is None or trial.user_attrs.get("constraint", 0.0) > 0:
        return math.inf
    return float(trial.value)


def hardest_first(study, names: list[str]) -> list[str]:
    """The conditions in the order that bounds a trial soonest: by how often each was the worst among the better
    half of the completed trials (the ones a new trial competes with; a bad trial's conditions are all alike),
    then by its share of their objectives, summed. The given order before any trial has completed, and between
    ties."""
    from optuna.trial import TrialState

    complete = [t for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
                if t.value and all(t.user_attrs.get("conditions", {}).get(c) is not None for c in names)]
    better = sorted(complete, key=lambda t: t.value)[: math.ceil(len(complete) / 2)]
    worst_count, share = dict.fromkeys(names, 0), dict.fromkeys(names, 0.0)
    for t in better:
        values = t.user_attrs["conditions"]
        worst_count[max(names, key=lambda c: values[c])] += 1
        for c in names:
            share[c] += values[c] / t.value
    return sorted(names, key=lambda c: (-worst_count[c], -share[c]))  # a stable sort


@dataclasses.dataclass
class TrialInFlight:
    trial: typing.Any  # optuna.Trial
    futures: dict  # condition name -> its task's future
    outcomes: dict = dataclasses.field(default_factory=dict)  # condition name -> its outcome, as they finish
    pruned: tuple | None = None  # (the period it stopped at, or None for the bound; the reason)
    against: list = dataclasses.field(default_factory=list)  # the completed trials its steady bound was set from


class TrialRuns:
    """The tasks of the trials in flight, a task per condition, and, with a pruner, the study's end of their
    reports: each run sends its running objective after each reference period through the scheduler
    (``engine.ask_study``), and waits for the answer. The study alone reads and writes its storage: it reports
    the value to the trial (step = condition index x periods a run + period) and asks the pruner, which compares
    it with the completed trials' at the same step. With ``pruner.bound``, a trial also stops once its finished
    conditions bound its objective above the completed trials' (``_check_bound``); its conditions are queued the
    hardest first so that the bound comes early."""

    # [s] how long the study waits for a task between looks at the reports (their answer's latency) and how soon
    # Ctrl-C reaches this thread; without a pruner nothing needs answering
    POLL, POLL_UNPRUNED = 0.1, 0.5

    def __init__(self, client, study, spec: TuneSpec, base: Scenario):
        self.client, self.study, self.spec = client, study, spec
        self.names = condition_names(spec)
        self.num_joints = base.num_joints
        self.periods = math.ceil(base.duration / base.reference_period)  # reports a run makes, at most, plus one
        self.in_flight: dict = {}  # future key -> (future, trial number, condition)
        self.trials: dict[int, TrialInFlight] = {}
        self.complete: list[TrialInFlight] = []  # trials done but not yet handed out (a pruned one's last tasks)
        self.pruner, self.queue, self.poll = None, None, self.POLL_UNPRUNED
        self.bound = spec.pruner.kind != "none" and spec.pruner.bound
        if spec.pruner.kind != "none":
            self.poll = self.POLL
            from distributed import Queue

            # The runs report even without mid-run pruning: a report is where a running condition learns to stop.
            self.pruner = spec.pruner.make() if spec.pruner.mid_run else None
            self.channel = f"afofc-tune-{uuid.uuid4().hex}"
            self.queue = Queue(self.channel, client=client)

    def submit(self, trial, scenario: Scenario, budget: float | None) -> None:
        futures = {}
        order = hardest_first(self.study, self.names) if self.bound else self.names
        # A run that can no longer end at or below the completed trials' threshold (as it stands now) stops itself.
        against = self._threshold() if self.bound else None
        stop_above = None if against is None else condition_stop_above(self.spec.aggregate, against[0],
                                                                        len(self.names))
        # Submitted in that order too: Dask hands the first tasks to an idle worker as they arrive, before their
        # priorities can order them; the priorities order the rest, across the trials in flight too.
        for name in order:
            c = self.names.index(name)
            report_to = None if self.queue is None else (self.channel, f"{self.channel}/{trial.number}/{c}",
                                                         self.spec.pruner.window)
            futures[name] = submit(self.client, condition_scenario(scenario, self.spec, name), budget,
                                   report_to=report_to, priority=len(order) - order.index(name),
                                   stop_above=stop_above)
            self.in_flight[futures[name].key] = (futures[name], trial.number, name)
        self.trials[trial.number] = TrialInFlight(trial, futures, against=[] if against is None else against[1])

    def finished(self) -> list[TrialInFlight]:
        """Waits for tasks to finish (answering reports meanwhile); the trials whose every task is done."""
        from distributed import wait

        done = set()
        while not done and not self.complete and self.in_flight:
            try:
                done = wait([f for f, _, _ in self.in_flight.values()], timeout=self.poll,
                            return_when="FIRST_COMPLETED").done
            except TimeoutError:
                pass
            if self.queue is not None:
                self._answer(self.queue.get(batch=True))
        for future in done:
            if future.key in self.in_flight:  # not cancelled meanwhile
                self._finish(future, outcome_of(future))
        complete, self.complete = self.complete, []
        return complete

    def _finish(self, future, outcome: dict) -> None:
        _, number, name = self.in_flight.pop(future.key)
        entry = self.trials[number]
        entry.outcomes[name] = outcome
        bound = outcome["metrics"].get("steady_rms_lower_bound")
        if bound is not None and entry.pruned is None:  # the run stopped itself (SteadyBound)
            reason = (f"{name}: {outcome['metrics']['message']} (the {_pruner_rule(self.spec.pruner)} of the completed "
                      "trials' objectives when it started)")
            self._prune_by_bound(number, entry, aggregate_lower_bound(self.spec.aggregate, [bound], len(self.names)),
                                 entry.against, reason)
            if number not in self.trials:  # stopping the other conditions finished the trial
                return
        if len(entry.outcomes) == len(self.names):
            self.complete.append(self.trials.pop(number))
        elif self.bound and entry.pruned is None:
            self._check_bound(number, entry)

    def _stop(self, number: int, entry: TrialInFlight, running: str | None = None) -> None:
        """Stop a pruned trial's conditions: a queued one never starts, a running one stops at its next report
        (``running``, the one reporting now, stops with its answer)."""
        from distributed import Event

        for other, future in entry.futures.items():
            Event(f"{self.channel}/{number}/{self.names.index(other)}/stop", client=self.client).set()
            if other != running and future.key in self.in_flight:
                future.cancel()
                self._finish(future, {"metrics": {"status": RunStatus.CANCELLED}, "task_wall_s": math.nan})

    def _threshold(self) -> tuple[float, list[int]] | None:
        """The pruner's median or percentile of the completed trials' feasible objectives [rad], and those trials'
        numbers; None before ``warmup_trials`` trials have completed."""
        from optuna.trial import TrialState

        completed = self.study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
        feasible = [t for t in completed if t.value is not None and t.user_attrs.get("constraint", 0.0) <= 0]
        if len(completed) < self.spec.pruner.warmup_trials or not feasible:
            return None
        share = 50.0 if self.spec.pruner.kind == "median" else self.spec.pruner.percentile
        return float(np.percentile([t.value for t in feasible], share)), sorted(t.number for t in feasible)

    def _check_bound(self, number: int, entry: TrialInFlight) -> None:
        """Prune the trial if its finished conditions already put its objective above the pruner's median or
        percentile of the completed trials' feasible objectives (after ``warmup_trials`` completed trials). A
        condition that did not end ok leaves the trial to end infeasible, as it would without the bound."""
        values = [condition_objective(outcome["metrics"], self.num_joints) for outcome in entry.outcomes.values()]
        against = self._threshold()
        if None in values or against is None:
            return
        threshold, numbers = against
        bound = aggregate_lower_bound(self.spec.aggregate, values, len(self.names))
        if bound <= threshold:
            return
        finished = [c for c in self.names if c in entry.outcomes]
        reason = (f"pruned after {', '.join(finished)}: its {self.spec.aggregate} already at least {bound:.3g} rad, "
                  f"worse than the {_pruner_rule(self.spec.pruner)} of the completed trials' objectives "
                  f"({threshold:.3g} rad) whatever the other conditions give")
        self._prune_by_bound(number, entry, bound, numbers, reason)

    def _prune_by_bound(self, number: int, entry: TrialInFlight, bound: float, against: list[int], reason: str) -> None:
        """Prune the trial by the bound: report it past every period's step, record the completed trials it was
        compared with, and stop its conditions still to finish (``_stop``, which finishes the trial)."""
        entry.trial.set_user_attr("pruned_against", against)
        entry.trial.report(bound, len(self.names) * self.periods)
        entry.pruned = (None, reason)
        if len(entry.outcomes) < len(self.names):
            self._stop(number, entry)

    def _answer(self, reports) -> None:
        from distributed import Event

        for tag, period, value in reports:
            number, c = (int(part) for part in tag.rsplit("/", 2)[1:])
            entry = self.trials.get(number)
            stop = entry is None or entry.pruned is not None
            if not stop and self.pruner is not None and math.isfinite(value):
                step = c * self.periods + period
                entry.trial.report(value, step)
                if self.pruner.prune(self.study, _reported_at(number, step, value)):
                    where = f" of {self.names[c]}" if self.spec.conditions else ""
                    share = ("that period" if self.spec.pruner.window == 1.0
                             else f"the last {self.spec.pruner.window:g} of that period")
                    reason = (f"pruned at the end of reference period {period}{where}: {value:.3g} rad over "
                              f"{share}, worse than the {_pruner_rule(self.spec.pruner)} of the completed trials at "
                              "that period")
                    entry.pruned = (period, reason)
                    stop = True
                    self._stop(number, entry, running=self.names[c])
            if stop:
                Event(f"{tag}/stop", client=self.client).set()
            Event(f"{tag}/{period}", client=self.client).set()


def _pruner_rule(config: PrunerConfig) -> str:
    return "median" if config.kind == "median" else f"{config.percentile:g}th percentile"


def _reported_at(number: int, step: int, value: float):
    """A trial as the pruner reads it: this one report alone (Optuna's pruners judge a trial by its best report
    over all steps, and steps of different conditions are not comparable)."""
    from optuna.trial import FrozenTrial, TrialState

    return FrozenTrial(number=number, state=TrialState.RUNNING, value=None, datetime_start=None,
                       datetime_complete=None, params={}, distributions={}, user_attrs={}, system_attrs={},
                       intermediate_values={step: value}, trial_id=-1)


def _tell(study, done: TrialInFlight, spec: TuneSpec, n: int) -> str:
    """Tell Optuna a trial's result from the outcome of each of its conditions."""
    from optuna.trial import TrialState

    trial, outcomes = done.trial, done.outcomes
    names = condition_names(spec)
    if done.pruned is not None:
        period, reason = done.pruned
        trial.set_user_attr("status", RunStatus.PRUNED.value)
        if period is not None:
            trial.set_user_attr("pruned_at_period", period)
        trial.set_user_attr("reason", reason)
        finished = {name: condition_objective(o["metrics"], n) for name, o in outcomes.items()}
        trial.set_user_attr("conditions", {k: v for k, v in finished.items() if v is not None})
        walls = [o.get("task_wall_s", math.nan) for o in outcomes.values()]
        trial.set_user_attr("wall_time_s", float(sum(w for w in walls if math.isfinite(w))))
        study.tell(trial, state=TrialState.PRUNED)
        return RunStatus.PRUNED
    first = outcomes[names[0]]["metrics"]
    trial.set_user_attr("wall_time_s", float(sum(o.get("task_wall_s", float("nan")) for o in outcomes.values())))
    trial.set_user_attr("task_wall_s", max(float(o.get("task_wall_s", float("nan"))) for o in outcomes.values()))
    trial.set_user_attr("steady_rms", joint_values(first, "steady_rms_error", n))
    trial.set_user_attr("peak_torque", joint_values(first, "peak_applied_torque", n))
    objectives, broken = {}, []
    for name in names:
        m = outcomes[name]["metrics"]
        status = m.get("status", RunStatus.FAILED)
        objectives[name] = max(joint_values(m, "steady_rms_error", n))
        if status != RunStatus.OK or not math.isfinite(objectives[name]):
            broken.append(f"{name}: {status} ({m.get('message', '')})" if spec.conditions else
                          (m.get("message", "") or status))
    trial.set_user_attr("conditions", {k: v if math.isfinite(v) else None for k, v in objectives.items()})
    finished = [v for v in objectives.values() if math.isfinite(v)]
    if broken and (not spec.conditions or not finished):
        trial.set_user_attr("status", str(first.get("status", RunStatus.FAILED)) if not spec.conditions else RunStatus.FAILED.value)
        trial.set_user_attr("reason", "; ".join(broken))
        study.tell(trial, state=TrialState.FAIL)
        return trial.user_attrs["status"]
    violation = max(torque_violation(outcomes[name]["metrics"], spec.peak_torque_limit) for name in names)
    per_condition = [smoothness_violations(outcomes[name]["metrics"], spec.constraints) for name in names]
    smooth = {key: max(v[key] for v in per_condition) for key in per_condition[0]}  # the worst condition's
    if broken:  # a condition that did not finish makes the trial infeasible, the condition named
        violation, reasons = max(violation, 1.0), broken
    else:
        reasons = [f"applied torque {100 * violation:.0f} % over a joint's limit"] if violation > 0 else []
        reasons += [f"{SMOOTHNESS_CONSTRAINTS[key][2]} {100 * v:.0f} % over its limit "
                    f"({getattr(spec.constraints, SMOOTHNESS_CONSTRAINTS[key][0]):g})" for key, v in smooth.items() if v > 0]
    worst = max([violation, *smooth.values()])
    status = RunStatus.INFEASIBLE if worst > 0 else RunStatus.OK
    trial.set_user_attr("status", status)
    if reasons:
        trial.set_user_attr("reason", "; ".join(reasons))
    for attr, key in (("chatter", "chatter_share"), ("torque_rate", "max_torque_rate")):  # over joints, conditions
        values = np.array([joint_values(outcomes[name]["metrics"], key, n) for name in names], dtype=float)
        trial.set_user_attr(attr, float(np.nanmax(values)) if np.isfinite(values).any() else math.nan)
    trial.set_user_attr("constraint", worst)
    trial.set_constraint("torque", violation)
    for key, v in smooth.items():
        trial.set_constraint(key, v)
    study.tell(trial, AGGREGATES[spec.aggregate](finished))
    return status


def write_tune_page(study, spec: TuneSpec, folder: Path, best) -> Path:
    """report.html: the best trial, the optimisation history, the objective against each parameter, the rows."""
    import matplotlib.pyplot as plt  # Optuna's plots draw with pyplot (headless: its default backend is Agg)
    import optuna.visualization.matplotlib as ovm

    from afofc_drake.pages.report import csv_page, write_page

    figures = []
    completed = [t for t in study.trials if t.value is not None]
    if completed:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # Optuna's matplotlib plots are marked experimental
            ax = ovm.plot_optimization_history(study)
            base_value = _objective_of(_base_trial(study))
            if math.isfinite(base_value):
                ax.axhline(base_value, color="0.3", linestyle="--", label=f"the base (trial 0): {base_value:.3g}")
                ax.legend()
            plt.gcf().set_size_inches(8, 4.5)
            plt.tight_layout()
            plt.savefig(folder / TUNE_HISTORY, dpi=110)
            plt.close("all")
            ovm.plot_slice(study)
            plt.gcf().set_size_inches(max(4.0 * len(spec.space), 6.0), 4.0)
            plt.tight_layout()
            plt.savefig(folder / TUNE_SLICE, dpi=110)
            plt.close("all")
        figures = [TUNE_HISTORY, TUNE_SLICE]
    summary = (f"best: trial {best.number}, worst joint's steady RMS error {best.value:.4g} rad; its scenario: "
               f"<a href=\"{TUNE_BEST}\">{TUNE_BEST}</a>") if best else "no feasible trial yet"
    base_value = _objective_of(_base_trial(study))
    intro = (f"{summary}; the base scenario, trial 0 (dashed in the history): {base_value:.4g} rad. "
             "Objective: the worst joint's steady RMS error, minimised; failed and infeasible trials are "
             f"rows with their reason. The spec: <a href=\"{TUNE_SPEC}\">{TUNE_SPEC}</a>; the rows: "
             f"<a href=\"{TUNE_CSV}\">{TUNE_CSV}</a>.")
    return write_page(folder / REPORT_FILE, csv_page(f"afofc tune: {folder.name}", intro,
                                                     trials_page_csv((folder / TUNE_CSV).read_text()), figures))


def trials_page_csv(text: str, reason_chars: int = 60) -> str:
    """trials.csv as the report shows it: the best trials first (feasible, by objective), then the rest by
    number; numbers to 3 significant digits, reasons cut to ``reason_chars``, peak torques left to the file."""
    rows = list(csv.DictReader(io.StringIO(text)))
    if not rows:
        return text
    columns = [c for c in rows[0] if not c.startswith("peak_torque_q")]

    def rank(row):
        ok = row["status"] == RunStatus.OK and row["objective"] not in ("", "nan")
        return (0, float(row["objective"]), int(row["trial"])) if ok else (1, 0.0, int(row["trial"]))

    def shown(column, value):
        if column in ("trial", "status", "pruned_at_period"):
            return value
        if column == "reason":
            return value if len(value) <= reason_chars else value[: reason_chars - 3] + "..."
        try:
            return f"{float(value):.3g}"
        except ValueError:
            return value

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    for row in sorted(rows, key=rank):
        writer.writerow([shown(c, row[c]) for c in columns])
    return buffer.getvalue()
