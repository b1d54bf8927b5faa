"""``python -m afofc_drake.cli``: as the ``afofc`` entry point."""

import sys

from afofc_drake.cli.main import main

sys.exit(main())
