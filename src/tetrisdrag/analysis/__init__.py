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

The names below are imported when first used (PEP 562), so that a command can
start reading results files (:func:`.selection.load_results`) before the
modules of the studies, SciPy and numba are imported.
"""

from .._lazy import lazy_exports

#: Each public name and the module that defines it.
_EXPORTS = {
    "Collapse": "collapse", "EffectiveSizeCollapse": "collapse", "ExponentFit": "collapse",
    "collapse_quality": "collapse", "LocalExponent": "exponents",
    "PowerLawFit": "exponents", "TwoTermResult": "exponents",
    "WindowedPowerLaw": "exponents", "fit_two_term": "exponents",
    "windowed_power_law": "exponents", "ResidualAutocorrelation": "fluctuations",
    "relative_changes": "fluctuations", "BinnedRuns": "force", "ForceCurve": "force",
    "MeanForce": "force", "Consistency": "interface", "InterfaceProfile": "interface",
    "PoweroidFit": "interface", "lambda_alpha_consistency": "interface", "FLOOR_D": "runs",
    "Z_MIN_D": "runs", "Run": "runs", "as_runs": "runs", "by_size": "runs",
    "select": "runs", "SlipEvents": "stickslip", "DisplacementField": "tracers",
    "Tracks": "tracers", "tracks": "tracers",
}

__all__ = [
    "BinnedRuns", "Collapse", "Consistency", "DisplacementField", "EffectiveSizeCollapse",
    "ExponentFit", "FLOOR_D", "ForceCurve", "InterfaceProfile", "LocalExponent", "MeanForce",
    "PowerLawFit", "PoweroidFit", "ResidualAutocorrelation", "Run", "SlipEvents", "Tracks",
    "TwoTermResult", "WindowedPowerLaw", "Z_MIN_D", "as_runs", "by_size", "collapse_quality",
    "fit_two_term", "lambda_alpha_consistency", "relative_changes", "select", "tracks",
    "windowed_power_law",
]


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
