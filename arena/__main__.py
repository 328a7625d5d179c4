"""``python -m arena``: the command line, as the ``arena`` script."""

import sys

from arena.cli import main

sys.exit(main())
