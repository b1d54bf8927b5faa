"""The pruner's bound on a trial's objective from the conditions it has finished."""


def test_the_bound_of_finished_conditions_is_the_least_the_aggregate_can_be():
    from afofc_drake.studies.tune import AGGREGATES, aggregate_lower_bound

    finished, rest = [0.2, 0.5], [0.0, 0.7]
    for aggregate in AGGREGATES:
        bound = aggregate_lower_bound(aggregate, finished, 4)
        assert bound == AGGREGATES[aggregate](finished + [0.0, 0.0]), aggregate  # the others at their least
        assert bound <= AGGREGATES[aggregate](finished + rest), aggregate
    assert aggregate_lower_bound("worst", finished, 4) == 0.5 and aggregate_lower_bound("mean", finished, 4) == 0.175


def test_the_conditions_queue_the_hardest_first_by_the_better_trials():
    import optuna

    from afofc_drake.studies.tune import hardest_first

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study()
    names = ["nominal", "noise", "delay"]
    assert hardest_first(study, names) == names  # nothing completed: the spec's order
    for conditions in ({"nominal": 1.0, "noise": 3.0, "delay": 2.0},   # the better half: noise is worst twice,
                       {"nominal": 1.0, "noise": 4.0, "delay": 3.9},   # delay close behind, nominal far
                       {"nominal": 9.0, "noise": 8.0, "delay": 8.5},   # bad trials, not counted: nominal worst
                       {"nominal": 9.9, "noise": 9.0, "delay": 9.5},
                       {"nominal": 1.0, "noise": None, "delay": 9.0}):  # a condition that failed: not counted
        trial = study.ask()
        trial.set_user_attr("conditions", conditions)
        study.tell(trial, max(v for v in conditions.values() if v is not None))
    assert hardest_first(study, names) == ["noise", "delay", "nominal"]
    # A tie in the worst count goes to the larger share: delay 2.9/3 + 2/2 against noise 3/3 + 1.9/2.
    tied = optuna.create_study()
    for conditions in ({"nominal": 1.0, "noise": 3.0, "delay": 2.9}, {"nominal": 1.0, "noise": 1.9, "delay": 2.0},
                       {"nominal": 9.0, "noise": 1.0, "delay": 1.0}, {"nominal": 9.0, "noise": 1.0, "delay": 1.0}):
        trial = tied.ask()
        trial.set_user_attr("conditions", conditions)
        tied.tell(trial, max(conditions.values()))
    assert hardest_first(tied, names) == ["delay", "noise", "nominal"]
