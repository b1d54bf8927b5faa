"""The trials in flight: a task per condition on the engine, and, with a pruner, the study's end of their reports
(``TrialRuns``). The decisions are the pure functions of ``pruning``; this module asks Optuna and Dask."""

import dataclasses
import math
import typing
import uuid

from afofc_drake.scenario import Scenario
from afofc_drake.simulation import Outcome
from afofc_drake.studies.engine import outcome_of, submit
from afofc_drake.studies.status import StudyStatus
from afofc_drake.studies.tune.pruning import (
    aggregate_lower_bound,
    condition_objective,
    condition_stop_above,
    hardest_first,
    pruner_rule,
    pruner_share,
    threshold,
)
from afofc_drake.studies.tune.record import TrialRecord, completed_conditions, feasible_completed
from afofc_drake.studies.tune.spec import TuneSpec, condition_names, condition_scenario


@dataclasses.dataclass


class TrialInFlight:
    trial: typing.Any  # optuna.Trial
    futures: dict  # condition name -> its task's future
    outcomes: dict[str, Outcome] = dataclasses.field(default_factory=dict)  # condition -> its outcome, as they finish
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
        self._rule = pruner_rule(spec.pruner.kind, spec.pruner.percentile)
        if spec.pruner.kind != "none":
            self.poll = self.POLL
            from distributed import Queue

            # The runs report even without mid-run pruning: a report is where a running condition learns to stop.
            self.pruner = spec.pruner.make() if spec.pruner.mid_run else None
            self.channel = f"afofc-tune-{uuid.uuid4().hex}"
            self.queue = Queue(self.channel, client=client)

    def submit(self, trial, scenario: Scenario, budget: float | None) -> None:
        futures = {}
        order = hardest_first(completed_conditions(self.study), self.names) if self.bound else self.names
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

    def _finish(self, future, outcome: Outcome) -> None:
        _, number, name = self.in_flight.pop(future.key)
        entry = self.trials[number]
        entry.outcomes[name] = outcome
        bound = outcome.metrics.steady_rms_lower_bound
        if bound is not None and entry.pruned is None:  # the run stopped itself (SteadyBound)
            reason = (f"{name}: {outcome.message} (the {self._rule} of the completed "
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
                self._finish(future, Outcome.failed("", StudyStatus.CANCELLED))

    def _threshold(self) -> tuple[float, list[int]] | None:
        """The pruner's median or percentile of the completed trials' feasible objectives [rad], and those trials'
        numbers; None before ``warmup_trials`` trials have completed."""
        from optuna.trial import TrialState

        completed = self.study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
        feasible = feasible_completed(self.study)
        config = self.spec.pruner
        value = threshold([t.value for t in feasible], len(completed), config.warmup_trials,
                          pruner_share(config.kind, config.percentile))
        return None if value is None else (value, sorted(t.number for t in feasible))

    def _check_bound(self, number: int, entry: TrialInFlight) -> None:
        """Prune the trial if its finished conditions already put its objective above the pruner's median or
        percentile of the completed trials' feasible objectives (after ``warmup_trials`` completed trials). A
        condition that did not end ok leaves the trial to end infeasible, as it would without the bound."""
        values = [condition_objective(o.metrics.joint("steady_rms_error", self.num_joints), o.ok)
                  for o in entry.outcomes.values()]
        against = self._threshold()
        if None in values or against is None:
            return
        threshold, numbers = against
        bound = aggregate_lower_bound(self.spec.aggregate, values, len(self.names))
        if bound <= threshold:
            return
        finished = [c for c in self.names if c in entry.outcomes]
        reason = (f"pruned after {', '.join(finished)}: its {self.spec.aggregate} already at least {bound:.3g} rad, "
                  f"worse than the {self._rule} of the completed trials' objectives "
                  f"({threshold:.3g} rad) whatever the other conditions give")
        self._prune_by_bound(number, entry, bound, numbers, reason)

    def _prune_by_bound(self, number: int, entry: TrialInFlight, bound: float, against: list[int], reason: str) -> None:
        """Prune the trial by the bound: report it past every period's step, record the completed trials it was
        compared with, and stop its conditions still to finish (``_stop``, which finishes the trial)."""
        TrialRecord(pruned_against=against).write(entry.trial)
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
                              f"{share}, worse than the {self._rule} of the completed trials at "
                              "that period")
                    entry.pruned = (period, reason)
                    stop = True
                    self._stop(number, entry, running=self.names[c])
            if stop:
                Event(f"{tag}/stop", client=self.client).set()
            Event(f"{tag}/{period}", client=self.client).set()


def _reported_at(number: int, step: int, value: float):
    """A trial as the pruner reads it: this one report alone (Optuna's pruners judge a trial by its best report
    over all steps, and steps of different conditions are not comparable)."""
    from optuna.trial import FrozenTrial, TrialState

    return FrozenTrial(number=number, state=TrialState.RUNNING, value=None, datetime_start=None,
                       datetime_complete=None, params={}, distributions={}, user_attrs={}, system_attrs={},
                       intermediate_values={step: value}, trial_id=-1)
