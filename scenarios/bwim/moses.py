"""Moses' algorithm: axle loads by least squares from a strain record and an influence line.

Moses (1979), "Weigh-in-motion system using instrumented bridges", Transportation Engineering
Journal of ASCE 105(TE3) 233-249: with the axles at x_i(t) (from the detections: speed and spacings)
the record is modelled as ``strain(t_k) = sum_i A_i I(x_i(t_k))``, i.e. ``b = M A`` with
``M[k, i] = I(x_i(t_k))``, and the axle loads A minimise ``||M A - b||``. ``fit="sum"`` uses the
girders' summed strain and line (the classical form); ``fit="each"`` stacks every girder's
equations (the girder distribution then also tells the lane and separates trucks side by side).
A record at several weighing sections (``StrainRecord.sections``, each section with its own
calibrated line) is one least-squares problem: ``fit="sum"`` stacks one block of rows per
section (its girders' sum; rows weighted to equal noise, ``section_weights``), ``fit="each"``
every gauge; the Cramer-Rao floor is then the stacked problem's (``estimator.stacked_floor``).

Axles closer than ``GROUP_SPACING`` form a group; with a group, ``regularisation="auto"`` solves
the Tikhonov variant of ``regularise`` (differences within groups penalised, the parameter by
GCV or the L-curve; the L-curve for B-WIM: O'Brien, Rowley, Gonzalez & Green 2009, "A regularised
solution to the bridge weigh-in-motion equations", Int. J. Heavy Vehicle Systems 16(3) 310-327).
The condition number of M (2-norm) is reported per truck. A load below zero is not physical: the
solve is then repeated with the loads bounded below by zero and the truck flagged
``"non-negative"``; given the gauges' noise, each load's scatter from it (the noise floor) is
reported beside it (``estimator``).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from bridge_ffrf import validation as v

from .estimator import noise_std, nonnegative
from .influence import InfluenceLine
from .record import AxleDetection, StrainRecord, section_groups
from .regularise import PARAMETER_RULES, group_difference, regularised

#: [m] Axles closer than this form a group (tandem, tridem): ours, above the 1.8 m of the widest
#: tandem of EU Directive 96/53/EC Annex I 3.4 and below a rigid truck's wheelbase.
GROUP_SPACING = 2.0
REGULARISATIONS = ("auto", "none", "tikhonov")
FITS = ("sum", "each")
#: Most vehicles solved jointly in one event: lane combinations grow as n_lanes ** n.
MAX_JOINT = 3


@dataclass(frozen=True, eq=False)
class Weighing:
    """One vehicle weighed.

    Attributes
    ----------
    axle_loads : (n_axles,) array
        [N], front first (NaN when ``"unsolved"`` is in ``flags``).
    speed : float
        [m/s], from the detections.
    spacings : (n_axles - 1,) array
        [m].
    groups : tuple of tuple of int
        Axle indices of each group (single axles are groups of one).
    lane : str or None
        The lane whose influence line fits best (the girder distribution).
    condition : float
        2-norm condition number of Moses' matrix of the solve [-].
    lam : float
        Tikhonov parameter used (0: plain least squares).
    residual : float
        RMS of the misfit over RMS of the fitted record [-].
    flags : tuple of str
        ``"multiple-presence"`` (another vehicle on the line at the same time), ``"joint"``
        (solved together with it), ``"unsolved"`` (too many at once: not weighed),
        ``"regularised"``, ``"non-negative"`` (a load came out below zero: solved with the loads
        bounded by zero).
    axle_noise : (n_axles,) array or None
        [N] standard deviation of each load of this estimate from the gauges' white noise
        (``weigh``'s ``gauge_noise``; ``estimator.noise_std``); None when no noise was given.
    axle_floor : (n_axles,) array or None
        [N] the same for the unregularised least squares: the Cramer-Rao bound of the record, the
        least scatter of any unbiased estimate from it (``estimator``).
    """

    axle_loads: np.ndarray
    speed: float
    spacings: np.ndarray
    groups: tuple[tuple[int, ...], ...]
    lane: str | None
    condition: float
    lam: float
    residual: float
    flags: tuple[str, ...] = ()
    axle_noise: np.ndarray | None = None
    axle_floor: np.ndarray | None = None

    @property
    def gross(self) -> float:
        """Gross vehicle weight [N]."""
        return float(np.sum(self.axle_loads))

    def group_loads(self) -> np.ndarray:
        """(n_groups,) [N] the load of each group (a single axle is a group of one)."""
        return np.array([self.axle_loads[list(g)].sum() for g in self.groups])


def axle_groups(spacings, group_spacing: float = GROUP_SPACING) -> tuple[tuple[int, ...], ...]:
    """Consecutive axles closer than ``group_spacing`` [m] grouped: indices per group."""
    groups, current = [], [0]
    for i, s in enumerate(np.asarray(spacings, float)):
        if s < group_spacing:
            current.append(i + 1)
        else:
            groups.append(tuple(current))
            current = [i + 1]
    groups.append(tuple(current))
    return tuple(groups)


def passage_window(record: StrainRecord, detections, x_range: tuple[float, float]) -> slice:
    """The samples from the first axle's arrival on the line to the last axle's departure;
    raises if the record does not cover them."""
    spans = [d.window(x_range) for d in detections]
    first, last = min(s[0] for s in spans), max(s[1] for s in spans)
    t, tol = record.time, 0.5 * record.step
    if t[0] > first + tol or t[-1] < last - tol:
        raise ValueError(
            f"the strain record covers t = {t[0]:.3f} ... {t[-1]:.3f} s, shorter than the truck's passage: its axles "
            f"are on the influence line ({x_range[0]:g} ... {x_range[1]:g} m) from t = {first:.3f} to {last:.3f} s; "
            "give a record covering the whole passage"
        )
    k0 = int(np.searchsorted(t, first - tol))
    k1 = int(np.searchsorted(t, last + tol, side="right"))
    return slice(k0, k1)


def section_weights(record: StrainRecord) -> np.ndarray:
    """(n_sections,) the weight of each section's rows in ``fit="sum"``: sqrt(n_least / n_s) for a
    section of n_s gauges, so that every row's noise is that of a sum of n_least gauges (the
    gauges' white noise independent and equal: weighted least squares, the best linear unbiased
    estimate; 1 for every section of equally many gauges)."""
    sizes = np.array([len(cols) for _, cols in section_groups(record.sections, len(record.girders))], float)
    return np.sqrt(sizes.min() / sizes)


def design(record: StrainRecord, detections, lines, fit: str, window: slice) -> tuple[np.ndarray, np.ndarray]:
    """Moses' matrix M (rows: samples, samples x sections for ``fit="sum"`` with several
    weighing sections, weighted by ``section_weights``, or samples x gauges for ``fit="each"``;
    columns: every axle of every detection in turn) and the record b."""
    t = record.time[window]
    blocks = []
    for d, line in zip(detections, lines, strict=True):
        il = line.total() if fit == "sum" else line
        blocks.append(il(d.positions(t)))  # (n_t, n_axles, n_g or n_sections)
    M = np.concatenate(blocks, axis=1)  # (n_t, n_all, n_g or n_sections)
    if fit == "sum" and record.sections is None:
        return M[:, :, 0], record.total[window]
    if fit == "sum":  # one block of rows per section, stacked
        w = section_weights(record)
        b = np.concatenate([ws * total[window] for ws, total in zip(w, record.section_totals(), strict=True)])
        return (M * w).transpose(2, 0, 1).reshape(-1, M.shape[1]), b
    return M.transpose(2, 0, 1).reshape(-1, M.shape[1]), record.strains[window].T.ravel()


def _check_lines(record: StrainRecord, lines) -> None:
    for line in lines:
        if not isinstance(line, InfluenceLine):
            raise TypeError(f"influence lines must be InfluenceLine, got {type(line).__name__}")
        if line.girders != record.girders:
            raise ValueError(f"the influence line is for girders {line.girders}, the record has {record.girders}")
        if line.sections != record.sections:
            raise ValueError(
                f"the influence line is for sections {line.sections}, the record has {record.sections}: give the "
                "line calibrated from records with the same gauges"
            )


def solve(M, b, groups_per_vehicle, regularisation: str, rule: str, bounded: bool = True, blocks: int = 1) -> tuple:
    """(loads, lam, condition number, L, free) of one event's system: L the penalty operator (None
    without), ``free`` the loads not held at zero by the non-negative bound (``bounded``);
    ``blocks`` the row blocks of one time (weighing sections, ``regularise.regularised``)."""
    n = M.shape[1]
    cond = float(np.linalg.cond(M))
    offsets = np.cumsum([0] + [sum(len(g) for g in gs) for gs in groups_per_vehicle])
    groups = [[o + i for i in g] for o, gs in zip(offsets, groups_per_vehicle, strict=False) for g in gs]
    has_group = any(len(g) > 1 for g in groups)
    L, lam = None, 0.0
    if has_group and regularisation in ("tikhonov", "auto"):
        L = group_difference(groups, n)
        A, lam = regularised(M, b, L, rule, blocks)
    else:
        A = np.linalg.lstsq(M, b, rcond=None)[0]
    free = np.ones(n, bool)
    if bounded and np.any(A < 0.0):
        A = nonnegative(M, b, L, lam)
        free = A > 0.0
    return A, lam, cond, L, free


def least_gauges(record: StrainRecord) -> int:
    """The fewest gauges of a weighing section of ``record`` (every gauge: one section)."""
    return min(len(cols) for _, cols in section_groups(record.sections, len(record.girders)))


def _residual(M, b, A) -> float:
    fit = M @ A
    return float(np.sqrt(np.mean((fit - b) ** 2)) / max(np.sqrt(np.mean(fit**2)), 1e-300))


def best_lanes(record: StrainRecord, detections, lines: dict, window: slice) -> tuple[str, ...]:
    """The lane of each vehicle: the combination whose per-girder least-squares fit leaves the
    smallest misfit (the girder distribution tells which lane a load is in)."""
    if len(lines) == 1:
        return (next(iter(lines)),) * len(detections)
    best, chosen = np.inf, None
    for combo in itertools.product(lines, repeat=len(detections)):
        M, b = design(record, detections, [lines[c] for c in combo], "each", window)
        r = np.linalg.norm(M @ np.linalg.lstsq(M, b, rcond=None)[0] - b)
        if r < best:
            best, chosen = r, combo
    return chosen


def weigh(
    record: StrainRecord,
    detections,
    lines,
    *,
    fit: str = "sum",
    regularisation: str = "auto",
    rule: str = "gcv-neff",
    nonnegative: bool = True,
    gauge_noise: float | None = None,
) -> list[Weighing]:
    """Weigh the vehicles of one event (detections on the line at overlapping times).

    Parameters
    ----------
    record : StrainRecord
    detections : AxleDetection or sequence of them
    lines : InfluenceLine or dict lane -> InfluenceLine
        With several lanes, each vehicle's lane is found from the girder distribution
        (``best_lanes``).
    fit : ``"sum"`` or ``"each"``
        The girders' sum, or every girder (``"each"`` is used for several vehicles at once).
    regularisation : ``"auto"``, ``"none"`` or ``"tikhonov"``
        ``"auto"``: the Tikhonov variant when a vehicle has an axle group.
    rule : a key of ``PARAMETER_RULES``
    nonnegative : bool
        Bound the loads below by zero where the solve gives a negative one (flag
        ``"non-negative"``).
    gauge_noise : float, optional
        [-] standard deviation of each gauge's white noise (strain); gives ``Weighing.axle_noise``.

    Returns
    -------
    list of Weighing
        One per detection, in order.
    """
    detections = [detections] if isinstance(detections, AxleDetection) else list(detections)
    for d in detections:
        if not isinstance(d, AxleDetection):
            raise TypeError(f"weigh: detections must be AxleDetection, got {type(d).__name__}")
    if not isinstance(record, StrainRecord):
        raise TypeError(f"weigh: record must be a StrainRecord, got {type(record).__name__}")
    lines = {lines.lane: lines} if isinstance(lines, InfluenceLine) else dict(lines)
    _check_lines(record, lines.values())
    v.choice("weigh", "fit", fit, FITS)
    v.choice("weigh", "regularisation", regularisation, REGULARISATIONS)
    v.choice("weigh", "rule", rule, tuple(PARAMETER_RULES))
    v.flag("weigh", "nonnegative", nonnegative)
    if gauge_noise is not None:
        v.nonnegative("weigh", "gauge_noise", gauge_noise)
    lo = min(line.x_range[0] for line in lines.values())
    hi = max(line.x_range[1] for line in lines.values())
    window = passage_window(record, detections, (lo, hi))
    groups = [axle_groups(d.spacings) for d in detections]
    many = len(detections) > 1
    if len(detections) > MAX_JOINT:
        return [_unsolved(d, g) for d, g in zip(detections, groups, strict=True)]
    lanes = best_lanes(record, detections, lines, window)
    fit = "each" if many else fit
    M, b = design(record, detections, [lines[c] for c in lanes], fit, window)
    blocks = 1  # one section: rows counted as one record (the per-girder rows too, as before sections)
    if record.sections is not None:
        blocks = len(section_groups(record.sections, len(record.girders))) if fit == "sum" else len(record.girders)
    A, lam, cond, L, free = solve(M, b, groups, regularisation, rule, nonnegative, blocks)
    residual = _residual(M, b, A)
    flags = (("multiple-presence", "joint") if many else ()) + (("regularised",) if lam > 0 else ())
    flags += ("non-negative",) if not free.all() else ()  # a bounded optimum has a load at zero
    noise = floor = None
    if gauge_noise is not None:  # one row of b: a (weighted) girders' sum (sigma sqrt(n)) or one gauge
        row = gauge_noise * (np.sqrt(least_gauges(record)) if fit == "sum" else 1.0)
        noise, floor = noise_std(M, row, L, lam, free), noise_std(M, row, free=free)
    out, start = [], 0
    for d, g, lane in zip(detections, groups, lanes, strict=True):
        part = slice(start, start + d.n_axles)
        start += d.n_axles
        extra = () if noise is None else (noise[part], floor[part])
        out.append(Weighing(A[part], d.speed, d.spacings, g, lane, cond, lam, residual, flags, *extra))
    return out


def _unsolved(d: AxleDetection, groups) -> Weighing:
    nan = np.full(d.n_axles, np.nan)
    return Weighing(nan, d.speed, d.spacings, groups, None, np.nan, np.nan, np.nan, ("multiple-presence", "unsolved"))


def events(detections, x_range: tuple[float, float]) -> list[list[int]]:
    """Indices of the detections grouped into events: vehicles whose times on ``x_range`` overlap
    (directly or through another) form one event (multiple presence)."""
    spans = sorted((d.window(x_range), k) for k, d in enumerate(detections))
    groups, end = [], -np.inf
    for (first, last), k in spans:
        if groups and first <= end:
            groups[-1].append(k)
            end = max(end, last)
        else:
            groups.append([k])
            end = last
    return groups


def weigh_record(record: StrainRecord, detections, lines, **options) -> list[Weighing]:
    """Weigh every vehicle of a record: events of one vehicle alone, of several jointly (flagged
    ``"multiple-presence"``, ``"joint"``; more than ``MAX_JOINT`` at once ``"unsolved"``).
    ``options`` as ``weigh``. Returns one ``Weighing`` per detection, in the given order."""
    detections = list(detections)
    all_lines = [lines] if isinstance(lines, InfluenceLine) else list(dict(lines).values())
    x_range = (min(li.x_range[0] for li in all_lines), max(li.x_range[1] for li in all_lines))
    out: list[Weighing | None] = [None] * len(detections)
    for event in events(detections, x_range):
        for k, w in zip(event, weigh(record, [detections[k] for k in event], lines, **options), strict=True):
            out[k] = w
    return out
