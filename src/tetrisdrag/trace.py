"""The JSON-lines trace of MODEL.md section 10, and the configuration hash."""

from __future__ import annotations

import hashlib
import json

import numpy as np


def config_sha256(x: np.ndarray, y: np.ndarray, s: np.ndarray) -> str:
    """SHA-256 of the lines ``"{x} {y} {s}\\n"`` sorted by ``(y, x)``.

    Examples
    --------
    >>> import numpy as np
    >>> h = config_sha256(np.array([2, 0]), np.array([0, 0]), np.array([1, -1]))
    >>> h == hashlib.sha256(b"0 0 -1\\n2 0 1\\n").hexdigest()
    True
    """
    order = np.lexsort((x, y))
    text = "".join(f"{int(x[i])} {int(y[i])} {int(s[i])}\n" for i in order)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def settled_line(h_s, n_dimers, settle_moves, settle_sweeps, sha) -> str:
    return json.dumps({"kind": "settled", "h_s": float(h_s), "n_dimers": int(n_dimers),
                       "settle_moves": int(settle_moves), "settle_sweeps": int(settle_sweeps),
                       "config_sha256": sha})


def step_line(k, yc, z, F, moves, sweeps, xc=None) -> str:
    """A ``step`` line; ``xc`` is written unless None (MODEL.md section 10: runs
    whose shape or drive is not v1's carry it)."""
    line = {"kind": "step", "k": int(k)}
    if xc is not None:
        line["xc"] = int(xc)
    line.update(yc=int(yc), z=float(z), F=int(F), moves=int(moves), sweeps=int(sweeps))
    return json.dumps(line)


def final_line(sha, n_steps) -> str:
    return json.dumps({"kind": "final", "config_sha256": sha, "n_steps": int(n_steps)})


def error_line(k, message) -> str:
    return json.dumps({"kind": "error", "error": "LatticeOverflow", "k": int(k),
                       "message": message})
