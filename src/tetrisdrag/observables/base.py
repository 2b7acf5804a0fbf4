"""What every observer shares, and the registry of the ones a run can be asked to record.

An observer that declares an :class:`Option` is registered under the
option's key, which is at once its ``RunSpec`` keyword, its command-line
flag (``--key`` with ``_`` as ``-``), its key in run and sweep config files,
and its ``sweep.toml`` entry.  Adding a recordable extra is one subclass
with an ``option``: the runner, the CLI, the configs, the checkpoints and
the sweeps take it from :func:`options`.

The CLI imports every observer module to build its flags, so they import
xarray and scipy inside the methods that use them: ``tetrisdrag trace``
starts without them.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import Any, Callable, ClassVar

#: key -> the observer class it records; filled as the observer modules are imported.
_REGISTRY: dict[str, type["Observer"]] = {}


def is_int(v) -> bool:
    """Whether ``v`` is an integer (not a bool)."""
    return isinstance(v, numbers.Integral) and not isinstance(v, bool)


def is_positive_int(v) -> bool:
    """Whether ``v`` is an integer >= 1 (not a bool)."""
    return is_int(v) and v >= 1


def parse_int(text: str) -> int:
    """An integer from command-line text; ValueError saying what to write."""
    try:
        return int(text)
    except ValueError:
        raise ValueError(f"expected an integer, got {text!r}") from None


@dataclass(frozen=True)
class Option:
    """How a run asks for an observer: one key, one flag, one config entry.

    Parameters
    ----------
    key : str
        The ``RunSpec`` keyword and config key; the flag is ``--`` + key with
        ``-`` for ``_``.
    help : str
        The flag's help.
    metavar : str, optional
        For an option with a value (e.g. ``"N"``); without one the option is
        a switch, off by default.
    parse : callable, optional
        Command-line text -> value; raises ValueError with a message that
        says what to write.
    toml : (str, callable, str), optional
        For config files: what the value must be, a test of a TOML value,
        and an example; a switch takes true or false.
    normalise : callable, optional
        A config or command-line value -> the value the run uses; raises
        ValueError when it is out of range.
    """

    key: str
    help: str
    metavar: str | None = None
    parse: Callable[[str], Any] | None = None
    toml: tuple[str, Callable[[Any], bool], str] = ("true or false",
                                                     lambda v: isinstance(v, bool), "true")
    normalise: Callable[[Any], Any] = bool

    @property
    def switch(self) -> bool:
        return self.metavar is None

    @property
    def flag(self) -> str:
        return "--" + self.key.replace("_", "-")

    def value(self, given):
        """The run's value from a given one (None: not given, the option is off)."""
        if given is None:
            return False if self.switch else None
        return self.normalise(given)


class Observer:
    """An extra recorded every step of a run, saved with it and in its checkpoints.

    Subclasses implement :meth:`update` and :meth:`to_dataset`, and for
    checkpoints :meth:`state_dict`, :meth:`load_state_dict` and
    :meth:`from_state`.  One with an ``option`` can be asked for by key (see
    :func:`options`) and implements :meth:`from_option`.
    """

    #: How a run asks for this observer; None for one attached only from Python.
    option: ClassVar[Option | None] = None
    #: Whether :meth:`update` reads ``sim.lifted_positions()`` (costs a copy a step).
    needs_lifted_positions: ClassVar[bool] = False

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        if cls.option is not None:
            _REGISTRY[cls.option.key] = cls

    @classmethod
    def from_option(cls, value, sim) -> "Observer":
        """The observer a run asked for with ``value`` (its option's value, not off)."""
        raise NotImplementedError

    @classmethod
    def from_state(cls, state: dict) -> "Observer":
        """A fresh observer configured as the one whose :meth:`state_dict` is ``state``."""
        raise NotImplementedError

    def start(self, sim):
        """Called when attached to ``sim``."""

    def update(self, sim, record):
        """Called after every step with its :class:`~tetrisdrag.state.StepRecord`."""
        raise NotImplementedError

    def to_dataset(self):
        """What was recorded, as an ``xarray.Dataset`` over ``step``."""
        raise NotImplementedError

    def state_dict(self) -> dict:
        """Arrays that :meth:`load_state_dict` (after :meth:`from_state`) restores."""
        raise NotImplementedError

    def load_state_dict(self, d: dict):
        """Restore what :meth:`state_dict` gave; call after ``sim.attach``."""
        raise NotImplementedError


def registry() -> dict[str, type[Observer]]:
    """Every recordable extra's observer class, by key, in the order runs attach them."""
    return dict(_REGISTRY)


def options() -> dict[str, Option]:
    """Every recordable extra's option, by key, in the order runs attach them."""
    return {key: cls.option for key, cls in _REGISTRY.items()}


def by_class_name(name: str) -> type[Observer] | None:
    """The registered observer class called ``name`` (as checkpoints store it), or None."""
    return next((cls for cls in _REGISTRY.values() if cls.__name__ == name), None)


def recording(given: dict) -> dict:
    """Every option's value for a run, from the given ones (missing or None: off).

    Raises
    ------
    ValueError
        For a value out of range, or a key that is no option.
    """
    unknown = set(given) - set(_REGISTRY)
    if unknown:
        raise ValueError(f"unknown recording option {sorted(unknown)[0]!r}; "
                         f"known: {', '.join(_REGISTRY)}")
    return {key: opt.value(given.get(key)) for key, opt in options().items()}


def attach_recorders(sim, values: dict) -> list:
    """Attach the observers that ``values`` (from :func:`recording`) turns on."""
    return [sim.attach(_REGISTRY[key].from_option(value, sim))
            for key, value in values.items() if value]


def positive_int(what: str):
    """A normaliser: ``what`` must be an integer >= 1."""
    def check(v):
        if not is_positive_int(v):
            raise ValueError(f"{what} must be an integer >= 1, got {v!r}")
        return int(v)
    return check
