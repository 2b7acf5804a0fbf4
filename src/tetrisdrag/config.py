"""Run configuration files (TOML).

The run's keys go at the top level of the file or in a ``[run]`` table (not
the same key in both).  A ``[sweep]`` table is reserved for parameter-sweep
files and is not read here; any other table is an error.

.. code-block:: toml

    [run]
    W = 64
    H0 = 40
    D = 4
    seed = 1
    max_sweeps = "none"     # or an integer; leaving it out also means none
    shape = "disk"          # diamond (default), disk or plate
    drive = "1:2"           # the direction a:b of the motion; default "0:1", straight up
    engine = "fast"
    output = "run.nc"       # paths are used as written (relative to the cwd)
    tracers = [8, 6]        # an nx by ny grid; a single n means n by n
    snapshot_every = 10

Ranges of the model's parameters (W even, ...) are checked by
:class:`~tetrisdrag.model.Params`; this module checks names and types.
"""

from __future__ import annotations

import difflib
import numbers
import tomllib
from pathlib import Path

from . import observables
from .engines import ENGINE_NAMES
from .model import SHAPES, TetrisError

RUN_TABLE = "run"
OTHER_TABLES = ("sweep",)

#: Keys whose value may be the string "none" (loaded as None).
NONE_KEYS = ("max_sweeps", "steps")


class ConfigError(TetrisError):
    """A config file is missing, unreadable, not TOML, or has a bad key or value."""


def _int(v):
    return isinstance(v, numbers.Integral) and not isinstance(v, bool)


def _path(example):
    return ("a path string", lambda v: isinstance(v, str) and v != "", example)


_BOOL = ("true or false", lambda v: isinstance(v, bool), "true")

#: key -> (what it must be, test, an example value)
KEYS = {
    "W": ("an integer", _int, "64"),
    "H": ("an integer", _int, "112"),
    "H0": ("an integer", _int, "40"),
    "D": ("an integer", _int, "4"),
    "seed": ("an integer", _int, "1"),
    "p_right": ("a number", lambda v: isinstance(v, numbers.Real) and not isinstance(v, bool),
                "0.5"),
    "max_sweeps": ('an integer or "none"', lambda v: _int(v) or v == "none", '3 (or "none")'),
    "steps": ('an integer or "none"', lambda v: _int(v) or v == "none", '100 (or "none")'),
    "shape": (" or ".join(f'"{s}"' for s in SHAPES), lambda v: isinstance(v, str) and v in SHAPES,
              '"disk"'),
    "drive": ('a string "a:b"', lambda v: isinstance(v, str), '"1:2"'),
    "engine": (" or ".join(f'"{e}"' for e in ENGINE_NAMES), lambda v: v in ENGINE_NAMES,
               f'"{ENGINE_NAMES[0]}"'),
    "check": _BOOL,
    "output": _path('"run.nc"'),
    "png": _path('"run.png"'),
    **{key: opt.toml for key, opt in observables.options().items()},
    "quiet": _BOOL,
}


def _closest(name: str, choices) -> str:
    """``" (did you mean 'x'?)"`` for the closest choice ignoring case, or ``""``."""
    lower = {c.lower(): c for c in choices}
    match = difflib.get_close_matches(name.lower(), lower, n=1)
    return f" (did you mean {lower[match[0]]!r}?)" if match else ""


def _check(path: Path, where: str, key: str, value):
    if key not in KEYS:
        raise ConfigError(f"{path}: unknown key {key!r}{where}{_closest(key, KEYS)}; "
                          f"allowed keys: {', '.join(KEYS)}")
    what, ok, example = KEYS[key]
    if not ok(value):
        raise ConfigError(f"{path}: key {key!r}{where} must be {what}, got {value!r} "
                          f"({type(value).__name__}); write e.g. {key} = {example}")


def read_toml(path, what: str = "config file") -> dict:
    """The TOML document at ``path``; ConfigError (one line) if unreadable or not TOML."""
    path = Path(path)
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except OSError as e:
        raise ConfigError(f"{path}: cannot read the {what} ({e.strerror}); "
                          f"check the path") from e
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
        raise ConfigError(f"{path}: not valid TOML: {e}; fix the syntax there") from e


def load_config(path) -> dict:
    """Read and check a run config.

    Returns
    -------
    dict
        The keys that were set: ``"none"`` becomes None (``max_sweeps``,
        ``steps``), ``p_right`` a float, and ``tracers`` a tuple ``(nx, ny)``.

    Raises
    ------
    ConfigError
        One line naming the file, the key and the fix.
    """
    path = Path(path)
    doc = read_toml(path)
    config = {}
    for key, value in doc.items():
        if key in OTHER_TABLES:
            continue  # read by its own reader
        if key == RUN_TABLE:
            if not isinstance(value, dict):
                raise ConfigError(f"{path}: {RUN_TABLE!r} must be a table; "
                                  f"write [{RUN_TABLE}] on its own line above its keys")
            for k, v in value.items():
                _check(path, f" in [{RUN_TABLE}]", k, v)
                if k in doc:
                    raise ConfigError(f"{path}: key {k!r} is set both at the top level and "
                                      f"in [{RUN_TABLE}]; keep one")
                config[k] = v
        elif isinstance(value, dict):
            tables = (RUN_TABLE,) + OTHER_TABLES
            raise ConfigError(f"{path}: unknown table [{key}]{_closest(key, tables)}; "
                              f"allowed tables: {', '.join(f'[{t}]' for t in tables)}")
        else:
            _check(path, "", key, value)
            config[key] = value
    return _normalise(config)


def _normalise(config: dict) -> dict:
    out = dict(config)
    for key in NONE_KEYS:
        if out.get(key) == "none":
            out[key] = None
    if "p_right" in out:
        out["p_right"] = float(out["p_right"])
    for key, opt in observables.options().items():
        if key in out:
            out[key] = opt.normalise(out[key])
    return out


def merge(config: dict, overrides: dict) -> dict:
    """The config with the explicitly given command-line values on top.

    Parameters
    ----------
    config : dict
        From :func:`load_config` (or empty).
    overrides : dict
        Command-line values; None means "not given" (use ``default=None`` in
        argparse).  To override a config value with "none" (no cap, no limit),
        pass the string ``"none"`` for ``max_sweeps`` or ``steps``.

    Returns
    -------
    dict
        A new dict; neither argument is changed.
    """
    out = dict(config)
    for key, value in overrides.items():
        if value is None:
            continue
        out[key] = None if key in NONE_KEYS and value == "none" else value
    return out
