"""``python -m orr.perception``: see ``orr.perception.cli``."""

import sys

from orr.perception.cli import main

sys.exit(main())
