"""Influence lines of the weighing section: calibrated from a pre-weighed truck, or the model's.

An ``InfluenceLine`` is the strain [-] of each girder at the weighing section per newton of one
axle at bridge coordinate x [m] (its wheels at the lane's wheel paths), piecewise linear between
its ordinates and zero outside them.

``calibrate_influence_line`` finds it from passes of a truck whose axle loads and spacings are
known (weighed statically): each sample of each pass is one equation
``strain(t_k) = sum_i W_i I(x_i(t_k))`` linear in the ordinates, and all passes together are
solved by least squares, one ordinate per grid point (O'Brien, Quilligan & Karoumi 2006,
"Calculating an influence line from direct measurements", Proc. ICE Bridge Engineering 159(1);
their method takes one ordinate per scan of one pass; here a grid of the user's spacing and
several passes, as on site), with a curvature penalty chosen by GCV
(``calibrate_influence_line``). ``model_influence_line`` is the FE model's static one
(``ModalBridge.element_forces``: the exact static strain per unit load, K^-1 of the full model),
for comparison: a site has no model as exact as its own response.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bridge_ffrf import validation as v

from .record import AxleDetection, StrainRecord, section_groups, section_labels, selected_columns

#: [m] A calibration truck's axle spacings and the detected ones may differ by this much (the
#: detectors' timing at road speed: 2 ms at 25 m/s is 5 cm, and tyre contact patches are some
#: 0.2 m long); more means the detections are not those of that truck.
SPACING_TOLERANCE = 0.25
#: Largest condition number of the calibration's normal equations: beyond it the grid is finer
#: than the passes can resolve.
MAX_CALIBRATION_CONDITION = 1e10


@dataclass(frozen=True, eq=False)
class InfluenceLine:
    """Strain per unit axle load at the weighing section, per girder.

    Parameters
    ----------
    x : (m,) array
        Axle positions [m] (bridge coordinate), increasing.
    ordinates : (m, n_girders) array
        Strain per newton [1/N] of each girder for an axle at x.
    girders : tuple of str
    lane : str, optional
        The lane whose wheel paths the line is for.
    source : str
        ``"calibrated"`` or ``"model"`` (free text).
    sections : tuple of str, optional
        The weighing section of each column, as the record's (``StrainRecord.sections``); None:
        one section.
    """

    x: np.ndarray
    ordinates: np.ndarray
    girders: tuple[str, ...]
    lane: str | None = None
    source: str = "calibrated"
    sections: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        x = v.array("InfluenceLine", "x", self.x, shape=(None,))
        if len(x) < 2 or np.any(np.diff(x) <= 0):
            raise ValueError("InfluenceLine.x must hold at least 2 increasing positions [m]")
        girders = tuple(v.sequence("InfluenceLine", "girders", self.girders))
        o = v.array("InfluenceLine", "ordinates", self.ordinates)
        if o.ndim == 1:
            o = o[:, None]
        if o.shape != (len(x), len(girders)):
            raise ValueError(f"InfluenceLine.ordinates must have shape ({len(x)}, {len(girders)}), got {o.shape}")
        for name, a in (("x", x), ("ordinates", o)):
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        object.__setattr__(self, "girders", girders)
        object.__setattr__(self, "sections", section_labels("InfluenceLine", self.sections, girders))

    @property
    def x_range(self) -> tuple[float, float]:
        return float(self.x[0]), float(self.x[-1])

    def __call__(self, x) -> np.ndarray:
        """Ordinates at positions ``x`` (any shape) [m]: shape ``x.shape + (n_girders,)``, zero
        outside the line."""
        x = np.asarray(x, float)
        out = np.stack([np.interp(x, self.x, self.ordinates[:, g], left=0.0, right=0.0)
                        for g in range(len(self.girders))], axis=-1)  # fmt: skip
        return out

    def total(self) -> InfluenceLine:
        """The line of the girders' sum (one column named ``"+".join(girders)``); with sections,
        one such column per section (``record.section_groups`` order)."""
        if self.sections is None:
            return InfluenceLine(self.x, self.ordinates.sum(axis=1, keepdims=True), ("+".join(self.girders),),
                                 self.lane, self.source)  # fmt: skip
        groups = section_groups(self.sections, len(self.girders))
        sums = np.column_stack([self.ordinates[:, cols].sum(axis=1) for _, cols in groups])
        names = tuple("+".join(self.girders[c] for c in cols) for _, cols in groups)
        return InfluenceLine(self.x, sums, names, self.lane, self.source, tuple(s for s, _ in groups))

    def select(self, sections) -> InfluenceLine:
        """The line of the columns at ``sections`` (labels of ``self.sections``) only."""
        cols = selected_columns("InfluenceLine", self.sections, self.girders, sections)
        return InfluenceLine(self.x, self.ordinates[:, cols], tuple(self.girders[c] for c in cols), self.lane,
                             self.source, tuple(self.sections[c] for c in cols))  # fmt: skip


@dataclass(frozen=True)
class CalibrationTruck:
    """A pre-weighed truck: its static axle loads [N] (front first) and axle spacings [m]."""

    axle_loads: tuple[float, ...]
    axle_spacings: tuple[float, ...]

    def __post_init__(self) -> None:
        loads = tuple(v.numbers_("CalibrationTruck", "axle_loads", self.axle_loads, low=0.0, low_open=True, unit="N"))
        if not loads:
            raise ValueError(
                "CalibrationTruck.axle_loads is empty: a calibration truck needs at least one axle; give its "
                "statically weighed axle loads [N], front first"
            )
        spacings = tuple(
            v.numbers_("CalibrationTruck", "axle_spacings", self.axle_spacings, low=0.0, low_open=True, unit="m")
        )
        if len(spacings) != len(loads) - 1:
            raise ValueError(
                f"CalibrationTruck: {len(loads)} axle loads need {len(loads) - 1} axle spacings [m], got "
                f"{len(spacings)} ({spacings})"
            )
        object.__setattr__(self, "axle_loads", loads)
        object.__setattr__(self, "axle_spacings", spacings)


def _hat_weights(grid: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Linear interpolation of positions ``x`` (flat) on ``grid``: (row, column, weight)
    triplets of the hat functions; positions outside the grid have none."""
    inside = (x >= grid[0]) & (x <= grid[-1])
    idx = np.flatnonzero(inside)
    j = np.clip(np.searchsorted(grid, x[inside], side="right") - 1, 0, len(grid) - 2)
    s = (x[inside] - grid[j]) / (grid[j + 1] - grid[j])
    return np.concatenate([idx, idx]), np.concatenate([j, j + 1]), np.concatenate([1 - s, s])


def _check_pass(truck: CalibrationTruck, detection: AxleDetection, k: int) -> None:
    if detection.n_axles != len(truck.axle_loads):
        raise ValueError(
            f"calibration pass {k}: the detectors saw {detection.n_axles} axles, the calibration truck has "
            f"{len(truck.axle_loads)}: give the detections of that truck alone"
        )
    spacing = detection.spacings
    worst = float(np.max(np.abs(spacing - np.asarray(truck.axle_spacings)))) if len(spacing) else 0.0
    if worst > SPACING_TOLERANCE:
        raise ValueError(
            f"calibration pass {k}: detected axle spacings {np.round(spacing, 2).tolist()} m differ from the "
            f"calibration truck's {list(truck.axle_spacings)} m by {worst:.2f} m (> {SPACING_TOLERANCE} m): "
            "mismatched spacings; give the truck's measured spacings, front first, or check the detections"
        )


def _pass_matrix(grid: np.ndarray, loads: np.ndarray, record: StrainRecord, detection: AxleDetection):
    """Sparse (n_t, m): row k is sum_i W_i phi_j(x_i(t_k)), the record's sample k per ordinate."""
    import scipy.sparse as sp

    x = detection.positions(record.time)  # (n_t, n_axles)
    rows, cols, w = _hat_weights(grid, x.ravel())
    n = detection.n_axles
    return sp.csr_matrix((w * loads[rows % n], (rows // n, cols)), shape=(len(record.time), len(grid)))


def second_difference(grid: np.ndarray) -> np.ndarray:
    """(m - 2, m) the second difference of ordinates on ``grid`` [1/m^2] (exact for a parabola)."""
    m = len(grid)
    D = np.zeros((m - 2, m))
    h0, h1 = np.diff(grid)[:-1], np.diff(grid)[1:]
    k = np.arange(m - 2)
    D[k, k], D[k, k + 1], D[k, k + 2] = 2 / (h0 * (h0 + h1)), -2 / (h0 * h1), 2 / (h1 * (h0 + h1))
    return D


def smoothing_parameter(normal, rhs, bb: float, D, n_eff: float) -> float:
    """The curvature penalty's lam by GCV with ``n_eff`` samples (``regularise``), from the normal
    equations alone: N = R R^T, R^-1 D^T D R^-T = Q diag(mu) Q^T, so that the influence matrix's
    trace is sum 1 / (1 + lam^2 mu) and the solution R^-T Q (I + lam^2 mu)^-1 Q^T R^-1 rhs."""
    from .regularise import LAMBDA_GRID

    R = np.linalg.cholesky(normal)
    Rinv = np.linalg.inv(R)
    mu, Q = np.linalg.eigh(Rinv @ (D.T @ D) @ Rinv.T)
    mu = np.maximum(mu, 0.0)
    c = Q.T @ (Rinv @ rhs)
    scale = np.sqrt(np.linalg.eigvalsh(normal)[-1] / max(mu.max(), 1e-300))
    best, chosen = np.inf, 0.0
    for lam in scale * LAMBDA_GRID:
        f = 1.0 / (1.0 + lam**2 * mu)
        misfit = bb - 2 * (f * c) @ c + (f * c) @ (f * c)  # ||A x - b||^2 with x = R^-T Q f c
        dof = n_eff - f.sum()
        g = misfit / dof**2 if dof > 0 else np.inf
        if g < best:
            best, chosen = g, float(lam)
    return chosen


def calibrate_influence_line(
    truck: CalibrationTruck, passes, grid, lane: str | None = None, smoothing: bool = True
) -> InfluenceLine:
    """The influence line that best explains passes of a pre-weighed truck (module docstring).

    Parameters
    ----------
    truck : CalibrationTruck
    passes : sequence of (StrainRecord, AxleDetection)
        Each pass's record (the same girders in each) and the truck's detection in it.
    grid : (m,) array
        Positions of the ordinates [m], increasing; cover the bridge (the line is zero outside).
    lane : str, optional
        Label of the lane the passes drove in.
    smoothing : bool
        Penalise the line's curvature, lam^2 ||D I||^2 (D ``second_difference``), lam by GCV on the
        girders' sum counting the residual's effective samples (``regularise``): the calibration
        truck's own axle loads change along a rough road, which an unpenalised line takes up as
        wiggles that then split axle groups wrongly (docs/bwim.md). An exact record is not smoothed.
        With several weighing sections (``StrainRecord.sections``) each section's columns are
        smoothed on their own, lam by GCV on that section's girder sum.

    Returns
    -------
    InfluenceLine
        ``source="calibrated"``.
    """
    grid = v.array("calibrate_influence_line", "grid", grid, shape=(None,))
    if len(grid) < 3 or np.any(np.diff(grid) <= 0):
        raise ValueError("calibrate_influence_line.grid must hold at least 3 increasing positions [m]")
    passes = v.sequence("calibrate_influence_line", "passes", passes)
    if not passes:
        raise ValueError("calibrate_influence_line: give at least one pass (StrainRecord, AxleDetection)")
    loads = np.asarray(truck.axle_loads)
    matrices, girders, sections = [], None, None
    for k, item in enumerate(passes):
        record, detection = item
        if not isinstance(record, StrainRecord) or not isinstance(detection, AxleDetection):
            raise TypeError(f"calibration pass {k} must be (StrainRecord, AxleDetection)")
        if girders is None:
            girders, sections = record.girders, record.sections
        if record.girders != girders or record.sections != sections:
            raise ValueError(
                f"calibration pass {k}: girders {record.girders} at sections {record.sections} differ from the "
                f"first pass's {girders} at {sections}"
            )
        _check_pass(truck, detection, k)
        matrices.append((_pass_matrix(grid, loads, record, detection), record.strains))
    normal = sum(np.asarray((A.T @ A).todense()) for A, _ in matrices)
    rhs = sum(A.T @ b for A, b in matrices)
    cond = np.linalg.cond(normal)
    if not np.isfinite(cond) or cond > MAX_CALIBRATION_CONDITION:
        raise ValueError(
            f"calibrate_influence_line: the grid ({len(grid)} ordinates, spacing {np.min(np.diff(grid)):.3g} m) is "
            f"not resolved by the passes (condition number {cond:.3g}): give a coarser grid, passes that cover it, "
            "or more passes"
        )
    ordinates = np.empty(rhs.shape)
    for _, cols in section_groups(sections, len(girders)):
        c = slice(None) if sections is None else cols  # one section: every column as it is
        ordinates[:, c] = _section_ordinates(grid, normal, rhs[:, c], [(A, b[:, c]) for A, b in matrices], smoothing)
    return InfluenceLine(grid, ordinates, girders, lane, "calibrated", sections)


def _section_ordinates(grid, normal, rhs, matrices, smoothing: bool) -> np.ndarray:
    """(m, n_columns) the ordinates of one weighing section's columns: least squares, and the
    curvature penalty's lam by GCV on the section's girder sum (``calibrate_influence_line``)."""
    from .regularise import EXACT_FIT, effective_samples

    plain = np.linalg.solve(normal, rhs)
    residuals = [A @ plain.sum(axis=1) - b.sum(axis=1) for A, b in matrices]
    bb = sum(float(b.sum(axis=1) @ b.sum(axis=1)) for _, b in matrices)
    exact = np.sqrt(sum(float(r @ r) for r in residuals)) <= EXACT_FIT * np.sqrt(bb)
    if not smoothing or exact:
        return plain
    D = second_difference(grid)
    lam = smoothing_parameter(normal, rhs.sum(axis=1), bb, D, sum(effective_samples(r) for r in residuals))
    return np.linalg.solve(normal + lam**2 * (D.T @ D), rhs)


def model_influence_line(
    bridge, points, grid, *, quantity: str = "bottom.strain", lane: str | None = None, lateral: float = 0.0,
    tread: float = 2.0,
) -> InfluenceLine:  # fmt: skip
    """The FE model's static influence line of ``quantity`` at force points ``points``
    (``Scenario.forces`` names, e.g. ``["G1@span1_mid", "G2@span1_mid"]``) for one axle of unit
    load [N] whose two wheels (half each) run ``tread`` [m] apart about ``lateral`` [m] from the
    lane's centre (or from y = 0 without a lane). Exact for the FE model: each ordinate is its
    static strain (``quasistatic`` channels of a run give the same)."""
    from bridge_ffrf.deck import DeckInterpolator

    from ..crossing.forces import channels_of, in_element_moment

    grid = v.array("model_influence_line", "grid", grid, shape=(None,))
    points = tuple(v.sequence("model_influence_line", "points", points))
    y0 = lateral + (bridge.lanes[lane][0] if lane is not None else 0.0)
    deck = DeckInterpolator(bridge)
    forces = bridge.element_forces
    lookup = -np.ones((len(bridge.node_names), 6), int)
    lookup[forces.load_nodes, forces.load_dofs] = np.arange(len(forces.load_nodes))
    columns = []
    for point in points:
        spec = {c.name: c for c in channels_of(bridge, point, "model_influence_line.points")}
        name = f"{point}.{quantity}"
        if name not in spec:
            raise ValueError(f"model_influence_line: no channel {name!r}; channels: {sorted(spec)}")
        c = spec[name]
        value = np.zeros(len(grid))
        for y in (y0 - tread / 2, y0 + tread / 2):
            rows = deck.rows(grid, y)
            cols = lookup[rows.nodes, rows.dofs]
            value -= 0.5 * np.sum(np.where(cols >= 0, rows.weights * c.static[np.maximum(cols, 0)], 0.0), axis=1)
            if deck.kind == "beam" and c.beta is not None and c.beta.any():
                dm, dv = in_element_moment(forces, c.point, grid)
                value += 0.5 * (c.beta[0] * dm + c.beta[1] * c.point.sign * dv)
        columns.append(value)
    return InfluenceLine(grid, np.column_stack(columns), tuple(p.split("@")[0] for p in points), lane, "model")
