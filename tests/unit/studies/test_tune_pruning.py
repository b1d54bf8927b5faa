"""A tune's pruning and constraint rules, pure functions of numbers (no Optuna, no Dask)."""

import math

import pytest

from afofc_drake.studies.tune.pruning import (
    AGGREGATES,
    aggregate_lower_bound,
    condition_objective,
    condition_stop_above,
    hardest_first,
    pruner_share,
    smoothness_violations,
    threshold,
    torque_violation,
)
from afofc_drake.studies.tune.spec import TuneConstraints


def test_the_bound_of_finished_conditions_is_the_least_the_aggregate_can_be():
    finished, rest = [0.2, 0.5], [0.0, 0.7]
    for aggregate in AGGREGATES:
        bound = aggregate_lower_bound(aggregate, finished, 4)
        assert bound == AGGREGATES[aggregate](finished + [0.0, 0.0]), aggregate  # the others at their least
        assert bound <= AGGREGATES[aggregate](finished + rest), aggregate
    assert aggregate_lower_bound("worst", finished, 4) == 0.5 and aggregate_lower_bound("mean", finished, 4) == 0.175


def test_one_condition_above_its_stop_value_puts_the_aggregate_above_the_threshold_whatever_the_others():
    for aggregate, total in (("worst", 3), ("mean", 3)):
        stop = condition_stop_above(aggregate, 0.3, total)
        assert aggregate_lower_bound(aggregate, [stop * 1.001], total) > 0.3, aggregate
        assert aggregate_lower_bound(aggregate, [stop * 0.999], total) <= 0.3, aggregate


def test_a_condition_s_objective_is_its_worst_joint_only_where_it_ended_ok_and_finite():
    assert condition_objective([0.1, 0.3], True) == 0.3
    assert condition_objective([0.1, 0.3], False) is None
    assert condition_objective([math.nan, math.nan], True) is None
    assert condition_objective([], True) is None


def test_the_threshold_waits_for_the_warmup_and_takes_the_pruner_s_percentile():
    values = [1.0, 2.0, 3.0, 4.0]
    assert threshold(values, completed=3, warmup_trials=4, share=50.0) is None  # before the warm-up
    assert threshold([], completed=9, warmup_trials=4, share=50.0) is None  # nothing feasible
    assert threshold(values, completed=4, warmup_trials=4, share=pruner_share("median", 10.0)) == 2.5
    assert threshold(values, completed=4, warmup_trials=4, share=pruner_share("percentile", 0.0)) == 1.0


def test_the_conditions_queue_the_hardest_first_by_the_better_trials():
    names = ["nominal", "noise", "delay"]
    assert hardest_first([], names) == names  # nothing completed: the spec's order
    trials = [{"nominal": 1.0, "noise": 3.0, "delay": 2.0},  # the better half: noise is worst twice,
              {"nominal": 1.0, "noise": 4.0, "delay": 3.9},  # delay close behind, nominal far
              {"nominal": 9.0, "noise": 8.0, "delay": 8.5},  # bad trials, not counted: nominal worst
              {"nominal": 9.9, "noise": 9.0, "delay": 9.5},
              {"nominal": 1.0, "noise": None, "delay": 9.0}]  # a condition that failed: not counted
    completed = [(max(v for v in c.values() if v is not None), c) for c in trials]
    assert hardest_first(completed, names) == ["noise", "delay", "nominal"]
    # A tie in the worst count goes to the larger share: delay 2.9/3 + 2/2 against noise 3/3 + 1.9/2.
    tied = [{"nominal": 1.0, "noise": 3.0, "delay": 2.9}, {"nominal": 1.0, "noise": 1.9, "delay": 2.0},
            {"nominal": 9.0, "noise": 1.0, "delay": 1.0}, {"nominal": 9.0, "noise": 1.0, "delay": 1.0}]
    assert hardest_first([(max(c.values()), c) for c in tied], names) == ["delay", "noise", "nominal"]


def test_the_torque_constraint_reads_the_effort_limits_and_the_spec_limit():
    peaks, limits = [100.0, 10.0], [150.0, math.inf]
    assert torque_violation(peaks, limits, None) == pytest.approx(100 / 150 - 1)
    assert torque_violation(peaks, limits, 50.0) == pytest.approx(1.0)
    assert torque_violation([1.0], [math.inf], None) < 0  # no finite limit: within
    assert torque_violation([1.0], [], None) < 0  # a run that read no limits


def test_a_smoothness_constraint_is_its_worst_joint_over_its_limit_and_an_unmeasured_figure_violates():
    constraints = TuneConstraints(chatter=0.05, torque_rate=None)
    assert smoothness_violations({"chatter_share": [0.01, 0.1]}, constraints) == {"chatter": pytest.approx(1.0)}
    assert smoothness_violations({"chatter_share": [0.01, math.nan]}, constraints) == {"chatter": 1.0}
    assert smoothness_violations({}, constraints) == {"chatter": 1.0}
    assert smoothness_violations({"chatter_share": [0.5]}, TuneConstraints()) == {}  # no constraint set
