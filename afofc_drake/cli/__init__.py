"""afofc's command line (the ``afofc`` entry point, ``python -m afofc_drake.cli``): ``main`` builds the parser
from one module a command family and maps each error to its exit code."""

from afofc_drake.cli.main import EXIT_CODES, build_parser, main

__all__ = ["EXIT_CODES", "build_parser", "main"]
