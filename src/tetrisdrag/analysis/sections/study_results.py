"""The typed results of the studies of :mod:`.studies`, one per study.

Intervals are ``[low, high]`` at the analysis config's level; a field
named ``x_ci`` is the interval of ``x``.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..section import Section


@dataclass(frozen=True, kw_only=True)
class StepChangesSection(Section):
    """``dF/F`` between consecutive steps: its autocorrelation, the force's decomposition.

    Attributes
    ----------
    lags : list of int
    reference : list of float
        The autocorrelation of white step noise on the smooth trend.
    acf, ci, band : list
        The pooled autocorrelation, its intervals and the white-noise band.
    n_pairs, n_runs : list of int, int
    pool : str
        Which runs are pooled (``"every run"`` or ``"runs without extras"``).
    detrended : dict
        The same (``acf, ci, band, n_pairs, n_runs``) less the mean's own change.
    per_size : dict
        ``{str(D): {acf, ci, band, n_pairs, n_runs}}``.
    decomposition : dict
        ``{str(D): {residual_acf, slow_fraction, xi_steps, xi_z_D, noise_acf,
        noise_band, noise_white, noise_excess_max, n_runs}}``.
    correlation : dict
        The portmanteau test of ``dF/F`` at lags >= 2.
    memory : dict
        The residuals' integrated time, beside that of longer runs.
    """

    lags: list
    reference: list
    acf: list
    ci: list
    band: list
    n_pairs: list
    n_runs: int
    pool: str
    detrended: dict
    per_size: dict
    decomposition: dict
    correlation: dict
    memory: dict


@dataclass(frozen=True, kw_only=True)
class SimilarSection(Section):
    """``F/D^2`` at fixed ``z/D`` across the sizes of the design ``H0 = c D``.

    Attributes
    ----------
    sizes : list of int
    z_D : list of float
        The depths compared (inside every size's window).
    d0 : float or None
        The effective size's offset (None in D itself).
    value : list
        ``F/D^2`` per size and depth, with ``value_ci``.
    value_ci : list
    spread, deviation, step : list
        The relative spread across sizes, the largest deviation from the
        mean, and the exponent ``a`` of ``F ~ D^a`` between consecutive
        sizes, per depth, each with its ``_ci``.
    spread_ci, deviation_ci, step_ci : list
    fss : dict
        The finite-size scaling of the values.
    effective : dict or None
        The same in ``D + d0`` (None where ``d0`` does not fit).
    H0_over_D : float
        The design's ``c``.
    z0_D : dict
        Each size's start depth over ``D``.
    n_runs : dict
        ``{str(D): runs}``.
    """

    sizes: list
    z_D: list
    d0: float | None
    value: list
    value_ci: list
    spread: list
    spread_ci: list
    deviation: list
    deviation_ci: list
    step: list
    step_ci: list
    fss: dict
    effective: dict | None
    H0_over_D: float
    z0_D: dict
    n_runs: dict


@dataclass(frozen=True, kw_only=True)
class HistoryStudySection(Section):
    """``<F>`` at fixed depth from several start depths.

    Attributes
    ----------
    at_D : list of float
        The depths ``z/D`` compared.
    variables : dict
        ``{depth variable: {str(D): {H0, z0_D, ...}} or None}`` for ``z``, the
        distance travelled and the immersion depth.
    scaling : dict
        ``{str(z0/D): {sizes, z_D, value, spread, spread_ci}}``: ``F/D^2`` at
        each start depth shared by two sizes or more.
    """

    at_D: list
    variables: dict
    scaling: dict


@dataclass(frozen=True, kw_only=True)
class SpeedSection(Section):
    """The force's response to a cap on the relaxation (a finite drive speed).

    Attributes
    ----------
    caps : list of int
        The caps run (``-1``: uncapped), slowest drive last.
    speed : list of float
        ``1/cap`` (0 uncapped).
    at_D : list of float
        The depths ``z/D`` compared.
    H0, W : int
    n_runs : int
    sizes : dict
        ``{str(D): {force, exponent, wake_void, heave, ... per cap, paired}}``:
        per cap, and paired by seed against the uncapped runs.
    """

    caps: list
    speed: list
    at_D: list
    H0: int
    W: int
    n_runs: int
    sizes: dict


@dataclass(frozen=True, kw_only=True)
class AngleSection(Section):
    """Drives at several angles: force, exponent, work against gravity, breakout.

    Attributes
    ----------
    D : int
    drives : list
        The drives ``(dx, dy)``; ``angle`` each one's angle (degrees).
    angle : list of float
    force, exponent, per_row, breakout, work : list
        Per drive, each with its ``_ci``: the force at ``at_D``, the exponent,
        the force per row of vertical progress, the breakout depth and the
        work against gravity.
    force_ci, exponent_ci, per_row_ci, breakout_ci, work_ci : list
    relative_per_row : list
        The force per row risen over the vertical drive's.
    path_slope : list
        The object's path, rows across per row up.
    mirror : dict
        Each drive against its mirror image.
    sideways : list of bool
        Whether a drive pushes sideways (outside the model's applicability).
    fit_from : list
        Where each drive's exponent is fitted from.
    at_D : list of float
    H0, n_runs : int
    curves : dict
        ``{drive: {z, per_row}}``.
    cluster : dict or None
        The lifted cluster's shape per drive.
    width : dict or None
        The same drives at another width, where run.
    """

    D: int
    drives: list
    angle: list
    force: list
    force_ci: list
    exponent: list
    exponent_ci: list
    per_row: list
    per_row_ci: list
    relative_per_row: list
    path_slope: list
    mirror: dict
    breakout: list
    breakout_ci: list
    work: list
    work_ci: list
    sideways: list
    fit_from: list
    at_D: list
    H0: int
    n_runs: int
    curves: dict
    cluster: dict | None
    width: dict | None


@dataclass(frozen=True, kw_only=True)
class ShapeSection(Section):
    """Shapes at one width: exponent, distance to the experiment's, prefactor ratios.

    Attributes
    ----------
    target : float
        The experiment's exponent.
    at_D : list of float
    W : int
    groups : dict
        ``{"H0=.., D=..": {shapes, force, exponent, prefactor, distance, ratio,
        nearest, separated, ...}}``.
    nearest : str or None
        The shape nearest the experiment in every group, where one is
        separated from the others in each.
    n_runs : int
    """

    target: float
    at_D: list
    W: int
    groups: dict
    nearest: str | None
    n_runs: int
