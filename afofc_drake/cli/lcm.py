"""`afofc arm` and `afofc control`: the two processes of an arm driven over LCM (docs: On an arm)."""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING

from afofc_drake.cli.options import SET_HELP, metrics_table, positive_float

if TYPE_CHECKING:  # the run's modules load with the command, not with `afofc --help`
    from afofc_drake.simulation.outcome import Metrics
    from afofc_drake.simulation.timing import RealtimeSetup, TimingHistogram


def _histogram_lines(name: str, histogram: TimingHistogram) -> list[str]:
    """A histogram's summary and its non-empty bins (none without a sample)."""
    if not histogram.count:
        return []
    return [f"{name}: {histogram.summary()}", f"  histogram [us]: {histogram.bars()}"]


def _realtime_lines(who: str, realtime: RealtimeSetup | None) -> list[str]:
    return [f"{who} realtime: {line}" for line in (realtime.lines() if realtime is not None else [])]


def _timing_lines(metrics: Metrics) -> list[str]:
    """The timing of `afofc arm` / `afofc control` (its ``Metrics.timing``), as the terminal summary prints it."""
    from afofc_drake.simulation.timing import ArmTiming, ControllerTiming

    timing = metrics.timing
    if isinstance(timing, ControllerTiming):
        c, cpu = timing.compute, timing.compute_cpu
        if not c.count:
            return ["timing: no status answered"]
        return [(f"controller compute per tick [us]: p50 {c.p50_us:.0f}, p99 {c.p99_us:.0f}, max {c.max_us:.0f} "
                 f"({c.count} ticks; its CPU time: p50 {cpu.p50_us:.0f}, p99 {cpu.p99_us:.0f}; then the tick's "
                 f"update: p50 {timing.update.p50_us:.0f}, max {timing.update.max_us:.0f}); statuses missed "
                 f"{timing.statuses_missed} ({100 * timing.missed_share:.2f} %), ignored {timing.ignored_statuses}"),
                *_histogram_lines("controller compute [us]", c)[1:],
                *_histogram_lines("command lateness after its tick's time", timing.lateness),
                *_realtime_lines("control", timing.realtime)]
    if isinstance(timing, ArmTiming):
        rejected = timing.rejected_commands
        return [f"command age at the arm [ticks]: {timing.command_age_ticks} (max {timing.command_age_max_ticks})",
                (f"missed commands {timing.missed_commands} of {timing.ticks} ticks "
                 f"({100 * timing.missed_share:.2f} %), late {timing.late_commands}, lost (reused) "
                 f"{timing.lost_commands}, longest lost run {timing.longest_lost_run} ticks, tick overruns "
                 f"{timing.tick_overruns} (its clock slipped {1e3 * timing.clock_slip:.3g} ms); rejected "
                 f"{sum(rejected.values())} {rejected}; clamped "
                 f"{timing.clamped_commands}; rate-limited ticks {timing.rate_limited_ticks}"),
                *_histogram_lines("command round trip (its tick's start -> the command in)", timing.command_latency),
                *_realtime_lines("arm", timing.realtime)]
    return []


def _priority(text: str) -> int:
    import argparse

    value = int(text)
    if not 1 <= value <= 99:
        raise argparse.ArgumentTypeError(f"a SCHED_FIFO priority is 1..99, got {value}")
    return value


def _lcm_summary(result, folder, who: str) -> None:
    if result.arrays["t"].size > 1:
        print(metrics_table(result))
    else:
        print(f"status: {result.status}")
    for line in _timing_lines(result.metrics):
        print(line)
    if result.message:
        print(f"{who}: {result.message}")
    replay = ", replay.html" if result.arrays["t"].size > 1 else ""
    print(f"wrote {folder}/ (report.html{replay}, log.npz, metrics.json with its timing, scenario.yaml)")


def _opened(args, who: str):
    """(scenario, lcm) of an LCM process's command line, every check made before the socket opens: its URL (a URL
    LCM cannot open is one line and exit 2, before anything is built), its scenario, its clock and its --out."""
    from afofc_drake.hardware.lcm_common import check_url, open_lcm
    from afofc_drake.loop.arm import require_discrete
    from afofc_drake.results import require_writable
    from afofc_drake.scenario import load_scenario

    check_url(args.lcm)
    scenario = load_scenario(args.scenario, args.set or [])
    require_discrete(scenario, who)
    require_writable(args.out)
    return scenario, open_lcm(args.lcm)


def _cmd_arm(args) -> int:
    from afofc_drake.hardware.arm_process import FAULT_EXIT_CODES, run_arm
    from afofc_drake.pages import save_run_with_pages
    from afofc_drake.simulation.status import RunStatus

    scenario, lcm = _opened(args, "the arm")
    watch = None
    if args.meshcat:
        from afofc_drake.pages.live import LiveView

        view = LiveView(scenario.plant, scenario.home)
        print(f"arm: watch it move at {view.url}", flush=True)
        watch = view.show
    result = run_arm(scenario, lcm, pace=args.pace, start_timeout=args.start_timeout, watch=watch,
                     priority=args.priority if args.pace == "realtime" else None, cpu=args.cpu)
    folder = save_run_with_pages(result, args.out, replay=result.arrays["t"].size > 1)
    _lcm_summary(result, folder, "arm")
    fault = result.metrics.arm.fault if result.metrics.arm is not None else None
    if fault:
        return FAULT_EXIT_CODES[fault]
    return 1 if result.status == RunStatus.LOST else 0  # as afofc run: it ran to its end, the arm lost


def _cmd_control(args) -> int:
    from afofc_drake.hardware.arm_process import FAULT_EXIT_CODES
    from afofc_drake.hardware.control_process import NoStatus, run_control
    from afofc_drake.pages import save_run_with_pages
    from afofc_drake.simulation.status import RunStatus

    scenario, lcm = _opened(args, "the controller process")
    try:
        result = run_control(scenario, lcm, url=args.lcm, first_status_timeout=args.first_status_timeout,
                             status_timeout=args.status_timeout, hold_off=args.hold_off, realtime=args.realtime,
                             priority=args.priority, cpu=args.cpu)
    except NoStatus as err:  # nothing ran and nothing is written, as for afofc arm with no controller
        print(f"afofc: error: {err}", file=sys.stderr)
        return FAULT_EXIT_CODES["no_controller"]  # the same code: the other process never answered
    status = result.status
    if status != RunStatus.OK:
        print(f"afofc control: {result.message}", file=sys.stderr)
    folder = save_run_with_pages(result, args.out, replay=result.arrays["t"].size > 1)
    _lcm_summary(result, folder, "control")
    return {RunStatus.OK: 0, RunStatus.STOPPED: 1, RunStatus.LOST: 1, RunStatus.INTERRUPTED: 130}[status]


def _process_parser(sub, name: str, *, help: str, scenario: str, out: str, realtime: str, priority: int, func):
    """One LCM process's parser with the arguments both share: the scenario, the URL, --out, --priority, --cpu and
    --set (``realtime``: the option that turns its realtime setup on, which --priority and --cpu need)."""
    from afofc_drake.hardware.lcm_common import DEFAULT_URL

    p = sub.add_parser(name, help=help)
    p.add_argument("scenario", help=scenario)
    p.add_argument("--lcm", default=DEFAULT_URL, help=f"LCM URL (default {DEFAULT_URL}: ttl=0 keeps the traffic on "
                                                      "this host; ttl>0 reaches the LAN, where anyone can command the arm)")
    p.add_argument("--out", required=True, help=out)
    p.add_argument("--priority", type=_priority, default=priority,
                   help=f"with {realtime}: SCHED_FIFO at this priority (1..99, default {priority}), memory locked, the "
                        "garbage collector off for the loop")
    p.add_argument("--cpu", type=int, default=None, help=f"with {realtime}: run on this CPU only (default: any)")
    p.add_argument("--set", action="append", metavar="FIELD=VALUE", help=SET_HELP)
    p.set_defaults(func=func)
    return p


def add_parsers(sub) -> None:
    """`afofc arm` and `afofc control`: the two processes of an arm driven over LCM (docs: On an arm). The arm's
    clock runs above its controller's: SCHED_FIFO 90 against 80."""
    p = _process_parser(sub, "arm", help="the simulated arm as hardware: publish its status every tick, apply the "
                        "latest valid command's torque (with the driver's gravity compensation and watchdog)",
                        scenario="a preset name or a YAML file (its discrete form: sampling.plant=discrete)",
                        out="result folder (written atomically, also after a fault)", realtime="--pace realtime",
                        priority=90, func=_cmd_arm)
    p.add_argument("--pace", choices=("lockstep", "realtime"), default="lockstep",
                   help="lockstep: a tick waits for its command (deterministic); realtime: the wall clock")
    p.add_argument("--start-timeout", type=positive_float, default=30.0,
                   help="wall time [s] to wait for the first command (default 30)")
    p.add_argument("--meshcat", action="store_true", help="show the arm live in Meshcat (localhost), beside a ghost "
                                                           "at q_desired, 25 frames a second of the arm's time")

    p = _process_parser(sub, "control", help="the controller as its own process: read the arm's status, publish the "
                        "command at every status", scenario="a preset name or a YAML file (the same as the arm's)",
                        out="result folder (written atomically)", realtime="--realtime", priority=80,
                        func=_cmd_control)
    p.add_argument("--first-status-timeout", type=positive_float, default=10.0,
                   help="wall time [s] to wait for the first status (default 10)")
    p.add_argument("--status-timeout", type=positive_float, default=0.5,
                   help="stop when the status stops for this long [s] (default 0.5)")
    p.add_argument("--hold-off", type=float, default=0.0,
                   help="answer no status for this long [s] after the first (a real iiwa driver aborts on a command "
                        "within 0.25 s of its first status: give 0.3 there; default 0)")
    p.add_argument("--realtime", action="store_true",
                   help="hold the tick on a shared machine: the compiled law only, SCHED_FIFO (--priority), memory "
                        "locked, --cpu, the garbage collector off for the loop; what the system granted is printed and "
                        "in metrics.json")
