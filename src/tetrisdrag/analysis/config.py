"""Every setting and threshold of :func:`~tetrisdrag.analysis.report.analyze`, in one place.

The claims' own thresholds (the bands a verdict tests) live with each claim
in :mod:`tetrisdrag.analysis.claims`; where a claim's rule depends on how the
analysis was run (the slip quantile, the lags), the rule is rendered from
the :class:`AnalysisConfig` recorded in the results.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .runs import FLOOR_D, Z_MIN_D

#: Pooled chi^2 per point below which F/D^2 vs z/D counts as collapsed.
COLLAPSE_CHI2 = 2.0
#: The experiment's withdrawal exponent as the paper quotes it (Hill, Yeung & Koehler).
EXPERIMENT_LAMBDA = 1.6


@dataclass(frozen=True)
class AnalysisConfig:
    """The settings of one analysis.

    Attributes
    ----------
    n_boot : int
        Bootstrap resamples of runs for the intervals (power laws, bands,
        interface exponents, d0, the tracer measure).
    n_boot_exponents : int
        Resamples for the collapse exponents ``(a, b)`` (a Nelder-Mead fit
        each: the slow part).
    seed : int
        Seed of every bootstrap.
    level : float
        Confidence level of every interval (and of the white-noise bands).
    band_level : float
        Level of the bands drawn around ``lambda_eff``.
    interval : {"percentile", "BCa"}
        How :func:`~.stats.bootstrap` forms the intervals of the group studies.
    bin_width : float
        Depth bin width of ``<F>(z)`` (2 = one step).
    lambda_bin_width : float
        Bin width for ``lambda_eff`` (finite differences want less noise).
    z_min_D, floor_D : float
        Surface layer and floor cut, in units of D.
    max_lag : int
        Lags of the residual autocorrelation.
    slip_quantile : float
        Quantile of relative force changes a slip must exceed.
    slip_window : int
        Steps of the local mean a slip is measured against.
    n_surrogates : int
        Surrogates of the run-level tests by circular shifts (stick-slip).
    history_bin_width : float
        Least bin width of the curves compared across fill heights.
    heave_bin_width : float
        Least bin width of the heave curves.
    history_threshold : float
        ``|t|`` beyond which two curves differ in a bin.
    history_run_length : int
        Consecutive differing bins that part two curves.
    history_min_bins : int
        Fewest consecutive agreeing bins that make an agreement stretch.
    history_points : tuple of float
        Depths ``z`` at which the history comparison is tabulated.
    window_edges_D : tuple of float
        Edges (z/D) of the windowed power-law fits.
    window_min_fraction : float
        Least fraction (in log z) of a nominal window that must survive the
        clipping to the trusted window for the windowed fit to be made.
    interface_depths_D : tuple of float
        Depths (z/D) of the interface profiles.
    interface_tolerance : float
        Depth tolerance (rows) of the steps averaged into an interface profile.
    interface_lambda_factor : float
        lambda is fitted for ``1 + 1/alpha`` within this factor of the profile's depth.
    interface_min_fraction : float
        A column is fitted if it is lifted in at least this fraction of the
        steps averaged into the profile.
    interface_alt_r_min : float
        The first fitted column of the sensitivity fit is ``r = D + interface_alt_r_min``
        (the object's corner bends the profile near ``r = D``).
    interface_r_mins : tuple of float
        The first fitted columns ``r = D + x`` of the tied poweroid's sensitivity to
        its lower cut, one fit per ``x`` (the first is the fit reported).
    min_interface_columns : int
        Fewest columns a poweroid fit needs to count in a verdict.
    table_depths_D : tuple of float
        Depths (z/D) at which lambda_eff, F/D^2 and the heave are tabulated.
    immersion_tolerance : float
        Depth tolerance (rows) of the steps averaged into the immersion offset at a depth.
    tracer_bins_D : tuple of float
        Edges (``|x0| / D``) of the tracer displacement profile.
    tracer_y0_min_D : float
        Tracers counted start at least this many D above the floor (the object
        passes under them).
    collapse_chi2 : float
        Collapse quality that sets the size it holds from.
    dff_max_lag : int
        Lags ``1..L`` of the autocorrelation of ``dF/F``.
    slow_lags, noise_lags, noise_smooth : int
        The force decomposition's lags (slow part, noise) and the width
        (steps, odd) of the running mean that estimates the slow part.
    similar_z_D : tuple of float
        Depths (z/D) of the similar design's collapse (those beyond a size's
        window are dropped).
    study_at_D : tuple of float
        Depths (z/D) of the history, speed, angle and shape comparisons.
    start_fractions : tuple of float
        Depths ``z / z0`` (as a fraction of the start depth) at which
        ``lambda_eff`` is measured across the starts of the history family.
    experiment_lambda : float
        The experiment's withdrawal exponent the shapes are compared with.
    scale_bin_D : float
        Bin width (in z/D) of the scale study's F/D^2 curves.
    scale_z_D : tuple of float
        Depths (z/D) at which the scale study tabulates F ~ D^a.
    scale_depths : tuple of float
        Depths (rows) at which the scale study compares starts and reads the column.
    scale_u : tuple of float
        Depths relative to the start, z/z0, of the scale study's exponents.
    scale_tolerance : float
        Relative half-width of the depth band averaged at one depth (``|z/z_k - 1| <= tol``).
    scale_agree_rel : float
        Relative difference of consecutive sizes' or starts' forces below which they agree
        even where the intervals are too narrow to hold zero.
    """

    n_boot: int = 200
    n_boot_exponents: int = 50
    seed: int = 0
    level: float = 0.95
    band_level: float = 0.68
    interval: str = "percentile"
    bin_width: float = 2.0
    lambda_bin_width: float = 8.0
    z_min_D: float = Z_MIN_D
    floor_D: float = FLOOR_D
    max_lag: int = 20
    slip_quantile: float = 0.9
    slip_window: int = 9
    n_surrogates: int = 999
    history_bin_width: float = 4.0
    heave_bin_width: float = 4.0
    history_threshold: float = 2.0
    history_run_length: int = 2
    history_min_bins: int = 3
    history_points: tuple = (20.0, 100.0, 200.0, 300.0)
    window_edges_D: tuple = (2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 400.0, 800.0)
    window_min_fraction: float = 0.6
    interface_depths_D: tuple = (10.0, 20.0, 50.0, 100.0, 200.0, 400.0)
    interface_tolerance: float = 3.0
    interface_lambda_factor: float = 1.5
    interface_min_fraction: float = 0.9
    interface_alt_r_min: float = 4.0
    interface_r_mins: tuple = (1.0, 3.0, 5.0, 9.0)
    min_interface_columns: int = 8
    table_depths_D: tuple = (5.0, 10.0, 20.0, 50.0, 100.0)
    immersion_tolerance: float = 2.0
    tracer_bins_D: tuple = (0.0, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 24.0, 32.0, 64.0)
    tracer_y0_min_D: float = 2.0
    collapse_chi2: float = COLLAPSE_CHI2
    dff_max_lag: int = 10
    slow_lags: int = 60
    noise_lags: int = 10
    noise_smooth: int = 9
    similar_z_D: tuple = (5.0, 10.0, 20.0, 40.0)
    study_at_D: tuple = (10.0, 20.0, 40.0)
    start_fractions: tuple = (0.25, 0.5)
    experiment_lambda: float = EXPERIMENT_LAMBDA
    scale_bin_D: float = 1.0
    scale_z_D: tuple = (4.0, 8.0, 16.0, 32.0)
    scale_depths: tuple = (50.0, 100.0, 200.0, 400.0, 800.0, 1600.0, 3200.0)
    scale_u: tuple = (0.1, 0.2, 0.3, 0.5, 0.7)
    scale_tolerance: float = 0.05
    scale_agree_rel: float = 0.02

    @classmethod
    def from_dict(cls, d: dict | None) -> "AnalysisConfig":
        """The config recorded in a results dict (defaults for what it lacks)."""
        names = {f.name: f for f in dataclasses.fields(cls)}
        kept = {k: tuple(v) if isinstance(names[k].default, tuple) else v
                for k, v in (d or {}).items() if k in names}
        return cls(**kept)
