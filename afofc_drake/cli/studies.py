"""The studies' commands: reproduce, sweep, tune, compare, bench and recovery, each on the study engine."""

from __future__ import annotations

import time
from pathlib import Path

from afofc_drake.cli.options import CHECK_HELP, SET_HELP, add_engine_options, positive_float, positive_int, would_run


def _cmd_recovery(args) -> int:
    from afofc_drake.results import require_writable
    from afofc_drake.scenario import load_scenario
    from afofc_drake.studies.progress import Progress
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
    print(f"wrote {args.out}/ (recovery.csv, recovery.png, report.html)")
    return 0


def _cmd_sweep(args) -> int:
    from afofc_drake.results import require_writable
    from afofc_drake.results.files import RUNS_DIR, SWEEP_CSV, SWEEP_FIGURE, SWEEP_SPEC
    from afofc_drake.studies.progress import Progress
    from afofc_drake.studies.sweep import expand, load_sweep_spec, run_sweep

    spec = load_sweep_spec(args.spec)
    cases = expand(spec)  # every case validated before a worker starts
    total = len(cases)
    if args.check:
        return would_run(f"{total} runs into {args.out}/", [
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
    from afofc_drake.studies.progress import Progress
    from afofc_drake.studies.tune import load_tune_spec, run_tune

    spec = load_tune_spec(args.spec)  # every key checked before any trial starts
    if args.trials is not None:
        spec = dataclasses.replace(spec, trials=args.trials)
    if args.check:
        from afofc_drake.studies.tune import check_spec, condition_names

        check_spec(spec)  # the base, each condition and each end of each range, as run_tune checks them
        conditions = condition_names(spec)
        return would_run(f"up to {spec.trials} trials x {len(conditions)} conditions = "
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
    from afofc_drake.studies.progress import Progress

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
        return would_run(f"{len(cases)} runs into {args.out}/ ({len(not_applicable)} pairs cannot apply: rows n/a)",
                          [case.run for case in cases]
                          + [f"n/a: {r.controller} | {r.condition}: {r.outcome.message}" for r in not_applicable])
    require_writable(args.out)
    run_compare(base, spec, args.out, workers=args.workers, scheduler=args.scheduler, progress=Progress(),
                run_timeout=args.run_timeout)
    folder = Path(args.out)
    print((folder / COMPARE_TABLE).read_text(), end="")
    print(f"wrote {folder}/ ({COMPARE_CSV}, {COMPARE_TABLE}, {COMPARE_CHART}, {COMPARE_TRACES})")
    return 0


def _cmd_bench(args) -> int:
    import dataclasses

    from afofc_drake.results import require_writable
    from afofc_drake.results.files import BENCH_CSV, BENCH_FAILURES, BENCH_SUMMARY_CSV, BENCH_SUMMARY_MD, REPORT_FILE
    from afofc_drake.studies.bench import bench_cases, load_bench_spec, run_bench
    from afofc_drake.studies.bench.spec import validate_spec
    from afofc_drake.studies.progress import Progress

    spec = load_bench_spec(args.spec)  # every field checked before any case is drawn
    if args.set:  # the command line's last word on every run (kept in bench.yaml as `last`)
        spec = dataclasses.replace(spec, last=[*spec.last, *args.set])
        validate_spec(spec, "--set")
    cases = bench_cases(spec)  # every case drawn and checked before a worker starts
    applicable = [c for c in cases if c.scenario is not None]
    if args.check:
        return would_run(f"{len(applicable)} runs into {args.out}/ ({len(cases) - len(applicable)} cannot apply: "
                         "rows n/a)", [f"{c.run} ({c.draw.kind})" for c in applicable]
                         + [f"n/a: {c.run}: {c.message}" for c in cases if c.scenario is None])
    require_writable(args.out)
    where = args.scheduler or f"a local cluster of {args.workers or 'all cores as'} worker processes"
    print(f"bench of {len(cases)} runs on {where} into {args.out}/", flush=True)
    summary = run_bench(spec, args.out, workers=args.workers, scheduler=args.scheduler, progress=Progress(),
                        cases=cases)
    folder = Path(args.out)
    print((folder / BENCH_SUMMARY_MD).read_text(), end="")
    print(f"{summary.total} runs: {summary.skipped} already done, {summary.ran} this call, {summary.wall_s:.0f} s")
    print(f"wrote {folder}/ ({BENCH_CSV}, {BENCH_SUMMARY_CSV}, {BENCH_SUMMARY_MD}, {BENCH_FAILURES}, {REPORT_FILE})")
    return 0


def _cmd_reproduce(args) -> int:
    from afofc_drake.results import require_writable
    from afofc_drake.results.files import INDEX_FILE
    from afofc_drake.studies.reproduce import run_reproduce

    require_writable(args.out)
    start = time.perf_counter()
    from afofc_drake.studies.progress import Progress

    folder = run_reproduce(args.out, workers=args.workers, scheduler=args.scheduler, progress=Progress())
    print(f"wrote {folder}/{INDEX_FILE} (and runs/*/report.html, recovery/) in {time.perf_counter() - start:.0f} s")
    return 0


def add_reproduce_parser(sub) -> None:
    p = sub.add_parser("reproduce", help="the paper's Section V: four presets and the recovery, with index.html "
                                         "(the main job)")
    p.add_argument("--out", required=True, help="folder for index.html, runs/ and recovery/ (written atomically)")
    add_engine_options(p)
    p.set_defaults(func=_cmd_reproduce)


def add_parsers(sub) -> None:
    """sweep, tune, compare, bench and recovery."""
    p = sub.add_parser("sweep", help="many runs on dask.distributed: a grid and a seeded Monte Carlo draw, "
                                     "resumable, failures recorded as rows")
    p.add_argument("spec", help="sweep spec YAML (base, set, grid, random)")
    p.add_argument("--out", required=True, help="sweep folder: sweep.csv grows a row per finished run")
    add_engine_options(p)
    p.add_argument("--run-timeout", type=positive_float, help="wall-clock budget of one run [s] (status timeout)")
    p.add_argument("--keep-logs", action="store_true", help="also save each run's folder under FOLDER/runs/")
    p.add_argument("--check", action="store_true", help=CHECK_HELP)
    p.set_defaults(func=_cmd_sweep)

    p = sub.add_parser("tune", help="tune a scenario's gains with Optuna on the Dask engine, resumable; writes "
                                    "trials.csv, best.yaml and report.html")
    p.add_argument("spec", help="tune spec YAML (base, set, space, trials, seed, sampler, conditions, aggregate, "
                                "pruner)")
    p.add_argument("--out", required=True, help="tune folder: the study, trials.csv, best.yaml, report.html")
    p.add_argument("--trials", type=positive_int, help="finished trials to reach (default: the spec's)")
    add_engine_options(p)
    p.add_argument("--run-timeout", type=positive_float, help="wall-clock budget of one trial [s] (default: "
                                                               "derived from the base run's wall time)")
    p.add_argument("--check", action="store_true", help=CHECK_HELP)
    p.set_defaults(func=_cmd_tune)

    p = sub.add_parser("compare", help="the fuzzy controller against computed torque, PD and Slotine-Li under a "
                                       "spec's conditions: disturbance, mass mismatch, encoder effects, a torque "
                                       "limit, friction, payload, delay")
    p.add_argument("--out", required=True, help="folder for compare.csv, compare.md and the figures")
    p.add_argument("--base", help="base scenario (default: the spec's base; tuned-output-feedback without --spec)")
    p.add_argument("--spec", help="controllers x conditions YAML (default: the two-link spec for the paper's arms, "
                                  "the any-arm spec otherwise; both in afofc_drake/studies/specs/)")
    p.add_argument("--run-timeout", type=positive_float, help="wall-clock budget of one run [s] (status timeout; "
                                                               "default: from each controller's nominal run)")
    p.add_argument("--set", action="append", metavar="FIELD=VALUE", help=SET_HELP)
    p.add_argument("--check", action="store_true", help=CHECK_HELP)
    add_engine_options(p)
    p.set_defaults(func=_cmd_compare)

    p = sub.add_parser("bench", help="a generalisation benchmark: arms x controllers x sensor sets x model errors on "
                                     "seeded postures and smooth tasks, each run judged as a driver sees it; "
                                     "resumable, failures as rows with their replay command")
    p.add_argument("spec", help="bench spec YAML (arms, controllers, sensors, errors, cases; specs/bench/)")
    p.add_argument("--out", required=True, help="bench folder: bench.csv grows a row per finished run")
    p.add_argument("--set", action="append", metavar="FIELD=VALUE", help=SET_HELP + " (applied last on every run, "
                   "after the arm's, the sensors' and the errors')")
    add_engine_options(p)
    p.add_argument("--check", action="store_true", help=CHECK_HELP)
    p.set_defaults(func=_cmd_bench)

    p = sub.add_parser("recovery", help="Theorem 2: max |q_OF - q_SF| for several observer eps")
    p.add_argument("--scenario", default="paper-output-feedback")
    p.add_argument("--eps", help="comma-separated eps values [s] (default: 0.04,0.02,0.01,0.005,0.0025)")
    p.add_argument("--out", required=True)
    add_engine_options(p)
    p.add_argument("--run-timeout", type=positive_float, help="wall-clock budget of one run [s] (status timeout)")
    p.add_argument("--set", action="append", metavar="FIELD=VALUE", help=SET_HELP)
    p.set_defaults(func=_cmd_recovery)
