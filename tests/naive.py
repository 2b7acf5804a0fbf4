"""Small, obviously-correct oracles, written from MODEL.md alone.

Nothing here imports tetrisdrag: these are what the engines' kernels and the
model's geometry are checked against.  Sites are ``(x, y)`` tuples; an
occupancy is a dict ``site -> owner`` (a dimer id ``>= 0`` or ``OBJ``).
"""

from __future__ import annotations

import random

OBJ = "object"

#: MODEL.md section 2's falling moves in priority order: (code, vector as a function of s).
#: Codes as in engines/fast/kernels.py: 1 drop, 2 slide along, 3 slide across, 0 none.
MOVES = ((1, lambda s: (0, -2)), (2, lambda s: (-s, -1)), (3, lambda s: (s, -1)))


def periodic_distance(a: int, b: int, W: int) -> int:
    d = (a - b) % W
    return min(d, W - d)


def diamond_sites(xc: int, yc: int, D: int, W: int) -> set:
    """Every lattice site with ``|dx| + |y - yc| <= D`` (``dx`` periodic), by brute force."""
    return {(x, y) for y in range(yc - D, yc + D + 1) for x in range(W)
            if (x + y) % 2 == 0 and periodic_distance(x, xc, W) + abs(y - yc) <= D}


#: MODEL.md section 3's shapes: whether an offset ``(|dx|, dy)`` is inside, for size D.
#: A shape is one entry: its start row and its sites follow (:func:`start_yc`).
SHAPES = {"diamond": lambda dx, dy, D: dx + abs(dy) <= D,
          "disk": lambda dx, dy, D: dx * dx + dy * dy <= D * D,
          "plate": lambda dx, dy, D: dx <= D and 0 <= dy <= 1}


def shape_sites(shape: str, xc: int, yc: int, D: int, W: int) -> set:
    """Every lattice site whose offset from ``(xc, yc)`` is inside ``shape`` (``dx``
    periodic), by brute force over the rows that a shape ``2D + 1`` high can reach."""
    return {(x, y) for y in range(yc - 2 * D, yc + 2 * D + 1) for x in range(W)
            if (x + y) % 2 == 0 and y >= 0 and SHAPES[shape](periodic_distance(x, xc, W), y - yc, D)}


def start_yc(shape: str, D: int) -> int:
    """MODEL.md section 3's start row: the one that puts the lowest site of the centre
    column, ``(xc, 0)``, on row 0; by brute force from the shape's test."""
    return max(t for t in range(2 * D + 1) if SHAPES[shape](0, -t, D))


def start_xc(W: int) -> int:
    """MODEL.md section 3: ``W/2`` if even, else ``W/2 + 1``."""
    return W // 2 if (W // 2) % 2 == 0 else W // 2 + 1


def dimer_sites(x, y, s, W):
    return [(x % W, y), ((x + s) % W, y + 1)]


def occupancy(x, y, s, W, object_sites=()) -> dict:
    """``site -> owner``; raises if a site is covered twice."""
    occ = {site: OBJ for site in object_sites}
    for d, (a, b, c) in enumerate(zip(x, y, s)):
        for site in dimer_sites(int(a), int(b), int(c), W):
            if site in occ:
                raise ValueError(f"site {site} covered twice")
            occ[site] = d
    return occ


def is_free(occ, x, y, W):
    return y >= 0 and (x % W, y) not in occ


def first_move(occ, x, y, s, W) -> int:
    """The code of the first allowed falling move (0 if none), from the table literally."""
    own = set(dimer_sites(x, y, s, W))
    for code, vec in MOVES:
        mx, my = vec(s)
        targets = [((sx + mx) % W, sy + my) for sx, sy in own]
        if all(t in own or is_free(occ, *t, W) for t in targets):
            return code
    return 0


def movable(occ, x, y, s, W) -> list[bool]:
    return [first_move(occ, int(a), int(b), int(c), W) != 0 for a, b, c in zip(x, y, s)]


def tag(occ, x, y, s, object_sites, W, push=(0, 2)) -> list[int]:
    """MODEL.md 7.2 by fixed-point iteration (no queue): the sorted cluster ids."""
    obj = set(object_sites)
    start = {((a + push[0]) % W, b + push[1]) for a, b in obj} - obj
    tagged = {occ[site] for site in start if isinstance(occ.get(site), int)}
    while True:
        more = set(tagged)
        for d in tagged:
            for a, b in dimer_sites(int(x[d]), int(y[d]), int(s[d]), W):
                o = occ.get(((a + push[0]) % W, b + push[1]))
                if isinstance(o, int):
                    more.add(o)
        if more == tagged:
            return sorted(tagged)
        tagged = more


def column_tops(x, y, s, W) -> list[int]:
    """Per column, 1 + the highest covered row (0 if none)."""
    top = [0] * W
    for a, b, c in zip(x, y, s):
        for sx, sy in dimer_sites(int(a), int(b), int(c), W):
            top[sx] = max(top[sx], sy + 1)
    return top


def shuffle(a: list, rng) -> None:
    """MODEL.md section 4's shuffle, literally."""
    for i in range(len(a) - 1, 0, -1):
        j = int(rng.random() * (i + 1))
        a[i], a[j] = a[j], a[i]


def random_packing(W, H, object_sites, n_tries, seed, max_row=None):
    """Dimers dropped at random free places (not a physical bed: many are movable).

    Returns int lists ``x, y, s``; no site is covered twice, nothing is at ``y >= H``.
    """
    r = random.Random(seed)
    occ = {site: OBJ for site in object_sites}
    xs, ys, ss = [], [], []
    top = H - 2 if max_row is None else min(max_row, H - 2)
    for _ in range(n_tries):
        yy = r.randint(0, top)
        xx = r.randrange(yy % 2, W, 2)
        sv = r.choice((1, -1))
        sites = dimer_sites(xx, yy, sv, W)
        if all(st not in occ for st in sites):
            for st in sites:
                occ[st] = len(xs)
            xs.append(xx)
            ys.append(yy)
            ss.append(sv)
    return xs, ys, ss


def column_top_below(occ, x, start) -> int:
    """1 + the highest row ``<= start`` of column ``x`` covered by a dimer (0 if none)."""
    for y in range(start, -1, -1):
        if isinstance(occ.get((x, y)), int):
            return y + 1
    return 0
