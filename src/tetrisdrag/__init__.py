"""tetrisdrag: the Tetris model for granular drag (Kott & Boettcher), exactly and fast.

The model is defined in MODEL.md (protocol v1); every run is fixed bit for
bit by its parameters and seed.

>>> from tetrisdrag import Params, Simulation
>>> sim = Simulation(Params(W=64, H0=40, D=4, seed=1))
>>> records = sim.run()
>>> int(records.F[0]) > 0
True

The names below are imported when first used (PEP 562), so that importing a
submodule, as the ``tetrisdrag`` command does first, imports no NumPy yet.
``__version__`` was fixed when the package was built; :func:`provenance` adds the
git commit and the dirty flag that every results file records.
"""

from ._lazy import lazy_exports
import logging

# The library logs to this logger and prints nothing itself; an application
# (the ``tetrisdrag`` command, a notebook's logging.basicConfig) shows it.
logging.getLogger(__name__).addHandler(logging.NullHandler())

try:
    from ._version import __version__
except ImportError:  # run from a source tree that was never built
    __version__ = "0.1.dev0"

#: Each public name and the module that defines it.
_EXPORTS = {
    "PROTOCOL": "model", "InvalidParameters": "model", "LatticeOverflow": "model",
    "Params": "model", "WrapWarning": "model",
    "Simulation": "simulation", "State": "state", "StepRecord": "state",
    "provenance": "_provenance",
}

__all__ = sorted([*_EXPORTS, "__version__"])


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
