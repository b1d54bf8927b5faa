"""afofc: the adaptive fuzzy output-feedback controller for robot arms as Drake block diagrams.

Start with `afofc reproduce --out results/reproduce`: the paper's Section V (the paper and tuned
presets, the Theorem 2 recovery) with plots, reports and Meshcat replays; open its index.html.
"""

# This package only parses arguments, dispatches and prints; the work is in the package's stages. One module a
# command family (runs, studies, lcm), each adding its parsers; this one builds the parser and maps errors to codes.

from __future__ import annotations

import argparse
import logging
import sys

from afofc_drake.cli.lcm import add_parsers as add_lcm_parsers
from afofc_drake.cli.runs import add_parsers as add_run_parsers
from afofc_drake.cli.studies import add_parsers as add_study_parsers
from afofc_drake.cli.studies import add_reproduce_parser


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="afofc", description=__doc__, epilog=EXIT_CODES,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    add_reproduce_parser(sub)  # the main job, listed first
    add_run_parsers(sub)
    add_study_parsers(sub)
    add_lcm_parsers(sub)
    return parser


RESUMABLE = ("sweep", "tune", "compare", "bench")  # the studies whose rows are kept as they finish


EXIT_CODES = """exit codes:
  0    done (a sweep's, tune's, compare's or bench's failed runs are rows of its table, not an error)
  1    afofc run: the run did not finish or lost the arm (failed, timeout or lost; its log is written);
       check-model: FAIL;
       afofc control: the arm's status stopped coming;
       afofc arm, afofc control: the arm was lost (past lost_error or lost_range_share; its folder is written)
  2    bad input: one line naming the field, the file or the key (nothing ran); or a command line argparse refused
  3    a study that needs every run (recovery, reproduce) had one that did not finish: one line naming each;
       afofc arm: its watchdog faulted (a command too old), it braked and wrote its folder
  4    afofc arm: no controller answered its first statuses; afofc control: no first status came from the arm
  5    afofc arm: its driver stopped after driver.lost_command_limit commands lost in a row (libfranka's rule)
  130  interrupted (Ctrl-C); 143 terminated (SIGTERM): what is kept is said, a resumable study resumes
"""


class Terminated(KeyboardInterrupt):
    """SIGTERM (a kill, a batch system ending a job), raised where Python is, so that it unwinds as Ctrl-C does:
    the cluster is closed, and the user told what is kept."""


def _raise_terminated(signum, frame):
    # The stop can land inside distributed's ``sync``, whose cancel callback then fails on the event loop's thread
    # (a NameError on a future it had not yet set: distributed's race) and tornado logs that with a traceback,
    # after the stop is decided: the process is ending, so those callback errors are not shown.
    logging.getLogger("tornado.application").setLevel(logging.CRITICAL)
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
