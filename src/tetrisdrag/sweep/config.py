"""A sweep's definition as TOML: the ``[sweep]`` table read, checked and written back."""

from __future__ import annotations

import json
from pathlib import Path

from .. import observables
from ..config import KEYS, ConfigError, _closest, read_toml
from .errors import SweepError
from .naming import parse_seeds, seed_ranges

#: Parameters a sweep can take several values of.
AXES = ("W", "H", "H0", "D", "p_right", "max_sweeps", "shape", "drive")
#: What a run records besides its steps: runs in one directory must agree on it.
RECORDING = tuple(observables.options())
OPTIONS = ("engine", "check") + RECORDING
#: The keys of a ``[sweep]`` table.
SWEEP_KEYS = AXES + ("seeds", "steps") + OPTIONS + ("output",)


def recording(options: dict) -> dict:
    """The recording options, normalised so that equal choices compare equal."""
    return observables.recording({k: options.get(k) for k in RECORDING})


def read_sweep_config(path) -> dict:
    """Read and check a sweep config: a TOML file with one ``[sweep]`` table.

    .. code-block:: toml

        [sweep]
        W = 1024
        H0 = 400
        D = [4, 8, 16, 32]      # a list is swept; a single value is shared
        max_sweeps = ["none", 3]
        seeds = "0:100"         # or a list: [0, 1, 5] or ["0:100", 200]
        interface = true        # run options: engine, check, interface, tracers,
        output = "results"      # snapshot_every; steps (one value); output

    Returns
    -------
    dict
        The keys as written (see :meth:`Sweep.from_config <tetrisdrag.sweep.Sweep.from_config>`).

    Raises
    ------
    ConfigError
        One line naming the file, the key and the fix.
    """
    path = Path(path)
    doc = read_toml(path, "sweep config")
    outside = [k for k in doc if k != "sweep"]
    if outside:
        raise ConfigError(f"{path}: {outside[0]!r} is outside the [sweep] table; a sweep config "
                          f"holds its keys in [sweep] only")
    table = doc.get("sweep")
    if not isinstance(table, dict):
        raise ConfigError(f"{path}: no [sweep] table; write [sweep] on its own line above the "
                          f"sweep's keys")
    for key, value in table.items():
        _check_key(path, key, value)
    return table


def _check_key(path, key, value):
    if key not in SWEEP_KEYS:
        raise ConfigError(f"{path}: unknown key {key!r} in [sweep]{_closest(key, SWEEP_KEYS)}; "
                          f"allowed keys: {', '.join(SWEEP_KEYS)}")
    if key == "seeds":
        try:
            parse_seeds(value)
        except SweepError as e:
            raise ConfigError(f"{path}: key 'seeds' in [sweep]: {e}") from None
        return
    swept = key in AXES and isinstance(value, list)
    what, ok, example = KEYS[key]
    bad = [v for v in (value if swept else [value]) if not ok(v)]
    if bad or (swept and not value):
        got = bad[0] if bad else value
        raise ConfigError(f"{path}: key {key!r} in [sweep] must be {what}"
                          f"{' or a non-empty list of them' if key in AXES else ''}, got "
                          f"{got!r}; write e.g. {key} = {'[' * swept}{example}{']' * swept}")


def sweep_toml(definition: dict, seeds, options: dict) -> str:
    """The text of ``sweep.toml`` for a sweep's axes and shared values, seeds and options."""
    lines = ["# The sweep of this directory, written by tetrisdrag; rerun it with",
             "#   tetrisdrag sweep -o <this directory> --resume", "[sweep]"]
    for key, value in definition.items():
        lines.append(f"{key} = {_toml_value(value)}")
    lines.append(f"seeds = {_toml_value(seed_ranges(seeds))}")
    for key, value in options.items():
        if value is not None:
            lines.append(f"{key} = {_toml_value(value)}")
    return "\n".join(lines) + "\n"


def _toml_value(value) -> str:
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(map(_toml_value, value)) + "]"
    if value is None:
        return '"none"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a TOML basic string
    return repr(value)
