"""Markdown tables of measured results, made from result files (never typed by hand): the docs site's
``hooks.py`` puts them into its pages, and anyone can print them from a folder of their own."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import re
from pathlib import Path

from afofc_drake.results.files import METRICS_FILE, SCENARIO_FILE, SWEEP_CSV, TUNE_CALLS, TUNE_CSV
from afofc_drake.simulation import Metrics, Outcome
from afofc_drake.simulation.status import RunStatus


def _folders(parent, marker: str, kind: str = "run") -> list[Path]:
    """The folders under ``parent`` that hold ``marker``, sorted; FileNotFoundError when there is none (a docs
    table must not be silently empty)."""
    folders = sorted(p.parent for p in Path(parent).glob(f"*/{marker}"))
    if not folders:
        raise FileNotFoundError(f"no {kind} folders (with {marker}) under {parent}")
    return folders


def _joints(values) -> str:
    return ", ".join(f"{float(v):.3g}" for v in values)


def runs_markdown(runs_dir) -> str:
    """One row per run folder under ``runs_dir`` (a reproduce's ``runs/``): worst-joint figures per joint.

    Columns: steady RMS and max error [rad], peak torque [N m], integrator steps; steady = t >= steady_start."""
    rows = ["| run | status | steady RMS error [rad] | steady max error [rad] | peak torque [N m] | steps |",
            "|---|---|---|---|---|---|"]
    for folder in _folders(runs_dir, METRICS_FILE):
        outcome = _outcome(folder)
        m = outcome.metrics
        rows.append(f"| `{folder.name}` | {outcome.status} | {_joints(m.steady_rms_error)} | "
                    f"{_joints(m.steady_max_error)} | {_joints(m.peak_torque)} | {m.integrator['num_steps_taken']} |")
    return "\n".join(rows) + "\n"


def recovery_markdown(csv_path) -> str:
    """The recovery table: max_t |q_OF - q_SF| per joint for each eps, from recovery.csv."""
    with open(csv_path) as f:
        reader = list(csv.DictReader(f))
    if not reader:
        raise ValueError(f"{csv_path} has no rows")
    joints = [k.removeprefix("max_dev_q").removesuffix("_rad") for k in reader[0] if k.startswith("max_dev_q")]
    head = "| eps [s] | " + " | ".join(f"max \\|q{j}_OF - q{j}_SF\\| [rad]" for j in joints) + " |"
    rows = [head, "|" + "---|" * (len(joints) + 1)]
    for r in reader:
        rows.append(f"| {float(r['eps']):g} | " + " | ".join(f"{float(r[f'max_dev_q{j}_rad']):.3g}" for j in joints)
                    + " |")
    return "\n".join(rows) + "\n"


COMMAND_FILE = "command.txt"  # beside a run's data in docs/results: the command line that made it
WALL_FILE = "wall.json"  # beside a study's data in docs/results: {"command", "wall_s", "workers", "cores"}


def timings_markdown(results_dir) -> str:
    """How long each study took where its result files were made: one row per ``wall.json`` under
    ``results_dir`` (reproduce, compare), then one per tune folder (its calls.json)."""
    rows = ["| command | wall time | workers | cores |", "|---|---|---|---|"]
    for path in sorted(Path(results_dir).glob(f"*/{WALL_FILE}")):
        w = json.loads(path.read_text())
        rows.append(f"| `{w['command']}` | {w['wall_s'] / 60:.1f} min | {w['workers']} | {w['cores']} |")
    for folder in _folders(Path(results_dir) / "tune", COMMAND_FILE, "tune"):
        calls = [c for c in json.loads((folder / TUNE_CALLS).read_text()) if c["trials_run"]]
        command = (folder / COMMAND_FILE).read_text().strip().replace("|", "\\|")
        trials = sum(c["trials_run"] for c in calls)
        rows.append(f"| `{command}` ({trials} trials) | {sum(c['wall_s'] for c in calls) / 60:.1f} min | "
                    f"{', '.join(sorted({str(c['workers']) for c in calls}))} | |")
    if len(rows) == 2:
        raise FileNotFoundError(f"no {WALL_FILE} nor tune folder under {results_dir}")
    return "\n".join(rows) + "\n"


def _outcome(folder: Path) -> Outcome:
    """A run folder's outcome, from its metrics.json alone (the tables read no logs)."""
    return Outcome.from_dict(json.loads((folder / METRICS_FILE).read_text()))


def _worst_figure(metrics: Metrics, name: str, shown) -> str:
    """The worst joint's figure ``name`` through ``shown``; "-" where the run has none (an older file)."""
    worst = metrics.worst(name)
    return shown(worst) if math.isfinite(worst) else "-"


def _effort_share(metrics: Metrics) -> float:
    """max_j |tau_j| / its effort limit (a joint without one: 0)."""
    limits = metrics.effort_limits or [float("inf")] * len(metrics.peak_torque)
    return max(abs(t) / lim for t, lim in zip(metrics.peak_applied_torque, limits))


def arms_markdown(runs_dir) -> str:
    """One row per run folder under ``runs_dir`` that holds a command.txt: the command, the status, the worst
    joint's steady RMS error [rad], the largest |tau_j| as a fraction of its effort limit, the worst joint's chatter
    share (its steady torque power above the cut-off) and the largest torque rate [N m/s], the real-time factor and
    the integrator steps."""
    rows = [("| command | status | worst steady RMS error [rad] | steady RMS error per joint [rad] | "
             "max \\|tau_j\\| / effort limit | chatter share, worst joint | largest torque rate [N m/s] | "
             "real-time factor | steps |"), "|---|---|---|---|---|---|---|---|---|"]
    for folder in _folders(runs_dir, COMMAND_FILE):
        outcome = _outcome(folder)
        m = outcome.metrics
        command = (folder / COMMAND_FILE).read_text().strip().replace("|", "\\|")
        chatter = _worst_figure(m, "chatter_share", lambda v: f"{100 * v:.0f} %")
        rate = _worst_figure(m, "max_torque_rate", lambda v: f"{v:.3g}")
        rows.append(f"| `{command}` | {outcome.status} | {max(m.steady_rms_error):.2g} | "
                    f"{_joints(m.steady_rms_error)} | {_effort_share(m):.2f} | {chatter} | {rate} | "
                    f"{m.real_time_factor:.1f} | {m.integrator['num_steps_taken']} |")
    return "\n".join(rows) + "\n"


def tasks_markdown(runs_dir) -> str:
    """One row per run folder under ``runs_dir`` that holds a command.txt: the command, the reference's kind, the
    status, the worst joint's steady RMS error [rad], the largest |tau_j| over its effort limit, a task-space
    run's frame position error over the steady window (RMS, max) [mm] and its IK's largest residual [m], the
    real-time factor and the integrator steps."""
    rows = [("| command | reference | status | worst steady RMS error [rad] | max \\|tau_j\\| / effort limit | "
             "frame error, steady RMS / max [mm] | IK residual, max [m] | real-time factor | steps |"),
            "|---|---|---|---|---|---|---|---|---|"]
    for folder in _folders(runs_dir, COMMAND_FILE):
        outcome = _outcome(folder)
        m, task = outcome.metrics, outcome.metrics.task_space
        command = (folder / COMMAND_FILE).read_text().strip().replace("|", "\\|")
        text = (folder / SCENARIO_FILE).read_text()
        kind = next((f"`!{k}`" for k in ("Sines", "Waypoints", "JointTrajectory", "TaskSpace")
                     if f"reference: !{k}" in text), "`!SquareWave`")
        frame = f"{1e3 * task.frame_error_steady_rms:.2f} / {1e3 * task.frame_error_steady_max:.2f}" if task else "-"
        ik = f"{task.ik_residual_max:.1e}" if task else "-"
        rows.append(f"| `{command}` | {kind} | {outcome.status} | {max(m.steady_rms_error):.2g} | "
                    f"{_effort_share(m):.2f} | {frame} | {ik} | {m.real_time_factor:.2f} | "
                    f"{m.integrator['num_steps_taken']} |")
    return "\n".join(rows) + "\n"


def tunes_markdown(tunes_dir) -> str:
    """One row per tune folder under ``tunes_dir`` (with command.txt): the command, the trials, how many did not
    finish ok, the best feasible trial and its objective [rad], the wall time of every call and the workers."""
    rows = ["| command | trials | not ok | best trial | best worst-joint steady RMS [rad] | wall time [s] | workers |",
            "|---|---|---|---|---|---|---|"]
    for folder in _folders(tunes_dir, COMMAND_FILE, "tune"):
        with open(folder / TUNE_CSV) as f:
            trials = list(csv.DictReader(f))
        calls = json.loads((folder / TUNE_CALLS).read_text())
        ok = [t for t in trials if t["status"] == RunStatus.OK]
        best = min(ok, key=lambda t: float(t["objective"])) if ok else None
        command = (folder / COMMAND_FILE).read_text().strip().replace("|", "\\|")
        best_cells = f"{best['trial']} | {float(best['objective']):.3g}" if best else "- | -"
        walls = " + ".join(f"{c['wall_s']:.0f}" for c in calls if c["trials_run"])
        workers = ", ".join(sorted({str(c["workers"]) for c in calls if c["trials_run"]}))
        rows.append(f"| `{command}` | {len(trials)} | {len(trials) - len(ok)} | {best_cells} | {walls} | {workers} |")
    return "\n".join(rows) + "\n"


def sweep_markdown(folder) -> str:
    """A sweep's rows (sweep.csv, in run order): the swept values (a plant by its file's name), the status, the
    worst joint's steady RMS error [rad] and which joint, and the run's wall time [s]; its command on top."""
    folder = Path(folder)
    with open(folder / SWEEP_CSV) as f:
        rows = sorted(csv.DictReader(f), key=lambda r: r["run"])
    fields = [c for c in rows[0] if c not in ("run", "status", "message") and not re.match(r"\w+_q\d+$", c)
              and c != "wall_time_s"]
    joints = [c for c in rows[0] if c.startswith("steady_rms_q")]

    def shown(value: str) -> str:
        found = re.search(r"file: ([^,}]+)", value)
        return Path(found.group(1).strip()).stem if found else value

    out = [f"`{(folder / COMMAND_FILE).read_text().strip()}`", "",
           f"| {' | '.join(fields)} | status | worst steady RMS [rad] | worst joint | wall time [s] |",
           "|" + "---|" * (len(fields) + 4)]
    for r in rows:
        values = [float(r[j]) for j in joints]
        worst = max(range(len(values)), key=lambda j: values[j])
        out.append(f"| {' | '.join(shown(r[c]) for c in fields)} | {r['status']} | {values[worst]:.2g} | "
                   f"{worst + 1} | {float(r['wall_time_s']):.1f} |")
    return "\n".join(out) + "\n"


def pruning_markdown(folder) -> str:
    """One row per ``research/bench_pruning.py`` result (*.json) under ``folder``: the pruner, the trials and how
    many were pruned, both wall times [s] and their ratio, both best objectives [rad] and their ratio, and how the
    two tunes ran (one after the other, or side by side; results from before it was recorded ran one after the
    other on 2 workers), and how many trials, from the first, drew the same parameters in both tunes."""
    rows = [("| spec | pruner | the two tunes ran | trials | pruned | wall time, pruned / unpruned [s] | speedup | best, "
             "pruned / unpruned [rad] | best ratio | same draws |"), "|---|---|---|---|---|---|---|---|---|---|"]
    files = sorted(Path(folder).glob("*.json"))
    if not files:
        raise FileNotFoundError(f"no bench_pruning results under {folder}")
    for path in files:
        r = json.loads(path.read_text())
        p, u, pruner = r["pruned"], r["unpruned"], r["pruner"]
        rule = "median" if pruner["kind"] == "median" else f"{pruner['percentile']:g}th percentile"
        window = pruner.get("window", 1.0)  # the share of each period a report covers (1 before it was a choice)
        # Results from before the rules were choices had the mid-run reports alone.
        rules = [("reports over the whole period" if window == 1.0 else f"reports over the last {window:g} of each "
                  "period")] if pruner.get("mid_run", True) else []
        if pruner.get("bound", False):  # results from before the steady window's bound had the conditions' alone
            rules += ["the bound of finished conditions and of the running steady window" if r.get("steady_bound")
                      else "the finished conditions' bound"]
        rule += f" on {' and '.join(rules)}"
        rows.append(f"| `{r['spec']}` | {rule}, {pruner['warmup_trials']} warm-up trials | "
                    f"{r.get('mode', 'one after the other, 2 workers')} | {p['trials']} | "
                    f"{p['pruned']} | {p['wall_s']:.0f} / {u['wall_s']:.0f} | {r['speedup']:.2f}x | "
                    f"{p['best']:.3g} / {u['best']:.3g} | {r['best_ratio']:.2f} | {r.get('same_draws', 'not kept')} |")
    return "\n".join(rows) + "\n"


def tune_conditions_markdown(folder) -> str:
    """A tune over conditions: its base trial (0) and its best feasible trial, each condition's worst-joint steady
    RMS [rad] and the nominal run's per-joint figures, from the folder's trials.csv."""
    with open(Path(folder) / TUNE_CSV) as f:
        trials = list(csv.DictReader(f))
    conditions = [c[len("objective["):-1] for c in trials[0] if c.startswith("objective[")]
    joints = [c for c in trials[0] if c.startswith("steady_rms_q")]
    ok = [t for t in trials if t["status"] == RunStatus.OK]
    best = min(ok, key=lambda t: float(t["objective"]))
    rows = [f"| trial | {' | '.join(conditions)} | worst | {conditions[0]}, per joint | peak torque [N m] |",
            "|---|" + "---|" * (len(conditions) + 3)]
    peaks = [c for c in trials[0] if c.startswith("peak_torque_q")]
    for label, t in (("0 (the base)", trials[0]), (f"{best['trial']} (the best)", best)):
        cells = [f"{float(t[f'objective[{c}]']):.3g}" if t[f"objective[{c}]"] else "-" for c in conditions]
        per_joint = ", ".join(f"{float(t[j]):.3g}" for j in joints)
        peak = max(float(t[c]) for c in peaks)
        rows.append(f"| {label} | {' | '.join(cells)} | {float(t['objective']):.3g} | {per_joint} | {peak:.4g} |")
    return "\n".join(rows) + "\n"


def _field_comments(cls) -> dict[str, str]:
    """field name -> the comment on its line in the source of ``cls`` or of the dataclass it inherits it from."""
    import dataclasses

    comments = {}
    for klass in cls.__mro__:
        if dataclasses.is_dataclass(klass):
            for name, comment in _own_field_comments(klass).items():
                comments.setdefault(name, comment)
    return comments


def _own_field_comments(cls) -> dict[str, str]:
    """field name -> the comment on its line in ``cls``'s source (units first, in brackets), or, for a field whose
    line has none, the comment lines just above it."""
    import inspect
    import io
    import tokenize

    comments, source = {}, inspect.getsource(cls)
    lines = source.splitlines()
    for token in tokenize.generate_tokens(io.StringIO(source).readline):
        if token.type == tokenize.COMMENT:
            line = lines[token.start[0] - 1].strip()
            name = line.split(":", 1)[0].strip()
            if name.isidentifier() and ":" in line:
                comments.setdefault(name, token.string.lstrip("# ").strip())
    above: list[str] = []
    for raw in lines:
        line = raw.strip()
        if line.startswith("#"):
            above.append(line.lstrip("# ").strip())
            continue
        name = line.split(":", 1)[0].strip()
        if above and name.isidentifier() and ":" in line and "=" in line and not line.startswith(("def ", "class ")):
            comments.setdefault(name, " ".join(above))
        above = []
    return comments


def _summary(cls) -> str:
    """The first sentence of a class docstring, as markdown."""
    text = " ".join((cls.__doc__ or "").split("\n\n")[0].split())
    sentence = re.split(r"\.\s+(?=[A-Z`])", text)[0].rstrip(".")
    return sentence.replace("``", "`").replace("|", "/")


def _default_text(value) -> str:
    if dataclasses.is_dataclass(value):
        return f"!{type(value).__name__}" if type(value).__name__ not in _SECTIONS else ""
    text = repr(value) if not isinstance(value, float) else f"{value:g}"
    return text.replace("|", "\\|")


_SECTIONS = set()  # config classes drawn as sections of their own, filled by scenario_fields_markdown


def scenario_fields_markdown() -> str:
    """Every field of a scenario (each variant of ``plant:`` and ``controller:`` too): its dotted name, its default
    and its comment (unit and meaning), read from the dataclasses themselves, so that the table cannot go stale."""
    import typing

    from afofc_drake.scenario import Scenario

    rows = ["| field | default | unit and meaning |", "|---|---|---|"]

    def walk(cls, prefix: str, instance) -> None:
        hints = typing.get_type_hints(cls)
        comments = _field_comments(cls)
        for field in dataclasses.fields(cls):
            value = getattr(instance, field.name)
            hint = hints[field.name]
            variants = [a for a in typing.get_args(hint) if dataclasses.is_dataclass(a)] \
                if typing.get_origin(hint) is typing.Union else []
            name = f"{prefix}{field.name}"
            if variants:
                for variant in variants:
                    tag = f"!{variant.__name__}"
                    first = " (the default)" if variant is type(value) else ""
                    rows.append(f"| **`{name}: {tag}`**{first} | | {_summary(variant)} |")
                    walk(variant, f"{name}.", value if variant is type(value) else variant())
            elif hasattr(type(value), "__fields__"):  # a C++ struct of Drake's, read by the same YAML reader
                rows.append(f"| **`{name}`** | | Drake's `{type(value).__name__}` (`ApplySimulatorConfig`) |")
                for sub in type(value).__fields__:
                    rows.append(f"| `{name}.{sub.name}` | `{_default_text(getattr(value, sub.name))}` | |")
            elif dataclasses.is_dataclass(value):
                _SECTIONS.add(type(value).__name__)
                doc = comments.get(field.name, "").replace("|", "/") or _summary(type(value))
                rows.append(f"| **`{name}`** | | {doc} |")
                walk(type(value), f"{name}.", value)
            else:
                comment = comments.get(field.name, "")
                rows.append(f"| `{name}` | `{_default_text(value)}` | {comment.replace('|', '/')} |")

    walk(Scenario, "", Scenario())
    return "\n".join(rows) + "\n"


CELL_FIGURES = {  # what a compare cell may quote: the worst joint's figure, and how it reads
    "rms": ("steady_rms_q", lambda v: f"{v:.2g} rad"),
    "chatter": ("chatter_q", lambda v: f"{100 * v:.0f} %"),
    "tv": ("torque_tv_per_s_q", lambda v: f"{v:.3g} N m/s"),
    "rate": ("torque_rate_q", lambda v: f"{v:.3g} N m/s"),
}


def compare_cell(csv_path, controller: str, condition: str, figure: str = "rms") -> str:
    """One cell of a compare.csv for a page's prose, its worst joint's figure: the steady RMS error ("0.0051 rad"),
    the chatter share ("chatter": "95 %"), the torque's total variation per second ("tv") or largest rate ("rate"),
    or the row's status when it did not finish ("timeout"). KeyError naming the pair when the file has no such row,
    or the figure when it is unknown or the file lacks it."""
    if figure not in CELL_FIGURES:
        raise KeyError(f"unknown compare cell figure {figure!r}: one of {', '.join(CELL_FIGURES)}")
    prefix, shown = CELL_FIGURES[figure]
    with open(csv_path) as f:
        for row in csv.DictReader(f):
            if row["controller"] == controller and row["condition"] == condition:
                if row["status"] != "ok":
                    return row["status"]
                values = [float(v) for k, v in row.items() if k.startswith(prefix) and k[len(prefix):].isdigit()]
                if not values:
                    raise KeyError(f"{csv_path} has no {prefix}N columns (figure {figure!r})")
                return shown(max(values))
    raise KeyError(f"{csv_path} has no row {controller!r} | {condition!r}")
