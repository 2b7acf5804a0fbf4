"""The paper's Fig. 2: the lifted cluster, its relaxation and the next lift."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..model import Params
from .snapshot import COLORS, draw_bed
from .style import styled


def _common_crop(states, margin=6):
    """One crop for all panels: centred on the object, holding every lifted cluster."""
    st = states[0]
    W, D, xc = st.W, st.D, st.xc
    half = max(4 * D, 24)
    for s in states:
        if len(s.last_cluster):
            dx = (s.x[s.last_cluster] - xc + W // 2) % W - W // 2
            half = max(half, int(np.abs(dx).max()) + margin)
    half = min(half, W // 2)
    top = 0
    for s in states:
        dx = (s.x - xc + W // 2) % W - W // 2
        inside = np.abs(dx) <= half
        top = max(top, int(s.y[inside].max()) + 2 if inside.any() else 0,
                  int(s.object_sites()[:, 1].max()) + 1)
    return xc - half, xc - half + min(2 * half, W), 0, min(st.H, top + 3)


@styled
def snapshot_panels(sim_or_params, at_step: int, *, engine: str = "fast", mode: str = "auto",
                    exact: bool = True, panel_width: float = 3.3) -> Figure:
    """The paper's Fig. 2: a lift, the relaxation after it, and the next lift.

    (a) The bed right after the lift of step ``k``, its lifted cluster
    green (the force ``F_k``), before the relaxation; (b) the bed after the
    relaxation of step ``k``, the dimers it moved orange; (c) the bed right
    after the lift of step ``k + 1``, its cluster green.

    The lifted beds of (a) and (c) are the simulation's
    (:meth:`~tetrisdrag.simulation.Simulation.lifted_state`, from where the
    engine lifted each cluster). With ``exact=False`` they are the beds
    after the steps instead, the lifted dimers shown where the relaxation
    left them.

    Parameters
    ----------
    sim_or_params : Simulation or Params
        A simulation at most ``at_step`` steps in (it is stepped on, to step
        ``at_step + 1``, and with ``exact`` keeps the lifted positions from
        then on), or parameters to start one.
    at_step : int
        ``k``; the run must have a step ``k + 1``.
    engine : str
        For a new simulation.
    mode : {"auto", "vector", "raster"}
        Passed to :func:`~tetrisdrag.plot.draw_bed`.
    exact : bool
        Rebuild the beds between lift and relaxation (default) or show the
        beds after the steps.
    panel_width : float
        Inches per panel.

    Returns
    -------
    Figure
        With the attribute ``caption`` (str) saying what the panels show,
        and ``states``, the three :class:`~tetrisdrag.state.State` drawn.
    """
    from ..simulation import Simulation
    sim = Simulation(sim_or_params, engine=engine) if isinstance(sim_or_params, Params) \
        else sim_or_params
    sim.settle()
    if at_step < 0:
        raise ValueError(f"at_step must be >= 0, got {at_step}")
    if sim.k > at_step:
        raise ValueError(f"the simulation is already {sim.k} steps in, past the start of "
                         f"step {at_step}")
    while sim.k < at_step:
        if sim.finished:
            raise ValueError(f"the run ended after {sim.k} steps, before step {at_step + 1}")
        sim.step()
    if sim.finished:
        raise ValueError(f"the run ended after {sim.k} steps, before step {at_step + 1}")
    if exact:
        sim.keep_lifted_positions()
    s0 = sim.state
    rec_a = sim.step()
    b = sim.state
    a = sim.lifted_state(s0) if exact else b
    if sim.finished:
        raise ValueError(f"the run ends at step {at_step}; panel (c) needs step {at_step + 1}")
    rec_c = sim.step()
    c = sim.lifted_state(b) if exact else sim.state
    k = at_step
    crop = _common_crop([a, b, c])
    x0, x1, y0, y1 = crop
    fig = Figure(figsize=(3 * panel_width + 0.6, panel_width * (y1 - y0) / (x1 - x0) + 1.2),
                 layout="constrained")
    axes = fig.subplots(1, 3, sharex=True, sharey=True)
    when = "lifted" if exact else "after the step"
    draw_bed(a, axes[0], crop=crop, mode=mode, show_moved=False, legend=False,
             title=f"(a) step {k} (z = {rec_a.z:.0f}), {when}: F = {rec_a.F}")
    draw_bed(b, axes[1], crop=crop, mode=mode, show_lifted=False, legend=False,
             title=f"(b) step {k}, relaxed: {len(b.last_moved)} moved")
    draw_bed(c, axes[2], crop=crop, mode=mode, show_moved=False, legend=False,
             title=f"(c) step {k + 1} (z = {rec_c.z:.0f}), {when}: F = {rec_c.F}")
    for ax in axes[1:]:
        ax.set_ylabel("")
    handles = [Patch(color=COLORS["object"], label="object"),
               Line2D([], [], color=COLORS["lifted"], lw=4, label="lifted"),
               Line2D([], [], color=COLORS["moved"], lw=4, label="moved in the relaxation"),
               Line2D([], [], color=COLORS["left"], lw=4, label="left-leaning"),
               Line2D([], [], color=COLORS["right"], lw=4, label="right-leaning")]
    fig.legend(handles=handles, loc="outside lower center", ncol=5, frameon=False)
    p = sim.params
    way = "up" if p.drive[0] == 0 else f"along {p.drive_text} (dx:dy)"
    head = (f"Lifting an object (black {p.shape}, D = {p.D}) {way} through a bed of dimers (red: "
            f"left-leaning, blue: right-leaning; W = {p.W}, H0 = {p.H0}, seed {p.seed}); voids "
            f"show as gaps (grey dots in small pictures). ")
    if exact:
        body = (f"(a) Step {k}: the object has moved one lattice step and pushed the "
                f"{rec_a.F} green dimers up with it (the force F = {rec_a.F}); bed before the "
                f"relaxation. (b) After the relaxation of step {k}: orange, the "
                f"{len(b.last_moved)} dimers that moved. (c) Step {k + 1}: the cluster of "
                f"{rec_c.F} dimers lifted next (green), before its relaxation.")
    else:
        body = (f"(a) After step {k}: green, the {rec_a.F} dimers lifted in that step (the "
                f"force F), drawn at their positions after the step's relaxation (the bed "
                f"between the lift and the relaxation is not shown). (b) The same bed: orange, "
                f"the {len(b.last_moved)} dimers moved in the relaxation of step {k}. (c) "
                f"After step {k + 1}: green, the {rec_c.F} dimers lifted in it, also after "
                f"its relaxation.")
    fig.caption = head + body
    fig.states = (a, b, c)
    return fig
