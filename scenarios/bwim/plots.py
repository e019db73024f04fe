"""Figures of the B-WIM study: gross-weight and axle errors against speed by road class, and the
calibrated influence line against the model's. Each function draws on ``ax`` (or new axes) and
returns the axes."""

from __future__ import annotations

import numpy as np

from .cost323 import TOLERANCES
from .study import MAX_AXLES, ROADS

COLOURS = dict(zip(ROADS, ("tab:green", "tab:blue", "tab:orange", "tab:red"), strict=True))
MARKERS = {"beam": "o", "paper": "s"}


def _axes(ax):
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7.5, 4.5))
    return ax


def plot_gvw_errors(rows, settings, ax=None):
    """Gross-weight error [%] against speed [m/s], colour by road, marker by bridge; the B+(7)
    tolerance dashed."""
    ax = _axes(ax)
    for bridge in settings.bridges:
        for road in settings.roads:
            sel = [r for r in rows if r["bridge"] == bridge and r["road"] == road and "unsolved" not in r["flags"]]
            if sel:
                x, y = [r["speed [m/s]"] for r in sel], [100 * r["error [-]"] for r in sel]
                ax.scatter(x, y, s=14, c=COLOURS[road], marker=MARKERS.get(bridge, "^"), label=f"{bridge}, road {road}")
    delta = TOLERANCES["gross weight"][1]
    for sign in (1, -1):
        ax.axhline(sign * delta, color="k", ls="--", lw=0.8, label="B+(7) tolerance" if sign > 0 else None)
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("gross weight error [%]")
    ax.set_title("B-WIM gross weight error against speed")
    ax.legend(fontsize=7, ncol=2)
    return ax


#: [%] The axle-error figure's range; the points beyond it are counted in its title.
AXLE_RANGE = 100.0


def plot_axle_errors(rows, settings, bridge: str, ax=None):
    """Every axle's error [%] against speed [m/s] on ``bridge``: single axles (dots) and axles
    of a group (crosses), colour by road; the axis spans +-``AXLE_RANGE``, the points beyond it
    counted in the title."""
    ax = _axes(ax)
    beyond = 0
    for road in settings.roads:
        sel = [r for r in rows if r["bridge"] == bridge and r["road"] == road and "unsolved" not in r["flags"]]
        single, grouped = [], []
        for r in sel:
            in_group = {int(i) for g in r["groups"].split("|") if "-" in g for i in g.split("-")}
            for k in range(1, MAX_AXLES + 1):
                t, e = r[f"axle{k} true [kN]"], r[f"axle{k} estimated [kN]"]
                if isinstance(t, float) and np.isfinite(t):
                    (grouped if k in in_group else single).append((r["speed [m/s]"], 100 * (e - t) / t))
        for points, marker, what in ((single, "o", "single axle"), (grouped, "x", "axle of a group")):
            if points:
                x, y = np.array(points).T
                beyond += int(np.sum(np.abs(y) > AXLE_RANGE))
                ax.scatter(x, y, s=12, marker=marker, c=COLOURS[road], label=f"{what}, road {road}")
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("axle load error [%]")
    ax.set_ylim(-AXLE_RANGE, AXLE_RANGE)
    ax.set_title(f"B-WIM axle load errors, {bridge} bridge ({beyond} axles beyond ±{AXLE_RANGE:g} %)")
    ax.legend(fontsize=7, ncol=2)
    return ax


def plot_influence_lines(calibrated, model, ax=None, title: str = ""):
    """The calibrated influence line of each girder [µε per 100 kN] against position [m], with
    the FE model's dashed; with several weighing sections, each section's girder sum."""
    ax = _axes(ax)
    several = calibrated.sections is not None
    if several:
        calibrated, model = calibrated.total(), model.total()
    for g, name in enumerate(calibrated.sections if several else calibrated.girders):
        ax.plot(calibrated.x, 1e6 * 1e5 * calibrated.ordinates[:, g], lw=1.2, label=f"{name}, calibrated")
        label = ("FE model" if g == 0 else None) if several else f"{name}, FE model"
        ax.plot(model.x, 1e6 * 1e5 * model.ordinates[:, g], "k--", lw=0.8, label=label)
    ax.set_xlabel("axle position x [m]")
    ax.set_ylabel("strain per 100 kN axle [µε]" + (", girders' sum" if several else ""))
    where = "sections" if several else "section"
    ax.set_title(f"influence lines of the weighing {where}, {title} bridge, lane {calibrated.lane or '-'}")
    ax.legend(fontsize=7 if several else 8, ncol=2 if several else 1)
    return ax
