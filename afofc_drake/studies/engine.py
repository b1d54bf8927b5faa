"""The engine of every study: cases (a named, validated scenario each) run as tasks on ``dask.distributed``.

Every study reads as spec -> cases -> rows -> page on this one engine, each step in its module:
- ``studies.spec`` reads a study's spec file, ``studies.folder`` claims its folder by the hash of what its runs
  compute, ``studies.rows`` appends its CSV rows, ``studies.progress`` draws its progress line;
- here, ``engine()`` gives a client (the caller's, an existing scheduler's, or a ``LocalCluster`` of worker
  processes bound to 127.0.0.1, closed on exit);
- ``run_cases`` submits cases and hands each finished run to a callback as it completes (``submit`` and
  ``outcome_of`` are its two halves, for a study that decides what to run next, as the tuner does). A run
  that fails, times out or loses its worker is an outcome with its status, never an exception;
- ``wall_budget`` is the one rule for a run's wall budget.
"""

import contextlib
import dataclasses
import logging
import os
import time
from collections.abc import Callable

from afofc_drake.scenario import CheckedScenario, Scenario, check_scenario
from afofc_drake.simulation.outcome import Outcome
from afofc_drake.validation import InputError


class RunsNotFinished(RuntimeError):
    """A study that needs every one of its runs (the recovery, reproduce) had one that did not finish: one line
    naming each, its status and why. Not bad input (the input was read and checked), not a bug: ``afofc`` exits
    with its own code (cli.EXIT_CODES)."""


@dataclasses.dataclass

class Case:
    run: str  # stable name, e.g. "run-0003"
    values: dict[str, str]  # swept field -> value (YAML text)
    scenario: Scenario


def one_line(err: BaseException, limit: int = 300) -> str:
    """An exception as one line of at most ``limit`` characters (a row's message, not a traceback)."""
    text = f"{type(err).__name__}: {' '.join(str(err).split())}"
    return text if len(text) <= limit else text[: limit - 3] + "..."


# [s] how long a run waits for the study's answer to a period's report before it goes on unpruned (the study
# answers within its polling slice; no answer means it is gone)
REPORT_REPLY_TIMEOUT = 60.0


def ask_study(queue_name: str, tag: str):
    """On a worker: a ``PeriodCheck.decide`` that sends (tag, period, value) to the study's ``distributed.Queue``
    and waits for its answer, the ``distributed.Event`` ``TAG/PERIOD``; the run stops where the study has set
    ``TAG/stop``. Both live on the scheduler, so a worker needs no access to the study's storage."""
    from distributed import Event, Queue

    queue = Queue(queue_name)

    def decide(period: int, value: float) -> bool:
        queue.put((tag, period, value))
        if not Event(f"{tag}/{period}").wait(timeout=REPORT_REPLY_TIMEOUT):
            return False
        return Event(f"{tag}/stop").is_set()

    return decide


def run_task(scenario: CheckedScenario, run_timeout: float | None, keep_result: bool,
             report_to: tuple[str, str, float] | None = None, stop_above: float | None = None) -> Outcome:
    """Run one checked scenario on a worker (it arrives as its YAML text, and is not checked again: its type
    says the study checked it): its ``Outcome``, with its arrays when ``keep_result`` and the task's wall time.
    Never raises: a failure is a status. With ``report_to``
    (queue name, tag, window share) the run reports its running objective after each reference period, over that
    share of the period (``ask_study``, ``PeriodCheck``). With ``stop_above`` [rad] the run stops ("pruned") once its
    worst joint's steady RMS error is sure to end above it (``SteadyBound``)."""
    from afofc_drake.simulation import PeriodCheck, SteadyBound, simulate

    start = time.perf_counter()
    try:
        check = None
        if report_to is not None:
            queue_name, tag, window = report_to
            check = PeriodCheck(scenario.reference_period, ask_study(queue_name, tag), window)
        bound = None if stop_above is None else SteadyBound(stop_above)
        outcome = simulate(scenario, wall_budget=run_timeout, period_check=check, steady_bound=bound)
        if not keep_result:
            outcome = outcome.without_arrays()
    except Exception as err:  # noqa: BLE001 (any exception is a failed row, with its one-line message)
        outcome = Outcome.failed(one_line(err))
    outcome.task_wall_s = time.perf_counter() - start
    return outcome


def wall_budget(wall: float, factor: float, minimum: float) -> float:
    """[s] The one rule for a study's run wall budget: ``factor`` x the wall time [s] of the run it derives from
    (the same loop's nominal run: a compare's controller, a tune's base trial), at least ``minimum`` [s]."""
    return max(minimum, factor * wall)


# What a client needs to reach a tls:// scheduler (dask's config, e.g. ~/.config/dask/*.yaml or DASK_* variables).
TLS_CLIENT_KEYS = ("distributed.comm.tls.ca-file", "distributed.comm.tls.client.cert")


def check_tls_config(scheduler: str) -> None:
    """For a ``tls://`` address, InputError naming the ``distributed.comm.tls.*`` keys that are not set (dask
    would fail later with "TLS expects a ssl_context argument")."""
    if not scheduler.startswith("tls://"):
        return
    import dask.config

    missing = [key for key in TLS_CLIENT_KEYS if not dask.config.get(key, None)]
    if missing:
        raise InputError(f"--scheduler {scheduler}: a tls:// scheduler needs dask's TLS config, and "
                         f"{', '.join(missing)} {'is' if len(missing) == 1 else 'are'} not set "
                         "(see docs/sweeps.md, On a cluster)")


SCHEDULER_CONNECT_TIMEOUT = 5.0  # [s] how long a client tries to reach an existing scheduler


def make_client(workers: int | None = None, scheduler: str | None = None):
    """A dask.distributed Client: an existing scheduler at ``scheduler`` (InputError naming it when none answers
    within SCHEDULER_CONNECT_TIMEOUT), else a LocalCluster of ``workers`` single-threaded worker processes (default:
    the machine's cores) on localhost only."""
    from distributed import Client, LocalCluster

    if scheduler:
        check_tls_config(scheduler)
        try:
            return Client(scheduler, timeout=SCHEDULER_CONNECT_TIMEOUT)
        except (OSError, TimeoutError):  # dask retries a refused connection until its timeout
            raise InputError(f"--scheduler {scheduler}: no dask scheduler answered within "
                             f"{SCHEDULER_CONNECT_TIMEOUT:g} s (is one running there, and reachable from here?)") from None
    n = workers or os.cpu_count() or 1
    # A batched stream that closes as the cluster shuts down (a stop by SIGTERM) logs its CommClosedError at INFO with
    # a traceback, and the cluster puts distributed's log level back when it closes, so that line could land after a
    # clean stop: this logger keeps to warnings.
    logging.getLogger("distributed.batched").setLevel(logging.WARNING)
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None, silence_logs=40)
    return Client(cluster)


def close_client(client) -> None:
    cluster = getattr(client, "cluster", None)
    client.close()
    if cluster is not None:
        cluster.close()


@contextlib.contextmanager

def engine(client=None, workers: int | None = None, scheduler: str | None = None, needed: bool = True):
    """``client`` itself when given; else, when ``needed``, a new ``make_client(workers, scheduler)``
    closed on exit (else None: nothing to run, no cluster started)."""
    if client is not None or not needed:
        yield client
        return
    own = make_client(workers, scheduler)
    try:
        yield own
    finally:
        close_client(own)


def _import_factory(factory: str) -> str:
    """On a worker: import a ``!Python`` controller's factory; the one-line reason when it cannot."""
    from afofc_drake.diagrams.controllers.python import Python, load_factory

    try:
        load_factory(Python(factory=factory))
    except InputError as err:
        return str(err)
    return ""


def prepare_workers(client, scenarios: list[Scenario]) -> None:
    """Make every ``!Python`` controller of ``scenarios`` importable on every worker of ``client``: a
    ``file.py`` factory is shipped to them (Dask's ``upload_file``, so a scheduler's workers on other machines
    get it too); then each worker imports each factory. InputError naming the worker and the factory
    otherwise, before any run."""
    from afofc_drake.diagrams.controllers import Python

    factories = {s.controller.factory: s.controller for s in scenarios if isinstance(s.controller, Python)}
    if not factories:
        return
    for config in factories.values():
        if config.file is not None and config.file.is_file():
            client.upload_file(str(config.file), load=False)
    for factory in factories:
        failed = {worker: why for worker, why in client.run(_import_factory, factory).items() if why}
        if failed:
            worker, why = next(iter(failed.items()))
            raise InputError(f"worker {worker} ({len(failed)} of {len(client.scheduler_info()['workers'])}): {why}")


def submit(client, scenario: CheckedScenario, run_timeout: float | None = None, keep_result: bool = False,
           report_to: tuple[str, str, float] | None = None, priority: int = 0, stop_above: float | None = None):
    """One run of a checked ``scenario`` as a task (its future); ``outcome_of`` reads it. ``report_to`` and
    ``stop_above``: see ``run_task``; ``priority``: Dask's (higher runs first)."""
    return client.submit(run_task, check_scenario(scenario), run_timeout, keep_result, report_to, stop_above,
                         pure=False, priority=priority)


def outcome_of(future) -> Outcome:
    """A finished task's ``Outcome``; a worker that died (a crash, a kill) is a failed outcome, not an exception.
    The future is released."""
    try:
        outcome = future.result()
    except Exception as err:  # noqa: BLE001 (KilledWorker, a crash in the worker: a failed row)
        outcome = Outcome.failed(one_line(err))
    future.release()
    return outcome


def run_cases(cases: list[Case], on_done: Callable[[Case, Outcome], None], client,
              run_timeout: float | None | Callable[[Case], float | None] = None, keep_result: bool = False) -> None:
    """Submit every case to ``client``; call ``on_done(case, outcome)`` in the order runs finish. ``run_timeout``
    [s]: every run's wall budget, or a function giving each case's.

    A ``!Python`` controller is made importable on every worker first (``prepare_workers``).
    """
    from distributed import as_completed

    if not cases:
        return
    prepare_workers(client, [case.scenario for case in cases])
    budget_of = run_timeout if callable(run_timeout) else lambda case: run_timeout
    futures = [submit(client, case.scenario, budget_of(case), keep_result) for case in cases]
    case_of = {future.key: case for future, case in zip(futures, cases)}
    for future in as_completed(futures):
        on_done(case_of[future.key], outcome_of(future))
