"""A study's typed result (its section) and the plain JSON form of any result.

Every study's ``compute(ctx)`` returns a :class:`Section`: a frozen
dataclass whose fields name the section's entries. :func:`plain` turns it
(and anything it holds: dicts, lists, NumPy arrays and scalars) into the
JSON values ``analysis.json`` stores, one entry per field in field order;
:meth:`Section.from_plain` rebuilds the typed object from them. A section
read back is the same type as the one computed, its values as the JSON
holds them (lists, None for NaN): the claims and the figures read every
section in that one form (:meth:`Section.read`), so that a figure drawn
from a computed analysis and from its file cannot differ.

Two kinds of field change how the section is stored:

- :func:`per_size` holds ``{str(D): entry}``, stored as entries of the
  section itself (``{"4": ..., "16": ..., "definition": ...}``);
- :func:`optional` is left out of the stored form while it is ``None``
  (an entry the section has only where the runs support it).

Examples
--------
>>> from dataclasses import dataclass
>>> @dataclass(frozen=True, kw_only=True)
... class Counts(Section):
...     n: int
...     sizes: dict = per_size()
...     note: str | None = optional()
>>> c = Counts(n=2, sizes={"4": [1.0, float("nan")]})
>>> plain(c)
{'n': 2, '4': [1.0, None]}
>>> Counts.from_plain(plain(c)).sizes
{'4': [1.0, None]}
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


def plain(obj):
    """``obj`` with sections, NumPy types, tuples and NaN turned into JSON values (NaN ->
    None); a :class:`Section` becomes the dict of its stored entries."""
    if isinstance(obj, Section):
        return plain(obj.entries())
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"cannot make {type(obj).__name__} plain")


def per_size():
    """A field of ``{str(D): entry}`` stored as entries of the section itself."""
    return dataclasses.field(default_factory=dict, metadata={"per_size": True})


def optional():
    """A field left out of the stored section while it is ``None``."""
    return dataclasses.field(default=None, metadata={"optional": True})


@dataclass(frozen=True, kw_only=True)
class Section:
    """Base of the studies' typed results: named fields, a plain form, a way back."""

    def entries(self) -> dict:
        """The stored entries in field order: a per-size field's entries in its place,
        an optional field only where it is set."""
        out = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.metadata.get("per_size"):
                out.update(value)
            elif value is not None or not f.metadata.get("optional"):
                out[f.name] = value
        return out

    @classmethod
    def from_plain(cls, d: dict) -> "Section":
        """The section stored as ``d`` (the inverse of :func:`plain`). An entry the type
        does not name goes to its per-size field (a size), or is dropped; a field ``d``
        lacks (a file written before the field existed) reads None."""
        fields = dataclasses.fields(cls)
        named = {f.name for f in fields if not f.metadata.get("per_size")}
        kw = {f.name: d.get(f.name) for f in fields if f.name in named}
        for f in fields:
            if f.metadata.get("per_size"):
                kw[f.name] = {k: v for k, v in d.items() if k not in named}
        return cls(**kw)

    def read(self) -> "Section":
        """This section in the form the claims and figures read: the same type, its
        values as ``analysis.json`` stores them."""
        return type(self).from_plain(plain(self))


@dataclass(frozen=True, kw_only=True)
class BySize(Section):
    """A section of one entry per size, stored as ``{str(D): entry}``.

    Attributes
    ----------
    sizes : dict
        ``{str(D): entry}`` (what an entry holds is the subclass's).
    """

    sizes: dict = per_size()
