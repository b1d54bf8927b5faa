"""The commands of one run: run, check-model, list, plot and animate."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from afofc_drake.cli.options import (
    CHECK_HELP,
    SET_HELP,
    metrics_table,
    positive_float,
    positive_int,
    print_progress,
    would_run,
)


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


def _cmd_run(args) -> int:
    from afofc_drake.pages import save_run_with_pages
    from afofc_drake.results import require_writable
    from afofc_drake.scenario import likely_causes, load_scenario
    from afofc_drake.simulation import simulate
    from afofc_drake.simulation.status import RunStatus

    scenario = load_scenario(args.scenario, args.set or [])  # every field checked before running
    if args.check:
        what = f"{scenario.feedback} feedback, {scenario.duration:g} s, {scenario.num_joints} joints"
        return would_run("1 run", [f"{args.scenario} ({what}) into {args.out}/"])
    require_writable(args.out)
    print(f"running {args.scenario} ({scenario.feedback} feedback, {scenario.duration:g} s) ...", flush=True)
    result = simulate(scenario, wall_budget=args.timeout, progress=print_progress, progress_every=3.0)
    folder = save_run_with_pages(result, args.out)  # the data (results), then its pages
    if not result.ok:
        print(f"afofc: run {result.status}: {result.message}; likely cause: {likely_causes(scenario)}; "
              f"{'log' if result.status == RunStatus.LOST else 'partial log'} in {folder}/", file=sys.stderr)
        return 1
    print(metrics_table(result))
    print(f"wrote {folder}/ (report.html, replay.html, log.npz, metrics.json, scenario.yaml, tracking.png, errors.png, "
          "torque.png)")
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


def _cmd_animate(args) -> int:
    from afofc_drake.pages.replay import write_replay
    from afofc_drake.results import load_result
    from afofc_drake.results.files import ARM_FILE, REPLAY_FILE

    out = write_replay(load_result(args.folder), args.out or f"{args.folder}/{REPLAY_FILE}",
                       saved_urdf=Path(args.folder) / ARM_FILE)
    print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB, self-contained: open it from the file)")
    return 0


def add_parsers(sub) -> None:
    """check-model, run, list, animate and plot."""
    from afofc_drake.models.robots import KNOWN_ROBOTS

    p = sub.add_parser("check-model", help="cross-check M, C(q,v)v and G: closed form, Pinocchio, Drake")
    p.add_argument("name", help=f"one of: {', '.join(KNOWN_ROBOTS)}; or a URDF file (see `afofc list`)")
    p.add_argument("--samples", type=positive_int, default=200, help="random states (default 200)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", help="also write the report as JSON to this file")
    p.set_defaults(func=_cmd_check_model)

    p = sub.add_parser("run", help="simulate a scenario, print its metrics, save log, metrics, config and figure")
    p.add_argument("scenario", help="a preset name (see `afofc list`) or a YAML file")
    p.add_argument("--out", required=True, help="result folder (written atomically)")
    p.add_argument("--set", action="append", metavar="FIELD=VALUE", help=SET_HELP)
    p.add_argument("--timeout", type=positive_float, help="wall-clock budget [s]; the run stops as 'timeout' past it")
    p.add_argument("--check", action="store_true", help=CHECK_HELP)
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
