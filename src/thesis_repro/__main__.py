"""``python -m thesis_repro``: the same command line as ``thesis-repro``."""

import sys

from thesis_repro.cli.main import main

sys.exit(main())
