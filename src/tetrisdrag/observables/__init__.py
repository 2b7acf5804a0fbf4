"""Optional per-step extras, recorded by observers attached to a Simulation.

Each observer (an :class:`~tetrisdrag.observables.base.Observer`) has
``start(sim)``, ``update(sim, record)`` (called by
:meth:`~tetrisdrag.simulation.Simulation.attach` and after every step),
``to_dataset()`` for :func:`tetrisdrag.io.write_results` (``extras=``), and
``state_dict()`` / ``load_state_dict(d)`` for checkpoints.  Attach them before
the first step so that they cover every step of the run.  Those a run can be
asked for by key (``interface``, ``tracers``, ...) are listed by
:func:`~tetrisdrag.observables.base.options`, in the order the imports below
register them.

Examples
--------
>>> from tetrisdrag.model import Params
>>> from tetrisdrag.simulation import Simulation
>>> sim = Simulation(Params(W=32, H0=20, D=2, seed=1), engine="reference")
>>> prof = sim.attach(InterfaceProfile())
>>> tr = sim.attach(Tracers(Tracers.on_grid(sim, 4, 3)))
>>> _ = sim.run()
>>> prof.to_dataset().interface_y.shape[0] == sim.k
True
"""

# The order of these imports is the order runs attach the observers (and of the flags).
from .base import Observer, Option, attach_recorders, options, recording, registry  # noqa: I001
from .interface import InterfaceProfile
from .tracers import Tracers
from .snapshots import Snapshots
from .surface import SurfaceProfile
from .wake import WakeVoid
from .column import ColumnProfile

__all__ = ["ColumnProfile", "InterfaceProfile", "Observer", "Option", "Snapshots", "SurfaceProfile", "Tracers",
           "WakeVoid", "attach_recorders", "options", "recording", "registry"]
