"""``python -m tetrisdrag.cli``: the ``tetrisdrag`` command."""

import sys

from . import console

sys.exit(console())
