"""Plots of post-processed results. Every function takes ``ax=None`` and returns the axes
(or an array of axes); nothing is shown or saved."""

from __future__ import annotations

import numpy as np

from .spectra import fourier_spectrum


def _axes(ax, n=1, figsize=(8, 3)):
    import matplotlib.pyplot as plt

    if ax is not None:
        return ax
    _, axes = plt.subplots(1, n, figsize=figsize, squeeze=False)
    return axes[0] if n > 1 else axes[0, 0]


def plot_history_and_spectrum(time, values, ax=None, label: str = "", unit: str = "m/s$^2$", f_max: float = 50.0):
    """Time history (left) and its Fourier amplitude spectrum (right): paper Fig. 7.
    ``ax`` is a pair of axes or None."""
    axes = _axes(ax, 2, figsize=(11, 3))
    t = np.asarray(time, float)
    fs = 1.0 / np.median(np.diff(t))
    axes[0].plot(t, values, lw=0.7)
    axes[0].set_xlabel("time [s]")
    axes[0].set_ylabel(f"{label} [{unit}]")
    f, a = fourier_spectrum(values, fs)
    keep = f <= f_max
    axes[1].plot(f[keep], a[keep], lw=0.7)
    axes[1].set_xlabel("frequency [Hz]")
    axes[1].set_ylabel(f"Fourier amplitude [{unit}]")
    for a_ in axes:
        a_.grid(True, alpha=0.3)
    return axes


def plot_band_levels(centres, levels_by_case: dict, ax=None, reference_label: str = "re 1e-5 m/s$^2$"):
    """Grouped bars of 1/3-octave band levels per case (paper Fig. 10)."""
    ax = _axes(ax, figsize=(10, 3.5))
    centres = np.asarray(centres)
    n = len(levels_by_case)
    width = 0.8 / max(n, 1)
    pos = np.arange(len(centres))
    for i, (case, levels) in enumerate(levels_by_case.items()):
        shown = np.where(np.isfinite(levels), levels, np.nan)  # an empty band (-inf dB) draws no bar
        ax.bar(pos + (i - (n - 1) / 2) * width, shown, width, label=case)
    ax.set_xticks(pos)
    ax.set_xticklabels([f"{c:.3g}" for c in centres], rotation=60)
    ax.set_xlabel("1/3-octave band centre [Hz]")
    ax.set_ylabel(f"VL [dB {reference_label}]")
    ax.legend(fontsize=8)
    ax.grid(True, axis="y", alpha=0.3)
    return ax


def plot_ovl_along(positions, ovl_by_case: dict, ax=None):
    """OVL against position along the span for several cases (paper Fig. 11)."""
    ax = _axes(ax, figsize=(8, 3.5))
    for case, ovl in ovl_by_case.items():
        ax.plot(positions, ovl, "-o", ms=3, label=case)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("OVL [dB]")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    return ax


def plot_reaction(time, dynamic_by_case: dict, ax=None):
    """Dynamic component of a reaction against time per case (paper Fig. 12), in kN."""
    ax = _axes(ax, figsize=(8, 3))
    for case, dyn in dynamic_by_case.items():
        ax.plot(time, np.asarray(dyn) / 1e3, lw=0.7, label=case)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("dynamic reaction [kN]")
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    return ax


def plot_rms_bars(rms_by_case: dict, ax=None, unit_scale: float = 1e-3, unit: str = "kN"):
    """Bars of the RMS dynamic reaction per case (paper Fig. 13)."""
    ax = _axes(ax, figsize=(6, 3))
    names = list(rms_by_case)
    ax.bar(range(len(names)), [rms_by_case[k] * unit_scale for k in names])
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names, rotation=30)
    ax.set_ylabel(f"RMS dynamic reaction [{unit}]")
    ax.grid(True, axis="y", alpha=0.3)
    return ax
