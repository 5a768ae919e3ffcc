"""``python -m rotalign.cli``: the ``rotalign`` command."""

import sys

from rotalign.cli import main

sys.exit(main())
