"""The candidate zones of a damage's location: the change of a bridge's static flexibility on
the deck when the stiffness of a zone is lowered, for every zone of a given length along the
deck (``zone_changes``), and the change of the deflection under a vehicle's tyres it gives
(``deflection_under_tyres``; ``damage_locate`` fits those shapes).

The flexibility F[i, j] is the upward static deflection at deck point i under a unit upward load
at deck point j [m/N], of the FE model's full stiffness (no modal truncation): on a beam model at
its nodes (``flexibility``); on any deck at points (x, y) through the deck's shape functions
(``deck_flexibility``: ``bridge_ffrf.deck.DeckInterpolator``, the rows the crossing loads the
modal deck with, bilinear on a plate deck, Hermite and twist on a beam line), F = R^T K^-1 R with
R the rows as load vectors; symmetric by Maxwell-Betti. For a simply supported beam that lost a
share ``loss`` of EI over a zone Z, by virtual work (the beam is statically determinate, so its
moments do not change),

    dF(x, x') = loss / (1 - loss) / EI * integral over Z of m(s; x) m(s; x') ds,

m(s; x) the moment at s under a unit load at x (``closed_form_flexibility_change``, the tests'
oracle).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from bridge_ffrf import validation as v

#: The loss [-] of the candidate zones' templates (the fit scales them).
REFERENCE_LOSS = 0.2


def _deck_nodes(model):
    """Indices [-] and x [m] of the beam nodes of a ``beam_bridge`` model, along x."""
    if len(model.beam_nodes) == 0 or len(getattr(model, "shell_nodes", ())) > 0:
        raise ValueError(f"flexibility: {model.name!r} is not a beam model (bridge_ffrf.beam_bridge)")
    nodes = np.unique(model.beam_nodes)
    x = model.node_xyz[nodes, 0]
    order = np.argsort(x)
    return nodes[order], x[order]


def flexibility(model) -> tuple[np.ndarray, np.ndarray]:
    """(x [m] of the deck nodes, F [m/N]): F[i, j] the upward deflection at node i under a unit
    upward load at node j, of a beam model's finite elements."""
    import scipy.sparse.linalg as spla

    from bridge_ffrf.fe.assembly import assemble

    nodes, x = _deck_nodes(model)
    system = assemble(model)
    lu = spla.splu((system.T.T @ system.K @ system.T).tocsc())
    load = np.zeros((model.n_dofs, len(nodes)))
    load[6 * nodes + 2, np.arange(len(nodes))] = 1.0
    u = system.T @ lu.solve(np.asarray(system.T.T @ load))
    return x, u[6 * nodes + 2, :]


def closed_form_flexibility_change(x, span: float, EI: float, loss: float, zone, points: int = 2001) -> np.ndarray:
    """dF [m/N] of the module docstring at the points ``x`` [m] (every pair) of a simply supported
    beam of ``span`` [m] and bending stiffness ``EI`` [N m^2] that lost ``loss`` of it over ``zone``
    (the integral by the trapezoid rule over ``points`` points)."""
    x = np.asarray(x, float)
    s = np.linspace(zone[0], zone[1], points)

    def moment(at):  # (n_x, n_s): the moment at s under a unit load at x
        a, b = at[:, None], s[None, :]
        return np.where(b <= a, b * (span - a), a * (span - b)) / span

    m = moment(x)
    return loss / (1 - loss) / EI * np.trapezoid(m[:, None, :] * m[None, :, :], s, axis=-1)


def deflection_under_tyres(record, x, dF, lines=None) -> np.ndarray:
    """(n, n_tyres) [m]: the change of the static deflection under each tyre of ``record`` from
    every tyre's static load (module docstring), ``dF`` [m/N] on the points ``x`` [m] of one line
    (n_x, n_x), or, with ``lines`` (the index of each tyre's line, n_tyres), of several lines
    (n_lines * n_x, n_lines * n_x), line by line (``ZoneChanges``)."""
    from scipy.interpolate import RegularGridInterpolator

    loads = record.model.static_tyre_loads()
    tx = record.tyre_x
    n = len(x)
    line = np.zeros(tx.shape[1], int) if lines is None else np.asarray(lines, int)
    out = np.zeros_like(tx)
    for j in range(tx.shape[1]):
        for i in range(tx.shape[1]):
            block = dF[line[j] * n : (line[j] + 1) * n, line[i] * n : (line[i] + 1) * n]
            grid = RegularGridInterpolator((x, x), block, bounds_error=False, fill_value=0.0)
            out[:, j] -= loads[i] * grid(np.column_stack([tx[:, j], tx[:, i]]))
    return out


def deck_interpolator(model):
    """The deck's shape functions (``bridge_ffrf.deck.DeckInterpolator``) of an FE ``BridgeModel``:
    its shells (a plate deck) or its ``"deck"`` node set (a beam line), as ``reduce_bridge`` gives
    them to the modal model."""
    from bridge_ffrf.deck import DeckInterpolator
    from bridge_ffrf.reduction.reduction import deck_topology

    shells, line = deck_topology(model)
    deck = SimpleNamespace(node_xyz=model.node_xyz, deck_shells=shells, deck_line=line, deck_width=model.deck_width)
    return DeckInterpolator(deck)


def deck_flexibility(model, x, y) -> np.ndarray:
    """(n, n) [m/N]: the upward deflection at deck point i under a unit upward load at deck
    point j (module docstring) of the FE ``model``, the points at ``x`` [m] and ``y`` [m]
    (arrays of n, or y a scalar) on the deck.

    Raises
    ------
    ValueError
        For a point off the deck's length.
    """
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    from bridge_ffrf.fe.assembly import assemble

    x = np.atleast_1d(np.asarray(x, float))
    deck = deck_interpolator(model)
    lo, hi = deck.x_range
    if np.any((x < lo) | (x > hi)):
        raise ValueError(
            f"deck_flexibility: points at x {x.min():g} .. {x.max():g} m, off the deck ({lo:g} .. {hi:g} m)"
        )
    y_all = np.broadcast_to(np.asarray(y, float), x.shape)
    y_lo, y_hi = deck.y_range
    if np.any((y_all < y_lo - 1e-9) | (y_all > y_hi + 1e-9)):
        raise ValueError(
            f"deck_flexibility: points at y {y_all.min():g} .. {y_all.max():g} m, off the deck's width "
            f"({y_lo:g} .. {y_hi:g} m)"
        )
    rows = deck.rows(x, y)
    cols = np.repeat(np.arange(len(x)), rows.nodes.shape[1])
    R = sp.csc_matrix(
        (rows.weights.ravel(), ((6 * rows.nodes + rows.dofs).ravel(), cols)), shape=(model.n_dofs, len(x))
    )
    system = assemble(model)
    lu = spla.splu((system.T.T @ system.K @ system.T).tocsc())
    q = lu.solve(np.asarray((system.T.T @ R).todense()))
    return np.asarray(R.T @ (system.T @ q))


def candidate_centres(span: float, length: float, step: float) -> np.ndarray:
    """[m] the centres of zones of ``length`` [m] that fit on the ``span`` [m], ``step`` [m] apart."""
    v.positive("candidate_centres", "length", length, "m")
    v.positive("candidate_centres", "step", step, "m")
    if length >= span:
        raise ValueError(f"candidate_centres: length {length:g} m must be below the span {span:g} m")
    n = int(np.floor((span - length) / step + 1e-9)) + 1
    return length / 2 + step * np.arange(n)


@dataclass(frozen=True, eq=False)
class ZoneChanges:
    """The flexibility change of every candidate zone of one bridge (``zone_changes``): ``x``
    [m] the points along each line, ``lines`` [m] the lines' y (``None``: a beam's one line, every
    tyre on it), zone ``centres`` [m] and ``length`` [m], ``changes`` (n_centres, n, n) [m/N] at
    ``REFERENCE_LOSS`` (``deflection_under_tyres``'s ``dF``)."""

    x: np.ndarray
    lines: np.ndarray | None
    centres: np.ndarray
    length: float
    changes: np.ndarray

    def tyre_lines(self, record, lane_y: float = 0.0):
        """The index of each tyre's line of ``record`` driven with its centre at ``lane_y`` [m]
        (``None`` on a beam's one line)."""
        if self.lines is None:
            return None
        out = []
        for t in record.model.tyres:
            at = np.flatnonzero(np.isclose(self.lines, lane_y + t.y, rtol=0.0, atol=1e-9))
            if len(at) == 0:
                raise ValueError(f"ZoneChanges: no line at y {lane_y + t.y:g} m (lines {list(self.lines)})")
            out.append(int(at[0]))
        return np.array(out)


def zone_changes(model, length: float, weaken=None, lines=None) -> ZoneChanges:
    """The ``ZoneChanges`` of zones of ``length`` [m], one deck node apart: on a beam model
    (``lines`` ``None``) its nodes' ``flexibility`` and ``bridges.damaged_beam``; on a plate deck
    the ``deck_flexibility`` at its grid's x on every line y of ``lines`` [m]
    and ``weaken(model, loss, zone)``, the damaged model (e.g. ``bridge_ffrf.fe.damage.weakened``
    of the girders)."""
    if lines is None:
        from .bridges import damaged_beam

        if weaken is not None:
            raise ValueError("zone_changes: a beam (lines=None) is weakened by bridges.damaged_beam; give no weaken")

        x, f0 = flexibility(model)
        weaken, solve = damaged_beam, lambda m: flexibility(m)[1]
    else:
        if weaken is None:
            raise ValueError("zone_changes: a plate deck needs weaken(model, loss, zone), its damaged model")
        lines = np.asarray(lines, float)
        x = deck_interpolator(model).xs
        points = (np.tile(x, len(lines)), np.repeat(lines, len(x)))
        solve = lambda m: deck_flexibility(m, *points)  # noqa: E731
        f0 = solve(model)
    span = float(x[-1] - x[0])
    centres = x[0] + candidate_centres(span, length, float(np.min(np.diff(x))))
    changes = [solve(weaken(model, REFERENCE_LOSS, (c - length / 2, c + length / 2))) - f0 for c in centres]
    return ZoneChanges(np.asarray(x), lines, centres, float(length), np.array(changes))
