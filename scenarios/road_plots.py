"""Plots of a road: the profile and its Welch PSD against the target (paper Fig. 6)."""

from __future__ import annotations

import numpy as np
from scipy import signal

from .road import Road
from .roughness import psd as make_psd


def road_psd(road: Road, track: str = "left", segment_length: float = 100.0) -> tuple[np.ndarray, np.ndarray]:
    """One-sided Welch PSD [m^2/(c/m)] of a track's random profile (bumps excluded)
    against spatial frequency [c/m]; Hann segments of ``segment_length`` metres."""
    i = ("left", "right").index(track)
    z = road.elevation_grid[i]
    nperseg = min(len(z), max(8, int(round(segment_length / road.dx))))
    return signal.welch(z, fs=1.0 / road.dx, nperseg=nperseg)


def plot_road_psd(road: Road, ax=None, segment_length: float = 100.0):
    """Welch PSD of both tracks and the target PSD on log axes (paper Fig. 6)."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4))
    band = road.description.get("band", [0.01, 10.0])
    for track in ("left", "right"):
        f, p = road_psd(road, track, segment_length)
        keep = (f >= band[0]) & (f <= band[1])
        ax.loglog(f[keep], p[keep], lw=0.8, label=f"{track} track (Welch)")
    gen = road.description.get("generator")
    if gen in ("paper", "iso8608"):
        params = {k: v for k, v in road.description["psd"].items() if k not in ("name", "gd0")}
        spectrum = make_psd(gen, **params)
        om = np.geomspace(*band, 200)
        scale = 2.0 if road.description.get("sided") == "two" else 1.0
        ax.loglog(om, scale * spectrum(om), "k--", label=f"target ({gen})")
    ax.set_xlabel("spatial frequency [c/m]")
    ax.set_ylabel("PSD [m$^2$/(c/m)]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return ax


def plot_profile(road: Road, ax=None, x_range: tuple[float, float] | None = None, step: float | None = None):
    """Elevation of both tracks [mm] over x [m], bumps included."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(8, 3))
    lo, hi = x_range if x_range is not None else road.x_range
    x = np.arange(lo, hi, step or road.dx / 2)
    for track in ("left", "right"):
        ax.plot(x, 1e3 * road.elevation(x, track), lw=0.8, label=track)
    ax.set_xlabel("x [m] (0 at the A1 joint)")
    ax.set_ylabel("elevation [mm]")
    ax.legend()
    ax.grid(True, alpha=0.3)
    return ax
