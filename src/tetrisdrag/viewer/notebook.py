"""The live viewer inside a Jupyter notebook cell.

:func:`show` embeds the same Bokeh application that ``tetrisdrag view``
serves: its server runs in the notebook's kernel (on its event loop, bound
to 127.0.0.1), and the cell holds the page's script, which loads the session
from that server.  The browser must reach the kernel's machine on 127.0.0.1,
as with JupyterLab running locally.
"""

from __future__ import annotations

from ..model import Params, TetrisError
from ..plot import frames as fr
from ..replay import Replay, Run, run_label

#: Where the viewer's server listens: this machine only (there is no password).
HOST = "127.0.0.1"


class NotebookError(TetrisError):
    """``show`` was called outside a running Jupyter kernel."""


def show(run, *, mode: str = "lifted", crop="full", notebook_url: str = "localhost:8888",
         port: int = 0, every: int | None = None):
    """Embed the live viewer of one run in the current notebook cell.

    Parameters
    ----------
    run : Params, Simulation, Replay or tetrisdrag.replay.Run
        The run to view; it is re-made from its parameters and seed (a
        :class:`~tetrisdrag.simulation.Simulation` gives its ``params``).
    mode : str
        The first colour mode: ``lifted``, ``orientation``, ``displacement``
        (or ``tracers``, for a :class:`~tetrisdrag.replay.Run` with tracks).
    crop : "full", "auto" or tuple
        The part of the lattice the image covers.
    notebook_url : str
        ``host:port`` of the notebook server the page comes from: the viewer's
        websocket accepts that origin only (Bokeh's ``notebook_url``).
    port : int
        The viewer's port on 127.0.0.1 (0: a free one).
    every : int, optional
        In-memory checkpoints every ``every`` steps (default
        :data:`tetrisdrag.replay.CHECKPOINT_EVERY`).

    Returns
    -------
    tetrisdrag.replay.Run
        The replayed run the viewer shows.

    Raises
    ------
    NotebookError
        Outside a Jupyter kernel (use ``tetrisdrag view`` there).

    Examples
    --------
    >>> from tetrisdrag import Params
    >>> from tetrisdrag.viewer import show
    >>> run = show(Params(W=128, H0=60, D=6, seed=1))   # doctest: +SKIP
    """
    fr.check_mode(mode)
    _require_kernel()
    replayed = as_run(run, every)
    if replayed.replay.n_steps == 0:
        raise NotebookError("the run has no steps to view; give it steps > 0")
    from bokeh.application import Application
    from bokeh.application.handlers.function import FunctionHandler
    from bokeh.io import output_notebook
    from bokeh.io import show as bokeh_show

    from .server import Session
    app = Application(FunctionHandler(lambda doc: Session(doc, replayed, mode, crop)))
    output_notebook(hide_banner=True)
    bokeh_show(app, notebook_url=notebook_url, port=port, address=HOST,
               websocket_max_message_size=1 << 30)
    return replayed


def as_run(run, every: int | None = None) -> Run:
    """``run`` as a :class:`~tetrisdrag.replay.Run` (re-made unless it is one)."""
    if isinstance(run, Run):
        return run
    if isinstance(run, Replay):
        return Run(run, None, run_label(run.params))
    params = run if isinstance(run, Params) else getattr(run, "params", None)
    if not isinstance(params, Params):
        raise TypeError(f"show() takes Params, a Simulation, a Replay or a replay.Run, "
                        f"got {type(run).__name__}")
    kw = {} if every is None else {"every": every}
    return Run(Replay(params, **kw), None, run_label(params))


def _require_kernel():
    try:
        from IPython import get_ipython
    except ImportError:
        get_ipython = None
    shell = get_ipython() if get_ipython is not None else None
    if shell is None or "IPKernelApp" not in shell.config:
        raise NotebookError("tetrisdrag.viewer.show embeds the viewer in a Jupyter notebook; "
                            "outside one, run tetrisdrag view with the run's parameters")
