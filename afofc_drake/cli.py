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


def _cmd_run(args) -> int:
    from afofc_drake.pages import save_run_with_pages
    from afofc_drake.results import require_writable
    from afofc_drake.scenario import likely_causes, load_scenario
    from afofc_drake.simulation import simulate

    scenario = load_scenario(args.scenario, args.set or [])  # every field checked before running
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
    total = len(expand(spec))  # every case validated before a worker starts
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
    from afofc_drake.results import require_writable
    from afofc_drake.results.files import COMPARE_CHART, COMPARE_CSV, COMPARE_TABLE, COMPARE_TRACES
    from afofc_drake.scenario import load_scenario
    from afofc_drake.studies.compare import BASE, default_spec, load_compare_spec, run_compare
    from afofc_drake.studies.engine import Progress

    if args.spec is not None:  # the spec's own base, unless --base is given
        spec = load_compare_spec(args.spec)
        base = load_scenario(args.base or spec.base, args.set or [])
    else:
        base = load_scenario(args.base or BASE, args.set or [])
        spec = load_compare_spec(default_spec(base))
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

    parser = argparse.ArgumentParser(prog="afofc", description=__doc__,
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

    set_help = "override one scenario value, e.g. --set observer.eps=0.005 (repeatable; YAML syntax)"
    p = sub.add_parser("run", help="simulate a scenario, print its metrics, save log, metrics, config and figure")
    p.add_argument("scenario", help="a preset name (see `afofc list`) or a YAML file")
    p.add_argument("--out", required=True, help="result folder (written atomically)")
    p.add_argument("--set", action="append", metavar="FIELD=VALUE", help=set_help)
    p.add_argument("--timeout", type=_positive_float, help="wall-clock budget [s]; the run stops as 'timeout' past it")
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
    p.set_defaults(func=_cmd_tune)

    p = sub.add_parser("compare", help="the fuzzy controller against computed torque, PD and Slotine-Li under a "
                                       "spec's conditions: disturbance, mass mismatch, encoder effects, a torque "
                                       "limit, friction, payload, delay")
    p.add_argument("--out", required=True, help="folder for compare.csv, compare.md and the figures")
    p.add_argument("--base", help="base scenario (default: the spec's base; tuned-output-feedback without --spec)")
    p.add_argument("--spec", help="controllers x conditions YAML (default: the two-link spec for the paper's arms, "
                                  "the any-arm spec otherwise; both in afofc_drake/studies/specs/)")
    p.add_argument("--run-timeout", type=_positive_float, help="wall-clock budget of one run [s] (status timeout; "
                                                               "default: derived from the base run's wall time)")
    p.add_argument("--set", action="append", metavar="FIELD=VALUE", help=set_help)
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
    return parser


RESUMABLE = ("sweep", "tune", "compare")  # the studies whose rows are kept as they finish


def main(argv: list[str] | None = None) -> int:
    from afofc_drake.validation import InputError

    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except InputError as err:
        # Bad input is a one-line message; anything else is a bug, and keeps its traceback.
        print(f"afofc: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        out = getattr(args, "out", None)
        kept = (f"every finished row is kept in {out}/: the same command resumes" if args.command in RESUMABLE
                else f"nothing was written{f' to {out}/' if out else ''}")
        print(f"\nafofc: interrupted; {kept}", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
