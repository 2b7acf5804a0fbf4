"""The CF conventions' metadata of the results files: one place for units and references.

Units are UDUNITS strings, as CF requires.  A lattice position (a row or a
column) and a count (dimers, moves, sweeps, sites) are pure numbers: the
model's lattice spacing has no physical size, so neither has a unit but
``"1"``; what the number counts, and along which axis, is in ``long_name``
("... in lattice rows").  A made-up unit such as ``"lattice rows"`` would
say the same to a reader but no units library parses it.

Examples
--------
>>> rows("depth of the object's top")
{'long_name': "depth of the object's top, in lattice rows", 'units': '1'}
>>> count("dimers lifted")["units"]
'1'
"""

from __future__ import annotations

#: The CF version the files follow.
CONVENTIONS = "CF-1.11"

#: The paper the model is from; ``%s`` is the protocol's number.
REFERENCES = ("T. M. Kott and S. Boettcher, \"Tetris Model for Granular Drag\" (the model); "
              "MODEL.md, protocol %s (its exact definition, which tetrisdrag implements)")

#: Dimensionless, for UDUNITS.
DIMENSIONLESS = "1"


def rows(long_name: str, **attrs) -> dict:
    """Attributes of a row coordinate or height: in lattice rows, unit ``"1"``."""
    return {"long_name": f"{long_name}, in lattice rows", "units": DIMENSIONLESS, **attrs}


def columns(long_name: str, **attrs) -> dict:
    """Attributes of a column coordinate or offset: in lattice columns, unit ``"1"``."""
    return {"long_name": f"{long_name}, in lattice columns", "units": DIMENSIONLESS, **attrs}


def count(long_name: str, **attrs) -> dict:
    """Attributes of a count or an index: unit ``"1"``, what it counts in ``long_name``."""
    return {"long_name": long_name, "units": DIMENSIONLESS, **attrs}
