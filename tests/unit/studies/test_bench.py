"""The bench's spec, draws and success rule, without running: every bad field one line naming it, draws
reproducible from the seed, homes in the stated share of each range, tasks at rest at t = 0 and within the limits,
and the success rule with each criterion failing alone."""

import math

import numpy as np
import pytest

from afofc_drake.diagrams.references import reference_caches, reference_envelope, reference_start
from afofc_drake.diagrams.references.sines import sines_value
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import Metrics, Outcome, RunStatus
from afofc_drake.simulation.outcome import Smoothness
from afofc_drake.studies.bench import (
    Reason,
    arm_limits_of,
    bench_cases,
    draw_cases,
    judge,
    load_bench_spec,
    pairs,
    summary_rows,
)
from afofc_drake.validation import InputError

SPEC = """
duration: 3.0
steady_start: 1.5
arms:
  - {name: ur5, plant: !LibraryRobot {name: ur5}, payload: 5.0}
  - {name: panda, plant: !UrdfArm {file: panda_description/urdf/panda.urdf}, payload: 3.0,
     set: ["smoothness.rate_limit=[1000.0]"]}
controllers:
  fuzzy: {base: arm-sines-output-feedback}
  ct: {base: arm-sines-output-feedback, compare: computed-torque}
sensors:
  ideal: []
  encoder: [encoder.counts_per_rev=131072, encoder.delay_samples=1]
errors:
  none: []
  payload: [payload.mass=rated*0.5, payload.at_time=1.0]
cases: {count: 6, seed: 3, home_share: 0.5}
"""


@pytest.fixture(scope="module")
def spec():
    return load_bench_spec(text=SPEC)


@pytest.mark.parametrize("edit, field", [
    ("cases: {count: 0}", "cases.count"),
    ("cases: {home_share: 1.5}", "cases.home_share"),
    ("cases: {sines: {frequency: [1.0, 0.5]}}", "cases.sines.frequency"),
    ("cases: {waypoints: {moves: 0}}", "cases.waypoints.moves"),
    ("tolerance: -1", "tolerance"),
    ("chatter: 2", "chatter"),
    ("lost_error: -1", "lost_error"),
    ("lost_error: 0.005", "lost_error"),  # within the tolerance: a run that succeeds would end lost
    ("combine: all", "combine"),
    ("sensors: {noisy: [encoder.nosie_std=1.0e-4]}", "sensors.noisy"),
    ("errors: {payload: [payload.mas=rated*0.5]}", "errors.payload"),
    ("controllers: {x: {compare: nonesuch}}", "controllers.x.compare"),
    ("controllers: {x: {set: [\"contrller.gains.KP=[1]\"]}}", "controllers.x.set"),
    ("arms: []", "arms"),
    ("arms: [{name: a b, plant: !LibraryRobot {name: ur5}}]", "arms[0].name"),
    ("arms: [{name: a, plant: !LibraryRobot {name: ur5}, payload: -1}]", "arms[0].payload"),
    ("cases: {cuont: 3}", "cuont"),
])
def test_a_bad_field_is_one_line_naming_it(edit, field):
    key = edit.split(":")[0]
    kept = [block for block in SPEC.strip().split("\n") if block]
    # drop the spec's own value of that key (a top-level key and the lines indented under it)
    text, skip = [], False
    for line in kept:
        if not line.startswith(" "):
            skip = line.startswith(key + ":")
        if not skip:
            text.append(line)
    with pytest.raises(InputError) as err:
        load_bench_spec(text="\n".join(text) + "\n" + edit + "\n")
    assert field in str(err.value) and "\n" not in str(err.value)


def test_draws_are_reproducible_from_the_seed_and_each_arm_has_its_own(spec):
    arm = spec.arms[1]
    first, again = draw_cases(arm, spec.cases), draw_cases(arm, spec.cases)
    assert [d.reference for d in first] == [d.reference for d in again]
    other = load_bench_spec(text=SPEC.replace("seed: 3", "seed: 4"))
    assert [d.reference for d in draw_cases(arm, other.cases)] != [d.reference for d in first]
    # another arm added before it leaves its draws as they were
    alone = load_bench_spec(text=SPEC.replace("  - {name: ur5, plant: !LibraryRobot {name: ur5}, payload: 5.0}\n", ""))
    assert [d.reference for d in draw_cases(alone.arms[0], alone.cases)] == [d.reference for d in first]
    assert {d.kind for d in first} == {"sines", "waypoints"}


def test_homes_lie_in_the_middle_share_and_tasks_start_at_rest_there_within_the_limits(spec):
    cases = bench_cases(spec)
    assert all(c.scenario is not None for c in cases), [c.message for c in cases if c.scenario is None]
    assert len(cases) == 2 * 2 * 6 * len(pairs(spec)) and len(pairs(spec)) == 3
    for c in cases:
        s = c.scenario
        lower, upper, velocity = arm_limits_of(s.plant)
        centre, half = (lower + upper) / 2, (upper - lower) / 2
        home = np.asarray(c.draw.home)
        assert np.all(np.abs(home - centre) <= 0.5 * half + 1e-12)
        np.testing.assert_allclose(reference_start(s.reference, s.plant), home, atol=1e-12)  # starts at home
        envelope = reference_envelope(s.reference, s.plant)
        assert np.all(envelope.q_min >= lower + 0.05 - 1e-9) and np.all(envelope.q_max <= upper - 0.05 + 1e-9)
        assert np.all(envelope.peak_velocity <= 0.5 * velocity + 1e-9)
        if c.draw.kind == "sines":
            _, v0, _ = sines_value(s.reference, [0.0])
            assert np.max(np.abs(v0)) < 1e-12  # at rest
        assert s.duration == 3.0 and s.steady_start == 1.5


def test_the_cases_size_the_payload_by_the_rated_one_and_take_the_compare_controller(spec):
    cases = {c.run: c for c in bench_cases(spec)}
    assert cases["panda/fuzzy/ideal/payload/000"].scenario.payload.mass == 1.5
    assert cases["ur5/fuzzy/ideal/payload/000"].scenario.payload.mass == 2.5
    assert cases["ur5/fuzzy/ideal/none/000"].scenario.payload.mass == 0.0
    enc = cases["ur5/fuzzy/encoder/none/000"].scenario.encoder
    assert enc.counts_per_rev == 131072 and enc.delay_samples == 1
    assert type(cases["ur5/ct/ideal/none/000"].scenario.controller).__name__ == "ComputedTorque"
    assert cases["panda/fuzzy/ideal/none/000"].scenario.smoothness.rate_limit == [1000.0]


def test_the_replay_command_loads_the_very_scenario(spec):
    import shlex

    from afofc_drake.scenario import dump_scenario

    case = bench_cases(spec)[7]
    words = shlex.split(case.replay("/tmp/x"))
    assert words[:3] == ["afofc", "run", case.base] and words[-2:] == ["--out", "/tmp/x"]
    sets = [words[k + 1] for k, w in enumerate(words) if w == "--set"]
    assert dump_scenario(load_scenario(case.base, sets)) == dump_scenario(case.scenario)


def test_the_spec_s_lost_error_is_every_run_s_and_its_replay_s(spec):
    import shlex

    own = load_scenario("arm-sines-output-feedback").lost_error
    assert all(c.scenario.lost_error == own for c in bench_cases(spec))  # 0: the base preset's own
    tight = load_bench_spec(text=SPEC + "lost_error: 0.3\n")
    cases = bench_cases(tight)
    assert own != 0.3 and all(c.scenario.lost_error == 0.3 for c in cases)
    words = shlex.split(cases[3].replay("/tmp/x"))
    sets = [words[k + 1] for k, w in enumerate(words) if w == "--set"]
    assert load_scenario(cases[3].base, sets).lost_error == 0.3


def _outcome(status=RunStatus.OK, rms=0.005, share=0.01, rate=500.0, limit=1000.0):
    smooth = Smoothness([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], 0.001, 20.0, run_chatter_share=[0.001, share],
                        run_torque_rate=[10.0, rate], torque_rate_limit=[1000.0, limit], rate_share=0.99)
    return Outcome(None, status, "", Metrics(steady_rms_error=[0.001, rms], smoothness=smooth))


@pytest.mark.parametrize("outcome, reason", [
    (_outcome(), Reason.SUCCESS),
    (_outcome(status=RunStatus.LOST), Reason.NOT_FINISHED),
    (_outcome(status=RunStatus.FAILED), Reason.NOT_FINISHED),
    (_outcome(rms=0.0101), Reason.TRACKING),
    (_outcome(rms=math.nan), Reason.TRACKING),
    (_outcome(share=0.051), Reason.CHATTER),
    (_outcome(rate=1000.5), Reason.TORQUE_RATE),
    (_outcome(rate=100.0, limit=99.0), Reason.TORQUE_RATE),
    (Outcome.failed("boom"), Reason.NOT_FINISHED),
])
def test_the_success_rule_names_the_criterion_that_fails_alone(outcome, reason):
    judged = judge(outcome, tolerance=0.01, chatter=0.05)
    assert judged.reason == reason and judged.success == (reason == Reason.SUCCESS)


def test_a_judged_run_reports_its_worst_joints():
    judged = judge(_outcome(rms=0.004, share=0.03, rate=800.0, limit=400.0), 0.01, 0.05)
    assert (judged.steady_rms, judged.chatter, judged.rate_ratio) == (0.004, 0.03, 2.0)


def test_the_summary_counts_each_group_and_its_median_and_worst():
    rows = [{"arm": "a", "controller": "c", "sensors": "s", "error": "e", "success": str(w), "reason": r,
             "steady_rms": str(v), "chatter": "0.01", "rate_ratio": "0.5"}
            for w, r, v in [(1, "success", 0.001), (0, "tracking", 0.02), (1, "success", 0.003)]]
    (s,) = summary_rows(rows)
    assert (s["runs"], s["success"], s["tracking"]) == (3, 2, 1)
    assert s["steady_rms_median"] == 0.003 and s["steady_rms_worst"] == 0.02


def test_the_reference_caches_count_and_clear():
    caches = reference_caches()
    assert {c.name for c in caches} == {"plants", "knots", "ik", "waypoints"}
    plants = caches[0]
    plants.clear()
    load_scenario("arm-sines-output-feedback")
    assert plants.misses == 1 and len(plants) == 1
    load_scenario("arm-sines-output-feedback", ["duration=10.0"])
    assert plants.misses == 1 and plants.hits >= 1
    plants.clear()
    assert len(plants) == 0 and plants.stats() == {"plants_hits": 0, "plants_misses": 0, "plants_size": 0}


def test_task_space_cases_start_at_the_hand_over_the_home_and_stay_within_the_limits():
    text = SPEC.replace("payload: 3.0,", "payload: 3.0, hand: panda_hand,").replace(
        "cases: {count: 6, seed: 3, home_share: 0.5}",
        "cases: {count: 3, seed: 0, sines: {weight: 0}, waypoints: {weight: 0}, task_space: {weight: 1}}")
    spec = load_bench_spec(text=text.replace("  ct: {base: arm-sines-output-feedback, compare: computed-torque}\n", ""))
    cases = [c for c in bench_cases(spec) if c.arm == "panda" and c.sensors == "ideal" and c.error == "none"]
    assert [c.draw.kind for c in cases] == ["task_space"] * 3  # only on the arm with a hand: the UR5 has none
    assert all(c.draw.kind != "task_space" for c in bench_cases(spec) if c.arm == "ur5")
    for c in cases:
        s = c.scenario
        lower, upper, _ = arm_limits_of(s.plant)
        np.testing.assert_allclose(reference_start(s.reference, s.plant), c.draw.home, atol=1e-6)
        envelope = reference_envelope(s.reference, s.plant)
        assert np.all(envelope.q_min >= lower - 1e-9) and np.all(envelope.q_max <= upper + 1e-9)


def test_the_last_overrides_have_the_last_word_and_are_checked():
    import dataclasses

    from afofc_drake.studies.bench.spec import validate_spec

    spec = load_bench_spec(text=SPEC.replace("cases: {count: 6", "set: [observer.eps=0.003]\nlast: [observer.eps=0.002]"
                                             "\ncases: {count: 6"))
    case = bench_cases(spec)[0]
    assert case.scenario.observer.eps == 0.002 and case.overrides[-1] == "observer.eps=0.002"
    with pytest.raises(InputError, match="last: 'observer.epz=1' names no scenario field"):
        validate_spec(dataclasses.replace(spec, last=["observer.epz=1"]), "--set")


def test_a_controller_sized_by_the_rated_payload_reads_each_arm_s_own():
    """``rated*F`` in a controller's overrides is F x the arm's rated payload, arm by arm, as in a model error's."""
    text = SPEC.replace("  ct: {base: arm-sines-output-feedback, compare: computed-torque}\n",
                        "  rated: {base: arm-sines-output-feedback, set: [controller.joint_scale.rated_payload=rated*1.0]}\n")
    cases = {c.run: c for c in bench_cases(load_bench_spec(text=text))}
    assert cases["ur5/rated/ideal/none/000"].scenario.controller.joint_scale.rated_payload == 5.0
    assert cases["panda/rated/encoder/none/000"].scenario.controller.joint_scale.rated_payload == 3.0
    assert cases["ur5/fuzzy/ideal/none/000"].scenario.controller.joint_scale.rated_payload == 0.0
