"""``python -m plantrain`` is the ``plantrain`` command."""

import sys

from .output.cli import main

sys.exit(main())
