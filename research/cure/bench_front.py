"""The bench's candidates side by side: docs/results/cure/bench-*/summary.csv (each one `afofc bench` run's own
summary, copied with its bench.yaml) -> docs/results/cure/bench-front.md, one row per candidate, its successes per
arm under each sensor set and error (ideal / encoder / payload), its total and the runs it lost. Each group's first
row is the preset the candidates were set on (the first round's, K read at the task's centre:
docs/results/cure/bench-centre/, the default bench's committed result before the scale followed the reference), its
last on the whole bench the preset as shipped (docs/results/bench/, K read at the reference).

    PYTHONPATH=. .venv/bin/python research/cure/bench_front.py

A candidate's folder name says what it sets (its bench.yaml's `last` holds the exact --set values); the rows are in
the order of CANDIDATES, then any other folder by name.
"""

import csv
import pathlib

import yaml

RESULTS = pathlib.Path(__file__).resolve().parents[2] / "docs" / "results" / "cure"
BASELINE = RESULTS / "bench-centre" / "bench.csv"  # the preset the candidates were set on
SHIPPED = RESULTS.parent / "bench"  # the default bench on the preset as shipped
CANDIDATES = ()  # the order of the candidates named here first; the rest by name
SETS = (("ideal", "none"), ("encoder", "none"), ("ideal", "payload"))


class _TagsAsData(yaml.SafeLoader):
    """Reads a bench.yaml's tagged variants (!UrdfArm {...}) as plain data: only `last` and `cases` are read."""


_TagsAsData.add_multi_constructor("!", lambda loader, suffix, node: (
    loader.construct_mapping(node) if isinstance(node, yaml.MappingNode) else None))


def read_spec(folder: pathlib.Path) -> dict:
    return yaml.load((folder / "bench.yaml").read_text(), Loader=_TagsAsData) or {}


# A folder run with the preset as it then was, no --set: what that preset was.
NOTES = {"bench-r3-base": "the third round's preset (K at the reference; 1df12f8), the r3-* rows' base",
         "bench-r9-base": "the preset as shipped before the ninth round (theta_s from 0; 1d509bf), the r9-* rows' base"}


def candidate_settings(folder: pathlib.Path) -> str:
    """The --set values the bench ran with (its bench.yaml's `last`), its controllers' own overrides and an arm's own
    of the controller, or what the preset was (``NOTES``)."""
    spec = read_spec(folder)
    items = [*(spec.get("last") or []), *(i for c in (spec.get("controllers") or {}).values() for i in c.get("set", [])),
             *(f"{a['name']}: {i}" for a in spec.get("arms") or [] for i in a.get("set", []) if i.startswith("controller."))]
    return ", ".join(f"`{item}`" for item in items) or NOTES.get(folder.name, "the preset as shipped")


def front_row(folder: pathlib.Path) -> tuple[str, list[str]]:
    rows = list(csv.DictReader((folder / "summary.csv").open()))
    arms = list(dict.fromkeys(row["arm"] for row in rows))
    cells, total, runs, lost = [], 0, 0, 0
    for arm in arms:
        counts = []
        for sensors, error in SETS:
            match = [r for r in rows if (r["arm"], r["sensors"], r["error"]) == (arm, sensors, error)]
            counts.append(f"{match[0]['success']}" if match else "-")
            for r in match:
                total += int(r["success"])
                runs += int(r["runs"])
                lost += int(r["not_finished"])
        cells.append(" / ".join(counts))
    return ",".join(arms), [folder.name.removeprefix("bench-"), candidate_settings(folder), *cells,
                            f"{total} of {runs}", str(lost)]


def baseline_row(arms: list[str], count: int) -> list[str]:
    """The candidates' preset on the same cases: bench-centre/bench.csv (the default bench, 20 cases an arm)
    restricted to these arms and their first ``count`` cases (each arm draws its own stream: the same cases)."""
    rows = [r for r in csv.DictReader(BASELINE.open()) if r["arm"] in arms and int(r["case"]) < count]
    cells = [" / ".join(str(sum(int(r["success"]) for r in rows if (r["arm"], r["sensors"], r["error"]) == (arm, s, e)))
                        for s, e in SETS) for arm in arms]
    total = sum(int(r["success"]) for r in rows)
    lost = sum(r["status"] != "ok" for r in rows)
    return ["baseline (K at the centre)", "docs/results/cure/bench-centre/bench.csv", *cells, f"{total} of {len(rows)}",
            str(lost)]


def main() -> None:
    folders = sorted(p for p in RESULTS.glob("bench-*") if (p / "summary.csv").exists() and p != BASELINE.parent)
    folders.sort(key=lambda p: (CANDIDATES.index(p.name) if p.name in CANDIDATES else len(CANDIDATES), p.name))
    groups: dict[str, list[list[str]]] = {}
    for folder in folders:
        arms, row = front_row(folder)
        if arms not in groups:
            count = read_spec(folder)["cases"]["count"]
            groups[arms] = [baseline_row(arms.split(","), count)]
        groups[arms].append(row)
    arms, row = front_row(SHIPPED)
    groups.setdefault(arms, [baseline_row(arms.split(","), read_spec(SHIPPED)["cases"]["count"])])
    shipped = ("the preset as shipped (docs/results/bench/): K at the reference, warm start, eps0 8 ms, load margin 3, "
               "damping at 50 rad/s, theta_s from its bound (the ninth round); the SO-100's payload held by its "
               "gripper's body (the fifth round; the rows up to r6-* put it on the moving jaw); a run also lost past half "
               "a limited joint's range (`lost_range_share`), which the rows up to r8-* were not judged by, and past "
               "0.5 rad (the spec's `lost_error`), which no other row was judged by")
    groups[arms].append(["shipped", shipped, *row[2:]])
    out = []
    for arms, rows in groups.items():
        names = arms.split(",")
        cases = "cases per arm: the successes under ideal / encoder / payload"
        out += [f"Arms {', '.join(names)} ({cases}):", "",
                "| candidate | settings | " + " | ".join(names) + " | success | not finished |",
                "|---|---|" + "---|" * len(names) + "---|---|"]
        out += ["| " + " | ".join(row) + " |" for row in rows]
        out.append("")
    (RESULTS / "bench-front.md").write_text("\n".join(out))
    print((RESULTS / "bench-front.md").read_text())


if __name__ == "__main__":
    main()
