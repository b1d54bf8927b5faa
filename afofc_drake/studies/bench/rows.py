"""The bench's rows: the success rule (``judge``, ``Reason``), bench.csv's columns, and the summary made from the
rows (per arm x controller x sensor set x model error; the throughput; the failures with their replay)."""

import dataclasses
import enum
import json
import math

import numpy as np

from afofc_drake.simulation import Outcome, RunStatus
from afofc_drake.studies.bench.cases import BenchCase, pairs
from afofc_drake.studies.bench.spec import BenchSpec
from afofc_drake.studies.rows import Column

# ---- the success rule ---------------------------------------------------------------------------

class Reason(str, enum.Enum):
    """Why a run is not a success: the first criterion it fails, in this order."""

    SUCCESS = "success"
    NOT_FINISHED = "not finished"  # its status is not ok (failed, lost, timeout, n/a: the status says)
    TRACKING = "tracking"  # its worst joint's steady RMS error passes the tolerance
    CHATTER = "chatter"  # some joint's torque power above the cut-off, whole run, passes the spec's share
    TORQUE_RATE = "torque rate"  # some joint's 99th-percentile torque rate, whole run, passes its limit

    def __str__(self) -> str:
        return self.value


@dataclasses.dataclass
class Judged:
    reason: Reason
    steady_rms: float  # [rad] the worst joint's
    chatter: float  # [-] the worst joint's whole-run share
    rate_ratio: float  # [-] max_j run_torque_rate_j / torque_rate_limit_j

    @property
    def success(self) -> bool:
        return self.reason == Reason.SUCCESS


def _worst(values) -> float:
    values = [float(v) for v in (values or [])]
    return max(values) if values and all(math.isfinite(v) for v in values) else math.nan


def judge(outcome: Outcome, tolerance: float, chatter: float) -> Judged:
    """The success rule (module docstring) on a run's outcome; a figure a run lacks fails its criterion."""
    m, s = outcome.metrics, outcome.metrics.smoothness
    rms = _worst(m.steady_rms_error)
    share = _worst(s.run_chatter_share if s else None)
    if s and s.run_torque_rate and s.torque_rate_limit:
        ratio = _worst([r / lim for r, lim in zip(s.run_torque_rate, s.torque_rate_limit)])
    else:
        ratio = math.nan
    if outcome.status != RunStatus.OK:
        reason = Reason.NOT_FINISHED
    elif not rms <= tolerance:
        reason = Reason.TRACKING
    elif not share <= chatter:
        reason = Reason.CHATTER
    elif not ratio <= 1.0:
        reason = Reason.TORQUE_RATE
    else:
        reason = Reason.SUCCESS
    return Judged(reason, rms, share, ratio)


# ---- rows ---------------------------------------------------------------------------------------

def _g(value) -> str:
    return f"{float(value):.6g}"


CACHE_KEYS = ("plants_hits", "plants_misses", "waypoints_hits", "waypoints_misses")

COLUMNS = [Column(name, name) for name in ("run", "arm", "controller", "sensors", "error", "case", "kind")] + [
    Column("home", "home"), Column("task", "task"), Column("status", "status"),
    Column("steady_rms", "steady_rms", _g), Column("chatter", "chatter", _g), Column("rate_ratio", "rate_ratio", _g),
    Column("success", "success"), Column("reason", "reason"), Column("wall_time_s", "wall_time_s", "{:.3g}".format),
    Column("cpu_s", "cpu_s", "{:.3g}".format), *[Column(k, k) for k in CACHE_KEYS], Column("message", "message"), Column("replay", "replay")]


def row_values(case: BenchCase, outcome: Outcome, judged: Judged, caches: dict) -> dict:
    return {"run": case.run, "arm": case.arm, "controller": case.controller, "sensors": case.sensors,
            "error": case.error, "case": case.draw.case, "kind": case.draw.kind,
            "home": json.dumps([round(v, 4) for v in case.draw.home]), "task": json.dumps(case.draw.values),
            "status": outcome.status, "steady_rms": judged.steady_rms, "chatter": judged.chatter,
            "rate_ratio": judged.rate_ratio, "success": int(judged.success), "reason": judged.reason,
            "wall_time_s": outcome.task_wall_s, **{k: caches.get(k, "") for k in ("cpu_s", *CACHE_KEYS)},
            "message": outcome.message, "replay": case.replay()}


# ---- summary ------------------------------------------------------------------------------------

SUMMARY_HEAD = ["arm", "controller", "sensors", "error", "runs", "success", "success_rate", "steady_rms_median",
                "steady_rms_worst", "chatter_median", "chatter_worst", "rate_ratio_median", "rate_ratio_worst",
                "tracking", "chatter_fails", "torque_rate", "not_finished"]


def _f(row, key) -> float:
    try:
        return float(row[key])
    except (TypeError, ValueError):
        return math.nan


def spec_order(spec: BenchSpec) -> list[tuple[str, str, str, str]]:
    """(arm, controller, sensors, error) of every group, in the spec's order."""
    return [(a.name, c, s, e) for a in spec.arms for c in spec.controllers for s, e in pairs(spec)]


def summary_rows(rows: list[dict], order: list[tuple] | None = None) -> list[dict]:
    """One row per arm x controller x sensor set x model error: in ``order`` (``spec_order``), then any other
    group in the order its rows first appear."""
    groups: dict[tuple, list[dict]] = {key: [] for key in order or []}
    for r in rows:
        groups.setdefault((r["arm"], r["controller"], r["sensors"], r["error"]), []).append(r)
    groups = {key: group for key, group in groups.items() if group}
    out = []
    for (arm, controller, sensors, error), group in groups.items():
        def stat(key, fn, group=group):
            values = [v for v in (_f(r, key) for r in group) if math.isfinite(v)]
            return float(fn(values)) if values else math.nan

        wins = sum(int(r["success"]) for r in group)
        reasons = [r["reason"] for r in group]
        out.append({"arm": arm, "controller": controller, "sensors": sensors, "error": error, "runs": len(group),
                    "success": wins, "success_rate": wins / len(group),
                    "steady_rms_median": stat("steady_rms", np.median), "steady_rms_worst": stat("steady_rms", max),
                    "chatter_median": stat("chatter", np.median), "chatter_worst": stat("chatter", max),
                    "rate_ratio_median": stat("rate_ratio", np.median), "rate_ratio_worst": stat("rate_ratio", max),
                    "tracking": reasons.count(Reason.TRACKING.value), "chatter_fails": reasons.count(
                        Reason.CHATTER.value), "torque_rate": reasons.count(Reason.TORQUE_RATE.value),
                    "not_finished": reasons.count(Reason.NOT_FINISHED.value)})
    return out


def _cell(value) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def summary_csv(summary: list[dict]) -> str:
    return ",".join(SUMMARY_HEAD) + "\n" + "".join(",".join(_cell(s[k]) for k in SUMMARY_HEAD) + "\n"
                                                   for s in summary)


def throughput(rows: list[dict], wall_s: float | None = None) -> dict:
    """Runs per minute (of this call's wall time when given, and per worker from the runs' own wall times), and the
    most hits and misses any worker's reference caches reported (cumulative in a worker: its misses are what it
    built, its hits what it reused)."""
    walls = [v for v in (_f(r, "wall_time_s") for r in rows) if math.isfinite(v)]
    cpus = [v for v in (_f(r, "cpu_s") for r in rows) if math.isfinite(v)]

    def most(key):
        return int(max((v for v in (_f(r, key) for r in rows) if math.isfinite(v)), default=0))

    return {"runs": len(rows), "run_wall_median_s": float(np.median(walls)) if walls else math.nan,
            "runs_per_worker_minute": 60.0 / float(np.mean(walls)) if walls else math.nan,
            "runs_per_cpu_minute": 60.0 / float(np.mean(cpus)) if cpus else math.nan,
            "runs_per_minute": len(rows) / wall_s * 60.0 if wall_s else math.nan,
            **{key: most(key) for key in CACHE_KEYS}}


def summary_markdown(summary: list[dict], spec: BenchSpec, speed: dict) -> str:
    """The success table (per arm x controller x sensor set x model error), then the throughput line."""
    head = ["arm", "controller", "sensors", "error", "success", "steady RMS median / worst [rad]",
            "chatter median / worst", "rate / limit median / worst", "failed: tracking, chatter, rate, unfinished"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in summary:
        lines.append(f"| {s['arm']} | {s['controller']} | {s['sensors']} | {s['error']} | {s['success']} of "
                     f"{s['runs']} ({100 * s['success_rate']:.0f} %) | {s['steady_rms_median']:.2g} / "
                     f"{s['steady_rms_worst']:.2g} | {100 * s['chatter_median']:.1f} % / {100 * s['chatter_worst']:.1f} "
                     f"% | {s['rate_ratio_median']:.2g} / {s['rate_ratio_worst']:.2g} | {s['tracking']}, "
                     f"{s['chatter_fails']}, {s['torque_rate']}, {s['not_finished']} |")
    total = sum(s["runs"] for s in summary)
    wins = sum(s["success"] for s in summary)
    lines += ["", f"Success: {wins} of {total} runs. A success: status ok, worst steady RMS <= {spec.tolerance:g} rad, "
              f"every joint over the whole run <= {100 * spec.chatter:g} % of its torque power above the cut-off and "
              f"its 99th-percentile torque rate within its limit. Throughput: {speed['runs_per_worker_minute']:.3g} "
              f"runs per minute per worker (median run {speed['run_wall_median_s']:.3g} s), "
              f"{speed['runs_per_cpu_minute']:.3g} per minute of one core's CPU time"
              + (f", {speed['runs_per_minute']:.3g} runs per minute in the last call" if math.isfinite(
                  speed["runs_per_minute"]) else "")
              + f"; a worker's reference caches at most: {speed['waypoints_hits']} waypoint trajectories reused, "
              f"{speed['waypoints_misses']} built, {speed['plants_hits']} arm plants reused, "
              f"{speed['plants_misses']} built."]
    return "\n".join(lines) + "\n"


def failures_markdown(rows: list[dict]) -> str:
    """Every run that is not a success, with its reason and its replay command."""
    bad = [r for r in rows if r["success"] != "1"]
    lines = [f"{len(bad)} of {len(rows)} runs are not a success.", ""]
    for r in sorted(bad, key=lambda r: r["run"]):
        lines += [f"- `{r['run']}` ({r['kind']}): {r['reason']}, status {r['status']}, steady RMS "
                  f"{_f(r, 'steady_rms'):.3g} rad, chatter {100 * _f(r, 'chatter'):.1f} %, rate/limit "
                  f"{_f(r, 'rate_ratio'):.3g}" + (f"; {r['message']}" if r["message"] else ""),
                  f"  `{r['replay']}`"]
    return "\n".join(lines) + "\n"


