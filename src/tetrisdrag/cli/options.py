"""Parser pieces the subcommands share: the parameter flags, the extras, the defaults.

Every flag that more than one subcommand takes is defined here once; a new
parameter flag is one entry of :data:`PARAMETERS`, a new extra one observer
with an :class:`~tetrisdrag.observables.Option`.
"""

from __future__ import annotations

import argparse
import sys

from .. import observables
from ..engines import ENGINE_NAMES
from ..model import DEFAULT_SHAPE, SHAPES, Params
from .errors import EXIT_USER_ERROR, UserError, one_line

#: The default withdrawal of ``tetrisdrag run``: seconds on a laptop.
RUN_DEFAULTS = dict(W=512, H0=200, D=8, seed=0)
#: The recordable extras' keys (``--interface`` ...), as the observers register them.
RECORDING_KEYS = tuple(observables.options())


class Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line and exit status 2."""

    def error(self, message):
        self.exit(EXIT_USER_ERROR,
                  one_line(f"{self.prog}: error: {message} (see {self.prog} --help)") + "\n")


def int_or_none(text: str):
    """An integer, or the string ``"none"`` (no cap, no limit)."""
    if text.lower() == "none":
        return "none"
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer or 'none', got {text!r}") from None


#: key -> (type, help) of the model parameters' flags (MODEL.md section 3); "{s}" is
#: the plural of the sweep, whose flags take one or more values, "{d}" how its
#: defaults are named (``trace`` has none).
PARAMETERS = {
    "W": (int, f"lattice width{{s}}, even ({{d}} {RUN_DEFAULTS['W']})"),
    "H": (int, "lattice height{s} (default: H0 + 4D + 16 + H0//4)"),
    "H0": (int, f"fill rows ({{d}} {RUN_DEFAULTS['H0']})"),
    "D": (int, f"object size{{s}} ({{d}} {RUN_DEFAULTS['D']})"),
    "seed": (int, "seed of the generator (default 0)"),
    "p_right": (float, "P(dimer leans right), default 0.5"),
    "max_sweeps": (int_or_none, "sweep cap{s} per step's relaxation (finite drive speed), an "
                                "integer or 'none' (default none)"),
    "steps": (int_or_none, "stop after this many steps (default none)"),
    "shape": (str, f"the object{{s}}: {', '.join(SHAPES)} (default {DEFAULT_SHAPE})"),
    "drive": (str, "direction{s} of motion a:b, b >= 1, abs(a) <= 1000 b (default 0:1, "
                   "straight up; a negative a as --drive=-1:2)"),
}
PARAM_KEYS = tuple(PARAMETERS)
#: The parameters a sweep takes several values of (all but the seed and the step limit).
SWEPT_KEYS = tuple(k for k in PARAM_KEYS if k not in ("seed", "steps"))
#: What ``--resume`` takes from the checkpoint, so refuses on the command line.
RESUMED_KEYS = PARAM_KEYS + ("engine",) + RECORDING_KEYS


def flag(key: str) -> str:
    """``p_right`` -> ``--p-right``."""
    return "--" + key.replace("_", "-")


def add_params(group, keys=PARAM_KEYS, *, many: bool = False):
    """Add the flags of the parameters ``keys``; ``many``: each takes one or more values,
    and a flag given again adds to them (``--drive 0:1 1:2 --drive=-1:2``)."""
    for key in keys:
        kind, text = PARAMETERS[key]
        group.add_argument(flag(key), dest=key, type=kind, nargs="+" if many else None,
                           action="extend" if many else "store",
                           help=text.format(s="s" if many else "",
                                            d="default" if many else "run default"))


def finish(p, func, quiet: str, **defaults):
    """``p`` completed as every subcommand ends its parser: its ``-q/--quiet`` flag
    (``quiet`` says what it leaves out) and the function that runs it (``func``, with any
    other ``defaults``)."""
    p.add_argument("-q", "--quiet", action="store_true", help=quiet)
    p.set_defaults(func=func, **defaults)
    return p


def add_engine(p):
    p.add_argument("--engine", choices=ENGINE_NAMES, help="default fast")
    p.add_argument("--check", action="store_true", default=None,
                   help="verify MODEL.md section 9's invariants after every step (slow)")


def add_single_run(p):
    """The flags of one run (``run``, ``trace``, ``snapshot``): parameters, engine, checkpoints."""
    add_params(p.add_argument_group("model parameters (MODEL.md section 3)"))
    add_engine(p)
    p.add_argument("--checkpoint", metavar="FILE", help="write a checkpoint FILE after step K")
    p.add_argument("--checkpoint-at", dest="checkpoint_at", metavar="K", type=int,
                   help="the step (k, from 0) after which --checkpoint is written")
    p.add_argument("--resume", metavar="FILE",
                   help="continue the run saved in a checkpoint (its parameters and extras "
                        "are used)")


def _typed(parse):
    """An argparse type from an option's parser (ValueError -> a usage error)."""
    def typed(text):
        try:
            return parse(text)
        except ValueError as e:
            raise argparse.ArgumentTypeError(str(e)) from None
    return typed


def add_extras(p):
    """The flags of the optional per-step extras (``run`` and ``sweep``), one per observer."""
    for opt in observables.options().values():
        if opt.switch:
            p.add_argument(opt.flag, dest=opt.key, action="store_true", default=None,
                           help=opt.help)
        else:
            p.add_argument(opt.flag, dest=opt.key, type=_typed(opt.parse), metavar=opt.metavar,
                           help=opt.help)


def given(args, keys) -> dict:
    """The values of ``keys`` in ``args`` (None where not given)."""
    return {k: getattr(args, k, None) for k in keys}


def params_from(values: dict, defaults: dict) -> Params:
    """Params from the given values over ``defaults``; ``"none"`` means no cap or limit."""
    kw = {k: values.get(k, defaults.get(k)) for k in PARAM_KEYS}
    kw = {k: v for k, v in kw.items() if v is not None}
    for k in ("max_sweeps", "steps"):
        if kw.get(k) == "none":
            kw.pop(k)
    missing = [k for k in ("W", "H0", "D") if k not in kw]
    if missing:
        raise UserError(f"missing parameter{'s' * (len(missing) > 1)} "
                        f"{', '.join('--' + k for k in missing)}")
    return Params(**kw)


def check_checkpoint_args(args, config: dict | None = None):
    """Refuse a half-given checkpoint, and what ``--resume`` would ignore.

    ``config``: the values a config file gave (``run --config``), refused too.
    """
    if (args.checkpoint is None) != (args.checkpoint_at is None):
        raise UserError("--checkpoint FILE and --checkpoint-at K go together; give both")
    if args.checkpoint_at is not None and args.checkpoint_at < 0:
        raise UserError(f"--checkpoint-at must be >= 0, got {args.checkpoint_at}")
    if args.resume:
        ignored = [flag(k) for k in RESUMED_KEYS if getattr(args, k, None) is not None]
        ignored += [f"{k} (in {args.config})" for k in RESUMED_KEYS if k in (config or {})]
        if ignored:
            raise UserError(f"--resume takes the parameters and extras from the checkpoint; "
                            f"drop {', '.join(ignored)}")


def checkpoint_hooks(args) -> list:
    """The hook that writes ``--checkpoint`` after step ``--checkpoint-at``, if asked."""
    if args.checkpoint is None:
        return []
    from ..runner import SaveCheckpoint
    return [SaveCheckpoint(args.checkpoint, args.checkpoint_at)]


def start_run(args, defaults: dict, ids: bool = True):
    """The Simulation of ``run``-like flags: resumed from ``--resume``, or new (not settled);
    ``ids=False``: without the dimers' ids (:class:`~tetrisdrag.simulation.Simulation`)."""
    from ..simulation import Simulation
    if args.resume:
        return Simulation.from_checkpoint(args.resume, check=args.check)
    params = params_from(given(args, PARAM_KEYS), defaults)
    return Simulation(params, engine=args.engine or "fast", check=bool(args.check), ids=ids)


def show_warning(message, category, filename, lineno, file=None, line=None):
    """Warnings as one ``tetrisdrag: warning: ...`` line on stderr."""
    print(one_line(f"tetrisdrag: warning: {message}"), file=sys.stderr)
