"""The JSON-lines trace of MODEL.md section 10, and the configuration hash."""

from __future__ import annotations

import hashlib
import json

import numpy as np

from .engines.fast.kernels import MAX_LINE, config_text, row_major_order

#: Bytes of text hashed at a time (the text of a large bed is larger).
CHUNK = 1 << 20


def config_sha256(x: np.ndarray, y: np.ndarray, s: np.ndarray, chunk: int = CHUNK) -> str:
    """SHA-256 of the lines ``"{x} {y} {s}\\n"`` sorted by ``(y, x)``.

    The text is written ``chunk`` bytes at a time by compiled code and never
    held whole (a large bed's is hundreds of megabytes).

    Examples
    --------
    >>> import numpy as np
    >>> h = config_sha256(np.array([2, 0]), np.array([0, 0]), np.array([1, -1]))
    >>> h == hashlib.sha256(b"0 0 -1\\n2 0 1\\n").hexdigest()
    True
    """
    x, y, s = (np.ascontiguousarray(a, dtype=np.int64) for a in (x, y, s))
    order = row_major_order(x, y)
    h = hashlib.sha256()
    buf = np.empty(max(chunk, MAX_LINE), np.uint8)
    i = 0
    while i < len(order):
        i, nbytes = config_text(x, y, s, order, i, buf)
        h.update(buf[:nbytes])
    return h.hexdigest()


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
