"""afofc: the adaptive fuzzy output-feedback controller for robot arms as Drake block diagrams.

Start with `afofc reproduce --out results/reproduce`: the paper's Section V (the paper and tuned
presets, the Theorem 2 recovery) with plots, reports and Meshcat replays; open its index.html.
"""

# This module only parses arguments, dispatches and prints; the work is in the package's stages.

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path


def _cmd_check_model(args) -> int:
    from afofc_drake.models.crosscheck import check_model
    from afofc_drake.models.robots import KNOWN_ROBOTS, load_robot, load_urdf_arm
    from afofc_drake.models.urdf_arm import UrdfArm

    if args.name in KNOWN_ROBOTS or not args.name.endswith(".urdf"):
        robot = load_robot(args.name)  # an unknown name: one line listing the known robots
    else:
        robot = load_urdf_arm(UrdfArm(file=args.name))
    report = check_model(robot, samples=args.samples, seed=args.seed)
    print(report.table())
    print("PASS" if report.ok else "FAIL")
    if args.json:
        from afofc_drake.results import write_text_atomic

        write_text_atomic(args.json, json.dumps(report.to_dict(), indent=2))
    return 0 if report.ok else 1


def _metrics_table(metrics: dict) -> str:
    n = len(metrics["steady_rms_error"])
    lines = [f"{'metric':<20}" + "".join(f"{'joint ' + str(j + 1):>12}" for j in range(n))]
    for key, unit in (("rms_error", "rad"), ("max_error", "rad"), ("steady_rms_error", "rad"),
                      ("steady_max_error", "rad"), ("peak_torque", "N m")):
        lines.append(f"{key + ' [' + unit + ']':<20}" + "".join(f"{v:12.4g}" for v in metrics[key]))
    if "theta_min" in metrics:  # the fuzzy controller's parameters
        lines.append(f"theta range [N m]   {metrics['theta_min']:.4g} .. {metrics['theta_max']:.4g}"
                     f"   (torque bound S = {metrics['torque_bound']:.4g} N m)")
    if "joint_torque_bound" in metrics:  # the controller's own budget per joint, and the share of the window at it
        lines.append(f"{'budget [N m]':<20}" + "".join(f"{v:12.4g}" for v in metrics["joint_torque_bound"]))
        lines.append(f"{'at budget [%]':<20}" + "".join(f"{100 * v:12.0f}" if math.isfinite(v) else f"{'-':>12}"
                                                        for v in metrics.get("time_at_bound", [])))
    if "chatter_share" in metrics:  # the smoothness of the torque the plant receives, over the steady window
        label = f"above {metrics['chatter_cutoff']:g} Hz [%]"
        lines.append(f"{label:<20}" + "".join(f"{100 * v:12.1f}" for v in metrics["chatter_share"]))
        for key, label in (("max_torque_rate", "max rate [N m/s]"), ("torque_tv_per_s", "TV [N m/s]")):
            lines.append(f"{label:<20}" + "".join(f"{v:12.4g}" for v in metrics[key]))
    lines.append(f"wall time {metrics['wall_time_s']:.2f} s, real-time factor {metrics['real_time_factor']:.1f}, "
                 f"{metrics['integrator']['num_steps_taken']} steps")
    warnings = metrics.get("warnings", [])
    lines.append(f"status: {metrics['status']}" + (f", {len(warnings)} warning(s):" if warnings else ""))
    lines += [f"  warning: {w}" for w in warnings]
    return "\n".join(lines)


def _print_progress(report) -> None:
    end = "\r" if sys.stderr.isatty() and not report.collapsed else "\n"
    print(f"  {report.line()}", end=end, file=sys.stderr, flush=True)


def _would_run(what: str, names: list[str]) -> int:
    """--check's answer: what the command would run, one name a line; nothing runs and --out is not touched."""
    print(f"--check: everything loads and checks; would run {what}:")
    for name in names:
        print(f"  {name}")
    print("(nothing ran)")
    return 0


def _cmd_run(args) -> int:
    from afofc_drake.pages import save_run_with_pages
    from afofc_drake.results import require_writable
    from afofc_drake.scenario import likely_causes, load_scenario
    from afofc_drake.simulation import simulate

    scenario = load_scenario(args.scenario, args.set or [])  # every field checked before running
    if args.check:
        what = f"{scenario.feedback} feedback, {scenario.duration:g} s, {scenario.num_joints} joints"
        return _would_run("1 run", [f"{args.scenario} ({what}) into {args.out}/"])
    require_writable(args.out)
    print(f"running {args.scenario} ({scenario.feedback} feedback, {scenario.duration:g} s) ...", flush=True)
    result = simulate(scenario, wall_budget=args.timeout, progress=_print_progress, progress_every=3.0)
    folder = save_run_with_pages(result, args.out)  # the data (results), then its pages
    if not result.ok:
        m = result.metrics
        print(f"afofc: run {m['status']}: {m['message']}; likely cause: {likely_causes(scenario)}; "
              f"partial log in {folder}/", file=sys.stderr)
        return 1
    print(_metrics_table(result.metrics))
    print(f"wrote {folder}/ (report.html, replay.html, log.npz, metrics.json, scenario.yaml, tracking.png, errors.png, torque.png)")
    return 0


def _cmd_list(args) -> int:
    from afofc_drake.models.robots import KNOWN_ROBOTS, library_urdf_arms
    from afofc_drake.scenario import load_scenario, preset_names

    print("scenarios:")
    for name in preset_names():
        print(f"  {name:<34} {load_scenario(name).description}")
    print("robots (plant: !LibraryRobot {name: NAME}; afofc check-model NAME):")
    for name in KNOWN_ROBOTS:
        print(f"  {name}")
    print("example-robot-data arms that load as !UrdfArm {file: PATH} (afofc check-model PATH):")
    for path, joints in library_urdf_arms():
        print(f"  {path:<58} {joints} joints")
    return 0


def _cmd_plot(args) -> int:
    from afofc_drake.pages.plots import plot_tracking
    from afofc_drake.results import load_result
    from afofc_drake.results.files import TRACKING_FIGURE

    result = load_result(args.folder)
    out = plot_tracking(result, args.out or f"{args.folder}/{TRACKING_FIGURE}")
    print(f"wrote {out}")
    return 0


def _cmd_recovery(args) -> int:
    from afofc_drake.results import require_writable
    from afofc_drake.scenario import load_scenario
    from afofc_drake.studies.engine import Progress
    from afofc_drake.studies.recovery import DEFAULT_EPS, run_recovery

    scenario = load_scenario(args.scenario, args.set or [])
    require_writable(args.out)
    eps = DEFAULT_EPS if args.eps is None else [float(e) for e in args.eps.split(",")]
    result = run_recovery(scenario, eps, progress=Progress(), workers=args.workers,
                          scheduler=args.scheduler, run_timeout=args.run_timeout)
    result.save(args.out)
    print(result.csv(), end="")
    slopes = ", ".join(f"{s:.2f}" for s in result.loglog_slope())
    print(f"log-log slope of max |q_OF - q_SF| against eps, per joint: {slopes}")
    print(f"wrote {args.out}/ (recovery.csv, recovery.png)")
    return 0


def _cmd_sweep(args) -> int:
    from afofc_drake.results import require_writable
    from afofc_drake.results.files import RUNS_DIR, SWEEP_CSV, SWEEP_FIGURE, SWEEP_SPEC
    from afofc_drake.studies.engine import Progress
    from afofc_drake.studies.sweep import expand, load_sweep_spec, run_sweep

    spec = load_sweep_spec(args.spec)
    cases = expand(spec)  # every case validated before a worker starts
    total = len(cases)
    if args.check:
        return _would_run(f"{total} runs into {args.out}/", [
            f"{case.run} ({', '.join(f'{k}={v}' for k, v in case.values.items()) or 'the base'})" for case in cases])
    require_writable(args.out)
    where = args.scheduler or f"a local cluster of {args.workers or 'all cores as'} worker processes"
    print(f"sweep of {total} runs on {where} into {args.out}/", flush=True)
    summary = run_sweep(spec, args.out, workers=args.workers, scheduler=args.scheduler,
                        run_timeout=args.run_timeout, keep_logs=args.keep_logs, progress=Progress())
    counts = ", ".join(f"{v} {k}" for k, v in sorted(summary.counts.items())) or "nothing new"
    print(f"{summary.total} runs: {summary.skipped} already done, this call {counts}, {summary.wall_s:.1f} s")
    logs = f", {RUNS_DIR}/" if args.keep_logs else ""
    print(f"wrote {args.out}/ ({SWEEP_CSV}, {SWEEP_SPEC}, {SWEEP_FIGURE}{logs})")
    return 0


def _cmd_tune(args) -> int:
    import dataclasses

    from afofc_drake.results import require_writable
    from afofc_drake.results.files import REPORT_FILE, TUNE_BEST, TUNE_CSV
    from afofc_drake.studies.engine import Progress
    from afofc_drake.studies.tune import load_tune_spec, run_tune

    spec = load_tune_spec(args.spec)  # every key checked before any trial starts
    if args.trials is not None:
        spec = dataclasses.replace(spec, trials=args.trials)
    if args.check:
        from afofc_drake.studies.tune import check_spec, condition_names

        check_spec(spec)  # the base, each condition and each end of each range, as run_tune checks them
        conditions = condition_names(spec)
        return _would_run(f"up to {spec.trials} trials x {len(conditions)} conditions = "
                          f"{spec.trials * len(conditions)} runs into {args.out}/ ({spec.sampler}, "
                          f"parameters {', '.join(spec.space)})",
                          [f"trial 0 (the base) and trials 1 .. {spec.trials - 1}, each under: {', '.join(conditions)}"
                           if spec.trials > 1 else f"trial 0 (the base), under: {', '.join(conditions)}"])
    require_writable(args.out)
    where = args.scheduler or f"a local cluster of {args.workers or 'all cores as'} worker processes"
    print(f"tune of {spec.trials} trials ({spec.sampler}, {len(spec.space)} parameters) on {where} into {args.out}/",
          flush=True)
    summary = run_tune(spec, args.out, workers=args.workers, scheduler=args.scheduler, run_timeout=args.run_timeout,
                       progress=Progress())
    best = f"trial {summary.best_trial}, {summary.best_value:.4g} rad" if summary.best_trial is not None else "none"
    print(f"{summary.finished} trials finished ({summary.ran} this call, {summary.wall_s:.0f} s); best: {best}; "
          f"the base scenario (trial 0): {summary.base_value:.4g} rad")
    print(f"wrote {args.out}/ ({TUNE_CSV}, {TUNE_BEST}, {REPORT_FILE})")
    return 0


def _cmd_compare(args) -> int:
    import dataclasses

    from afofc_drake.results import require_writable
    from afofc_drake.results.files import COMPARE_CHART, COMPARE_CSV, COMPARE_TABLE, COMPARE_TRACES
    from afofc_drake.scenario import load_scenario
    from afofc_drake.studies.compare import BASE, default_spec, load_compare_spec, run_compare
    from afofc_drake.studies.engine import Progress

    if args.spec is not None:  # the spec's own base, unless --base is given
        spec = load_compare_spec(args.spec)
        base = load_scenario(args.base or spec.base)
    else:
        base = load_scenario(args.base or BASE)
        spec = load_compare_spec(default_spec(load_scenario(args.base or BASE, args.set or [])))
    # The command line's --set comes after the spec's set (it has the last word, as on `afofc run`), and compare.yaml
    # keeps both.
    spec = dataclasses.replace(spec, set=[*spec.set, *(args.set or [])])
    if args.check:
        from afofc_drake.scenario import apply_overrides
        from afofc_drake.studies.compare import compare_cases

        cases, not_applicable = compare_cases(apply_overrides(base, spec.set), spec)  # each case checked
        return _would_run(f"{len(cases)} runs into {args.out}/ ({len(not_applicable)} pairs cannot apply: rows n/a)",
                          [case.run for case in cases]
                          + [f"n/a: {r.controller} | {r.condition}: {r.metrics['message']}" for r in not_applicable])
    require_writable(args.out)
    run_compare(base, spec, args.out, workers=args.workers, scheduler=args.scheduler, progress=Progress(),
                run_timeout=args.run_timeout)
    folder = Path(args.out)
    print((folder / COMPARE_TABLE).read_text(), end="")
    print(f"wrote {folder}/ ({COMPARE_CSV}, {COMPARE_TABLE}, {COMPARE_CHART}, {COMPARE_TRACES})")
    return 0


def _cmd_animate(args) -> int:
    from afofc_drake.pages.replay import write_replay
    from afofc_drake.results import load_result
    from afofc_drake.results.files import ARM_FILE, REPLAY_FILE

    out = write_replay(load_result(args.folder), args.out or f"{args.folder}/{REPLAY_FILE}",
                       saved_urdf=Path(args.folder) / ARM_FILE)
    print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB, self-contained: open it from the file)")
    return 0


def _cmd_reproduce(args) -> int:
    from afofc_drake.results import require_writable
    from afofc_drake.results.files import INDEX_FILE
    from afofc_drake.studies.reproduce import run_reproduce

    require_writable(args.out)
    start = time.perf_counter()
    from afofc_drake.studies.engine import Progress

    folder = run_reproduce(args.out, workers=args.workers, scheduler=args.scheduler, progress=Progress())
    print(f"wrote {folder}/{INDEX_FILE} (and runs/*/report.html, recovery/) in {time.perf_counter() - start:.0f} s")
    return 0


def _timing_lines(metrics: dict) -> list[str]:
    """The timing of `afofc arm` / `afofc control`, as the terminal summary prints it."""
    timing = metrics.get("timing", {})
    if "compute" in timing:  # the controller's
        c = timing["compute"]
        if not c["count"]:
            return ["timing: no status answered"]
        cpu = timing["compute_cpu"]
        return [(f"controller compute per tick [us]: p50 {c['p50_us']:.0f}, p99 {c['p99_us']:.0f}, max "
                 f"{c['max_us']:.0f} ({c['count']} ticks; its CPU time: p50 {cpu['p50_us']:.0f}, p99 "
                 f"{cpu['p99_us']:.0f}); statuses missed {timing['statuses_missed']} "
                 f"({100 * timing['missed_share']:.2f} %), ignored {timing['ignored_statuses']}")]
    if "command_age_ticks" in timing:  # the arm's
        rejected = timing["rejected_commands"]
        return [f"command age at the arm [ticks]: {timing['command_age_ticks']} (max {timing['command_age_max_ticks']})",
                (f"missed commands {timing['missed_commands']} of {timing['ticks']} ticks "
                f"({100 * timing['missed_share']:.2f} %), late {timing['late_commands']}, tick overruns "
                f"{timing['tick_overruns']}; rejected {sum(rejected.values())} {rejected}; clamped "
                f"{timing['clamped_commands']}; rate-limited ticks {timing['rate_limited_ticks']}")]
    return []


def _lcm_summary(result, folder, who: str) -> None:
    m = result.metrics
    if result.arrays["t"].size > 1:
        print(_metrics_table(m))
    else:
        print(f"status: {m['status']}")
    for line in _timing_lines(m):
        print(line)
    if m.get("message"):
        print(f"{who}: {m['message']}")
    replay = ", replay.html" if result.arrays["t"].size > 1 else ""
    print(f"wrote {folder}/ (report.html{replay}, log.npz, metrics.json with its timing, scenario.yaml)")


def _cmd_arm(args) -> int:
    from afofc_drake.loop.arm import require_discrete
    from afofc_drake.pages import save_run_with_pages
    from afofc_drake.results import require_writable
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation.arm_process import FAULT_EXIT_CODES, run_arm
    from afofc_drake.simulation.lcm_common import open_lcm

    scenario = load_scenario(args.scenario, args.set or [])
    require_discrete(scenario, "the arm")  # before any socket opens
    require_writable(args.out)
    lcm = open_lcm(args.lcm)
    watch = None
    if args.meshcat:
        from afofc_drake.pages.live import LiveView

        view = LiveView(scenario.plant, scenario.home)
        print(f"arm: watch it move at {view.url}", flush=True)
        watch = view.show
    result = run_arm(scenario, lcm, pace=args.pace, start_timeout=args.start_timeout, watch=watch)
    folder = save_run_with_pages(result, args.out, replay=result.arrays["t"].size > 1)
    _lcm_summary(result, folder, "arm")
    fault = result.metrics.get("fault")
    return FAULT_EXIT_CODES[fault] if fault else 0


def _cmd_control(args) -> int:
    from afofc_drake.loop.arm import require_discrete
    from afofc_drake.pages import save_run_with_pages
    from afofc_drake.results import require_writable
    from afofc_drake.scenario import load_scenario
    from afofc_drake.simulation.control_process import run_control
    from afofc_drake.simulation.lcm_common import open_lcm
    from afofc_drake.simulation.status import RunStatus

    scenario = load_scenario(args.scenario, args.set or [])
    require_discrete(scenario, "the controller process")  # before any socket opens
    require_writable(args.out)
    lcm = open_lcm(args.lcm)
    result = run_control(scenario, lcm, url=args.lcm, first_status_timeout=args.first_status_timeout,
                         status_timeout=args.status_timeout, hold_off=args.hold_off)
    status = result.metrics["status"]
    if status != RunStatus.OK:
        print(f"afofc control: {result.metrics['message']}", file=sys.stderr)
    folder = save_run_with_pages(result, args.out, replay=result.arrays["t"].size > 1)
    _lcm_summary(result, folder, "control")
    return {RunStatus.OK: 0, RunStatus.STOPPED: 1, RunStatus.INTERRUPTED: 130}[status]


def _add_lcm_commands(sub, set_help: str) -> None:
    """`afofc arm` and `afofc control`: the two processes of an arm driven over LCM (docs: On an arm)."""
    from afofc_drake.simulation.lcm_common import DEFAULT_URL

    lcm_help = (f"LCM URL (default {DEFAULT_URL}: ttl=0 keeps the traffic on this host; ttl>0 reaches the LAN, "
                "where anyone can command the arm)")
    p = sub.add_parser("arm", help="the simulated arm as hardware: publish its status every tick, apply the latest "
                                   "valid command's torque (with the driver's gravity compensation and watchdog)")
    p.add_argument("scenario", help="a preset name or a YAML file (its discrete form: sampling.plant=discrete)")
    p.add_argument("--lcm", default=DEFAULT_URL, help=lcm_help)
    p.add_argument("--out", required=True, help="result folder (written atomically, also after a fault)")
    p.add_argument("--pace", choices=("lockstep", "realtime"), default="lockstep",
                   help="lockstep: a tick waits for its command (deterministic); realtime: the wall clock")
    p.add_argument("--start-timeout", type=_positive_float, default=30.0,
                   help="wall time [s] to wait for the first command (default 30)")
    p.add_argument("--meshcat", action="store_true", help="show the arm live in Meshcat (localhost), beside a ghost "
                                                           "at q_desired, 25 frames a second of the arm's time")
    p.add_argument("--set", action="append", metavar="FIELD=VALUE", help=set_help)
    p.set_defaults(func=_cmd_arm)

    p = sub.add_parser("control", help="the controller as its own process: read the arm's status, publish the "
                                       "command at every status")
    p.add_argument("scenario", help="a preset name or a YAML file (the same as the arm's)")
    p.add_argument("--lcm", default=DEFAULT_URL, help=lcm_help)
    p.add_argument("--out", required=True, help="result folder (written atomically)")
    p.add_argument("--first-status-timeout", type=_positive_float, default=10.0,
                   help="wall time [s] to wait for the first status (default 10)")
    p.add_argument("--status-timeout", type=_positive_float, default=0.5,
                   help="stop when the status stops for this long [s] (default 0.5)")
    p.add_argument("--hold-off", type=float, default=0.0,
                   help="answer no status for this long [s] after the first (a real iiwa driver aborts on a command "
                        "within 0.25 s of its first status: give 0.3 there; default 0)")
    p.add_argument("--set", action="append", metavar="FIELD=VALUE", help=set_help)
    p.set_defaults(func=_cmd_control)


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def _positive_float(text: str) -> float:
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {value}")
    return value


def _add_engine_options(p) -> None:
    p.add_argument("--workers", type=_positive_int, help="local worker processes (default: the machine's cores)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="an existing dask scheduler, e.g. tcp://host:8786")


def build_parser() -> argparse.ArgumentParser:
    from afofc_drake.models.robots import KNOWN_ROBOTS

    parser = argparse.ArgumentParser(prog="afofc", description=__doc__, epilog=EXIT_CODES,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("reproduce", help="the paper's Section V: four presets and the recovery, with index.html "
                                         "(the main job)")
    p.add_argument("--out", required=True, help="folder for index.html, runs/ and recovery/ (written atomically)")
    _add_engine_options(p)
    p.set_defaults(func=_cmd_reproduce)

    p = sub.add_parser("check-model", help="cross-check M, C(q,v)v and G: closed form, Pinocchio, Drake")
    p.add_argument("name", help=f"one of: {', '.join(KNOWN_ROBOTS)}; or a URDF file (see `afofc list`)")
    p.add_argument("--samples", type=_positive_int, default=200, help="random states (default 200)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", help="also write the report as JSON to this file")
    p.set_defaults(func=_cmd_check_model)

    check_help = "load and check everything, print what would run, and run nothing (--out is not touched)"
    set_help = "override one scenario value, e.g. --set observer.eps=0.005 (repeatable; YAML syntax)"
    p = sub.add_parser("run", help="simulate a scenario, print its metrics, save log, metrics, config and figure")
    p.add_argument("scenario", help="a preset name (see `afofc list`) or a YAML file")
    p.add_argument("--out", required=True, help="result folder (written atomically)")
    p.add_argument("--set", action="append", metavar="FIELD=VALUE", help=set_help)
    p.add_argument("--timeout", type=_positive_float, help="wall-clock budget [s]; the run stops as 'timeout' past it")
    p.add_argument("--check", action="store_true", help=check_help)
    p.set_defaults(func=_cmd_run)

    p = sub.add_parser("list", help="list the scenario presets and robots")
    p.set_defaults(func=_cmd_list)

    p = sub.add_parser("animate", help="replay a result folder's logged q in Meshcat, beside a ghost at q_desired, "
                                       "as one self-contained HTML page")
    p.add_argument("folder", help="a result folder (afofc run --out)")
    p.add_argument("--out", help="HTML path (default: FOLDER/replay.html)")
    p.set_defaults(func=_cmd_animate)

    p = sub.add_parser("plot", help="redraw the tracking figure of a saved result folder")
    p.add_argument("folder")
    p.add_argument("--out", "--output", dest="out", help="PNG path (default: FOLDER/tracking.png; --output is "
                                                          "the old spelling)")
    p.set_defaults(func=_cmd_plot)

    p = sub.add_parser("sweep", help="many runs on dask.distributed: a grid and a seeded Monte Carlo draw, "
                                     "resumable, failures recorded as rows")
    p.add_argument("spec", help="sweep spec YAML (base, set, grid, random)")
    p.add_argument("--out", required=True, help="sweep folder: sweep.csv grows a row per finished run")
    _add_engine_options(p)
    p.add_argument("--run-timeout", type=_positive_float, help="wall-clock budget of one run [s] (status timeout)")
    p.add_argument("--keep-logs", action="store_true", help="also save each run's folder under FOLDER/runs/")
    p.add_argument("--check", action="store_true", help=check_help)
    p.set_defaults(func=_cmd_sweep)

    p = sub.add_parser("tune", help="tune a scenario's gains with Optuna on the Dask engine, resumable; writes "
                                    "trials.csv, best.yaml and report.html")
    p.add_argument("spec", help="tune spec YAML (base, set, space, trials, seed, sampler, conditions, aggregate, "
                                "pruner)")
    p.add_argument("--out", required=True, help="tune folder: the study, trials.csv, best.yaml, report.html")
    p.add_argument("--trials", type=_positive_int, help="finished trials to reach (default: the spec's)")
    _add_engine_options(p)
    p.add_argument("--run-timeout", type=_positive_float, help="wall-clock budget of one trial [s] (default: "
                                                               "derived from the base run's wall time)")
    p.add_argument("--check", action="store_true", help=check_help)
    p.set_defaults(func=_cmd_tune)

    p = sub.add_parser("compare", help="the fuzzy controller against computed torque, PD and Slotine-Li under a "
                                       "spec's conditions: disturbance, mass mismatch, encoder effects, a torque "
                                       "limit, friction, payload, delay")
    p.add_argument("--out", required=True, help="folder for compare.csv, compare.md and the figures")
    p.add_argument("--base", help="base scenario (default: the spec's base; tuned-output-feedback without --spec)")
    p.add_argument("--spec", help="controllers x conditions YAML (default: the two-link spec for the paper's arms, "
                                  "the any-arm spec otherwise; both in afofc_drake/studies/specs/)")
    p.add_argument("--run-timeout", type=_positive_float, help="wall-clock budget of one run [s] (status timeout; "
                                                               "default: from each controller's nominal run)")
    p.add_argument("--set", action="append", metavar="FIELD=VALUE", help=set_help)
    p.add_argument("--check", action="store_true", help=check_help)
    _add_engine_options(p)
    p.set_defaults(func=_cmd_compare)

    p = sub.add_parser("recovery", help="Theorem 2: max |q_OF - q_SF| for several observer eps")
    p.add_argument("--scenario", default="paper-output-feedback")
    p.add_argument("--eps", help="comma-separated eps values [s] (default: 0.04,0.02,0.01,0.005,0.0025)")
    p.add_argument("--out", required=True)
    _add_engine_options(p)
    p.add_argument("--run-timeout", type=_positive_float, help="wall-clock budget of one run [s] (status timeout)")
    p.add_argument("--set", action="append", metavar="FIELD=VALUE", help=set_help)
    p.set_defaults(func=_cmd_recovery)

    _add_lcm_commands(sub, set_help)
    return parser


RESUMABLE = ("sweep", "tune", "compare")  # the studies whose rows are kept as they finish


EXIT_CODES = """exit codes:
  0    done (a sweep's, tune's or compare's failed runs are rows of its table, not an error)
  1    afofc run: the run did not finish (failed or timeout; its partial log is written); check-model: FAIL;
       afofc control: the arm's status stopped coming
  2    bad input: one line naming the field, the file or the key (nothing ran); or a command line argparse refused
  3    a study that needs every run (recovery, reproduce) had one that did not finish: one line naming each;
       afofc arm: its watchdog faulted (a command too old), it braked and wrote its folder
  4    afofc arm: no controller answered its first statuses
  130  interrupted (Ctrl-C); 143 terminated (SIGTERM): what is kept is said, a resumable study resumes
"""


class Terminated(KeyboardInterrupt):
    """SIGTERM (a kill, a batch system ending a job), raised where Python is, so that it unwinds as Ctrl-C does:
    the cluster is closed, and the user told what is kept."""


def _raise_terminated(signum, frame):
    raise Terminated


def main(argv: list[str] | None = None) -> int:
    import signal
    import threading

    from afofc_drake.studies.engine import RunsNotFinished
    from afofc_drake.validation import InputError

    args = build_parser().parse_args(argv)
    in_main_thread = threading.current_thread() is threading.main_thread()  # only it may set a handler
    previous = signal.signal(signal.SIGTERM, _raise_terminated) if in_main_thread else None
    try:
        return args.func(args)
    except InputError as err:
        # Bad input is a one-line message; anything else is a bug, and keeps its traceback.
        print(f"afofc: error: {err}", file=sys.stderr)
        return 2
    except RunsNotFinished as err:
        print(f"afofc: error: {err}", file=sys.stderr)
        return 3
    except KeyboardInterrupt as stop:
        out = getattr(args, "out", None)
        kept = (f"every finished row is kept in {out}/: the same command resumes" if args.command in RESUMABLE
                else f"nothing was written{f' to {out}/' if out else ''}")
        terminated = isinstance(stop, Terminated)
        print(f"\nafofc: {'terminated (SIGTERM)' if terminated else 'interrupted'}; {kept}", file=sys.stderr)
        return 128 + (signal.SIGTERM if terminated else signal.SIGINT)
    finally:
        if in_main_thread:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
