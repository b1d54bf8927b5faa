"""Tuning: a scenario's gains found by Optuna, trials run on the Dask engine, resumable from the folder.

By concern: ``spec`` (the schema and its check), ``record`` (``TrialRecord``, the only reader and writer of
Optuna's user attributes, and trials.csv), ``pruning`` (the pruning and constraint rules, pure functions),
``scheduler`` (the trials in flight and the study's end of their reports), ``study`` (``run_tune``); the page is
``pages.tune_page``.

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
  trial; the same command resumes up to ``trials``; a different spec into the same folder is refused (its tune.yaml
  carries the spec's hash: ``studies.folder.claim_folder``, as every study's folder).
- Outputs: ``trials.csv``, ``best.yaml`` (the best feasible trial's complete scenario: ``afofc run best.yaml``
  gives its metrics again) and ``report.html`` with the optimisation history and the objective against
  each parameter.
"""

from afofc_drake.studies.tune.pruning import AGGREGATES, aggregate_lower_bound, hardest_first, torque_violation
from afofc_drake.studies.tune.record import TrialRecord
from afofc_drake.studies.tune.spec import (
    PrunerConfig,
    SearchRange,
    TuneConstraints,
    TuneSpec,
    check_spec,
    condition_names,
    condition_scenario,
    dump_tune_spec,
    load_tune_spec,
    overrides_for,
    tune_spec_from_text,
)
from afofc_drake.studies.tune.study import TuneSummary, run_tune

__all__ = [
    "AGGREGATES",
    "PrunerConfig",
    "SearchRange",
    "TrialRecord",
    "TuneConstraints",
    "TuneSpec",
    "TuneSummary",
    "aggregate_lower_bound",
    "check_spec",
    "condition_names",
    "condition_scenario",
    "dump_tune_spec",
    "hardest_first",
    "load_tune_spec",
    "overrides_for",
    "run_tune",
    "torque_violation",
    "tune_spec_from_text",
]
