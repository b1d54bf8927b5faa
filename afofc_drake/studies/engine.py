"""The engine of every study: cases (a named, validated scenario each) run as tasks on ``dask.distributed``.

Every study reads as spec -> cases -> rows -> page on this one engine:
- ``load_spec`` reads a study's spec file (one line naming the file, the key or the field on bad input) and
  ``content_hash`` fingerprints what its runs compute, so that a folder refuses another spec;
- ``engine()`` gives a client (the caller's, an existing scheduler's, or a ``LocalCluster`` of worker processes
  bound to 127.0.0.1, closed on exit);
- ``run_cases`` submits cases and hands each finished run to a callback as it completes (``submit`` and
  ``outcome_of`` are its two halves, for a study that decides what to run next, as the tuner does). A run
  that fails, times out or loses its worker is an outcome with its status, never an exception;
- ``Progress`` is the one progress protocol: ``start(total, already)``, ``update(run, status, note)`` and
  ``say(line)``, on one terminal line; a study given none is silent.
"""

import contextlib
import csv
import dataclasses
import hashlib
import io
import os
import sys
import time
from collections.abc import Callable, Iterable
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load, yaml_load_typed

from afofc_drake.results.atomic import write_text_atomic
from afofc_drake.scenario import CheckedScenario, Scenario, check_scenario
from afofc_drake.scenario.loading import explain
from afofc_drake.simulation.status import RunStatus
from afofc_drake.validation import InputError, yaml_syntax_error


class RunsNotFinished(RuntimeError):
    """A study that needs every one of its runs (the recovery, reproduce) had one that did not finish: one line
    naming each, its status and why. Not bad input (the input was read and checked), not a bug: ``afofc`` exits
    with its own code (cli.EXIT_CODES)."""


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


def load_spec(schema, kind: str, path=None, text: str | None = None, prepare: Callable[[dict], dict] | None = None):
    """A study's spec (a ``schema`` dataclass) from the file ``path`` or from ``text``; ``prepare`` may take keys
    out of the raw mapping first (the sweep's grid values stay YAML text). A relative ``base`` that names a file
    beside the spec is read from there. InputError in one line naming the file and the key otherwise."""
    folder, where = None, kind
    if text is None:
        text, folder, where = read_spec_file(path, kind)
    keys = ", ".join(f.name for f in dataclasses.fields(schema))
    raw = spec_mapping(text, where, keys)
    if prepare is not None:
        raw = prepare(raw)
    try:
        # PyYAML's dump keeps the mapping's order (a compare spec's controllers and conditions are its table's).
        spec = yaml_load_typed(schema=schema, data=yaml.safe_dump(raw, sort_keys=False) if raw else "{}")
    except (RuntimeError, ValueError, TypeError) as err:
        raise InputError(f"{where}: {explain(raw, schema) or ' '.join(str(err).split())}") from err
    base = getattr(spec, "base", None)
    if folder is not None and base and not Path(base).is_absolute() and (folder / base).is_file():
        spec.base = str(folder / base)
    return spec


def content_hash(parts: Iterable[str]) -> str:
    """16 hex digits of what a study's runs compute (its expanded scenarios, and what else decides them): a
    folder holding another study's rows is refused by it."""
    digest = hashlib.sha256()
    for part in parts:
        digest.update(part.encode())
    return digest.hexdigest()[:16]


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
             report_to: tuple[str, str, float] | None = None, stop_above: float | None = None) -> dict:
    """Run one checked scenario on a worker (it arrives as its YAML text, and is not checked again: its type
    says the study checked it). Never raises: a failure is a status. With ``report_to``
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
        result = simulate(scenario, wall_budget=run_timeout, period_check=check, steady_bound=bound)
        out = {"metrics": result.metrics, "result": result if keep_result else None}
    except Exception as err:  # noqa: BLE001 (any exception is a failed row, with its one-line message)
        out = {"metrics": {"status": RunStatus.FAILED, "message": one_line(err)}, "result": None}
    out["task_wall_s"] = time.perf_counter() - start
    return out


def wall_budget(wall: float, factor: float, minimum: float) -> float:
    """[s] The one rule for a study's run wall budget: ``factor`` x the wall time [s] of the run it derives from
    (the same loop's nominal run: a compare's controller, a tune's base trial), at least ``minimum`` [s]."""
    return max(minimum, factor * wall)


def _csv_line(columns: list[str], row: dict) -> str:
    buffer = io.StringIO()
    csv.DictWriter(buffer, columns, lineterminator="\n").writerow(row)
    return buffer.getvalue()


def read_rows(path) -> list[dict]:
    """The complete rows of a study's CSV (a line cut off by a kill is dropped)."""
    path = Path(path)
    if not path.is_file():
        return []
    text = path.read_text()
    lines = text.splitlines(keepends=True)
    if lines and not lines[-1].endswith("\n"):
        lines = lines[:-1]
    reader = csv.DictReader(io.StringIO("".join(lines)))
    return [row for row in reader if row.get("wall_time_s") not in (None, "")]


class RowFile:
    """A study's CSV, appended a row at a time (flushed and fsynced) as runs finish, repaired of a cut-off last
    line: a study killed half way keeps every finished row, and ``done`` says which runs (its "run" column) to
    skip."""

    def __init__(self, path: Path, columns: list[str]):
        self.path, self.columns = path, columns
        self.rows = read_rows(path)
        # Rewrite atomically with only complete rows (drops a half-written line left by a kill).
        header = ",".join(columns) + "\n"  # column names are dotted fields and plain words: no quoting
        write_text_atomic(path, header + "".join(_csv_line(columns, r) for r in self.rows))
        self.done = {r["run"] for r in self.rows}

    def append(self, row: dict) -> None:
        with open(self.path, "a") as f:
            f.write(_csv_line(self.columns, row))
            f.flush()
            os.fsync(f.fileno())
        self.rows.append(row)
        self.done.add(row["run"])


def claim_folder(folder: Path, spec_file: str, digest: str, spec_text: str, kind: str) -> None:
    """Make ``folder`` a study's, writing its spec as ``spec_file`` under a first line ``# spec hash DIGEST``;
    InputError when it holds another study's (another hash), so that rows of two specs never mix."""
    existing = Path(folder) / spec_file
    if existing.is_file():
        text = existing.read_text()
        first = text.splitlines()[0] if text else ""
        if first != f"# spec hash {digest}":
            raise InputError(f"{folder} holds another {kind} ({first.removeprefix('# ').strip() or 'no hash'}); "
                             f"this spec has hash {digest}: use another --out")
    Path(folder).mkdir(parents=True, exist_ok=True)
    write_text_atomic(existing, f"# spec hash {digest}\n" + spec_text)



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


def outcome_of(future) -> dict:
    """A finished task's outcome ({"metrics", "result", "task_wall_s"}); a worker that died (a crash, a kill) is a
    failed outcome, not an exception. The future is released."""
    try:
        outcome = future.result()
    except Exception as err:  # noqa: BLE001 (KilledWorker, a crash in the worker: a failed row)
        outcome = {"metrics": {"status": RunStatus.FAILED, "message": one_line(err)}, "result": None,
                   "task_wall_s": float("nan")}
    future.release()
    return outcome


def run_cases(cases: list[Case], on_done: Callable[[Case, dict], None], client,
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


def joint_values(metrics: dict, key: str, n: int) -> list[float]:
    """``metrics[key]`` as n floats, NaN where a failed run has none."""
    values = list(metrics.get(key, [])) + [float("nan")] * n
    return [float(v) for v in values[:n]]



class Progress:
    """The one progress protocol of every study: a count, the statuses so far, a note and an ETA on one
    terminal line (one line per run when not a tty). A study calls ``start(total, already)`` once, then
    ``update(run, status, note)`` as each run finishes; ``say(line)`` prints a line of its own."""

    def __init__(self, stream=None):
        self.stream = stream or sys.stderr
        self.start(0)

    def start(self, total: int, already: int = 0) -> None:
        self.total, self.done, self.already = total, already, already
        self.counts: dict[str, int] = {}
        self.started = time.perf_counter()

    def update(self, run: str, status: str, note: str = "") -> None:
        self.done += 1
        self.counts[status] = self.counts.get(status, 0) + 1
        elapsed = time.perf_counter() - self.started
        finished_here = self.done - self.already
        eta = elapsed / finished_here * max(self.total - self.done, 0)
        width = 24
        filled = int(width * min(self.done, self.total) / max(self.total, 1))
        statuses = " ".join(f"{k} {v}" for k, v in sorted(self.counts.items()))
        line = (f"[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} ({statuses}) "
                f"last {run}: {status}{', ' + note if note else ''}, ETA {eta:.0f} s")
        print(line, end="\r" if self._tty() and self.done < self.total else "\n", file=self.stream, flush=True)

    def say(self, line: str) -> None:
        print(line, file=self.stream, flush=True)

    def _tty(self) -> bool:
        return getattr(self.stream, "isatty", lambda: False)()


