"""The identifications of one group of passes (one bridge, road, roughness sample, speed, traffic
setting and sensor vehicle): every signal with every method that applies, each flagged.

Signals: ``"body"`` (the first body accelerometer, the vehicle's own transfer function still in
it), ``"contact"`` (the contact-point response, the vehicle's transfer function divided out:
``contact``) and ``"residual"`` (front minus rear contact point on one track, lagged: the road
removed, ``residual``; vehicles with two axles). Methods (``methods.METHODS``): ``peak`` on all,
``ssi-cov`` on the contact point and the residual, ``fdd`` on all contact points (two or more
tyres, a record long enough), ``peak-average`` over the group's passes on the contact point and
the residual. Each signal's road-only part (from the road profile under the tyres, through the
vehicle's transfer function for the body) gives the ``"road"`` flag.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .contact import contact_accelerations, road_accelerations, vehicle_response
from .identify import check_duration
from .methods import identify_average, identify_flagged
from .outliers import DEFAULT_OUTLIER_LEVEL
from .quality import BLIND_MIN, DEFAULT_TOLERANCE, spread_flags
from .residual import blind_factor, contact_residual, pairs_on_track

PASS_METHODS = {"body": ("peak",), "contact": ("peak", "ssi-cov", "fdd"), "residual": ("peak", "ssi-cov")}
AVERAGED = ("contact", "residual")


@dataclass(frozen=True, eq=False)
class PassSignals:
    """The signals of one pass: name -> (record (n,) or (n, m), its road-only part); fs [Hz]."""

    signals: dict
    fs: float
    vehicle_hz: tuple
    lag: tuple | None  # (spacing [m], speed [m/s]) of the residual's pair
    speed: float = 0.0  # [m/s] of the pass (the driving split v / (2 L_k) of the "split" flag)
    residual_x: np.ndarray | None = None  # [m] the residual's front tyre on the deck, from its start (``matched``)


def pass_signals(record, road_elevation, f_max: float) -> PassSignals:
    """``PassSignals`` of one record and the road elevation under its tyres (n, n_tyres) [m]."""
    model, fs = record.model, record.fs
    contact = contact_accelerations(model, record.accelerations, fs, f_max)
    road_c = road_accelerations(road_elevation, fs, f_max)
    road_body = vehicle_response(model, road_c, fs, f_max)
    on = record.on_bridge
    signals = {"body": (record.accelerations[on, :1], road_body[on, :1]), "contact": (contact[on], road_c[on])}
    lag, position = None, None
    pairs = pairs_on_track(model)
    if pairs:
        front, rear, spacing = pairs[0]
        x = record.tyre_x[:, front]
        sel = (x >= record.deck[0]) & (x <= record.deck[1])
        res = contact_residual(contact, fs, front, rear, spacing, record.speed)
        res_road = contact_residual(road_c, fs, front, rear, spacing, record.speed)
        signals["residual"] = (res[sel, None], res_road[sel, None])
        lag = (spacing, record.speed)
        position = x[sel] - record.deck[0]
    return PassSignals(signals, fs, vehicle_frequencies(model), lag, float(record.speed), position)


def vehicle_frequencies(model) -> tuple[float, ...]:
    """The natural frequencies [Hz] of a vehicle model on rigid ground (undamped)."""
    from scipy.linalg import eigh

    M, _, K = model.matrices()
    return tuple(float(f) for f in np.sqrt(np.abs(eigh(K, M, eigvals_only=True))) / (2 * np.pi))


def _blind(idents, lag, design_hz):
    """``idents`` flagged ``"blind"`` where the residual keeps less than ``BLIND_MIN`` of a mode at
    the identified frequency or at the mode's design frequency (the search band's, ``design_hz``
    [Hz]): a residual blind at the mode shows whatever else is in the band."""
    if lag is None:
        return idents

    def blind(f):
        return np.isfinite(f) and blind_factor(f, *lag) < BLIND_MIN

    return [i.with_flags("blind") if np.isfinite(i.frequency) and (blind(i.frequency) or blind(fd)) else i
            for i, fd in zip(idents, design_hz, strict=True)]  # fmt: skip


def blind_average(idents, lags, design_hz):
    """``_blind`` for the passes' averaged spectrum: each pass keeps 2 abs(sin(pi f tau)) of the
    mode at its own lag (``residual.blind_factor``), and their average the root mean square of
    those gains (the passes' powers are averaged); flagged where that is below ``BLIND_MIN``."""
    if any(lag is None for lag in lags):
        return idents

    def blind(f):
        return np.isfinite(f) and np.sqrt(np.mean([blind_factor(f, *lag) ** 2 for lag in lags])) < BLIND_MIN

    return [i.with_flags("blind") if np.isfinite(i.frequency) and (blind(i.frequency) or blind(fd)) else i
            for i, fd in zip(idents, design_hz, strict=True)]  # fmt: skip


def group_rows(
    passes: list[PassSignals],
    bands,
    true_hz,
    resolution: float,
    half_waves=None,
    tolerance=DEFAULT_TOLERANCE,
    outlier_level=DEFAULT_OUTLIER_LEVEL,
) -> list[dict]:
    """Rows (pass, signal, method, mode, f_true, f_identified, error, flag, uncertainty) of a group;
    ``half_waves`` [m]: each mode's half-wave length on the path (the ``"split"`` flag; None: none);
    ``tolerance`` [-]: the error the user accepts (``quality``); ``outlier_level`` [-]: the accepted
    probability that a peak is noise (``outliers``)."""
    rows = []
    first = passes[0]

    def splits(speed: float):
        return None if half_waves is None else [speed / (2.0 * lk) for lk in half_waves]

    for signal, methods in PASS_METHODS.items():
        if signal not in first.signals:
            continue
        for method in methods:
            x0 = first.signals[signal][0]
            if method == "fdd" and (x0.shape[1] < 2 or not _long_enough(passes, signal, resolution)):
                continue  # one channel, or a pass too short for FDD's segments
            per_pass = []
            for p in passes:
                x, road = p.signals[signal]
                found = identify_flagged(x, p.fs, bands, method, p.vehicle_hz, road, resolution, False,
                                         splits(p.speed), tolerance, outlier_level)  # fmt: skip
                per_pass.append(_blind(found, p.lag, true_hz) if signal == "residual" else found)
            for k in range(len(bands)):
                spread = spread_flags([found[k] for found in per_pass], tolerance)
                for j, found in enumerate(per_pass):
                    ident = found[k].with_flags("spread") if spread else found[k]
                    rows.append(result_row(j, signal, method, k, ident, true_hz[k]))
    for signal in AVERAGED:
        if signal in first.signals and len(passes) > 1:
            rows += average_rows(passes, signal, bands, true_hz, half_waves, tolerance, outlier_level)
    return rows


def average_rows(
    passes: list[PassSignals],
    signal: str,
    bands,
    true_hz,
    half_waves=None,
    tolerance=DEFAULT_TOLERANCE,
    outlier_level=DEFAULT_OUTLIER_LEVEL,
    method: str = "peak-average",
) -> list[dict]:
    """The rows (as ``group_rows``, ``pass`` ``"all"``) of the passes' averaged spectrum of
    ``signal``, one per band, named ``method`` (``"peak-average"`` for a group's passes,
    ``"survey"`` for a survey's, ``survey``); arguments as ``group_rows``."""
    first = passes[0]
    xs = [p.signals[signal][0][:, 0] for p in passes]
    roads = [p.signals[signal][1][:, 0] for p in passes]
    fastest = max(p.speed for p in passes)

    def splits(speed: float):
        return None if half_waves is None else [speed / (2.0 * lk) for lk in half_waves]

    own = None if half_waves is None else [splits(p.speed) for p in passes]
    found = identify_average(xs, first.fs, bands, first.vehicle_hz, roads, False, splits(fastest), tolerance,
                             outlier_level, own)  # fmt: skip
    found = blind_average(found, [p.lag for p in passes], true_hz) if signal == "residual" else found
    return [result_row("all", signal, method, k, ident, true_hz[k]) for k, ident in enumerate(found)]


def single_rows(
    p: PassSignals, j: int, signal: str, bands, true_hz, resolution: float, half_waves=None,
    tolerance=DEFAULT_TOLERANCE, outlier_level=DEFAULT_OUTLIER_LEVEL,
) -> list[dict]:  # fmt: skip
    """The rows (as ``group_rows``, ``pass`` ``j``, method ``"peak"``) of one pass's own peak of
    ``signal``, flagged as one pass (without the group's ``"spread"``); arguments as ``group_rows``."""
    x, road = p.signals[signal]
    splits = None if half_waves is None else [p.speed / (2.0 * lk) for lk in half_waves]
    found = identify_flagged(x, p.fs, bands, "peak", p.vehicle_hz, road, resolution, False, splits, tolerance,
                             outlier_level)  # fmt: skip
    found = _blind(found, p.lag, true_hz) if signal == "residual" else found
    return [result_row(j, signal, "peak", k, ident, true_hz[k]) for k, ident in enumerate(found)]


def _long_enough(passes, signal: str, resolution: float) -> bool:
    """Every pass's record of ``signal`` is long enough for FDD at ``resolution`` [Hz]."""
    try:
        for p in passes:
            check_duration(p.signals[signal][0].shape[0] / p.fs, resolution, "fdd")
    except ValueError:
        return False
    return True


def result_row(pass_, signal, method, k, ident, f_true) -> dict:
    return {
        "pass": pass_, "signal": signal, "method": method, "mode": k + 1, "f_true [Hz]": float(f_true),
        "f_identified [Hz]": ident.frequency, "error [-]": (ident.frequency - f_true) / f_true, "flag": ident.flag,
        "uncertainty [Hz]": float(ident.uncertainty), "bias [Hz]": float(ident.bias),
    }  # fmt: skip
