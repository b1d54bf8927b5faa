"""mkdocs hook: fills ``<!-- results: KIND PATH -->`` markers with tables made from the result files under
``docs/results/`` by ``afofc_drake.pages.tables`` (``research/refresh_results.py`` rewrites those files).

KIND is ``runs`` (a folder of run folders), ``arms`` (run folders with the command that made each), ``tasks``
(the same, with each run's reference and a task-space run's frame error), ``tunes`` (tune folders), ``conditions``
(a tune over conditions: its base and best trials), ``sweep`` (a sweep's rows), ``pruning`` (bench_pruning.py's
results), ``timings`` (the wall times of the studies below PATH), ``recovery`` (a recovery.csv) or ``include`` (a
generated markdown file, such as compare.md, put in as it is). A missing file fails the build.

``<!-- fields: scenario -->`` is the table of every scenario field, read from the dataclasses themselves,
``<!-- fields: log -->`` the arrays of a run's log.npz with their units (``simulation.ARRAY_DOC``), and
``<!-- cell: FILE | CONTROLLER | CONDITION -->`` one cell of a compare.csv, for a figure quoted in prose (its worst
joint's steady RMS error; ``<!-- cell: FILE | CONTROLLER | CONDITION | chatter -->``, ``| tv`` or ``| rate`` its
chatter share, torque total variation per second or largest torque rate).

``NUMBER [UNIT]<!-- quote: FILE [FIELD=VALUE ...] KEY [OP ...] -->`` holds a figure quoted in prose to its file
(``quote_value``): FILE under ``docs/results/`` (JSON, or CSV read as rows), ``FILE#NAME`` the list NAME of a JSON
mapping (``franka/measurements.json#runs``); FIELD=VALUE picks the records of a list (a CSV's rows, a JSON list of
mappings) whose FIELD reads VALUE (quoted with "..." where it has spaces);
KEY is a field of each, or a dotted path into it (``integrator.num_steps_taken``), or ``count`` (how many records
were picked); each OP then applies in turn: ``qN`` (joint N's entry, from 1), ``max``, ``min``, ``sum``, ``abs``,
``%`` (times
100), ``*F`` or ``/F`` (a scale, e.g. ``*1000`` for mm), ``/FIELD`` (entry by entry, by another field of the one
record: ``peak_applied_torque /effort_limits max``), ``+F`` or ``-F`` (an offset: ``best_ratio -1 %``, a ratio's
excess in percent). The page's NUMBER must be the value written to as many
significant digits as NUMBER has (``quote_matches``): the build fails (strict) and
``tests/integration/test_docs_numbers.py`` fails where it is not, so a figure cannot outlive its file. The marker
renders as nothing."""

import csv
import json
import logging
import math
import re
import shlex
from pathlib import Path

from afofc_drake.pages.tables import (
    arms_markdown,
    compare_cell,
    pruning_markdown,
    recovery_markdown,
    runs_markdown,
    scenario_fields_markdown,
    sweep_markdown,
    tasks_markdown,
    timings_markdown,
    tune_conditions_markdown,
    tunes_markdown,
)

MARKER = re.compile(r"<!-- results: (\w+) (\S+) -->")
CELL = re.compile(r"<!-- cell: (\S+) \| ([^|]+?) \| ([^|]+?)(?: \| (\w+))? -->")
RESULTS = Path(__file__).parent / "results"
# A number (1818, 0.0094, 4.93e7, -2.5), up to three unit words (rad, N m/s, %), then the marker.
QUOTE = re.compile(r"(?P<number>(?<![\w.])-?\d+(?:\.\d+)?(?:e[-+]?\d+)?)(?P<unit>(?:[ \t]+[A-Za-z%][\w/^%*]*){0,3})"
                   r"<!-- quote: (?P<body>[^>]*?) -->")
log = logging.getLogger("mkdocs.plugins.afofc_docs")


def _records(file: Path):
    if file.suffix == ".csv":
        with file.open(newline="") as f:
            return list(csv.DictReader(f))
    if file.suffix == ".json":
        return json.loads(file.read_text())
    raise ValueError(f"{file}: a quote reads a .json or .csv file")


def _flat(value) -> list[float]:
    if isinstance(value, (list, tuple)):
        return [x for v in value for x in _flat(v)]
    return [float(value)]


def quote_value(body: str, root: Path = RESULTS) -> float:
    """The value that ``<!-- quote: BODY -->`` names, read from its file under ``root`` (see the module's doc)."""
    words = shlex.split(body)
    if not words:
        raise ValueError("an empty quote")
    name, _, inner = words[0].partition("#")
    file, words = root / name, words[1:]
    data = _records(file)
    if inner:
        if not isinstance(data, dict) or inner not in data:
            raise ValueError(f"quote {body!r}: {file.name} has no {inner!r} at its top")
        data = data[inner]
    filters = [w for w in words if "=" in w]
    rest = [w for w in words if "=" not in w]
    if not rest:
        raise ValueError(f"quote {body!r}: no key")
    key, ops = rest[0], rest[1:]
    if filters:
        if isinstance(data, dict):
            raise ValueError(f"quote {body!r}: {file.name} is a mapping, not a list of records to pick from")
        for f in filters:
            name, _, want = f.partition("=")
            data = [r for r in data if str(r.get(name)) == want]
        if not data:
            raise ValueError(f"quote {body!r}: no record of {file.name} has {' '.join(filters)}")
    records = data if isinstance(data, list) else [data]
    if key == "count":
        value = [float(len(records))]
    else:
        value = []
        for record in records:
            for part in [key] if isinstance(record, dict) and key in record else key.split("."):  # a CSV column: a.b
                if not isinstance(record, dict) or part not in record:
                    raise ValueError(f"quote {body!r}: {file.name} has no {key!r}")
                record = record[part]
            value.append(record)
        value = value[0] if len(value) == 1 else value
    for op in ops:
        if re.fullmatch(r"q\d+", op):
            value = value[int(op[1:]) - 1]
        elif op in ("max", "min", "sum"):
            value = {"max": max, "min": min, "sum": sum}[op](_flat(value))
        elif op == "abs":
            value = [abs(v) for v in _flat(value)] if isinstance(value, list) else abs(float(value))
        elif op[0] == "/" and not re.fullmatch(r"/[\d.e+-]+", op):  # /FIELD: entry by entry, by another field
            if len(records) != 1 or op[1:] not in records[0]:
                raise ValueError(f"quote {body!r}: {op!r} needs one record with the field {op[1:]!r}")
            value = [v / d for v, d in zip(_flat(value), _flat(records[0][op[1:]]), strict=True)]
        elif re.fullmatch(r"[+-][\d.]+", op):  # an offset: a ratio's excess is ``-1 %``
            value = [v + float(op) for v in _flat(value)] if isinstance(value, list) else float(value) + float(op)
        elif op == "%" or op[0] in "*/":
            factor = 100.0 if op == "%" else float(op[1:])
            scale = factor if op[0] != "/" else 1.0 / factor
            value = [v * scale for v in _flat(value)] if isinstance(value, list) else float(value) * scale
        else:
            raise ValueError(f"quote {body!r}: unknown op {op!r} (qN, max, min, sum, abs, %, *F, /F, /FIELD, +F, -F)")
    flat = _flat(value)
    if len(flat) != 1:
        raise ValueError(f"quote {body!r}: {len(flat)} values, not one (add qN, max or min)")
    return flat[0]


def significant_digits(number: str) -> int:
    """How many significant digits ``number`` is written to (trailing zeros of an integer count)."""
    mantissa = number.lower().split("e")[0].lstrip("-").replace(".", "").lstrip("0")
    return max(len(mantissa), 1)


def as_written(value: float, number: str) -> str:
    """``value`` to as many significant digits as ``number`` is written with."""
    return f"{value:.{significant_digits(number)}g}"


def quote_matches(number: str, value: float) -> bool:
    return math.isfinite(value) and float(as_written(value, number)) == float(number)


def check_quotes(text: str, root: Path = RESULTS) -> list[str]:
    """One line per quote of ``text`` whose number is not its file's value (or whose file or key is wrong)."""
    problems = []
    for m in QUOTE.finditer(text):
        try:
            value = quote_value(m.group("body"), root)
        except (OSError, ValueError, KeyError, IndexError, TypeError) as e:
            problems.append(f"{m.group(0)!r}: {e}")
            continue
        if not quote_matches(m.group("number"), value):
            problems.append(f"{m.group('number')} written, its file gives {as_written(value, m.group('number'))} "
                            f"({value!r}): <!-- quote: {m.group('body')} -->")
    if "<!-- quote:" in QUOTE.sub("", text):
        problems.append("a quote marker without a number right before it (NUMBER [UNIT]<!-- quote: ... -->)")
    return problems


def _table(match: re.Match) -> str:
    kind, path = match.group(1), RESULTS / match.group(2)
    if kind == "runs":
        return runs_markdown(path)
    if kind == "arms":
        return arms_markdown(path)
    if kind == "tasks":
        return tasks_markdown(path)
    if kind == "tunes":
        return tunes_markdown(path)
    if kind == "pruning":
        return pruning_markdown(path)
    if kind == "sweep":
        return sweep_markdown(path)
    if kind == "conditions":
        return tune_conditions_markdown(path)
    if kind == "recovery":
        return recovery_markdown(path)
    if kind == "timings":
        return timings_markdown(path)
    if kind == "include":
        return path.read_text()
    raise ValueError(f"unknown results marker kind {kind!r} (runs, recovery, include)")


def _log_arrays_markdown() -> str:
    from afofc_drake.simulation import ARRAY_DOC

    rows = ["| array | [unit] what |", "|---|---|"] + [f"| `{k}` | {v} |" for k, v in ARRAY_DOC.items()]
    return "\n".join(rows) + "\n"


def on_page_markdown(markdown, page, config, files):
    for problem in check_quotes(markdown):  # a warning: mkdocs build --strict fails on it
        log.warning(f"{page.file.src_path if page else '?'}: {problem}")
    markdown = markdown.replace("<!-- fields: scenario -->", scenario_fields_markdown())
    markdown = markdown.replace("<!-- fields: log -->", _log_arrays_markdown())
    markdown = CELL.sub(lambda m: compare_cell(RESULTS / m.group(1), m.group(2).strip(), m.group(3).strip(),
                                               m.group(4) or "rms"), markdown)
    return MARKER.sub(_table, markdown)
