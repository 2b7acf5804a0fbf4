"""What ``animate`` and ``view`` share: a run given by its parameters or a results file.

Either way the run is re-made from its parameters and seed (a
:class:`~tetrisdrag.replay.Replay`); a results file adds what was recorded
in it (tracer tracks) and is checked against the re-run.
"""

from __future__ import annotations

import numpy as np

from ..model import TetrisError
from .errors import UserError
from .options import PARAM_KEYS, RUN_DEFAULTS, add_params, flag, given, params_from

#: The colour modes of :mod:`tetrisdrag.plot.frames`, for the commands' help (a test keeps
#: the two equal; importing frames would load matplotlib whenever the CLI starts).
COLOR_MODES = "lifted, orientation, displacement, tracers"


def add_run_arguments(p, *, positional: bool):
    """The model parameters and the results file a run can come from."""
    g = p.add_argument_group("the run: its parameters (MODEL.md section 3) or a results file")
    text = "a results file (tetrisdrag run); its run is re-made from its parameters and seed"
    if positional:
        g.add_argument("results", nargs="?", metavar="RUN.nc", help=text)
    else:
        g.add_argument("--from", dest="results", metavar="RUN.nc", help=text)
    add_params(g)


def load_run(args, *, every: int | None, need_tracks=False, quiet=False):
    """Re-make the run that ``args`` names, a :class:`~tetrisdrag.replay.Run`.

    Raises UserError if it cannot give what is asked.
    """
    from ..replay import Run, run_label
    values = {k: v for k, v in given(args, PARAM_KEYS).items() if v is not None}
    if args.results is not None:
        if values:
            raise UserError(f"{args.results} fixes the parameters; drop "
                            f"{', '.join(flag(k) for k in values)}")
        return _from_file(args.results, every, need_tracks, quiet)
    if need_tracks:
        raise UserError("the tracers colour mode needs tracer tracks: pass a results file "
                        "made with tetrisdrag run --tracers NXxNY, or choose another --color")
    params = params_from(values, RUN_DEFAULTS)
    return Run(_replay(params, every, quiet), None, run_label(params))


def _from_file(path, every, need_tracks, quiet):
    from ..io import params_from_results, read_results
    from ..replay import Run, run_label
    ds = read_results(path)
    tracks = None
    if "tracer_x" in ds and ds["tracer_x"].shape[1]:
        tracks = (ds["tracer_x"].values.astype(np.int64), ds["tracer_y"].values.astype(np.int64))
    elif need_tracks:
        raise UserError(f"{path} has no tracer tracks, which the tracers colour mode needs; "
                        f"rerun with tetrisdrag run --tracers NXxNY, or choose another --color")
    try:
        params = params_from_results(ds)
    except TetrisError as e:
        raise UserError(f"{path}: its parameters are not valid here ({e})") from None
    replay = _replay(params, every, quiet)
    F = ds["F"].values
    if len(F) != replay.n_steps or not np.array_equal(F, replay.records["F"]):
        raise UserError(f"{path}: re-running its parameters and seed does not give its "
                        f"records (written by another version of the model?); remake it "
                        f"with this tetrisdrag's run")
    return Run(replay, tracks, run_label(params))


def _replay(params, every, quiet):
    from ..progress import progress_bar
    from ..replay import Replay
    bar = progress_bar(None, "re-running the withdrawal", quiet=quiet)
    last = [0]

    def progress(k):
        bar.update(k - last[0])
        last[0] = k

    try:
        return Replay(params, every=every, progress=progress)
    finally:
        bar.close()
