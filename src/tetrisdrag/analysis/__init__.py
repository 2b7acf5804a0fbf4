"""Analysis of drag runs: pure NumPy/SciPy, no simulation.

Compute objects are built with their parameters, ``.compute(runs)``
returns the object, and results are read as attributes (in the style of
``freud``). ``runs`` is a run or a list of runs, each an
:class:`xarray.Dataset` from the simulator or a :class:`Run` built from
arrays.

Compute modules: :mod:`.runs` (input, depth window), :mod:`.force`
(``<F>(z)``), :mod:`.collapse`, :mod:`.exponents`, :mod:`.interface`,
:mod:`.fluctuations`, :mod:`.stickslip`, :mod:`.tracers`. On top of them,
the ensemble analysis: :mod:`.selection` (which runs), :mod:`.windows`
(which depths), :mod:`.config` (every setting), :mod:`.sections` (one
function per section of the results), :mod:`.report` (``analyze``),
:mod:`.claims` (the verdicts) and :mod:`.text`.
"""

from .collapse import Collapse, EffectiveSizeCollapse, ExponentFit, collapse_quality
from .exponents import (LocalExponent, PowerLawFit, TwoTermResult, WindowedPowerLaw,
                        fit_two_term, windowed_power_law)
from .fluctuations import ResidualAutocorrelation, relative_changes
from .force import BinnedRuns, ForceCurve, MeanForce
from .interface import (Consistency, InterfaceProfile, PoweroidFit,
                        lambda_alpha_consistency)
from .runs import FLOOR_D, Z_MIN_D, Run, as_runs, by_size, select
from .stickslip import SlipEvents
from .tracers import DisplacementField, Tracks, tracks

__all__ = [
    "BinnedRuns", "Collapse", "Consistency", "DisplacementField", "EffectiveSizeCollapse",
    "ExponentFit", "FLOOR_D", "ForceCurve", "InterfaceProfile", "LocalExponent", "MeanForce",
    "PowerLawFit", "PoweroidFit", "ResidualAutocorrelation", "Run", "SlipEvents", "Tracks",
    "TwoTermResult", "WindowedPowerLaw", "Z_MIN_D", "as_runs", "by_size", "collapse_quality",
    "fit_two_term", "lambda_alpha_consistency", "relative_changes", "select", "tracks",
    "windowed_power_law",
]
