"""``python -m segreplay``: the ``segreplay`` command line."""

import sys

from .cli import main

sys.exit(main())
