"""The `afofc` command line: argument parsing and printing only."""

from __future__ import annotations

import argparse
import json
import sys


def _cmd_check_model(args) -> int:
    from afofc_drake.models.crosscheck import check_model
    from afofc_drake.models.robots import load_robot

    report = check_model(load_robot(args.name), samples=args.samples, seed=args.seed)
    print(report.table())
    print("PASS" if report.ok else "FAIL")
    if args.json:
        from afofc_drake.io import write_text_atomic

        write_text_atomic(args.json, json.dumps(report.to_dict(), indent=2))
    return 0 if report.ok else 1


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    from afofc_drake.models.robots import KNOWN_ROBOTS

    parser = argparse.ArgumentParser(prog="afofc", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("check-model", help="cross-check M, C(q,v)v and G: closed form, Pinocchio, Drake")
    p.add_argument("name", help=f"one of: {', '.join(KNOWN_ROBOTS)}")
    p.add_argument("--samples", type=_positive_int, default=200, help="random states (default 200)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", help="also write the report as JSON to this file")
    p.set_defaults(func=_cmd_check_model)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, FileNotFoundError, OSError) as err:
        # Bad input is a one-line message, not a traceback.
        print(f"afofc: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
