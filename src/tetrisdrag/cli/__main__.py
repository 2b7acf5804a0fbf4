"""``python -m tetrisdrag.cli``: the ``tetrisdrag`` command."""

import sys

from . import main

sys.exit(main())
