"""A tune spec: its schema (``TuneSpec``: the base, the search space, the sampler, the conditions, the pruner, the
constraints) and its check, every key before any trial starts; the overrides that write a trial's parameters into
its scenario, and Optuna's distributions and sampler for the space."""

# No `from __future__ import annotations`: pydrake's YAML reader needs real types in TuneSpec.

import dataclasses
import math
import re
import typing

from pydrake.common.yaml import yaml_dump_typed

from afofc_drake.scenario import Scenario, apply_overrides, check_scenario, dump_scenario, load_scenario
from afofc_drake.scenario.loading import OLD_CONTROLLER_SECTIONS
from afofc_drake.studies.conditions import check_conditions, sized_overrides
from afofc_drake.studies.folder import content_hash
from afofc_drake.studies.spec import load_spec
from afofc_drake.studies.tune.pruning import AGGREGATES
from afofc_drake.validation import InputError

SAMPLERS = ("tpe", "random", "cmaes")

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



CONSTRAINT_WINDOWS = ("steady", "run")


@dataclasses.dataclass

class TuneConstraints:
    """Smoothness a trial must keep to be feasible, over every joint and condition (each optional; the torque the
    plant receives, as ``simulation.metrics.smoothness_metrics`` measures it). ``window: run`` holds the whole run,
    start included, as a real arm's driver and the bench judge it: the chatter share over the run
    (``run_chatter_share``) and the rate on 99 % of its ticks (``run_torque_rate``, the scenario's
    ``smoothness.rate_share``); ``steady``, the steady window's share and its largest rate."""

    chatter: typing.Optional[float] = None  # noqa: UP045 ([-] the largest chatter share; e.g. 0.05)
    torque_rate: typing.Optional[float] = None  # noqa: UP045 ([N m/s] the largest torque rate; e.g. 1000)
    window: str = "steady"  # "steady" (t >= steady_start) or "run" (the whole run, start included)

    def validate(self, prefix: str = "constraints") -> None:
        if self.window not in CONSTRAINT_WINDOWS:
            raise InputError(f"{prefix}.window must be one of {CONSTRAINT_WINDOWS}, got {self.window!r}")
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



def load_tune_spec(path=None, text: str | None = None) -> TuneSpec:
    """A tune spec file (or its ``text``), every key checked (``check_spec``)."""
    spec = load_spec(TuneSpec, "tune spec", path, text, prepare=_no_empty_conditions)
    check_spec(spec)
    return spec



def dump_tune_spec(spec: TuneSpec) -> str:
    """The spec as YAML that ``load_tune_spec`` reads back to the same spec (a tune folder's tune.yaml): with no
    conditions the key is left out, since a written empty ``conditions`` is refused as a slip."""
    text = yaml_dump_typed(spec)
    return text if spec.conditions else re.sub(r"^conditions: \{\}\n", "", text, flags=re.MULTILINE)


def _no_empty_conditions(raw: dict) -> dict:
    if "conditions" in raw and not raw["conditions"]:
        raise InputError("conditions is empty: name at least one (nominal: [] is the trial's scenario itself), "
                         "or leave the key out to tune for the nominal case alone")
    return raw



def tune_spec_from_text(text: str) -> TuneSpec:
    return load_tune_spec(text=text)



def field_value(scenario: Scenario, key: str):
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
        value = field_value(base, key)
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



NOMINAL = "nominal"  # the condition name of a spec without conditions: the trial's scenario itself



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
        current = field_value(base, key)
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



def base_params(base: Scenario, spec: TuneSpec) -> dict[str, float]:
    """The base's own value of every searched field (a list field's first searched entry), for its trial."""
    params = {}
    for key, r in spec.space.items():
        value = field_value(base, key)
        params[key] = float(value[(r.entries or [0])[0]] if isinstance(value, list) else value)
    return params



def distributions(spec: TuneSpec) -> dict:
    from optuna.distributions import CategoricalDistribution, FloatDistribution

    return {key: CategoricalDistribution(r.choices) if r.choices else FloatDistribution(r.low, r.high, log=r.log)
            for key, r in spec.space.items()}



def sampler_of(spec: TuneSpec, seed: int):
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
