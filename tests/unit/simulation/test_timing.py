"""The LCM processes' timing, typed: each histogram, grant and process timing reads back from its JSON form (the
mapping metrics.json holds under "timing"), and a mapping neither process writes is left to ``Metrics.extra``."""

import dataclasses
import json
import math

import numpy as np
import pytest

from afofc_drake.simulation import Metrics
from afofc_drake.simulation.timing import (
    EDGES_US,
    ArmTiming,
    ControllerTiming,
    Grant,
    RealtimeSetup,
    TimingHistogram,
    timing_from_dict,
    timing_to_dict,
)


def _json(data):
    """Through the file and back: JSON has no infinity, so none may be left in what is written."""
    return json.loads(json.dumps(data, allow_nan=False))


def test_a_timing_histogram_counts_every_sample_in_its_bin_and_is_json():
    samples = np.array([10, 30, 30, 90, 110, 2500, 20000]) * 1e-6  # [s]
    histogram = TimingHistogram.of(samples)
    assert sum(histogram.counts) == histogram.count == 7 and histogram.max_us == pytest.approx(20000)
    assert histogram.counts[list(EDGES_US).index(25)] == 2  # [25, 50)
    assert histogram.counts[list(EDGES_US).index(75)] == 1 and histogram.counts[list(EDGES_US).index(100)] == 1
    assert histogram.counts[-1] == 1  # [10000, inf)
    assert _json(histogram.to_dict())["edges_us"][-1] is None
    assert TimingHistogram.of([]).count == 0


def test_a_histogram_reads_back_with_its_unbounded_last_edge():
    for samples in ([10e-6, 20e-3], []):
        histogram = TimingHistogram.of(samples)
        again = TimingHistogram.from_dict(_json(histogram.to_dict()))
        assert again == histogram and math.isinf(again.edges_us[-1])
    assert TimingHistogram.from_dict(_json(TimingHistogram.of([]).to_dict())).p99_us is None
    assert "inf" in TimingHistogram.of([20e-3]).bars()


def test_the_grants_read_back_in_the_order_asked():
    setup = RealtimeSetup([Grant("sched_fifo", False, "EPERM"), Grant("mlockall", True, "MCL_CURRENT")])
    assert RealtimeSetup.from_dict(_json(setup.to_dict())) == setup
    assert RealtimeSetup.from_dict(None) is None


def _histogram():
    return TimingHistogram.of([50e-6, 120e-6, 3e-3])


ARM = ArmTiming(ticks=3, command_age_ticks={"0": 2, "1": 1}, command_age_max_ticks=1, missed_commands=1,
                missed_share=1 / 3, late_commands=0, rejected_commands={"stale": 2}, lost_commands=1,
                longest_lost_run=1, command_latency=_histogram(),
                realtime=RealtimeSetup([Grant("gc", True, "collector off")]), clamped_commands=0,
                rate_limited_ticks=0, tick_overruns=0, clock_slip=0.0)
CONTROLLER = ControllerTiming(compute=_histogram(), compute_cpu=_histogram(), update=_histogram(),
                              lateness=TimingHistogram.of([]),
                              statuses_answered=3, statuses_missed=0, missed_share=0.0,
                              ignored_statuses={"undecodable": 0}, realtime=None)


@pytest.mark.parametrize("timing", [ARM, CONTROLLER], ids=["arm", "controller"])
def test_each_process_timing_reads_back_as_its_own_type_with_its_keys_in_field_order(timing):
    data = timing_to_dict(timing)
    assert list(data) == [f.name for f in dataclasses.fields(timing)]
    again = timing_from_dict(_json(data))
    assert type(again) is type(timing) and again == timing
    metrics = Metrics(process="arm" if timing is ARM else "control", timing=timing)
    back = Metrics.from_dict(_json(metrics.to_dict()))
    assert back == metrics and not back.extra


def test_a_mapping_neither_process_writes_is_no_timing_and_stays_in_extra_as_read():
    for unknown in ({"ticks": 3}, {**timing_to_dict(ARM), "new_count": 1}, [], None, "fast"):
        assert timing_from_dict(unknown) is None
    metrics = Metrics.from_dict({"timing": {"ticks": 3}})
    assert metrics.timing is None and metrics.extra == {"timing": {"ticks": 3}}
    assert metrics.to_dict() == {"timing": {"ticks": 3}}
