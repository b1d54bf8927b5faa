"""A tune's study: Optuna's journal storage in the tune folder, the base trial first, then as many trials in flight
as there are workers (Optuna's ask and tell), each told from its ``TrialRecord``; trials.csv, best.yaml, the page
and calls.json written as they finish."""

import dataclasses
import json
import math
import time
import warnings
from pathlib import Path

from afofc_drake.pages.tune_page import write_tune_page
from afofc_drake.results.atomic import write_text_atomic
from afofc_drake.results.files import TUNE_BEST, TUNE_CALLS, TUNE_CSV, TUNE_SPEC, TUNE_STUDY
from afofc_drake.scenario import Scenario, apply_overrides, check_scenario, dump_scenario
from afofc_drake.simulation import RunStatus
from afofc_drake.studies.engine import engine, prepare_workers, wall_budget
from afofc_drake.studies.folder import claim_folder
from afofc_drake.studies.progress import Progress
from afofc_drake.studies.status import StudyStatus, row_status
from afofc_drake.studies.tune.record import (
    TrialRecord,
    base_trial,
    best,
    close_interrupted,
    counted,
    judge,
    objective_of,
    pruned_record,
    trials_columns,
    trials_csv,
)
from afofc_drake.studies.tune.scheduler import TrialInFlight, TrialRuns
from afofc_drake.studies.tune.spec import (
    TuneSpec,
    base_params,
    check_spec,
    condition_names,
    distributions,
    dump_tune_spec,
    overrides_for,
    sampler_of,
    spec_hash,
)

STUDY_NAME = "afofc-tune"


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


def open_study(folder: Path, spec: TuneSpec):
    """The folder's Optuna study (created, or loaded to resume), its sampler seeded past the trials it holds, so that
    a resumed tune does not draw its first trials again. The folder is claimed first (``claim_folder``)."""
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = JournalStorage(JournalFileBackend(str(folder / TUNE_STUDY)))
    study = optuna.create_study(study_name=STUDY_NAME, storage=storage, direction="minimize",
                                sampler=sampler_of(spec, spec.seed), load_if_exists=True)
    study.sampler = sampler_of(spec, spec.seed + len(study.trials))
    return study


def tell(study, done: TrialInFlight, spec: TuneSpec, num_joints: int) -> RunStatus | StudyStatus:
    """Tell Optuna a finished trial from its record (``record.judge``, or ``record.pruned_record``); its status."""
    from optuna.trial import TrialState

    trial = done.trial
    if done.pruned is not None:
        period, reason = done.pruned
        pruned_record(done.outcomes, reason, period, num_joints).write(trial)
        study.tell(trial, state=TrialState.PRUNED)
        return RunStatus.PRUNED
    record, value, constraints = judge(done.outcomes, condition_names(spec), spec, num_joints)
    record.write(trial)
    if value is None:
        study.tell(trial, state=TrialState.FAIL)
    else:
        for name, violation in constraints.items():
            trial.set_constraint(name, violation)
        study.tell(trial, value)
    return row_status(record.status)


def winner_scenario(base: Scenario, spec: TuneSpec, winner) -> Scenario:
    """The best trial's scenario (best.yaml), its description naming the trial and its objective."""
    scenario = base if TrialRecord.of(winner).base else apply_overrides(base, overrides_for(base, spec, winner.params))
    return dataclasses.replace(scenario, description=f"{scenario.description} (afofc tune: trial {winner.number}, "
                                                     f"{winner.value:.4g} rad)")


def write_trials(folder: Path, study, columns: list, num_joints: int) -> None:
    """trials.csv as the study stands: rewritten after each trial, so that a running tune can be read."""
    write_text_atomic(folder / TUNE_CSV, trials_csv(study, columns, num_joints))


def run_tune(spec: TuneSpec, folder, workers: int | None = None, scheduler: str | None = None,
             run_timeout: float | None = None, client=None, progress: Progress | None = None) -> TuneSummary:
    """Run the spec's trials not yet in ``folder``'s study, on the engine; write trials.csv, best.yaml and
    report.html."""
    base = check_spec(spec)  # every key checked before any trial starts
    folder = Path(folder)
    claim_folder(folder, TUNE_SPEC, spec_hash(spec, base), dump_tune_spec(spec), "tune")
    study = open_study(folder, spec)
    close_interrupted(study)
    space = distributions(spec)
    n = base.num_joints
    columns = trials_columns(list(spec.space), list(spec.conditions), n)
    start = time.perf_counter()
    ran = 0
    budget = run_timeout
    todo = spec.trials - len(counted(study))
    todo_at_start, slots = todo > 0, 0
    with engine(client, workers, scheduler, needed=todo > 0) as running:
        if todo > 0:
            prepare_workers(running, [base])
        if progress and todo > 0:
            progress.start(spec.trials, spec.trials - todo)
        runs = TrialRuns(running, study, spec, base) if todo > 0 else None
        if todo > 0 and base_trial(study) is None:
            # The base scenario is the first trial, so that best.yaml is never worse than where the user started;
            # its wall time sets each trial's budget (gains that track badly are also the stiff ones).
            study.enqueue_trial(base_params(base, spec), user_attrs=TrialRecord(base=True).to_dict())
            with warnings.catch_warnings():
                warnings.filterwarnings("ignore", "Fixed parameter")  # the base's own value may lie outside the space
                trial = study.ask(space)
            runs.submit(trial, base, run_timeout)
            while runs.in_flight:
                for done in runs.finished():
                    status = tell(study, done, spec, n)
                    if progress:
                        progress.update(f"trial {trial.number} (the base)", status)
            todo, ran = todo - 1, ran + 1
            write_trials(folder, study, columns, n)
        base_record = TrialRecord.of(base_trial(study))
        if todo > 0 and budget is None:
            wall = base_record.task_wall_s
            budget = wall_budget(wall, spec.wall_budget_factor, spec.min_wall_budget)
            if progress:
                progress.say(f"base trial: {base_record.status}, its longest run {wall:.1f} s; run "
                             f"wall budget {budget:.0f} s")
        slots = max(1, len(running.scheduler_info().get("workers", {}))) if todo > 0 else 1
        while todo > 0 or (runs is not None and runs.in_flight):  # as many runs in flight as workers
            while todo > 0 and len(runs.in_flight) < slots:  # Optuna asks with what it was told
                trial = study.ask(space)
                runs.submit(trial, check_scenario(apply_overrides(base, overrides_for(base, spec, trial.params))),
                            budget)
                todo -= 1
            for done in runs.finished():
                status = tell(study, done, spec, n)
                ran += 1
                leader = best(study)
                if progress:
                    progress.update(f"trial {done.trial.number}", status,
                                    f"best {leader.value if leader else math.inf:.3g} rad")
                write_trials(folder, study, columns, n)
    winner = best(study)
    write_trials(folder, study, columns, n)
    best_yaml = None if winner is None else dump_scenario(winner_scenario(base, spec, winner))
    write_tune_page(study, len(spec.space), folder, winner, objective_of(base_trial(study)))
    if best_yaml is not None:  # written with calls.json, the call's last files
        write_text_atomic(folder / TUNE_BEST, best_yaml)
    calls = json.loads((folder / TUNE_CALLS).read_text()) if (folder / TUNE_CALLS).is_file() else []
    calls.append({"trials_run": ran, "wall_s": time.perf_counter() - start, "workers": slots if todo_at_start else 0,
                  "trial_budget_s": budget, "finished_after": len(counted(study))})
    write_text_atomic(folder / TUNE_CALLS, json.dumps(calls, indent=2) + "\n")  # how long each call took
    return TuneSummary(folder, len(counted(study)), ran, winner.value if winner else math.inf,
                       winner.number if winner else None, time.perf_counter() - start, budget or float("nan"),
                       objective_of(base_trial(study)))
