"""The loop split at the process boundary (docs: On an arm): the arm and the controller over LCM equal the
in-process discrete loop to the last bit, in one process on memq:// and as two processes on udpm:// inside a private
network namespace; the watchdog brakes when the controller dies; the controller stops when the arm dies; no bad
command ever reaches the plant."""

import dataclasses
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from pydrake.lcm import DrakeLcm

from afofc_drake.hardware.arm_process import FAULT_EXIT_CODES, ArmProcess
from afofc_drake.hardware.control_process import ControllerProcess
from afofc_drake.hardware.lcm_common import utime_of
from afofc_drake.hardware.lcm_pair import run_lockstep_pair
from afofc_drake.scenario import load_scenario
from afofc_drake.simulation import simulate
from afofc_drake.simulation.status import RunStatus

ROOT = Path(__file__).resolve().parents[2]
DISCRETE = ["sampling.period=0.001", "sampling.plant=discrete"]
SHORT = ["duration=0.5", "steady_start=0.25"]
# Gravity compensation off (an !Iiwa's other behaviours on: they act only on a lost or old command).
NO_GRAVITY = "driver=!Iiwa {gravity_compensation: false}"
PANDA = "plant=!UrdfArm {file: panda_description/urdf/panda.urdf}"
# The scenarios of issues 43 and 44: the paper's in its discrete form with no driver (!Direct, the default), the
# UR5's through an !Iiwa (gravity compensation, expiry), the generic preset on the Panda through a !Panda without
# its rate limit and gravity compensation, and through the !Panda as shipped (every behaviour on, the same blocks
# in process and in the arm). Each equals the in-process run to the last bit.
SCENARIOS = {
    "paper-output-feedback": ("paper-output-feedback", [*DISCRETE, *SHORT]),
    "ur5-output-feedback": ("ur5-output-feedback", [*DISCRETE, *SHORT, "driver=!Iiwa {}"]),
    "arm-output-feedback on the Panda": ("arm-output-feedback", [
        PANDA, *SHORT, "driver=!Panda {gravity_compensation: false, torque_rate_limit: 1.0e+12}"]),
    "arm-output-feedback on the Panda through !Panda {}": ("arm-output-feedback", [PANDA, *SHORT, "driver=!Panda {}"]),
}
ARM_ARRAYS = ("t", "q", "v", "q_measured", "q_desired", "v_desired", "tau", "tau_applied")
CONTROLLER_ARRAYS = ("t", "q_measured", "q_desired", "tau", "e_hat", "theta_norm", "tau_d", "tau_s")


def _assert_bit_equal(reference: dict, arm: dict, controller: dict, limits=None) -> None:
    """``limits``: the arm's clamp of each command it receives (its ``tau`` is the clamped command; the in-process
    loop's driver clamps it too, so the applied torque is the same)."""
    at_arm = dict(reference)
    if limits is not None:
        at_arm["tau"] = np.clip(reference["tau"], -np.asarray(limits), np.asarray(limits))
    for name in ARM_ARRAYS:
        assert np.array_equal(at_arm[name], arm[name]), f"arm {name}: max |diff| " \
            f"{np.max(np.abs(at_arm[name] - arm[name])) if at_arm[name].shape == arm[name].shape else 'shape'}"
    for name in CONTROLLER_ARRAYS:
        if name in reference:
            assert np.array_equal(reference[name], controller[name]), f"controller {name}"


@pytest.mark.slow
@pytest.mark.parametrize("case", list(SCENARIOS))
def test_the_lockstep_pair_on_memq_equals_the_in_process_discrete_loop_to_the_last_bit(case):
    name, sets = SCENARIOS[case]
    scenario = load_scenario(name, sets)
    in_process = simulate(scenario)
    arm, controller = run_lockstep_pair(scenario)
    assert arm.ok and controller.ok, arm.message
    _assert_bit_equal(in_process.arrays, arm.arrays, controller.arrays, arm.metrics.joint_torque_bound)
    assert arm.metrics.driver == in_process.metrics.driver or in_process.metrics.driver is None
    assert arm.metrics.timing.command_age_ticks == {"0": 501} and arm.metrics.timing.missed_commands == 0
    assert controller.metrics.timing.statuses_answered == 501


@pytest.mark.parametrize("name, sets", [
    ("paper-output-feedback", [*DISCRETE, *SHORT, "lost_error=0.05"]),  # past lost_error
    ("arm-output-feedback", [PANDA, *SHORT, "lost_range_share=0.0005"]),  # past a share of a limited joint's range
])
def test_a_lost_arm_is_lost_in_process_in_the_arm_and_in_the_controller_alike(name, sets):
    """One end-of-run writer judges a lost arm: the three results of one lock-step run end ``LOST`` with one message."""
    scenario = load_scenario(name, sets)
    results = [simulate(scenario), *run_lockstep_pair(scenario)]
    assert [r.status for r in results] == [RunStatus.LOST] * 3
    assert results[0].message.startswith("the arm is lost: joint ")
    assert results[1].message == results[0].message == results[2].message


def _typed(metrics) -> list[tuple[str, type]]:
    return [(f.name, type(getattr(metrics, f.name))) for f in dataclasses.fields(metrics)]


def test_the_in_process_arm_and_controller_results_are_one_type_that_reads_back_from_its_metrics_json(tmp_path):
    """One end-of-run writer: the three results of one lock-step run are ``Outcome``s whose ``Metrics`` have the
    same fields, each process' timing typed (none in process), and each folder's metrics.json reads back into the
    same metrics, field for field and type for type."""
    from afofc_drake.results import load_result, save_result
    from afofc_drake.simulation import Metrics, Outcome
    from afofc_drake.simulation.timing import ArmTiming, ControllerTiming

    scenario = load_scenario("paper-output-feedback", [*DISCRETE, "duration=0.1", "steady_start=0.05"])
    results = {"in_process": simulate(scenario), **dict(zip(("arm", "control"), run_lockstep_pair(scenario)))}
    assert all(type(r) is Outcome and type(r.metrics) is Metrics and r.ok for r in results.values())
    fields = {name: [f.name for f in dataclasses.fields(r.metrics)] for name, r in results.items()}
    assert fields["in_process"] == fields["arm"] == fields["control"]
    m = {name: r.metrics for name, r in results.items()}
    assert m["in_process"].timing is None and m["in_process"].process is None and m["in_process"].arm is None
    assert isinstance(m["arm"].timing, ArmTiming) and m["arm"].process == "arm" and m["arm"].pace == "lockstep"
    assert m["arm"].arm.fault is None and m["arm"].arm.last_command_tick == 100
    assert isinstance(m["control"].timing, ControllerTiming) and m["control"].process == "control"
    assert not any(r.metrics.extra for r in results.values())  # nothing left untyped
    for name, result in results.items():
        again = load_result(save_result(result, tmp_path / name))
        assert _typed(again.metrics) == _typed(result.metrics), name
        # JSON's NaN is a new float: compared through the one form both write.
        assert json.dumps(dataclasses.asdict(again.metrics)) == json.dumps(dataclasses.asdict(result.metrics)), name
        assert json.dumps(again.to_dict()) == json.dumps(result.to_dict()), name


def test_gravity_compensation_adds_g_of_q_to_the_command():
    """With it on (an !Iiwa's default; !Direct, the default driver, has none), the torque the plant receives is
    the command plus g(q), as the real drivers add."""
    from pydrake.multibody.plant import MultibodyPlant  # noqa: F401 (the model's type)

    from afofc_drake.models.plant_config import make_loop_plant

    scenario = load_scenario("ur5-output-feedback", [*DISCRETE, "duration=0.02", "steady_start=0.01",
                                                      "log_period=0.001", "driver=!Iiwa {}"])
    arm, _ = run_lockstep_pair(scenario)
    model = make_loop_plant(scenario.plant)
    context = model.CreateDefaultContext()
    for q, tau, applied in zip(arm.arrays["q"], arm.arrays["tau"], arm.arrays["tau_applied"]):
        model.SetPositions(context, q)
        gravity = -model.CalcGravityGeneralizedForces(context)
        np.testing.assert_allclose(applied, tau + gravity, rtol=0, atol=1e-9)


def test_no_bad_command_is_ever_applied_and_each_is_counted():
    """Garbage bytes, a wrong num_joints, a NaN or infinite torque, a command for a tick not yet come and a stale
    repeat, published at every tick before the controller's answer: the run equals the clean one, all counted."""
    scenario = load_scenario("paper-output-feedback", [*DISCRETE, "duration=0.1", "steady_start=0.05", NO_GRAVITY])
    clean, _ = run_lockstep_pair(scenario)
    lcm = DrakeLcm("memq://")
    arm = ArmProcess(scenario, lcm, log=lambda line: None)
    ControllerProcess(scenario, lcm, log=lambda line: None)
    driver, n = scenario.driver, 2
    rng = np.random.default_rng(0)
    published = 0
    while True:
        bad = [rng.bytes(int(rng.integers(1, 60))),
               driver.command(utime_of(arm.k, 0.001), np.zeros(3), np.zeros(3)).encode(),
               driver.command(utime_of(arm.k, 0.001), np.zeros(n), np.array([np.nan, 0.0])).encode(),
               driver.command(utime_of(arm.k, 0.001), np.zeros(n), np.array([0.0, np.inf])).encode(),
               driver.command(utime_of(arm.k + 1, 0.001), np.zeros(n), np.full(n, 50.0)).encode()]
        if arm.k > 0:
            bad.append(driver.command(utime_of(arm.k - 1, 0.001), np.zeros(n), np.full(n, 50.0)).encode())
        for data in bad:
            lcm.Publish(driver.command_channel, data)
        published += len(bad)
        lcm.HandleSubscriptions(0)  # the garbage first
        arm.publish_status()
        for _ in range(4):
            lcm.HandleSubscriptions(0)
            if arm.has_own_command():
                break
        arm.apply()
        if arm.k >= arm.last_tick:
            break
        arm.advance()
    result = arm.result("lockstep")
    for name in ARM_ARRAYS:
        assert np.array_equal(result.arrays[name], clean.arrays[name]), name
    ticks = arm.last_tick + 1
    assert arm.rejected == {"undecodable": ticks, "wrong_num_joints": ticks, "not_finite": 2 * ticks,
                            "future_tick": ticks, "stale": ticks - 1}
    assert sum(arm.rejected.values()) == published


def test_a_status_repeated_at_every_tick_is_answered_with_the_same_command_and_the_run_is_unchanged():
    """The controller performs a tick's update right after its command goes out: a second status of the same tick
    (a driver's resend) gets the same command again, not a torque from the next tick's state, and the run equals
    the clean one to the last bit, arm and controller."""
    scenario = load_scenario("paper-output-feedback", [*DISCRETE, "duration=0.1", "steady_start=0.05", NO_GRAVITY])
    clean, clean_control = run_lockstep_pair(scenario)
    lcm = DrakeLcm("memq://")
    arm = ArmProcess(scenario, lcm, log=lambda line: None)
    control = ControllerProcess(scenario, lcm, log=lambda line: None)
    sent = []
    lcm.Subscribe(scenario.driver.command_channel, sent.append)
    while True:
        for _ in range(2):
            arm.publish_status()
            lcm.HandleSubscriptions(0)
        arm.apply()
        if arm.k >= arm.last_tick:
            break
        arm.advance()
    assert len(sent) == 2 * (arm.last_tick + 1) and all(a == b for a, b in zip(sent[::2], sent[1::2]))
    result = arm.result("lockstep")
    for name in ARM_ARRAYS:
        assert np.array_equal(result.arrays[name], clean.arrays[name]), name
    log = control.result(RunStatus.OK, "", 1.0).arrays
    for name in CONTROLLER_ARRAYS:
        assert np.array_equal(log[name], clean_control.arrays[name]), name


def _answers(scenario, q_of_tick: dict) -> tuple[dict, ControllerProcess]:
    """The controller's command torque per tick [N m], given a status (q from ``q_of_tick``, at rest) for each tick
    the dict names, in order."""
    from afofc_drake.hardware.lcm_wire import STATUS_FIELDS

    lcm = DrakeLcm("memq://")
    control = ControllerProcess(scenario, lcm, log=lambda line: None)
    driver, n = scenario.driver, len(scenario.home)
    commands = {}
    lcm.Subscribe(driver.command_channel, lambda data: commands.__setitem__(
        round(driver.COMMAND_TYPE.decode(data).utime * 1e-3), list(driver.COMMAND_TYPE.decode(data).joint_torque)))
    message = driver.STATUS_TYPE()
    message.num_joints = n
    for field in message.__slots__:
        if isinstance(getattr(message, field), list):
            setattr(message, field, [0.0] * n)
    q_field = STATUS_FIELDS[driver.STATUS_TYPE.__name__][0]
    for tick, q in q_of_tick.items():
        message.utime = utime_of(tick, scenario.sampling.period)
        setattr(message, q_field, list(q))
        control._on_status(message.encode())
        lcm.HandleSubscriptions(0)
    return commands, control


def test_a_status_that_never_came_is_as_if_the_last_q_came_again():
    """Ticks whose status is missing: the controller runs their updates with the q it last read, as it would had
    that q come again at them; every tick both answered has the same command to the last bit, and the missed ones
    are counted. (The clock moves on to the next tick right after each update, outside the next status' compute.)"""
    scenario = load_scenario("paper-output-feedback", [*DISCRETE, "duration=0.1", "steady_start=0.05", NO_GRAVITY])
    home = np.asarray(scenario.home, dtype=float)
    q = {k: home + 0.02 * np.sin(0.05 * k + np.arange(home.size)) for k in range(101)}
    missing = {20, 21, 57}
    gaps, control = _answers(scenario, {k: v for k, v in q.items() if k not in missing})
    last = {k: q[max(j for j in q if j <= k and j not in missing)] for k in q}
    full, _ = _answers(scenario, last)
    assert control.skipped == len(missing) and set(gaps) == set(q) - missing
    assert all(gaps[k] == full[k] for k in gaps)
    assert any(full[k] != full[k - 1] for k in range(1, 101))  # the torque moves: the test can fail


def test_a_torque_beyond_the_effort_limit_is_clamped_and_counted():
    scenario = load_scenario("ur5-output-feedback", [*DISCRETE, "duration=0.1", "steady_start=0.05"])
    arm = ArmProcess(scenario, DrakeLcm("memq://"), log=lambda line: None)
    limit = arm.loop.effort_limits
    arm._on_command(scenario.driver.command(0, np.zeros(6), 2 * limit).encode())
    assert arm.clamped == 1
    arm.apply()
    np.testing.assert_array_equal(arm.loop.subsystem("command_receiver").GetOutputPort("torque").Eval(
        arm.loop.subsystem("command_receiver").GetMyContextFromRoot(arm.context)), limit)


# Two processes on udpm, inside a network namespace of their own: no packet reaches the host's network.
NAMESPACE = ("ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec \"$@\"")
URL = "udpm://239.255.76.67:7667?ttl=0"


def _namespaces_allowed() -> str | None:
    try:
        done = subprocess.run(["unshare", "-rn", "sh", "-c", NAMESPACE, "sh", "true"], capture_output=True, timeout=20,
                              check=False)
    except (OSError, subprocess.TimeoutExpired) as err:
        return f"unshare: {err}"
    return None if done.returncode == 0 else f"no private network namespace here: {done.stderr.decode().strip()}"


SKIP = _namespaces_allowed()
needs_namespace = pytest.mark.skipif(SKIP is not None, reason=SKIP or "")


def _in_namespace(script: str, env: dict) -> subprocess.Popen:
    """``script`` (bash) in a new user and network namespace with multicast on its loopback only."""
    return subprocess.Popen(["unshare", "-rn", "bash", "-c", NAMESPACE, "bash", "bash", "-c", script],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, text=True,
                            start_new_session=True)


def _env() -> dict:
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def _cli(command: str, scenario: str, out: Path, sets: list[str], *extra: str) -> str:
    args = " ".join(f"--set '{s}'" for s in sets)
    return (f"{sys.executable} -m afofc_drake.cli {command} {scenario} --lcm '{URL}' --out {out} {args} "
            + " ".join(extra))


@pytest.mark.slow
@needs_namespace
def test_two_processes_on_udpm_in_lockstep_equal_the_in_process_loop(tmp_path):
    name, sets = SCENARIOS["paper-output-feedback"]
    script = (f"{_cli('arm', name, tmp_path / 'arm', sets, '--pace lockstep')} > {tmp_path}/arm.txt 2>&1 & "
              f"{_cli('control', name, tmp_path / 'control', sets)} > {tmp_path}/control.txt 2>&1; c=$?; wait $!; "
              "a=$?; echo rc $a $c")
    process = _in_namespace(script, _env())
    out, _ = process.communicate(timeout=300)
    assert "rc 0 0" in out, out + (tmp_path / "arm.txt").read_text()[-2000:] + (tmp_path / "control.txt").read_text()
    in_process = simulate(load_scenario(name, sets))
    with np.load(tmp_path / "arm" / "log.npz") as arm, np.load(tmp_path / "control" / "log.npz") as control:
        _assert_bit_equal(in_process.arrays, dict(arm), dict(control))
    assert "command age at the arm [ticks]: {'0': 501}" in (tmp_path / "arm.txt").read_text()


def _wait_for(path: Path, text: str, seconds: float) -> None:
    end = time.time() + seconds
    while time.time() < end:
        if path.exists() and text in path.read_text():
            return
        time.sleep(0.05)
    raise AssertionError(f"{text!r} not in {path} after {seconds} s: {path.read_text() if path.exists() else ''}")


@pytest.mark.slow
@needs_namespace
def test_the_controller_killed_mid_run_the_arm_brakes_within_two_ticks_of_its_watchdog_age(tmp_path):
    # A 0.25 s watchdog: a loaded machine may hold the controller back for more than the default 10 ms (101 ms was
    # seen with 6 test runs on 2 cores), which would fault the arm before the kill; the brake's timing is counted in
    # ticks either way.
    name, sets = "paper-output-feedback", [*DISCRETE, "duration=30",
                                           "driver=!Iiwa {gravity_compensation: false, watchdog_age: 0.25}"]
    script = (f"{_cli('arm', name, tmp_path / 'arm', sets, '--pace realtime')} > {tmp_path}/arm.txt 2>&1 & "
              f"{_cli('control', name, tmp_path / 'control', sets)} > {tmp_path}/control.txt 2>&1 & c=$!; "
              f"while ! grep -q warmed {tmp_path}/control.txt 2>/dev/null; do sleep 0.05; done; sleep 1.5; "
              "kill -9 $c; wait %1; echo arm rc $?")
    process = _in_namespace(script, _env())
    out, _ = process.communicate(timeout=120)
    assert f"arm rc {FAULT_EXIT_CODES['watchdog']}" in out, out + (tmp_path / "arm.txt").read_text()[-3000:]
    metrics = json.loads((tmp_path / "arm" / "metrics.json").read_text())
    assert metrics["fault"] == "watchdog" and "watchdog" in (tmp_path / "arm.txt").read_text()
    assert metrics["fault_tick"] > 500, metrics["message"]  # mid-run: the kill came 1.5 s after the start
    age_ticks = round(0.25 / 0.001)
    assert age_ticks < metrics["fault_tick"] - metrics["last_command_tick"] <= age_ticks + 2, metrics["message"]
    # The brake: zero command, -D q' on the plant, from the fault on (in the logs after it).
    with np.load(tmp_path / "arm" / "log.npz") as log:
        after = log["t"] > metrics["fault_tick"] * 0.001
        np.testing.assert_allclose(log["tau_applied"][after], -10.0 * log["v"][after], rtol=0, atol=1e-12)
        assert after.sum() >= 99  # held for the brake time (1 s at the 10 ms log)


@pytest.mark.slow
@needs_namespace
def test_the_arm_killed_the_controller_stops_with_one_line(tmp_path):
    name, sets = "paper-output-feedback", [*DISCRETE, "duration=30", NO_GRAVITY]
    script = (f"{_cli('arm', name, tmp_path / 'arm', sets, '--pace lockstep')} > {tmp_path}/arm.txt 2>&1 & a=$!; "
              f"{_cli('control', name, tmp_path / 'control', sets)} > {tmp_path}/control.txt 2>&1 & "
              f"while ! grep -q warmed {tmp_path}/control.txt 2>/dev/null; do sleep 0.05; done; sleep 1.5; "
              "kill -9 $a; wait %2; echo control rc $?")
    process = _in_namespace(script, _env())
    out, _ = process.communicate(timeout=120)
    text = (tmp_path / "control.txt").read_text()
    assert "control rc 1" in out, out + text[-3000:]
    lines = [line for line in text.splitlines() if line.startswith("afofc control:")]
    assert len(lines) == 1 and "the status stopped" in lines[0], text[-3000:]
    assert "Traceback" not in text
    assert json.loads((tmp_path / "control" / "metrics.json").read_text())["status"] == "stopped"
    os.killpg(process.pid, signal.SIGKILL) if process.poll() is None else None


def test_the_controller_with_no_arm_stops_with_one_line_and_its_own_exit_code(tmp_path, capsys):
    """`afofc control` on a bus no arm publishes on: exit 4 (the other process never answered, as `afofc arm` with no
    controller), one line naming the channel and the URL, and no folder (nothing ran): not the bad-input code 2."""
    from afofc_drake.cli import main

    out = tmp_path / "control"
    code = main(["control", "paper-output-feedback", "--set", DISCRETE[0], "--set", DISCRETE[1], "--lcm", "memq://",
                 "--first-status-timeout", "0.2", "--out", str(out)])
    error = capsys.readouterr().err.strip().splitlines()
    assert code == FAULT_EXIT_CODES["no_controller"] == 4, error
    errors = [line for line in error if line.startswith("afofc: error:")]  # beside the progress lines
    assert len(errors) == 1 and "no status on" in errors[0] and "memq://" in errors[0], error
    assert not out.exists()


SMOOTHNESS = ("chatter_share", "max_torque_rate", "torque_tv_per_s", "torque_sample_period", "chatter_cutoff",
              "run_chatter_share", "run_torque_rate", "torque_rate_limit", "rate_share")


def test_the_arm_reports_the_in_process_runs_smoothness_from_every_tick_whatever_its_log_period():
    """The arm logs at 10 ms, but its smoothness figures (and its warnings) are those of the torque it applied at
    every tick: equal to the in-process run's on a bit-equal lock-step run."""
    name, sets = SCENARIOS["arm-output-feedback on the Panda"]
    scenario = load_scenario(name, [*sets, "log_period=0.01"])
    in_process = simulate(scenario)
    arm, _ = run_lockstep_pair(scenario)
    assert arm.ok, arm.message
    np.testing.assert_array_equal(arm.arrays["tau_tick"], in_process.arrays["tau_tick"])
    assert arm.arrays["t"].size < arm.arrays["t_tick"].size == round(scenario.duration / 0.001) + 1
    ours, theirs = arm.metrics.to_dict(), in_process.metrics.to_dict()
    for key in SMOOTHNESS:
        assert ours[key] == theirs[key], key
    def smoothness_warnings(warnings):
        return [w for w in warnings if "chatters" in w or "torque rate" in w]

    assert smoothness_warnings(ours["warnings"]) == smoothness_warnings(theirs["warnings"])


@pytest.mark.parametrize("command", ["arm", "control"])
@pytest.mark.parametrize("url", ["udpm://999.1.1.1:7667?ttl=0", "udp://239.255.76.67:7667", "udpm://239.255.76.67:7667?tll=0"])
def test_a_url_lcm_cannot_open_is_one_line_naming_lcm_and_exit_2_before_anything_starts(tmp_path, capfd, command, url):
    """DrakeLcm would print LCM's own complaint and fall back to memq silently: the arm would wait for a controller
    that can never hear it. A malformed group, an unknown scheme, an unknown option: refused, nothing written."""
    from afofc_drake.cli import main

    out = tmp_path / command
    code = main([command, "paper-output-feedback", "--set", DISCRETE[0], "--set", DISCRETE[1], "--lcm", url,
                 "--out", str(out)])
    error = capfd.readouterr().err.strip().splitlines()
    assert code == 2 and len(error) == 1 and error[0].startswith("afofc: error: --lcm"), error
    assert url in error[0] and not out.exists()


def test_the_url_check_asks_lcm_itself_and_keeps_its_reason_on_one_line():
    """What the parser lets through, LCM's own lcm_create judges: its complaint is caught, not printed."""
    from afofc_drake.hardware.lcm_common import _quietly, _vendor_lcm_opens, check_url

    assert _quietly(lambda: _vendor_lcm_opens("udpm://999.1.1.1:7667")) == 'Bad multicast IP address "999.1.1.1"'
    assert _quietly(lambda: _vendor_lcm_opens("memq://")) is None
    check_url("memq://")  # accepted as it is


FLOOD = """
import sys, time
import numpy as np
from pydrake.lcm import DrakeLcm
from afofc_drake.scenario import load_scenario
scenario = load_scenario(sys.argv[1], sys.argv[2:])
driver, lcm, n = scenario.driver, DrakeLcm(%r), 7
bad = [b"garbage", driver.command(0, np.zeros(n), np.zeros(n - 1)).encode(),
       driver.command(0, np.zeros(n), np.full(n, np.nan)).encode()]
print("flooding", flush=True)
while True:
    for data in bad:
        lcm.Publish(driver.command_channel, data)
    time.sleep(1e-4)  # about ten thousand a second: what an arm that judges each one can keep up with
"""


@pytest.mark.slow
@needs_namespace
def test_a_flood_of_malformed_commands_leaves_a_lockstep_run_on_udpm_bit_equal_to_the_clean_one(tmp_path):
    """Garbage, wrong sizes and NaN torques published without a pause on the command channel, beside the
    controller's commands: each is judged as it comes and counted, and none pushes out a valid command (DrakeLcm's
    subscription queues one message: the arm's watchdog faulted such a run at 11 ms)."""
    name, sets = SCENARIOS["arm-output-feedback on the Panda"]
    (tmp_path / "flood.py").write_text(FLOOD % URL)
    flood = f"{sys.executable} {tmp_path}/flood.py {name} " + " ".join(f"'{s}'" for s in sets)
    script = (f"{flood} > {tmp_path}/flood.txt 2>&1 & f=$!; "
              f"while ! grep -q flooding {tmp_path}/flood.txt 2>/dev/null; do sleep 0.05; done; "
              f"{_cli('arm', name, tmp_path / 'arm', sets, '--pace lockstep')} > {tmp_path}/arm.txt 2>&1 & a=$!; "
              f"{_cli('control', name, tmp_path / 'control', sets)} > {tmp_path}/control.txt 2>&1; c=$?; wait $a; "
              "r=$?; kill $f; echo rc $r $c")
    process = _in_namespace(script, _env())
    out, _ = process.communicate(timeout=300)
    assert "rc 0 0" in out, out + (tmp_path / "arm.txt").read_text()[-2000:]
    metrics = json.loads((tmp_path / "arm" / "metrics.json").read_text())
    rejected = metrics["timing"]["rejected_commands"]
    assert rejected["undecodable"] > 100 and rejected["wrong_num_joints"] > 100 and rejected["not_finite"] > 100
    print("rejected during the run:", rejected)  # -s shows the flood's size
    assert metrics["timing"]["command_age_ticks"] == {"0": 501}
    in_process = simulate(load_scenario(name, sets))
    with np.load(tmp_path / "arm" / "log.npz") as arm, np.load(tmp_path / "control" / "log.npz") as control:
        _assert_bit_equal(in_process.arrays, dict(arm), dict(control))


# The realtime controller (issue 44.3): the messages read and written in place, the histograms, what the system
# grants, the per-tick command accounting the driver chain will read.
@pytest.mark.parametrize("driver_tag", ["!Iiwa {}", "!Panda {}"])
def test_the_status_reader_and_the_command_writer_equal_the_types_own_decode_and_encode(driver_tag):
    from afofc_drake.hardware.lcm_wire import BadMessage, CommandWriter, StatusReader

    driver = load_scenario("ur5-output-feedback", [*DISCRETE, f"driver={driver_tag}"]).driver
    n, rng = 6, np.random.default_rng(1)
    reader, writer = StatusReader(driver, n), CommandWriter(driver, n)
    assert reader.fast and writer.fast
    def status_of(size):
        status = driver.STATUS_TYPE()
        status.utime, status.num_joints = 123_456_789_012, size
        for name, _, dims in zip(status.__slots__, status.__typenames__, status.__dimensions__):
            if dims:
                setattr(status, name, list(rng.normal(size=size)))
        return status.encode()

    data = status_of(n)
    assert reader.read(data) == 123_456_789_012
    q, v, _ = driver.status_fields(driver.STATUS_TYPE.decode(data))
    assert np.array_equal(reader.q, q) and np.array_equal(reader.v, v)
    for tick in range(3):
        q, tau = rng.normal(size=n), rng.normal(size=n) * 1e3
        writer.write(utime_of(tick, 0.001), q, tau)
        assert bytes(writer.buffer) == driver.command(utime_of(tick, 0.001), q, tau).encode()
    with pytest.raises(BadMessage, match="wrong_num_joints"):
        reader.read(status_of(n + 1))
    with pytest.raises(BadMessage, match="undecodable"):
        reader.read(b"\x00" * len(data))


REALTIME_PROBE = """
import gc, json, os
from afofc_drake.hardware.realtime import realtime_loop, request_realtime
setup = request_realtime(10, max(os.sched_getaffinity(0)))
lines = []
held = setup.latency_request is not None
with realtime_loop(setup, lines.append, "probe"):
    gc_off = not gc.isenabled()
    fifo = os.sched_getscheduler(0) == os.SCHED_FIFO
    # The kernel's PM QoS target while the request is held: the smallest of all requests, so 0.
    latency = int.from_bytes(open("/dev/cpu_dma_latency", "rb").read(4), "little") if held else None
released = os.sched_getscheduler(0) == os.SCHED_OTHER and gc.isenabled() and setup.latency_request is None
print(json.dumps({"grants": setup.to_dict(), "fifo": fifo, "gc_off": gc_off, "released": released, "lines": lines,
                  "cpus": sorted(os.sched_getaffinity(0)), "latency": latency}))
"""


def test_the_realtime_setup_gets_sched_fifo_locked_memory_a_cpu_and_no_idle_latency_or_says_why_not():
    """In a process of its own (the test's stays time-shared): each grant, or its reason; all of it given back."""
    done = subprocess.run([sys.executable, "-c", REALTIME_PROBE], capture_output=True, text=True, env=_env(),
                          timeout=60, check=True)
    probe = json.loads(done.stdout.strip().splitlines()[-1])
    grants = probe["grants"]
    names = ["sched_fifo", "mlockall", "affinity", "cpu_dma_latency", "gc"]
    assert list(grants) == names and probe["gc_off"]
    assert probe["released"], probe  # SCHED_OTHER, the collector and the idle states back once the loop is left
    assert [line.split(":")[2] for line in probe["lines"]] == [f" {name}" for name in names], probe
    for name in names[:4]:
        if not grants[name]["granted"]:
            pytest.skip(f"{name} not permitted here: {grants[name]['detail']}")
    assert probe["fifo"] and len(probe["cpus"]) == 1 and probe["latency"] == 0, probe


def test_control_realtime_refuses_a_controller_with_python_blocks_in_one_line(tmp_path, capfd):
    from afofc_drake.cli import main

    code = main(["control", "paper-output-feedback", "--set", DISCRETE[0], "--set", DISCRETE[1], "--set",
                 "controller=!SlotineLi {}", "--set", "feedback=state", "--lcm", "memq://", "--realtime",
                 "--out", str(tmp_path / "control")])
    error = [line for line in capfd.readouterr().err.splitlines() if line.startswith("afofc: error:")]
    assert code == 2 and len(error) == 1 and "compiled law only" in error[0] and "slotine_li" in error[0], error


def test_the_arm_keeps_per_tick_whether_a_fresh_command_came_and_the_acting_commands_age():
    """Tick 0 has its command, ticks 1 and 2 none (the last reused: lost, as libfranka counts), tick 3 its own."""
    scenario = load_scenario("paper-output-feedback", [*DISCRETE, "duration=0.01", "steady_start=0.005",
                                                       "log_period=0.001", NO_GRAVITY])
    arm = ArmProcess(scenario, DrakeLcm("memq://"), log=lambda line: None)
    command = scenario.driver.command
    for k in range(4):
        if k in (0, 3):
            arm._on_command(command(utime_of(k, 0.001), np.zeros(2), np.ones(2)).encode())
        arm.apply()
        assert arm.command_fresh == (k in (0, 3)) and arm.command_age == pytest.approx(0.001 * (k in (1, 2)) * k)
        arm.advance()
    assert arm.fresh[:4].tolist() == [True, False, False, True] and arm.age_ticks[:4].tolist() == [0, 1, 2, 0]
    timing = arm.timing()
    assert timing.lost_commands == 2 and timing.longest_lost_run == 2 and timing.missed_commands == 2


@pytest.mark.slow
@needs_namespace
def test_the_realtime_pair_on_udpm_reports_what_it_got_and_its_histograms(tmp_path):
    """A short realtime run (a 1 s watchdog: the timing is measured, not required, on a shared machine); the grants
    and the histograms in both metrics.json, each histogram counting every tick it timed."""
    name, sets = SCENARIOS["paper-output-feedback"]
    sets = [*sets, "duration=1", "steady_start=0.5", "driver=!Iiwa {gravity_compensation: false, watchdog_age: 1.0}"]
    script = (f"{_cli('arm', name, tmp_path / 'arm', sets, '--pace realtime')} > {tmp_path}/arm.txt 2>&1 & "
              f"{_cli('control', name, tmp_path / 'control', sets, '--realtime')} > {tmp_path}/control.txt 2>&1; "
              "c=$?; wait $!; echo rc $? $c")
    process = subprocess.Popen(["unshare", "-n", "bash", "-c", NAMESPACE, "bash", "bash", "-c", script],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=_env(), text=True)
    out, _ = process.communicate(timeout=300)
    if "Operation not permitted" in out:
        pytest.skip(f"no network namespace without a user namespace here (SCHED_FIFO needs the real root): {out}")
    assert "rc 0 0" in out, out + (tmp_path / "control.txt").read_text()[-2000:]
    control = json.loads((tmp_path / "control" / "metrics.json").read_text())["timing"]
    arm = json.loads((tmp_path / "arm" / "metrics.json").read_text())["timing"]
    for timing in (control, arm):
        grants = timing["realtime"]
        if not grants["sched_fifo"]["granted"]:
            pytest.skip(f"SCHED_FIFO not permitted here: {grants['sched_fifo']['detail']}")
        assert grants["mlockall"]["granted"] and grants["gc"]["granted"], grants
    assert sum(control["compute"]["counts"]) == control["statuses_answered"] == control["lateness"]["count"] + 1
    assert sum(arm["command_latency"]["counts"]) == arm["command_latency"]["count"] > 0
    assert "controller compute [us]" in (tmp_path / "control.txt").read_text() or "histogram" in \
        (tmp_path / "control.txt").read_text()


# The arm held by its host (issue 44.3): a real arm's clock is never held, so the simulated arm's slips to now and
# counts it, rather than run the ticks it missed back to back, faster than the arm's time.
ARM_HELD = """
import json, sys, time
from afofc_drake.hardware.arm_process import run_arm
from afofc_drake.hardware.lcm_common import open_lcm
from afofc_drake.scenario import load_scenario
calls = []
def held_once(q, q_desired):
    calls.append(1)
    if len(calls) == 2:  # at t = 0.25 s: 100 ms without a tick
        time.sleep(0.100)
result = run_arm(load_scenario(sys.argv[1], sys.argv[3:]), open_lcm(sys.argv[2]), pace="realtime", watch=held_once,
                 watch_period=0.25)
timing = result.metrics.timing
print("HELD", json.dumps({"overruns": timing.tick_overruns, "slip": timing.clock_slip,
                          "fault": result.metrics.arm.fault, "longest_lost_run": timing.longest_lost_run,
                          "ticks": timing.ticks, "real_time_factor": result.metrics.real_time_factor}))
"""


@pytest.mark.slow
@needs_namespace
def test_an_arm_held_by_its_host_slips_its_clock_instead_of_racing_through_the_ticks_it_missed(tmp_path):
    name, sets = SCENARIOS["paper-output-feedback"]
    sets = [*sets, "duration=1", "steady_start=0.5", "driver=!Iiwa {gravity_compensation: false, watchdog_age: 1.0}"]
    (tmp_path / "arm.py").write_text(ARM_HELD)
    arm = f"{sys.executable} {tmp_path / 'arm.py'} {name} '{URL}' " + " ".join(f"'{s}'" for s in sets)
    script = (f"{arm} > {tmp_path}/arm.txt 2>&1 & {_cli('control', name, tmp_path / 'control', sets)} > "
              f"{tmp_path}/control.txt 2>&1; wait $!; echo rc $?")
    out, _ = _in_namespace(script, _env()).communicate(timeout=300)
    text = (tmp_path / "arm.txt").read_text()
    assert "rc 0" in out and "HELD" in text, out + text[-3000:]
    held = json.loads(text.split("HELD", 1)[1])
    assert held["fault"] is None and held["ticks"] == 1001, held
    assert 0.095 <= held["slip"], held  # the 100 ms, less the tick it may absorb
    # Its wall time is the run's, slips included: 1 s of the arm's time took at least 1.095 s.
    assert held["real_time_factor"] <= 1 / 1.095, held
    # Without the slip the arm runs the missed ticks back to back as fast as its controller answers (150 to 180
    # overruns in a row), its clock never slipping and its run taking 1 s of wall time: the slip and the real-time
    # factor above refuse it. With it, one overrun at the hold, and those of the machine's own stalls, which a
    # loaded machine multiplies (67 and 119 counted on a loaded 2-core machine, a test run beside other work):
    # their count is not the test's.
    assert held["overruns"] >= 1, held
    assert held["longest_lost_run"] < 20, held  # libfranka's stop
