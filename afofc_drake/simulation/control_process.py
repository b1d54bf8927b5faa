"""``afofc control``: the controller as its own process. At every status it fixes the measured q (and q') on the
controller's diagram, steps it to the status' tick, and publishes the command: the status' utime echoed, the
measured q in joint_position (the real iiwa driver reads it in torque mode), the torque.

Its tick 0 is the first status it answers (a real driver stamps its status with the host's clock; the simulated
arm with its own time from 0). It warms its compiled kernels (one evaluation at the home posture) before it waits for the first status, and stops
at the scenario's end, when the status stops for ``status_timeout``, or on Ctrl-C (``KeyboardInterrupt``: the caller
prints one line and still saves the folder).
"""

from __future__ import annotations

import sys
import time

import numpy as np
from pydrake.systems.analysis import Simulator

from afofc_drake.loop.controller import ControllerLoop, make_controller_diagram
from afofc_drake.scenario import Scenario
from afofc_drake.simulation.lcm_common import percentiles_us, tick_of
from afofc_drake.simulation.metrics import compute_metrics
from afofc_drake.simulation.outcome import Outcome
from afofc_drake.simulation.status import RunStatus


class NoStatus(RuntimeError):
    """No first status came (no arm, or another LCM URL): not bad input; the one line says what to check."""


class ControllerProcess:
    def __init__(self, scenario: Scenario, lcm, log=None, hold_off: float = 0.0):
        self.scenario, self.lcm = scenario, lcm
        self.hold_off = hold_off  # [s] statuses are not answered for this long after the first (a driver's guard)
        self.first_status_wall: float | None = None
        self.utime0: int | None = None  # the first answered status' utime: tick 0 (a real driver stamps host time)
        self.log = log or (lambda line: print(line, file=sys.stderr, flush=True))
        self.loop: ControllerLoop = make_controller_diagram(scenario)
        self.h = scenario.sampling.period
        self.last_tick = round(scenario.duration / self.h)
        self.log_every = max(1, round(scenario.log_period / self.h))
        self.driver = scenario.driver
        self.warm()
        self.simulator = Simulator(self.loop.diagram)
        self.context = self.simulator.get_mutable_context()
        self.loop.set_initial_values(self.context)
        n = self.loop.num_joints
        self.loop.q_input.FixValue(self.context, scenario.home)
        if self.loop.v_input is not None:
            self.loop.v_input.FixValue(self.context, np.zeros(n))
        self.simulator.Initialize()
        self.logger_context = self.loop.logger.GetMyContextFromRoot(self.context)
        lcm.Subscribe(self.driver.status_channel, self._on_status)
        self.tick: int | None = None  # the tick of the last status answered
        self.last_status_wall: float | None = None
        self.compute: list[float] = []  # [s] status received -> command published, per status answered
        self.compute_cpu: list[float] = []  # [s] the CPU time of the same (without the waits a loaded machine adds)
        self.skipped = 0  # ticks whose status never came (the gaps between answered statuses' ticks)
        self.ignored = {"undecodable": 0, "wrong_num_joints": 0, "stale": 0}
        self.error: Exception | None = None

    def warm(self) -> None:
        """Evaluate the torque once at the home posture on a throwaway context: compiled kernels load (or compile)
        now, not at the first tick."""
        context = self.loop.diagram.CreateDefaultContext()
        self.loop.set_initial_values(context)
        self.loop.q_input.FixValue(context, self.scenario.home)
        if self.loop.v_input is not None:
            self.loop.v_input.FixValue(context, np.zeros(self.loop.num_joints))
        self.loop.tau.Eval(context)

    def _on_status(self, data: bytes) -> None:
        start, start_cpu = time.perf_counter(), time.thread_time()
        try:
            message = self.driver.STATUS_TYPE.decode(data)
        except Exception:  # noqa: BLE001 (a bad message is counted, never raised)
            self.ignored["undecodable"] += 1
            return
        q, v, num_joints = self.driver.status_fields(message)
        n = self.loop.num_joints
        if num_joints != n or q.size != n:
            self.ignored["wrong_num_joints"] += 1
            return
        if self.first_status_wall is None:
            self.first_status_wall = start
        if start - self.first_status_wall < self.hold_off:
            return
        if self.utime0 is None:
            self.utime0 = message.utime
        tick = tick_of(message.utime - self.utime0, self.h)
        if self.tick is not None and tick < self.tick:
            self.ignored["stale"] += 1
            return
        new = self.tick is None or tick > self.tick
        try:
            if new and tick > 0:
                if self.tick is not None:
                    self.skipped += tick - self.tick - 1
                self.simulator.AdvanceTo(tick * self.h)  # the updates of the ticks before, with the q they read
            self.loop.q_input.FixValue(self.context, q)
            if self.loop.v_input is not None:
                self.loop.v_input.FixValue(self.context, v)
            tau = self.loop.tau.Eval(self.context)
            command = self.driver.command(message.utime, q, tau)
            self.lcm.Publish(self.driver.command_channel, command.encode())
        except Exception as err:  # noqa: BLE001 (an LCM handler cannot raise through C++: kept, raised after)
            self.error = err
            return
        self.last_status_wall = time.perf_counter()
        if new:
            self.compute.append(self.last_status_wall - start)
            self.compute_cpu.append(time.thread_time() - start_cpu)
            self.tick = tick
            if tick % self.log_every == 0:
                self.loop.logger.ForcedPublish(self.logger_context)

    def timing(self) -> dict:
        answered = len(self.compute)
        return {"compute": percentiles_us(self.compute), "compute_cpu": percentiles_us(self.compute_cpu),
                "statuses_answered": answered,
                "statuses_missed": self.skipped,
                "missed_share": self.skipped / (answered + self.skipped) if answered else 0.0,
                "ignored_statuses": dict(self.ignored)}

    def result(self, status: str, message: str, wall: float) -> Outcome:
        n = self.loop.num_joints
        log = self.loop.logger.FindLog(self.context)
        data = {name: log.data()[rows].T for name, rows in self.loop.logged_rows.items()}
        arrays = {"t": log.sample_times().copy(), "q": data["q_measured"], "q_desired": data["q_desired"],
                  "v_desired": data["v_desired"], "q_measured": data["q_measured"], "tau": data["tau"],
                  "tau_applied": data["tau"]}
        # What the controller saw: the measured q, and its velocity estimate (q_d' - e2_hat), or the status' q'.
        if "e_used" in data:
            arrays["v"] = data["v_desired"] - data["e_used"][:, n:]
        else:
            arrays["v"] = np.gradient(data["q_measured"], arrays["t"], axis=0) if arrays["t"].size > 1 \
                else np.zeros_like(data["q_measured"])
        arrays["e"] = np.hstack([arrays["q_desired"] - arrays["q"], arrays["v_desired"] - arrays["v"]])
        if "theta_summary" in data:
            arrays.update({"tau_d": data["tau_d"], "tau_s": data["tau_s"], "theta_s": data["theta_s"][:, 0],
                           "theta_norm": data["theta_summary"][:, 0], "theta_min": data["theta_summary"][:, 1],
                           "theta_max": data["theta_summary"][:, 2]})
        if self.scenario.feedback == "output" and "e_used" in data:
            arrays["e_hat"] = data["e_used"]
            arrays["v_hat"] = arrays["v"]
        arrays = {k: np.ascontiguousarray(v) for k, v in arrays.items()}
        metrics = compute_metrics(arrays, self.scenario.steady_start) if arrays["t"].size else {}
        t_end = (self.tick or 0) * self.h
        metrics.update({
            "status": status, "message": message, "t_end": t_end, "feedback": self.scenario.feedback,
            "process": "control", "torque_bound": self.loop.torque_bound,
            "joint_torque_bound": self.loop.joint_torque_bound, "wall_time_s": wall,
            "real_time_factor": t_end / wall if wall else float("nan"),
            "integrator": {"num_steps_taken": self.tick or 0}, "timing": self.timing(),
        })
        return Outcome.from_dict(metrics, self.scenario, arrays)

    def handle(self, timeout_s: float) -> None:
        self.lcm.HandleSubscriptions(max(0, int(timeout_s * 1000)))
        if self.error is not None:
            raise self.error

    @property
    def done(self) -> bool:
        return self.tick is not None and self.tick >= self.last_tick


def run_control(scenario: Scenario, lcm, url: str = "", first_status_timeout: float = 10.0,
                status_timeout: float = 0.5, hold_off: float = 0.0, log=None) -> Outcome:
    """Answer statuses until the scenario's end. No first status within ``first_status_timeout`` [s]: ``NoStatus``
    (what to check); the status stopping for ``status_timeout`` [s]: a result with status "stopped". Ctrl-C: a
    result with status "interrupted". ``hold_off`` [s]: answer no status for this long after the first (the iiwa
    driver aborts on a command within 0.25 s of its first status)."""
    control = ControllerProcess(scenario, lcm, log, hold_off)
    channel = scenario.driver.status_channel
    control.log(f"control: warmed; waiting for {channel} on {url or 'the bus'} ...")
    start = time.perf_counter()
    while control.tick is None:
        control.handle(0.05)
        if control.first_status_wall is None and time.perf_counter() - start > first_status_timeout:
            raise NoStatus(f"no status on {channel} at {url} within {first_status_timeout:g} s: is `afofc arm` "
                           "running on the same --lcm URL and the same driver? For udpm, the multicast route: `ip "
                           "route get 239.255.76.67` must name an interface (on one host: `sudo ip route add "
                           "224.0.0.0/4 dev lo`, and `ip link set lo multicast on`); without it DrakeLcm falls back "
                           "to memq silently and the two processes never hear each other")
    begin = time.perf_counter()
    status, message = RunStatus.OK, ""
    try:
        while not control.done:
            control.handle(0.01)
            if time.perf_counter() - control.last_status_wall > status_timeout:
                status = RunStatus.STOPPED
                message = (f"the status stopped at t = {control.tick * control.h:.4g} s (none for "
                           f"{status_timeout:g} s): the arm stopped, faulted or was killed")
                break
    except KeyboardInterrupt:
        status, message = RunStatus.INTERRUPTED, f"interrupted (Ctrl-C) at t = {(control.tick or 0) * control.h:.4g} s"
    return control.result(status, message, time.perf_counter() - begin)
