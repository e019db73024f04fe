"""The contact tables' two per-point evaluations compiled (numba, cached on disk), for the
compiled engine: the plate deck's interpolation rows (``bridge_ffrf.deck.DeckInterpolator.rows``)
and a road path's elevation and slope (``scenarios.road.Road.surface``: its cubic Hermite spline,
evaluated as ``scipy.interpolate.PPoly`` evaluates it).

Each is the same arithmetic, operation for operation and in the same order, as the numpy and
scipy code it replaces (no fast-math licences here: no reassociation, no fused multiply-add), so
the tables are bit-identical (``tests/test_stream_speed.py`` compares them with
``np.array_equal``); what changes is that a window's tables take one pass over its points
instead of some forty numpy passes and a spline call per path. ``TABLE_KERNELS`` is what
``scenarios.crossing.prepare`` takes (``ContactTables(..., kernels=...)``). ``exit_steps`` reads
the deck rows for the step from which each vehicle is past the deck (``block_loop``).

The spline: for x clipped to the grid, the interval i with x_i <= x < x_(i+1) (the last one at
the grid's end), s = x - x_i and, with the interval's coefficients c_0 .. c_3 (highest power
first), z = c_3 + c_2 s + c_1 s^2 + c_0 s^3 and dz/dx = c_2 + 2 c_1 s + 3 c_0 s^2, summed in
that order with the powers formed as s, s*s, (s*s)*s (scipy's ``evaluate_poly1``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from bridge_ffrf.deck import DeckRows


@njit(cache=True)
def _plate_rows(xs, ys, grid, x, y, nodes, w, dw):
    """The plate deck's bilinear rows at (x, y) (``DeckInterpolator.rows``, kind ``"plate"``)."""
    nx, ny = xs.shape[0], ys.shape[0]
    for p in range(x.shape[0]):
        i = min(max(np.searchsorted(xs, x[p], side="right") - 1, 0), nx - 2)
        j = min(max(np.searchsorted(ys, y[p], side="right") - 1, 0), ny - 2)
        hx = xs[i + 1] - xs[i]
        s = (x[p] - xs[i]) / hx
        t = (y[p] - ys[j]) / (ys[j + 1] - ys[j])
        u, v = 1 - s, 1 - t
        nodes[p, 0], nodes[p, 1], nodes[p, 2], nodes[p, 3] = (
            grid[i, j],
            grid[i + 1, j],
            grid[i + 1, j + 1],
            grid[i, j + 1],
        )
        if xs[0] <= x[p] <= xs[nx - 1]:
            w[p, 0], w[p, 1], w[p, 2], w[p, 3] = u * v, s * v, s * t, u * t
            dw[p, 0], dw[p, 1], dw[p, 2], dw[p, 3] = (-v) / hx, v / hx, t / hx, (-t) / hx


@njit(cache=True)
def _surface(knots, c, path, x, z, dz):
    """Elevation and slope at x (n_t, n_w), clipped, of the spline of knots ``knots`` and
    coefficients ``c[path[col]]`` (4, n - 1) for each column; each column's interval found from the
    one before (a wheel moves on steadily)."""
    lo, hi, n = knots[0], knots[knots.shape[0] - 1], knots.shape[0]
    for col in range(x.shape[1]):
        i, k = -1, path[col]
        for p in range(x.shape[0]):
            xc = min(max(x[p, col], lo), hi)
            if i < 0:
                i = min(np.searchsorted(knots, xc, side="right") - 1, n - 2)
            while i < n - 2 and xc >= knots[i + 1]:  # the interval with knots[i] <= xc < knots[i + 1]
                i += 1
            while i > 0 and xc < knots[i]:
                i -= 1
            s = xc - knots[i]
            s2 = s * s
            c0, c1, c2, c3 = c[k, 0, i], c[k, 1, i], c[k, 2, i], c[k, 3, i]
            z[p, col] = (((c3 * 1.0) * 1.0 + (c2 * s) * 1.0) + (c1 * s2) * 1.0) + (c0 * (s2 * s)) * 1.0
            dz[p, col] = ((c2 * 1.0) * 1.0 + (c1 * s) * 2.0) + (c0 * s2) * 3.0


@njit(cache=True)
def _wheel_columns(nodes, dofs, weights, lookup, influence, out):
    """out[p] = sum over the point's entries of weight * influence[load DOF], from zero and in the
    order of their load DOFs (``lookup[node, dof]``), the entries of zero weight left out (the sparse
    product's sums); 1 where a point has two entries on one load DOF (``out`` unfinished), 2 where
    an entry of nonzero weight has none (-1 in ``lookup``), else 0."""
    k = nodes.shape[1]
    order, cols = np.empty(k, np.int64), np.empty(k, np.int64)
    for p in range(nodes.shape[0]):
        m = 0
        for e in range(k):  # insertion sort of the used entries by load DOF
            if weights[p, e] != 0.0:
                col = lookup[nodes[p, e], dofs[p, e]]
                if col < 0:
                    return 2
                a = m
                while a > 0 and cols[a - 1] >= col:
                    if cols[a - 1] == col:
                        return 1
                    order[a], cols[a] = order[a - 1], cols[a - 1]
                    a -= 1
                order[a], cols[a] = e, col
                m += 1
        for a in range(m):
            w, row = weights[p, order[a]], cols[a]
            for j in range(influence.shape[1]):
                out[p, j] += w * influence[row, j]
    return 0


class TableKernels:
    """``deck_rows(deck, x, y)`` and ``road_surface(road, x, track)``: compiled where the deck is a
    plate and the road has no bumps, the library's own code otherwise (the same numbers); and
    ``wheel_columns``, the force channels' sparse product at the wheels."""

    def __init__(self) -> None:
        self._stacked: dict = {}  # the last road, its knots and its paths' spline coefficients

    def deck_rows(self, deck, x: np.ndarray, y: np.ndarray) -> DeckRows:
        if deck.kind != "plate":
            return deck.rows(x, y)
        x, y = np.ascontiguousarray(x, dtype=float), np.ascontiguousarray(np.broadcast_to(y, x.shape), dtype=float)
        n = len(x)
        nodes, w, dw = np.zeros((n, 4), np.int64), np.zeros((n, 4)), np.zeros((n, 4))
        _plate_rows(deck.xs, deck.ys, np.ascontiguousarray(deck.grid, dtype=np.int64), x, y, nodes, w, dw)
        return DeckRows(nodes, np.full((n, 4), 2, np.int64), w, dw)

    def road_surface(self, road, x: np.ndarray, track: str) -> tuple[np.ndarray, np.ndarray]:
        """``road.surface(x, track)``."""
        points = np.asarray(x, dtype=float).reshape(np.shape(x)[0] if np.ndim(x) else 1, -1)
        z, dz = self.road_tables(road, points, (track,) * points.shape[1])
        return z.reshape(np.shape(x)), dz.reshape(np.shape(x))

    def road_tables(self, road, x: np.ndarray, tracks) -> tuple[np.ndarray, np.ndarray]:
        """Elevation and slope (n_t, n_w) of each column of x (n_t, n_w) [m] on its path ``tracks``
        (``Road.surface`` column by column, in one pass)."""
        x = np.ascontiguousarray(x, dtype=float)
        if road.bumps:
            z, dz = np.zeros_like(x), np.zeros_like(x)
            for j, track in enumerate(tracks):
                z[:, j], dz[:, j] = road.surface(x[:, j], track)
            return z, dz
        names = list(dict.fromkeys(tracks))  # x and each path checked as Road.surface checks them
        road.spline(x, names[0])
        for name in names[1:]:
            road.spline(x[:1, :1], name)
        if self._stacked.get("road") is not road:  # every path's coefficients, stacked once per road
            splines = [road.spline(x[:1, :1], name) for name in road.paths]
            if not all(np.array_equal(s.x, splines[0].x) for s in splines):  # not a Road's: one grid
                raise ValueError("road_tables: the road's paths have different grids")
            self._stacked = {"road": road, "knots": np.ascontiguousarray(splines[0].x, dtype=float),
                             "c": np.ascontiguousarray(np.stack([s.c for s in splines]), dtype=float)}  # fmt: skip
        path = np.array([road.paths.index(t) for t in tracks], dtype=np.int64)
        z, dz = np.empty_like(x), np.empty_like(x)
        _surface(self._stacked["knots"], self._stacked["c"], path, x, z, dz)
        return z, dz

    def wheel_columns(self, rows, lookup: np.ndarray, influence: np.ndarray) -> np.ndarray | None:
        """The sparse product ``W @ influence`` of the rows' weights on their load DOFs
        (``lookup[node, dof]``; ``scenarios.crossing.forces``), point by point (n_points, n_columns);
        None where a point has two entries on one DOF (none on a plate or beam deck: the sparse
        product then). ``RuntimeError`` where an entry of nonzero weight has no load DOF."""
        c = np.ascontiguousarray
        out = np.zeros((len(rows.nodes), influence.shape[1]))
        arrays = (c(rows.nodes, dtype=np.int64), c(rows.dofs, dtype=np.int64), c(rows.weights, dtype=float))
        status = _wheel_columns(*arrays, c(lookup, dtype=np.int64), c(influence, dtype=float), out)
        if status == 2:
            raise RuntimeError("a wheel loads a DOF without static element forces (internal error)")
        return out if status == 0 else None


#: The kernels the compiled engine hands to ``prepare``.
TABLE_KERNELS = TableKernels()


@njit(cache=True)
def exit_steps(wts, dwts, wheel_start, past_end, past_start):
    """Each vehicle's ``exit_step`` (``block_loop.integrate_blocks``): the step after its last with a tyre on
    the deck (a non-zero deck row weight ``wts`` or ``dwts``, (n_t, n_w, k)) if every tyre of it is
    past the deck's far end at the run's end (``past_end``, (n_w,) bool); 0 if it is past already
    at the start (``past_start``) and never on the deck; n_t otherwise."""
    nt, nv = wts.shape[0], wheel_start.shape[0] - 1
    out = np.full(nv, nt, np.int64)
    for v in range(nv):
        w0, w1 = wheel_start[v], wheel_start[v + 1]
        if w1 == w0:
            continue
        gone, before = True, True
        for w in range(w0, w1):
            gone = gone and past_end[w]
            before = before and past_start[w]
        if not gone:
            continue
        last = -1
        for n in range(nt - 1, -1, -1):
            for w in range(w0, w1):
                for i in range(wts.shape[2]):
                    if wts[n, w, i] != 0.0 or dwts[n, w, i] != 0.0:
                        last = n
            if last >= 0:
                break
        if last >= 0:
            out[v] = last + 1
        elif before:
            out[v] = 0
    return out
