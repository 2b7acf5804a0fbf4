"""The fast engine: the kernels of :mod:`.kernels` behind the engine interface."""

from __future__ import annotations

import hashlib
import itertools

import numpy as np

from ...model import FREE, NOT_A_SITE, OBJECT, LatticeOverflow, Params, drive_path, \
    object_edges, push_vector
from ..base import Capabilities
from . import kernels as K
from . import loop, pcg

#: Bytes of configuration text hashed at a time (a large bed's is far larger).
HASH_CHUNK = 1 << 20

#: A transparent huge page (x86-64), and the size from which NumPy asks the
#: kernel for them (``madvise``) when it allocates.
HUGE_PAGE, NUMPY_HUGE_FROM = 1 << 21, 1 << 22

#: Arrays of words are put on huge pages from this many bytes together: a step
#: touches a few words of each of their rows, over many rows, and on 4 KiB
#: pages those spread over more pages than the processor's first-level
#: translation buffer holds (64 entries, 256 KiB).
HUGE_FROM = 1 << 19


def zeroed_words(sizes) -> tuple[np.ndarray, ...]:
    """Zeroed ``uint64`` arrays of ``sizes`` words, views of one buffer that starts
    on a huge page if they hold :data:`HUGE_FROM` bytes or more (else apart).

    Where the system gives no huge pages (``transparent_hugepage`` ``never``) the
    buffer is ordinary memory; the arrays are the same either way.  Pages never
    written are never resident, so the padding costs address space, not memory.
    """
    total = 8 * sum(sizes)
    if total < HUGE_FROM:
        return tuple(np.zeros(n, np.uint64) for n in sizes)
    buf = np.zeros(max(total + HUGE_PAGE, NUMPY_HUGE_FROM + HUGE_PAGE) // 8, np.uint64)
    at = (-buf.ctypes.data % HUGE_PAGE) // 8
    out = []
    for n in sizes:
        out.append(buf[at:at + n])
        at += n
    return tuple(out)


class FastEngine:
    """Event-driven engine over bitmaps; same runs as the reference, bit for bit.

    The moves, taggings and lifts read and write three bits a site (covered;
    the lower site of a right- or left-leaning dimer) and the candidates' bit.
    With ``ids`` (the default) the engine also keeps every dimer's persistent
    identity, which observers, snapshots and checkpoints need; a run that only
    reports its records and configuration (``tetrisdrag trace``) does without,
    and then :meth:`configuration` lists the dimers by position and
    ``last_cluster``, ``last_moved``, :meth:`positions` and :meth:`occupancy`
    are not available.

    Memory: about 1/2 byte a site (the bitmaps, the candidates) and 8-16 bytes
    for each dimer of the largest cluster (the tagging list, grown by
    doubling); with ``ids``, 4 bytes more a site (``owner``) and 32 bytes a
    dimer (its record, its two ids, two per-step lists).

    With ``ids``, dimers are numbered inside by their position after
    deposition (rows, then columns), so that neighbours on the lattice are
    neighbours in memory: the deposition's own order is shuffled within each
    row, which would spread a step's work over memory in proportion to the
    width.  ``ext[i]`` is the persistent id (deposition order, as in MODEL.md)
    of internal dimer ``i``; everything this class returns speaks persistent ids.

    It implements :class:`~tetrisdrag.engines.base.Engine` and
    :class:`~tetrisdrag.engines.base.Batching`.
    """

    name = "fast"
    capabilities = Capabilities(batches=True, untracked=True)

    def __init__(self, params: Params, rng: np.random.Generator, *, deposit: bool = True,
                 ids: bool = True):
        self.p = params
        self.rng = rng
        self._rs = np.empty(4, np.uint64)  # the kernels' copy of its state: pcg.load, pcg.store
        self.tracks_ids = ids
        W, H = params.W, params.H
        self.W, self.H = W, H
        self.xc, self.yc = params.xc, params.yc0
        self.X = self.Y = 0  # the drive's progress: total displacement, X not mod W
        self.obj_off = params.offsets()
        self._edges = {}  # push vector -> the object's edges for it (object_edges)
        self.obj_top = int(self.obj_off[:, 1].max())
        self.obj_bot = int(self.obj_off[:, 1].min())
        # The bitmaps and the candidates (:mod:`.kernels`), in one buffer.  The
        # layout's sizes come from the kernels' own functions run by Python
        # (``py_func``), which loads no compiled code for them.
        NW, NS = K.words.py_func(W)
        self.R = K.row_bits.py_func(W)  # the sites' row stride
        rows = K.rows_allocated(H)
        sizes = (K.site_words(W, H),) * 3 + (rows * NW, rows * NS, (rows + 63) // 64)
        words = zeroed_words(sizes)
        self.bits, self.cands = words[:3], words[3:]
        # Untracked, the kernels get empty id arrays they never touch.
        self.owner = np.full(H * self.R if ids else 0, FREE, dtype=np.int32)
        self._place_object()
        self.h_s = 0.0
        self.record_lifted = False  # keep lifted_positions(): costs a copy of the cluster
        self._lifted = np.zeros((0, 3), np.int32)
        self.event = 0  # the last id handed to a relaxation
        if deposit:
            self._deposit()
        else:
            self._records(np.zeros(0, np.int32), np.zeros(0, np.int32), np.zeros(0, np.int32))

    def _place_object(self):
        x = (self.xc + self.obj_off[:, 0]) % self.W
        i = (self.yc + self.obj_off[:, 1]) * self.R + x // 2
        occ = self.bits[0]
        np.bitwise_or.at(occ, i // 64, np.uint64(1) << (i % 64).astype(np.uint64))
        if self.tracks_ids:
            self.owner[i] = OBJECT

    def _deposit(self):
        """MODEL.md section 5's deposition; with ids, numbered by position in the kernel."""
        W2 = self.W // 2
        # Each dimer covers 2 sites of rows <= H0.
        cap = (self.p.H0 + 1) * W2 // 2 if self.tracks_ids else 0
        # np.empty: pages the bed does not fill are never touched, so never resident.
        dim = np.empty(cap * K.N_FIELDS, np.int32)
        ext, int_of = np.empty(cap, np.int32), np.empty(cap, np.int32)
        n = K.deposit(self.bits, self.W, self.p.H0, self.p.p_right, pcg.load(self.rng, self._rs),
                      np.empty(W2, np.int64), self.tracks_ids, self.owner, dim, ext, int_of,
                      np.empty(W2, np.int32))
        pcg.store(self._rs, self.rng)
        self._index(n, dim[:n * K.N_FIELDS], ext[:n], int_of[:n])

    def _records(self, x, y, s):
        """Take the dimers ``x, y, s`` (by persistent id), numbered by position."""
        n = len(x)
        K.load_dimers(self.bits, x, y, s, self.W)
        if not self.tracks_ids:
            return self._index(n, *(np.zeros(0, np.int32) for _ in range(3)))
        order = np.lexsort((x, y))
        int_of = np.empty(n, np.int32)
        int_of[order] = np.arange(n, dtype=np.int32)
        dim = np.full((n, K.N_FIELDS), -1, dtype=np.int32)
        dim[:, K.X], dim[:, K.Y], dim[:, K.S] = x[order], y[order], s[order]
        K.cover_all(self.owner, dim.reshape(-1), n, self.W)
        self._index(n, dim.reshape(-1), order.astype(np.int32), int_of)

    def _index(self, n, flat, ext, int_of):
        """Adopt ``n`` dimers (records ``flat``, ids ``ext``, inverse ``int_of``);
        find the movable."""
        m = n if self.tracks_ids else 0
        self._n = n
        self.flat, self.ext, self.int_of = flat, ext, int_of
        self.dim = flat.reshape(m, K.N_FIELDS)
        self.tagged = np.empty(1024, np.int64)  # the cluster's dimers (K.tag), while a step runs
        self.cluster = np.zeros(m, np.int32)
        self.n_cluster = 0
        self.moved = np.zeros(m, np.int32)
        self.n_moved = 0
        self.buf = np.zeros(self.W // 2, np.int32)
        K.add_movable(self.bits, self.cands, self.W)

    @property
    def ids(self):
        return self.owner, self.flat, self.moved

    def _next_event(self) -> int:
        self.event += 1
        return self.event

    @property
    def n(self) -> int:
        return self._n

    def _need_ids(self, what):
        if not self.tracks_ids:
            raise RuntimeError(f"{what} needs the dimers' ids, which this run does not keep "
                               f"(made with ids=False)")

    # -- the engine interface ----------------------------------------------

    def settle(self):
        moves, sweeps = self.relax(None)
        self.h_s = int(K.column_tops(self.bits, self.W).sum()) / self.W
        return moves, sweeps

    def relax(self, max_sweeps):
        moves, sweeps, self.n_moved = K.relax(
            self.bits, self.cands, self.tracks_ids, self.ids, self.W, self.H,
            0 if max_sweeps is None else max_sweeps, pcg.load(self.rng, self._rs), self.buf,
            self._next_event())
        pcg.store(self._rs, self.rng)
        return moves, sweeps

    def edges(self, v):
        """The object's edges ``(O \\ (O + v), (O + v) \\ O)`` for push ``v``, made once."""
        e = self._edges.get(v)
        if e is None:
            e = self._edges[v] = object_edges(self.obj_off, v)
        return e

    def step(self, k, max_sweeps=None):
        xc, yc = self.xc, self.yc
        z = self.h_s - (yc + self.obj_top)
        vx, vy = v = push_vector(*self.p.drive, self.X, self.Y)
        freed_off, new_off = self.edges(v)
        n, top = K.tag(self.bits, self.W, self.H, xc, yc, new_off, vx, vy, self.tagged)
        while n > len(self.tagged):  # grown as clusters grow, not sized for the whole bed
            K.untag(self.bits, self.W, self.tagged, n)
            self.tagged = np.empty(2 * n, np.int64)
            n, top = K.tag(self.bits, self.W, self.H, xc, yc, new_off, vx, vy, self.tagged)
        top = max(top, yc + self.obj_top + vy)
        if top >= self.H:
            K.untag(self.bits, self.W, self.tagged, n)
            raise LatticeOverflow(k, self.H, top + 1)
        K.lift(self.bits, self.cands, self.tracks_ids, self.ids, self.cluster, self.W, self.H,
               xc, yc, freed_off, new_off, vx, vy, self.tagged, n)
        self.n_cluster = n
        if self.record_lifted:
            self._lifted = self.dim[self.cluster[:n]][:, [K.X, K.Y, K.S]]
        self.xc, self.yc = (xc + vx) % self.W, yc + vy
        self.X, self.Y = self.X + vx, self.Y + vy
        moves, sweeps = self.relax(max_sweeps)
        return xc, yc, z, n, moves, sweeps, self.yc + self.obj_bot > self.h_s

    def steps(self, k, n, max_sweeps=None, budget=1 << 22):
        """Up to ``n`` steps from step ``k`` in one compiled call (:func:`.loop.run_steps`).

        The same steps as ``n`` calls of :meth:`step`; they stop early when the
        object leaves the bed or once they have processed ``budget`` dimers
        (tagged plus moved).  Not with ``record_lifted``: only the last step's
        cluster and moved dimers are kept.

        Returns
        -------
        rows : list of tuple
            ``(xc, yc, z, F, moves, sweeps, finished)`` per step, as :meth:`step`.
        overflow : LatticeOverflow or None
            The step after the last row would overflow; nothing of it is done.
        """
        path = itertools.islice(drive_path(*self.p.drive, self.X, self.Y), n)
        push = np.array([(vx, vy) for vx, vy, _, _ in path], dtype=np.int64).reshape(-1, 2)
        vectors = list(dict.fromkeys(map(tuple, push.tolist())))  # at most two per drive
        which = np.array([vectors.index(v) for v in map(tuple, push.tolist())], dtype=np.int64)
        edges = tuple(a for v in vectors * (2 // len(vectors)) for a in self.edges(v))
        out = np.zeros((len(push), 5), np.int64)
        made, why, top, xc, yc, self.event, n_cluster, n_moved, self.tagged = \
            loop.run_steps(self.bits, self.cands, self.tracks_ids, self.ids, self.cluster, self.W,
                           self.H, self.xc, self.yc, self.h_s, self.obj_top, self.obj_bot, push,
                           which, edges, 0 if max_sweeps is None else max_sweeps, budget,
                           pcg.load(self.rng, self._rs), self.buf, self.event, self.tagged, out)
        pcg.store(self._rs, self.rng)
        self.xc, self.yc = int(xc), int(yc)
        if made:  # else a refused step: the last cluster and moved dimers stay
            self.n_cluster, self.n_moved = int(n_cluster), int(n_moved)
        self.X += int(push[:made, 0].sum())
        self.Y += int(push[:made, 1].sum())
        rows = [(int(r[loop.XC]), int(r[loop.YC]), self.h_s - (int(r[loop.YC]) + self.obj_top),
                 int(r[loop.F]), int(r[loop.MOVES]), int(r[loop.SWEEPS]), False)
                for r in out[:made]]
        if why == loop.LEFT_BED:
            rows[-1] = rows[-1][:-1] + (True,)
        overflow = LatticeOverflow(k + made, self.H, int(top) + 1) if why == loop.OVERFLOW else None
        return rows, overflow

    @property
    def last_cluster(self):
        self._need_ids("last_cluster")
        return np.sort(self.ext[self.cluster[:self.n_cluster]])

    def lifted_positions(self):
        """``x, y, s`` of ``last_cluster`` (same order) right after the lift, before relaxing."""
        rec = self._lifted[np.argsort(self.ext[self.cluster[:self.n_cluster]])]
        return rec[:, 0], rec[:, 1], rec[:, 2]

    @property
    def last_moved(self):
        self._need_ids("last_moved")
        return np.sort(self.ext[self.moved[:self.n_moved]])

    def configuration(self):
        """``x, y, s`` by persistent id (with ids), else by row, then column."""
        if not self.tracks_ids:
            return K.lower_sites(self.bits, self.W, self.n)
        out = tuple(np.empty(self.n, np.int32) for _ in range(3))
        for a, field in zip(out, (K.X, K.Y, K.S)):
            a[self.ext] = self.dim[:, field]
        return out

    def config_sha256(self, chunk: int = HASH_CHUNK) -> str:
        """MODEL.md section 10's ``config_sha256``, written from the bitmaps in
        ``(y, x)`` order (no sort), about ``chunk`` bytes at a time."""
        h = hashlib.sha256()
        buf = np.empty(max(chunk, 64 * K.MAX_LINE), np.uint8)  # a word's lines at least
        w = 0
        while w < len(self.bits[1]):
            w, nbytes = K.config_text_bits(self.bits, self.W, w, buf)
            h.update(buf[:nbytes])
        return h.hexdigest()

    def positions(self, ids):
        self._need_ids("positions")
        rec = self.dim[self.int_of[ids]]
        return rec[:, K.X], rec[:, K.Y], rec[:, K.S]

    def occupancy(self, window=None):
        self._need_ids("occupancy")
        W, H = self.W, self.H
        x0, x1, y0, y1 = (0, W, 0, H) if window is None else window
        ys = np.arange(y0, y1)[:, None]
        xs = np.arange(x0, x1)[None, :] % W
        grid = self.owner[ys * self.R + xs // 2]
        covered = grid >= 0
        grid[covered] = self.ext[grid[covered] >> 2]
        grid[(xs + ys) % 2 == 1] = NOT_A_SITE
        return grid

    def column_tops(self, cols, start):
        return K.column_tops_from(self.bits, self.W, np.asarray(cols, np.int64),
                                  np.asarray(start, np.int64))

    def load(self, x, y, s, xc, yc, X, Y, h_s, last_cluster=(), last_moved=()):
        self.xc, self.yc, self.X, self.Y, self.h_s = int(xc), int(yc), int(X), int(Y), float(h_s)
        self.owner[:] = FREE
        for b in self.bits + self.cands:
            b[:] = 0
        self._place_object()
        self._records(*(np.asarray(a, dtype=np.int32) for a in (x, y, s)))
        if not self.tracks_ids:
            return
        self.n_cluster, self.n_moved = len(last_cluster), len(last_moved)
        self.cluster[:self.n_cluster] = self.int_of[np.asarray(last_cluster, dtype=np.int64)]
        self.moved[:self.n_moved] = self.int_of[np.asarray(last_moved, dtype=np.int64)]
