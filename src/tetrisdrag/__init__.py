"""tetrisdrag: the Tetris model for granular drag (Kott & Boettcher), exactly and fast.

The model is defined in MODEL.md (protocol v1); every run is fixed bit for
bit by its parameters and seed.

>>> from tetrisdrag import Params, Simulation
>>> sim = Simulation(Params(W=64, H0=40, D=4, seed=1))
>>> records = sim.run()
>>> int(records.F[0]) > 0
True
"""

from .model import PROTOCOL, InvalidParameters, LatticeOverflow, Params, WrapWarning
from .simulation import Simulation, State, StepRecord

__all__ = ["PROTOCOL", "InvalidParameters", "LatticeOverflow", "Params", "Simulation", "State",
           "StepRecord", "WrapWarning"]
