"""The JSON-lines trace of MODEL.md section 10, and the configuration hash.

Engine-neutral: plain Python on what any engine reports.  The reference
engine hashes its configuration with :func:`config_sha256`; the fast engine
writes the same text from its bitmaps in compiled code
(:meth:`~tetrisdrag.engines.fast.FastEngine.config_sha256`), and the tests
hold the two to each other.
"""

from __future__ import annotations

import hashlib
import json

#: Lines of text hashed at a time (the text of a large bed is hundreds of megabytes).
CHUNK = 1 << 16


def config_lines(x, y, s) -> list[str]:
    """MODEL.md section 10's configuration text: one line ``"{x} {y} {s}\\n"`` per
    dimer, sorted by ``(y, x)``.

    Examples
    --------
    >>> config_lines([2, 0], [0, 0], [1, -1])
    ['0 0 -1\\n', '2 0 1\\n']
    """
    rows = sorted(zip((int(v) for v in y), (int(v) for v in x), (int(v) for v in s)))
    return [f"{a} {b} {c}\n" for b, a, c in rows]


def config_sha256(x, y, s, chunk: int = CHUNK) -> str:
    """SHA-256 (hex) of :func:`config_lines`' text, hashed ``chunk`` lines at a time.

    Examples
    --------
    >>> h = config_sha256([2, 0], [0, 0], [1, -1])
    >>> h == hashlib.sha256(b"0 0 -1\\n2 0 1\\n").hexdigest()
    True
    """
    lines, step = config_lines(x, y, s), max(chunk, 1)
    h = hashlib.sha256()
    for i in range(0, len(lines), step):
        h.update("".join(lines[i:i + step]).encode())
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
