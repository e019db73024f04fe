"""Identification methods by name, each returning flagged frequencies (``quality``).

``METHODS`` (the ``method`` column of the study):

- ``"peak"``: peak picking of the first channel's amplitude spectrum (``identify``);
- ``"fdd"``: the first singular value of the cross-spectral matrix of two or more channels
  (frequency-domain decomposition, ``identify``), of the record resampled as for SSI-COV;
- ``"ssi-cov"``: covariance-driven stochastic subspace identification with a stabilisation
  diagram (``ssi``) of the record resampled to ``SSI_RATE`` times the highest band edge;
- ``"peak-average"``: peak picking of the average of several passes' power spectra
  (``identify_average``), each pass scaled to unit power in the search bands first so that one
  loud pass does not outweigh the others, and all on one frequency grid (the spectra aligned).
  Road-roughness lines move with the speed and the other traffic's excitation varies from pass
  to pass; the bridge's frequency stays;
- ``"matched"``: a survey's passes each projected on the record the mode gives a moving sensor
  (its shape along the path at the pass's speed), the projections stacked (``matched``): the
  moving sensor's split f -+ v / (2 L_k) modelled, not picked. Not a one-record spectrum:
  ``matched.identify_matched`` runs it, ``identify_flagged`` refuses it.

``identify_flagged`` runs one method on one record; ``identify_average`` the average over passes.
Both take the sensor vehicle's natural frequencies (flag ``"vehicle"``) and, optionally, the
road-only part of the same signal (flag ``"road"``), and warn (``quality.warn_untrusted``) when
a mode is flagged, unless told not to.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import signal as sps

from bridge_ffrf import validation as v

from .identify import DEFAULT_GRID, amplitude_spectrum, check_duration, fdd_spectrum, pick_peak
from .outliers import DEFAULT_OUTLIER_LEVEL, effective_passes
from .quality import (
    DEFAULT_TOLERANCE,
    Identification,
    average_spread,
    context_flags,
    peak_flags,
    rival_line,
    value_at,
    warn_untrusted,
)
from .split import split_bias
from .ssi import ssi_cov
from .uncertainty import frequency_uncertainty

#: Resampling of a record for SSI-COV: this many times the highest band edge [-] (ours: 4 keeps
#: the modes well below Nyquist and the correlation lags few).
SSI_RATE = 4.0
#: Model orders of the stabilisation diagram (ours: 30, some fifteen modes, enough for the few
#: modes and the road's coloured response below the bands' edge).
SSI_MAX_ORDER = 30
#: Stability criteria of SSI-COV on a drive-by record: frequency and mode shape as
#: ``ssi.DEFAULT_CRITERIA``, the damping's relative change up to 50 % instead of 5 % (ours: a
#: crossing of a few seconds holds some ten to thirty cycles of the mode, too few to fix its
#: damping from order to order; the frequency is what drive-by identifies).
SSI_CRITERIA = {"damping": 0.5}


@dataclass(frozen=True)
class Method:
    """A registry entry: name, the spectrum it picks in (``(x, fs, bands) -> (f, amplitude)``),
    whether it needs several channels, and its source."""

    name: str
    spectrum: Callable
    multichannel: bool
    source: str


def _peak_spectrum(x, fs, bands):
    return amplitude_spectrum(x[:, 0], fs, DEFAULT_GRID)


def _resampled(x, fs, bands):
    """``x`` resampled to about ``SSI_RATE`` times the highest band edge (an integer factor), and its rate [Hz]."""
    q = max(int(fs // (SSI_RATE * max(b[1] for b in bands))), 1)
    return (sps.resample_poly(x, 1, q, axis=0) if q > 1 else x), fs / q


def _fdd_spectrum(x, fs, bands):
    y, fd = _resampled(x, fs, bands)
    f, s1 = fdd_spectrum(y, fd, DEFAULT_GRID, f_max=max(b[1] for b in bands) + 1.0)
    return f, np.sqrt(s1)


def _stacked_only(x, fs, bands):
    raise ValueError("'matched' stacks a survey's passes: call matched.identify_matched, not a one-record spectrum")


METHODS: dict[str, Method] = {
    m.name: m
    for m in (
        Method("peak", _peak_spectrum, False, "peak picking (Yang, Lin & Yau 2004)"),
        Method("fdd", _fdd_spectrum, True, "Brincker, Zhang & Andersen 2001"),
        Method("ssi-cov", _peak_spectrum, False, "Peeters & De Roeck 1999"),
        Method("peak-average", _peak_spectrum, False, "peak picking of spectra averaged over passes"),
        Method("matched", _stacked_only, False, "matched filter of the moving sensor's record (Kay 1998)"),
    )
}


def _pick(f, a, band) -> tuple[float, bool]:
    """(frequency [Hz], at the band's edge) of the largest value of ``a`` in ``band``."""
    inside = np.nonzero((f >= band[0]) & (f <= band[1]))[0]
    if inside.size == 0:
        return float("nan"), False
    k = inside[np.argmax(a[inside])]
    return pick_peak(f, a, band), bool(k in (inside[0], inside[-1]))


def _ssi(x, fs, bands) -> list[tuple[float, bool]]:
    """SSI-COV's frequency in each band, from the record resampled to ``SSI_RATE`` times the top edge."""
    y, fd = _resampled(x, fs, bands)
    n, n_ch = y.shape
    rows = max(int(np.ceil(SSI_MAX_ORDER / n_ch)) + 1, int(np.ceil(2 * fd / min(b[0] for b in bands))))
    rows = min(rows, n // 5)
    order = min(SSI_MAX_ORDER, rows * n_ch - (rows * n_ch) % 2)
    if rows < 2 or order < 2:
        return [(float("nan"), False) for _ in bands]
    return [(f, False) for f, _, _ in ssi_cov(y, fd, bands, max_order=order, block_rows=rows, criteria=SSI_CRITERIA)]


def _model_pick(m: Method, bands, band):
    """The peak picking of method ``m`` in ``band`` as a function of an (n, 1) record and its rate
    (``split.split_bias``); a multichannel method sees the record twice."""

    def pick(y, fs):
        y = np.column_stack([y, y]) if m.multichannel else y
        return _pick(*m.spectrum(y, fs, bands), band)[0]

    return pick


def _road_share(spectrum, road, fs, bands, f_id, a_id) -> float | None:
    if road is None or not np.isfinite(f_id) or a_id <= 0:
        return None
    fr, ar = spectrum(np.atleast_2d(np.asarray(road, float).T).T, fs, bands)
    return value_at(fr, ar, f_id) / a_id


def identify_flagged(
    signals,
    fs: float,
    bands,
    method: str = "peak",
    vehicle_hz=(),
    road=None,
    resolution=None,
    warn: bool = True,
    splits=None,
    tolerance: float = DEFAULT_TOLERANCE,
    outlier_level: float = DEFAULT_OUTLIER_LEVEL,
) -> list[Identification]:
    """Flagged frequencies [Hz] of each band by ``method`` (a key of ``METHODS``).

    Parameters
    ----------
    signals : (n,) or (n, n_channels) array
        The record (for "fdd" two or more channels; the others use the first).
    fs : float
        Sampling rate [Hz].
    bands : sequence of (low, high)
        Search bands [Hz] (``search_bands``).
    vehicle_hz : sequence of float
        The sensor vehicle's natural frequencies [Hz] (flag ``"vehicle"``).
    road : array like ``signals``, optional
        The road-only part of the same signal [same unit] (flag ``"road"``).
    resolution : float, optional
        Required resolution [Hz]: ``ValueError`` if the record is too short (``check_duration``).
    warn : bool
        Warn (``UntrustedIdentification``) when a mode is flagged.
    splits : sequence of float, optional
        Per band, the mode's driving split v / (2 L_k) [Hz] (flag ``"split"``).
    tolerance : float
        The error the user accepts, a share of the frequency [-] (flags ``"imprecise"``, ``"split"``).
    outlier_level : float
        The largest accepted probability that the band's peak is noise [-] (flag ``"snr"``, ``outliers``).
    """
    v.choice("identify_flagged", "method", method, tuple(m for m in METHODS if m not in ("peak-average", "matched")))
    x = np.asarray(signals, float)
    x = x[:, None] if x.ndim == 1 else x
    m = METHODS[method]
    if m.multichannel and x.shape[1] < 2:
        raise ValueError(f"identify_flagged: {method!r} needs two or more channels, got {x.shape[1]}")
    check_duration(x.shape[0] / fs, resolution, "fdd" if method == "fdd" else "peak")
    f, a = m.spectrum(x, fs, bands)
    picks = _ssi(x, fs, bands) if method == "ssi-cov" else [_pick(f, a, b) for b in bands]
    # 1 / T of the method's window [Hz]: the record, or FDD's segments of half of it
    rf = (2.0 if method == "fdd" else 1.0) * fs / x.shape[0]
    out = []
    splits = [0.0] * len(bands) if splits is None else list(splits)
    for band, (f_id, edge), split in zip(bands, picks, splits, strict=True):
        snr, flags = peak_flags(f, a, band, f_id, edge, rf, outlier_level)
        ident = Identification(f_id, snr, flags, frequency_uncertainty(snr, 1.0 / rf))
        share = _road_share(m.spectrum, road, fs, bands, f_id, value_at(f, a, f_id) if np.isfinite(f_id) else 0.0)
        if method == "ssi-cov":
            bias = split
        else:
            bias = split_bias(_model_pick(m, bands, band), f_id, split, x.shape[0] / fs, fs)
            bias = _widest(bias, rival_line(f, a, band, f_id, snr, split, rf, x.shape[0] / fs))
        out.append(context_flags(ident, rf, vehicle_hz, share, bias, tolerance))
    if warn:
        warn_untrusted(out, f"identify_flagged ({method})")
    return out


def average_spectrum(signals, fs: float, bands, grid: float = DEFAULT_GRID):
    """Frequencies [Hz] and the root of the mean power spectrum of several passes, each scaled
    to unit power over the bands and put on the grid of the first (module docstring); with the
    scale factors [1/unit]."""
    if len(signals) < 1:
        raise ValueError("average_spectrum: needs one or more passes")
    f0, power, scales = None, [], []
    for x in signals:
        f, a = amplitude_spectrum(np.asarray(x, float), fs, grid)
        inside = np.zeros(len(f), bool)
        for b in bands:
            inside |= (f >= b[0]) & (f <= b[1])
        scale = 1.0 / np.sqrt(np.mean(a[inside] ** 2))
        f0 = f if f0 is None else f0
        power.append(np.interp(f0, f, (a * scale) ** 2))
        scales.append(scale)
    return f0, np.sqrt(np.mean(power, axis=0)), scales


def identify_average(
    signals, fs: float, bands, vehicle_hz=(), roads=None, warn: bool = True, splits=None,
    tolerance: float = DEFAULT_TOLERANCE, outlier_level: float = DEFAULT_OUTLIER_LEVEL, pass_splits=None,
) -> list[Identification]:  # fmt: skip
    """Flagged frequencies [Hz] of each band from the passes' averaged spectrum ("peak-average").

    ``signals``: the passes' records ((n_k,) arrays, same ``fs``); ``roads``: their road-only parts,
    optional; ``splits``: per band, the largest driving split of the passes [Hz] (as
    ``identify_flagged``); ``tolerance`` the error the user accepts [-] and ``outlier_level`` the
    outlier probability [-] (as ``identify_flagged``); ``pass_splits``: per pass, per band, its
    own driving split [Hz], where the passes ran at different speeds: the split's model is then
    the passes' models averaged as the records are (``average_split_bias``). The flag ``"spread"`` is
    added where the passes' own peaks cannot vouch for the average within the tolerance
    (``quality.average_spread``: their standard error, Student's t). The uncertainty is that of
    the averaged spectrum's peak over the shortest pass's length, over sqrt(N) for N passes.
    """
    f, a, scales = average_spectrum(signals, fs, bands)
    rf = fs / min(len(x) for x in signals)
    singles = [amplitude_spectrum(np.asarray(x, float), fs) for x in signals]
    road_avg = None
    if roads is not None:
        power = [np.interp(f, *_sq(amplitude_spectrum(np.asarray(r, float), fs), scale))
                 for r, scale in zip(roads, scales, strict=True)]  # fmt: skip
        road_avg = np.sqrt(np.mean(power, axis=0))
    out = []
    for k, band in enumerate(bands):
        f_id, edge = _pick(f, a, band)
        levels = [np.median((ap[(fp >= band[0]) & (fp <= band[1])] * sc) ** 2)
                  for (fp, ap), sc in zip(singles, scales, strict=True)]  # fmt: skip
        snr, flags = peak_flags(f, a, band, f_id, edge, rf, outlier_level, effective_passes(levels))
        share = None
        if road_avg is not None and np.isfinite(f_id):
            share = value_at(f, road_avg, f_id) / value_at(f, a, f_id)
        split = 0.0 if splits is None else splits[k]
        # the noise of N independent passes averages: the peak's variance falls as 1 / N
        ident = Identification(f_id, snr, flags, frequency_uncertainty(snr, 1.0 / rf) / np.sqrt(len(signals)))
        if pass_splits is None:
            bias = split_bias(_model_pick(METHODS["peak"], bands, band), f_id, split, 1.0 / rf, fs)
        else:
            durations = [len(x) / fs for x in signals]
            bias = average_split_bias(band, f_id, [ps[k] for ps in pass_splits], durations, fs)
        kept = effective_passes(levels)
        bias = _widest(bias, rival_line(f, a, band, f_id, snr, split, rf, 1.0 / rf, kept))
        ident = context_flags(ident, rf, vehicle_hz, share, bias, tolerance)
        if average_spread([_pick(fp, ap, band)[0] for fp, ap in singles], f_id, ident.bias, tolerance):
            ident = ident.with_flags("spread")
        out.append(ident)
    if warn:
        warn_untrusted(out, "identify_average")
    return out


def average_split_bias(band, frequency: float, splits, durations, fs: float) -> float:
    """[Hz] the averaged spectrum's bias from the moving sensor's split: each pass's model record
    (``split.moving_mode`` at its own split [Hz] and duration [s]) averaged as the passes are
    (``average_spectrum``) and picked in ``band``, less ``frequency``; the lines f -+ v / (2 L_k)
    move with each pass's speed while f stays, so passes at distinct speeds average the split
    out. 0 where a pass has no split or the frequency is not found."""
    from .split import moving_mode

    if not np.isfinite(frequency) or not all(s > 0 for s in splits):
        return 0.0
    models = [moving_mode(frequency, s, d, fs) for s, d in zip(splits, durations, strict=True)]
    f, a, _ = average_spectrum(models, fs, [band])
    return float(_pick(f, a, band)[0] - frequency)


def _widest(bias: float, rival: float) -> float:
    """The split's part of the error budget [Hz]: the model's bias, or the distance to the
    mode's other line where the noise could have picked that one (``quality.rival_line``)."""
    return bias if not np.isfinite(bias) or abs(bias) >= rival else rival


def _sq(spectrum, scale):
    f, a = spectrum
    return f, (a * scale) ** 2
