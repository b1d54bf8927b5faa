"""A tune's pruning and constraints as pure functions of numbers (no Optuna, no Dask): the aggregate over a
trial's conditions and the least it can be once some have finished, the threshold a trial is pruned above, the
order that bounds a trial soonest, and how far a run's torque passes its limits."""

import math

import numpy as np

AGGREGATES = {"worst": max, "mean": lambda values: sum(values) / len(values)}




def aggregate_lower_bound(aggregate: str, finished: list[float], total: int) -> float:
    """The least the aggregate over ``total`` conditions can be once ``finished`` of them are known: each
    condition still to run gives an RMS error >= 0, and every aggregate grows with each condition's value."""
    return AGGREGATES[aggregate]([*finished, *[0.0] * (total - len(finished))])




def condition_stop_above(aggregate: str, threshold: float, total: int) -> float:
    """The value of one condition above which the aggregate over ``total`` conditions exceeds ``threshold`` whatever
    the others give (each >= 0): the threshold itself for the worst, ``total`` times it for the mean."""
    return {"worst": threshold, "mean": threshold * total}[aggregate]


def condition_objective(steady_rms_error: list[float], ok: bool) -> float | None:
    """A finished condition's objective, its worst joint's steady RMS error [rad]; None unless it ended ok (``ok``)
    with a finite one."""
    value = max(steady_rms_error) if steady_rms_error else math.nan
    return value if ok and math.isfinite(value) else None


def threshold(feasible: list[float], completed: int, warmup_trials: int, share: float) -> float | None:
    """[rad] The ``share`` [%] percentile (50: the median) of the completed trials' ``feasible`` objectives, above
    which a trial is pruned; None before ``warmup_trials`` trials have ``completed`` or while none is feasible."""
    if completed < warmup_trials or not feasible:
        return None
    return float(np.percentile(feasible, share))


def pruner_share(kind: str, percentile: float) -> float:
    """[%] The percentile a pruner of ``kind`` compares with: 50 for the median."""
    return 50.0 if kind == "median" else percentile


def pruner_rule(kind: str, percentile: float) -> str:
    """How a reason names the pruner's threshold."""
    return "median" if kind == "median" else f"{percentile:g}th percentile"


def hardest_first(completed: list[tuple[float, dict[str, float | None]]], names: list[str]) -> list[str]:
    """The conditions in the order that bounds a trial soonest, from the ``completed`` trials' (objective, condition
    -> objective) pairs: by how often each was the worst among the better half of those with every condition
    finished (the ones a new trial competes with; a bad trial's conditions are all alike), then by its share of
    their objectives, summed. The given order before any trial has completed, and between ties."""
    complete = [(value, conditions) for value, conditions in completed
                if value and all(conditions.get(c) is not None for c in names)]
    better = sorted(complete, key=lambda pair: pair[0])[: math.ceil(len(complete) / 2)]
    worst_count, share = dict.fromkeys(names, 0), dict.fromkeys(names, 0.0)
    for value, conditions in better:
        worst_count[max(names, key=lambda c: conditions[c])] += 1
        for c in names:
            share[c] += conditions[c] / value
    return sorted(names, key=lambda c: (-worst_count[c], -share[c]))  # a stable sort


def torque_violation(peak_applied_torque: list[float], effort_limits: list[float], limit: float | None) -> float:
    """max_j |tau_j| / limit_j - 1 over the joints with a finite limit (<= 0: within them); ``limit`` [N m] caps
    every joint's ``effort_limits`` [N m] (empty: none)."""
    peaks = np.asarray(peak_applied_torque, dtype=float)
    limits = np.asarray(effort_limits or [math.inf] * peaks.size, dtype=float)
    if limit is not None:
        limits = np.minimum(limits, limit)
    finite = np.isfinite(limits)
    return float(np.max(peaks[finite] / limits[finite]) - 1.0) if finite.any() else -1.0


# constraint name -> (its limit in TuneConstraints, the per-joint metric it bounds, how a reason names it)
SMOOTHNESS_CONSTRAINTS = {"chatter": ("chatter", "chatter_share", "chatter share"),
                          "torque_rate": ("torque_rate", "max_torque_rate", "torque rate")}


def smoothness_violations(per_joint: dict[str, list[float]], constraints) -> dict[str, float]:
    """Constraint name -> max_j value_j / limit - 1 (<= 0: within it), for each constraint ``constraints`` (a
    ``TuneConstraints``) sets, from ``per_joint`` (metric name -> per-joint values); a figure that could not be
    measured (NaN, or none) counts as 1 (infeasible)."""
    violations = {}
    for name, (field, key, _) in SMOOTHNESS_CONSTRAINTS.items():
        limit = getattr(constraints, field)
        if limit is None:
            continue
        values = np.asarray(per_joint.get(key) or [math.nan], dtype=float)
        violations[name] = float(values.max() / limit - 1.0) if np.all(np.isfinite(values)) else 1.0
    return violations
