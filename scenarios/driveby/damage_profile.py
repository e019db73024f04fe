"""The apparent profile's change along the deck, for the eye: the damaged survey's contact
points minus the sound survey's (``damage_locate.profile_difference``) integrated twice in time
under the front axle, beside the fitted zone's change of the static deflection
(``damage_locate``; OBrien, E.J. & Keenahan, J., 2015, Struct. Control Health Monit. 22(5),
813-825, plot this difference along the span)."""

from __future__ import annotations

import numpy as np

from .damage_locate import LOWPASS_SHARE, ProfileLocation, profile_difference
from .damage_zones import ZoneChanges, deflection_under_tyres


def _along_path(record, values, grid) -> np.ndarray:
    """``values`` (n,) of the front axle's tyres' time line at the positions ``grid`` [m] it passes."""
    return np.interp(grid, record.tyre_x[:, 0], values)


def integrate_twice(record, acceleration) -> np.ndarray:
    """(n,) [m]: ``acceleration`` (n,) [m/s^2] integrated twice in time from the front axle's
    entry onto the deck, less the line that makes it zero at its exit too (a deflection is zero
    at the supports)."""
    from scipy.integrate import cumulative_trapezoid

    dt = 1.0 / record.fs
    x = record.tyre_x[:, 0]
    on = np.nonzero((x >= record.deck[0]) & (x <= record.deck[1]))[0]
    a, b = on[0], on[-1]
    w = np.zeros_like(acceleration)
    w[a:] = cumulative_trapezoid(cumulative_trapezoid(acceleration[a:], dx=dt, initial=0.0), dx=dt, initial=0.0)
    return w - w[b] * (np.arange(len(w)) - a) / (b - a)


def profile_curves(changes: ZoneChanges, pairs, found: ProfileLocation, f1: float, points: int = 201,
                   lane_y: float = 0.0) -> dict:  # fmt: skip
    """The apparent profile's change along the path [m] under the front axle (its tyres'
    mean), averaged over the pairs: ``"x"`` [m] along the deck, ``"measured"`` (the
    difference integrated twice, ``integrate_twice``) and ``"fitted"`` (the fitted zone's
    ``deflection_under_tyres`` with the same low-pass; its change from ``changes``, the tyres'
    lines about ``lane_y`` [m]), and the zone found, ``"zone"`` [m]."""
    from .contact import lowpass

    f_low = LOWPASS_SHARE * f1
    x = changes.x
    zone = (found.centre - found.length / 2, found.centre + found.length / 2)
    dF = found.amplitude * changes.changes[int(np.argmin(np.abs(changes.centres - found.centre)))]
    grid = np.linspace(x[0], x[-1], points)
    measured, fitted = [], []
    for s, d in pairs:
        front = [j for j, t in enumerate(s.model.tyres) if t.x == max(t.x for t in s.model.tyres)]
        diff = profile_difference(s, d, f_low)[:, front].mean(axis=1)
        measured.append(_along_path(s, integrate_twice(s, diff), grid))
        tyre_w = deflection_under_tyres(s, x, dF, changes.tyre_lines(s, lane_y))
        fitted.append(_along_path(s, lowpass(tyre_w, s.fs, f_low)[:, front].mean(axis=1), grid))
    return {"x": grid, "measured": np.mean(measured, axis=0), "fitted": np.mean(fitted, axis=0), "zone": zone}
