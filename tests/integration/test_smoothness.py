"""Every run measures its torque's smoothness at the control tick: a chattering run is flagged per joint, a smooth
one is not, and the tick's samples are the torque the plant receives (the regular log's, at the times both hold)."""

import numpy as np
import pytest

from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate

SHORT = ["duration=3", "steady_start=1", "reference.period=2"]  # a reference jump in the steady window too
# The generic preset's gains before the chatter study (issue 33): fast adaptation at the per-M_jj scale
CHATTERING = ["controller.fuzzy.gamma=1e8", "controller.gains.Q=[1000.0, 1.0]",
              "controller.joint_scale.source=per_unit_inertia", "controller.robust.eps0=0.002",
              "controller.joint_scale.load_margin=2.0", "controller.joint_scale.damping_frequency=0.0",
              "controller.joint_scale.posture=centre"]


@pytest.fixture(scope="module")
def chattering():
    """The generic arm preset on its UR5 with its gains before the chatter study (issue 33: 98 to 100 % of the power
    above 20 Hz)."""
    return simulate(load_scenario("arm-output-feedback", [*SHORT, *CHATTERING]))


def test_a_chattering_run_is_flagged_on_every_joint(chattering):
    m = chattering.to_dict()
    assert m["status"] == "ok", m["message"]
    assert m["torque_sample_period"] == 0.001 and m["chatter_cutoff"] == 20.0
    assert min(m["chatter_share"]) > 0.5, m["chatter_share"]
    flagged = [w for w in m["warnings"] if " chatters: " in w]
    assert [w.split(" chatters")[0] for w in flagged] == [f"joint {j + 1}" for j in range(6)], m["warnings"]
    # Bang-bang at 1 kHz: far above the 1000 N m/s a Franka's interface accepts, on the proximal joints
    assert max(m["max_torque_rate"]) > 1e4 and max(m["torque_tv_per_s"]) > 1e3


def test_the_tick_samples_are_the_applied_torque_at_every_tick(chattering):
    a = chattering.arrays
    np.testing.assert_allclose(np.diff(a["t_tick"]), 0.001, rtol=0, atol=1e-12)
    assert a["tau_tick"].shape == (a["t_tick"].size, 6)
    # Both loggers publish on the same ticks every log_period (10 ms): the same values there
    every = round(chattering.scenario.log_period / 0.001)
    common = min(a["t"].size, a["t_tick"][::every].size)
    np.testing.assert_allclose(a["t_tick"][::every][:common], a["t"][:common], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(a["tau_tick"][::every][:common], a["tau_applied"][:common])


def test_a_smooth_run_is_not_flagged_and_a_continuous_loop_reads_its_log():
    result = simulate(load_scenario("ur5-output-feedback", ["duration=4", "steady_start=2", "reference.period=4"]))
    m = result.to_dict()
    assert m["status"] == "ok", m["message"]
    assert "t_tick" not in result.arrays and m["torque_sample_period"] == result.scenario.log_period
    assert max(m["chatter_share"]) < result.scenario.smoothness.warn_share, m["chatter_share"]
    assert not [w for w in m["warnings"] if " chatters: " in w], m["warnings"]


def test_the_warning_share_is_the_scenarios(chattering):
    """The same run judged with warn_share 1 (the share cannot pass it) has no chatter warning."""
    m = simulate(load_scenario("arm-output-feedback", [*SHORT, *CHATTERING, "smoothness.warn_share=1.0"])).to_dict()
    assert not [w for w in m["warnings"] if " chatters: " in w]
    assert m["chatter_share"] == chattering.metrics.smoothness.chatter_share


XARM7 = "plant=!UrdfArm {file: xarm_description/urdf/xarm7.urdf}"
LATE_ENCODER = ["encoder.counts_per_rev=131072", "encoder.delay_samples=1"]


@pytest.mark.slow
def test_the_smooth_task_preset_holds_the_xarm7_one_tick_late_where_the_square_wave_scale_limit_cycles():
    """Issue 43 (docs: the cure): the xArm7's stiffly damped wrists, their damping counted as inertia at 20 rad/s in
    the scale, limit-cycle at the tick under one tick of encoder delay (nearly all the power above 20 Hz on some
    joint, over the whole run); arm-sines-output-feedback's 50 rad/s, Gd 3e5 and eps 3 ms keep every joint below
    5 %."""
    short = [XARM7, *LATE_ENCODER, "duration=3", "steady_start=1.5"]
    cured = simulate(load_scenario("arm-sines-output-feedback", short)).metrics.smoothness
    assert max(cured.run_chatter_share) <= 0.05, cured.run_chatter_share
    old = simulate(load_scenario("arm-sines-output-feedback", [
        *short, "controller.joint_scale.damping_frequency=20.0", "controller.fuzzy.gamma=1.0e6", "observer.eps=0.001",
        # and the rest as before the cure: the scale read once, Theta from zero, the boundary layer 6 ms
        "controller.joint_scale.posture=centre", "controller.fuzzy.warm_start=false", "controller.robust.eps0=0.006",
        "controller.joint_scale.load_margin=1.5"]))
    assert max(old.metrics.smoothness.run_chatter_share) > 0.5, old.metrics.smoothness.run_chatter_share
