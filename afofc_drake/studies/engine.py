"""The engine of every study: cases (a named, validated scenario each) run as tasks on ``dask.distributed``.

``engine()`` gives a client (the caller's, an existing scheduler's, or a ``LocalCluster`` of worker processes
bound to 127.0.0.1, closed on exit); ``run_cases`` submits cases and hands each finished run to a callback as
it completes. A run that fails, times out or loses its worker is an outcome with its status, never an
exception. ``Progress`` is the one-line progress bar of sweep, compare, recovery and reproduce.
"""

import contextlib
import dataclasses
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path

from pydrake.common.yaml import yaml_load

from afofc_drake.scenario import Scenario, dump_scenario, validate_scenario
from afofc_drake.validation import InputError, yaml_syntax_error


@dataclasses.dataclass
class Case:
    run: str  # stable name, e.g. "run-0003"
    values: dict[str, str]  # swept field -> value (YAML text)
    scenario: Scenario



def read_spec_file(path, kind: str) -> tuple[str, Path, str]:
    """(text, folder, name) of a study's spec file; InputError naming it when it is missing."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{kind} {str(path)!r} not found")
    return path.read_text(), path.parent, str(path)


def spec_mapping(text: str, where: str, keys: str) -> dict:
    """A spec's YAML text as a mapping: a syntax error is one line with its place, anything but a mapping is
    refused naming the ``keys`` expected."""
    try:
        raw = yaml_load(data=text) or {}
    except Exception as err:
        if (syntax := yaml_syntax_error(err, where)) is not None:
            raise syntax from err
        raise
    if not isinstance(raw, dict):
        raise InputError(f"{where}: expected a mapping with {keys}")
    return raw


def check_case(scenario: Scenario) -> Scenario:
    """Everything a run checks before it is built (the scenario, and its controller's own sections), so that
    a study rejects a bad case before any worker starts."""
    return validate_scenario(scenario)


def one_line(err: BaseException, limit: int = 300) -> str:
    """An exception as one line of at most ``limit`` characters (a row's message, not a traceback)."""
    text = f"{type(err).__name__}: {' '.join(str(err).split())}"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def run_task(scenario_yaml: str, run_timeout: float | None, keep_result: bool) -> dict:
    """Run one scenario (given as YAML text) on a worker. Never raises: a failure is a status."""
    from afofc_drake.scenario import scenario_from_yaml_text
    from afofc_drake.simulation import simulate

    start = time.perf_counter()
    try:
        # The study checked the case before submitting it: the worker trusts it.
        result = simulate(scenario_from_yaml_text(scenario_yaml, trusted=True), wall_budget=run_timeout)
        out = {"metrics": result.metrics, "result": result if keep_result else None}
    except Exception as err:  # noqa: BLE001 (any exception is a failed row, with its one-line message)
        out = {"metrics": {"status": "failed", "message": one_line(err)}, "result": None}
    out["task_wall_s"] = time.perf_counter() - start
    return out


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
                         "(see docs/clusters.md)")


def make_client(workers: int | None = None, scheduler: str | None = None):
    """A dask.distributed Client: an existing scheduler at ``scheduler``, else a LocalCluster of
    ``workers`` single-threaded worker processes (default: the machine's cores) on localhost only."""
    from distributed import Client, LocalCluster

    if scheduler:
        check_tls_config(scheduler)
        return Client(scheduler)
    n = workers or os.cpu_count() or 1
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


def run_cases(cases: list[Case], on_done: Callable[[Case, dict], None], client, run_timeout: float | None = None,
              keep_result: bool = False) -> None:
    """Submit every case to ``client``; call ``on_done(case, outcome)`` in the order runs finish.

    A worker that dies (a crash, a kill) makes its run a failed row, not an exception. A ``!Python``
    controller is made importable on every worker first (``prepare_workers``).
    """
    from distributed import as_completed

    if not cases:
        return
    prepare_workers(client, [case.scenario for case in cases])
    submitted = [(client.submit(run_task, dump_scenario(case.scenario), run_timeout, keep_result, pure=False), case)
                 for case in cases]
    case_of = {future.key: case for future, case in submitted}
    for future in as_completed([future for future, _ in submitted]):
        case = case_of[future.key]
        try:
            outcome = future.result()
        except Exception as err:  # noqa: BLE001 (KilledWorker, a crash in the worker: a failed row)
            outcome = {"metrics": {"status": "failed", "message": one_line(err)}, "result": None,
                       "task_wall_s": float("nan")}
        future.release()
        on_done(case, outcome)


def joint_values(metrics: dict, key: str, n: int) -> list[float]:
    """``metrics[key]`` as n floats, NaN where a failed run has none."""
    values = list(metrics.get(key, [])) + [float("nan")] * n
    return [float(v) for v in values[:n]]



class Progress:
    """A count, the statuses so far and an ETA on one terminal line (one line per run when not a tty)."""

    def __init__(self, total: int, already: int, stream=None):
        self.total, self.done, self.already = total, already, already
        self.counts = {}
        self.stream = stream or sys.stderr
        self.start = time.perf_counter()

    def update(self, run: str, status: str) -> None:
        self.done += 1
        self.counts[status] = self.counts.get(status, 0) + 1
        elapsed = time.perf_counter() - self.start
        finished_here = self.done - self.already
        eta = elapsed / finished_here * (self.total - self.done)
        width = 24
        filled = int(width * self.done / max(self.total, 1))
        statuses = " ".join(f"{k} {v}" for k, v in sorted(self.counts.items()))
        line = (f"[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} ({statuses}) "
                f"last {run}: {status}, ETA {eta:.0f} s")
        tty = getattr(self.stream, "isatty", lambda: False)()
        print(line, end="\r" if tty and self.done < self.total else "\n", file=self.stream, flush=True)


