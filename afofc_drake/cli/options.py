"""What every command family shares: argument types, the engine's options, --check's answer, the metrics table and
the progress line."""

from __future__ import annotations

import argparse
import math
import sys

CHECK_HELP = "load and check everything, print what would run, and run nothing (--out is not touched)"
SET_HELP = "override one scenario value, e.g. --set observer.eps=0.005 (repeatable; YAML syntax)"



def positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value



def positive_float(text: str) -> float:
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {value}")
    return value



def add_engine_options(p) -> None:
    p.add_argument("--workers", type=positive_int, help="local worker processes (default: the machine's cores)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="an existing dask scheduler, e.g. tcp://host:8786")



def would_run(what: str, names: list[str]) -> int:
    """--check's answer: what the command would run, one name a line; nothing runs and --out is not touched."""
    print(f"--check: everything loads and checks; would run {what}:")
    for name in names:
        print(f"  {name}")
    print("(nothing ran)")
    return 0



def print_progress(report) -> None:
    end = "\r" if sys.stderr.isatty() and not report.collapsed else "\n"
    print(f"  {report.line()}", end=end, file=sys.stderr, flush=True)



def metrics_table(result) -> str:
    """A run's metrics (an ``Outcome``) as the terminal prints them."""
    m = result.metrics
    n = len(m.steady_rms_error)
    lines = [f"{'metric':<20}" + "".join(f"{'joint ' + str(j + 1):>12}" for j in range(n))]
    for key, unit in (("rms_error", "rad"), ("max_error", "rad"), ("steady_rms_error", "rad"),
                      ("steady_max_error", "rad"), ("peak_torque", "N m")):
        lines.append(f"{key + ' [' + unit + ']':<20}" + "".join(f"{v:12.4g}" for v in getattr(m, key)))
    if m.theta is not None:  # the fuzzy controller's parameters
        lines.append(f"theta range [N m]   {m.theta.theta_min:.4g} .. {m.theta.theta_max:.4g}"
                     f"   (torque bound S = {m.torque_bound:.4g} N m)")
    if m.joint_torque_bound is not None:  # the controller's own budget per joint, and the share of the window at it
        lines.append(f"{'budget [N m]':<20}" + "".join(f"{v:12.4g}" for v in m.joint_torque_bound))
        lines.append(f"{'at budget [%]':<20}" + "".join(f"{100 * v:12.0f}" if math.isfinite(v) else f"{'-':>12}"
                                                        for v in m.time_at_bound or []))
    if m.smoothness is not None:  # the smoothness of the torque the plant receives, over the steady window
        smooth = m.smoothness
        above = f"above {smooth.chatter_cutoff:g} Hz [%]"
        lines.append(f"{above:<20}" + "".join(f"{100 * v:12.1f}" for v in smooth.chatter_share))
        for key, label in (("max_torque_rate", "max rate [N m/s]"), ("torque_tv_per_s", "TV [N m/s]")):
            lines.append(f"{label:<20}" + "".join(f"{v:12.4g}" for v in getattr(smooth, key)))
        if smooth.run_chatter_share is not None:  # over the whole run, start included: what a driver sees
            lines.append(f"{'run: ' + above:<20}" + "".join(f"{100 * v:12.1f}" for v in smooth.run_chatter_share))
            rate = f"run: p{100 * smooth.rate_share:g} rate"
            lines.append(f"{rate:<20}" + "".join(f"{v:12.4g}" for v in smooth.run_torque_rate))
            lines.append(f"{'rate limit [N m/s]':<20}" + "".join(f"{v:12.4g}" for v in smooth.torque_rate_limit))
    if m.driver is not None:  # the ticks each of the driver's limiters acted (docs: On a Franka)
        d = m.driver
        lines.append(f"driver: of {d.ticks} ticks, rate limited {d.rate_limited_ticks} "
                     f"({d.rate_limited_ticks_after_1s} after 1 s), reused {d.reused_ticks} ({d.dropped_ticks} "
                     f"dropped), expired {d.expired_ticks}, braked {d.braked_ticks}")
    lines.append(f"wall time {result.wall_time_s:.2f} s, real-time factor {m.real_time_factor:.1f}, "
                 f"{m.integrator['num_steps_taken']} steps")
    rough = m.smoothness.rough_joints(result.scenario.smoothness.warn_share) if m.smoothness and result.scenario else []
    status = f"{result.status}, not smooth over the run ({'; '.join(rough)})" if rough else f"{result.status}"
    lines.append(f"status: {status}" + (f", {len(m.warnings)} warning(s):" if m.warnings else ""))
    lines += [f"  warning: {w}" for w in m.warnings]
    return "\n".join(lines)
