"""Figures of the drive-by study: spectra with the true frequencies marked, and the error of
mode 1 against speed per method, one panel per road class. Drawing functions take ``ax`` (or
make new axes) and return it."""

from __future__ import annotations

import numpy as np

from . import summary as s
from .study import ROADS


def plot_spectra(spectra, true_hz, ax=None, title: str = ""):
    """Amplitude spectra ``spectra`` (label -> (frequency [Hz], amplitude)) up to 1.3 times the
    highest true bending frequency ``true_hz`` [Hz] (marked), each scaled to its largest there."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7.5, 4.5))
    top = 1.3 * max(true_hz)
    for label, (f, a) in spectra.items():
        keep = (f > 0.3) & (f <= top)
        ax.semilogy(f[keep], a[keep] / a[keep].max(), label=label, lw=1.0)
    for k, f in enumerate(true_hz):
        ax.axvline(f, color="k", ls="--", lw=0.8, label="true bending frequencies" if k == 0 else None)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("amplitude / its largest [-]")
    ax.set_title(title)
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    return ax


def _style(k: int) -> dict:
    """The k-th method's colour and line: the ten default colours, then dashed (``plot_error_against_speed``)."""
    return {"color": f"C{k % 10}", "ls": "-" if k < 10 else "--"}


#: [%] where the band of failed medians (flagged, or none found) starts, above the lines: each
#: method's crosses in its own row, ``FAILED_STEP`` times the row below, so that crosses of
#: several methods at one speed do not hide each other's colours.
FAILED_AT, FAILED_STEP = 30.0, 1.25


def failed_row(k: int) -> float:
    """[%] the height of the k-th method's failed medians in ``plot_error_against_speed``."""
    return FAILED_AT * FAILED_STEP**k


def plot_error_against_speed(rows, bridge: str, road: str, traffic: bool, ax=None, methods=None):
    """Median abs(error) [%] of mode 1 against speed, a line per (signal, method, sensor) (of
    ``methods``, default those in ``rows``, in that order for the colours); flagged results
    count as failed (infinite), and a median that is a failure is drawn as a cross in the
    method's own row of the shaded band above ``FAILED_AT`` (``failed_row``), not joined to the
    line (which runs through the medians that are numbers)."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(5, 4))
    picked = s.select(rows, bridge=bridge, road=road, traffic=traffic, mode=1)
    speeds = np.array(sorted({r["speed [m/s]"] for r in picked}))
    keys = methods if methods is not None else s.methods_of(picked)
    top = failed_row(len(keys))  # a row above the last
    ax.axhspan(FAILED_AT / FAILED_STEP, top, color="0.92", zorder=0)
    for k, key in enumerate(keys):
        if not s.select(picked, **s.of_method(key)):
            continue
        e = np.array([100 * s.median_error(picked, **s.of_method(key), **{"speed [m/s]": v}) for v in speeds])
        failed = ~np.isfinite(e)
        ax.semilogy(speeds, np.where(failed, np.nan, e), marker="o", ms=3, label=s.method_label(key), **_style(k))
        ax.plot(speeds[failed], np.full(failed.sum(), failed_row(k)), "x", ms=4, color=_style(k)["color"])
    ax.axhline(2.0, color="k", ls=":", lw=0.8)
    ax.set_ylim(0.01, top)
    # no number inside the band, which holds failures, not errors: one tick there, "failed"
    from matplotlib.ticker import NullLocator

    ticks = [y for y in (0.01, 0.1, 1.0, 10.0) if y < FAILED_AT / FAILED_STEP]
    middle = float(np.sqrt(FAILED_AT * failed_row(max(len(keys) - 1, 0))))
    ax.set_yticks([*ticks, middle], [f"{y:g}" for y in ticks] + ["failed"])
    ax.yaxis.set_minor_locator(NullLocator())
    ax.set_xlabel("speed [m/s]")
    ax.set_ylabel("median |error| of mode 1 [%]")
    ax.set_title(f"road {road}")
    ax.grid(True, alpha=0.3)
    return ax


#: Legend entries per row below the panels of ``write_error_figure``.
LEGEND_COLUMNS = 4


def write_error_figure(rows, bridge: str, traffic: bool, path):
    """One panel per road class of ``plot_error_against_speed``, the legend below them (one
    entry per method, the same colours in every panel); returns ``path``."""
    import matplotlib.pyplot as plt

    from bridge_ffrf.files import write_figure_atomic
    from postproc.plots import check_labelled

    roads = [r for r in ROADS if s.select(rows, bridge=bridge, road=r)]
    methods = s.methods_of(s.select(rows, bridge=bridge, traffic=traffic, mode=1))
    legend_rows = -(-len(methods) // LEGEND_COLUMNS)
    height = 4.0 + 0.22 * legend_rows  # [in] the panels' 4 in and the legend's rows
    fig, axes = plt.subplots(1, len(roads), figsize=(3.6 * len(roads), height), sharey=True, squeeze=False)
    for ax, road in zip(axes[0], roads, strict=True):
        plot_error_against_speed(rows, bridge, road, traffic, ax, methods)
    entries = {}
    for ax in axes[0]:
        entries.update(zip(*reversed(ax.get_legend_handles_labels()), strict=True))
    labels = [s.method_label(m) for m in methods if s.method_label(m) in entries]
    fig.legend([entries[x] for x in labels], labels, loc="lower center", ncol=LEGEND_COLUMNS, fontsize=7,
               frameon=False)  # fmt: skip
    what = "with" if traffic else "without"
    fig.suptitle(f"{bridge}, {what} other traffic (x in the grey band: median failed, flagged; a row per method)")
    fig.tight_layout(rect=(0, (0.22 * legend_rows + 0.1) / height, 1, 1))
    check_labelled(fig)
    write_figure_atomic(fig, path, dpi=110)
    plt.close(fig)
    return path


def write_spectra_figure(spectra, true_hz, bridge: str, path):
    """``plot_spectra`` of one bridge to ``path``."""
    from ..studies.plots import write_figure

    return write_figure(path, lambda ax: plot_spectra(spectra, true_hz, ax, f"{bridge}: two-axle car, no traffic"))
