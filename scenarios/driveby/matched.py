"""The matched survey: a survey's passes projected on the record a mode of frequency f gives a
moving sensor, and stacked (method ``"matched"`` of the study).

Why. A mode of frequency f, shape phi(x) on the sensor's path and modal coordinate q(t) is seen
from a contact point at x(t) = x_0 + v t as phi(x(t)) q(t); the sensors measure its second
derivative

    d^2/dt^2 [phi(x) q] = v^2 phi''(x) q + 2 v phi'(x) q' + phi(x) q''.

With q = cos(w t + theta) the spectrum of this record is the two lines f -+ v / (2 L_k) of Yang,
Lin & Yau (2004; ``split``), and the plain spectrum's peak is biased by them: where the shape
changes sign along the path (two half-waves) the record's spectrum has a dip at f and the peak
sits on a line; where the lines merge, the acceleration's weighting lifts the upper one. On
a synthetic survey about 10 m/s (11 passes at 5-15 m/s, tests/test_driveby_matched.py) the
averaged spectrum's peak sits +4.4 % above f for a 30 + 30 m girder's mode at 2.98 Hz and
+1.0 % for a 25 m beam's at 2.52 Hz; on the simulated beam without sensor noise the smooth
road's survey reads +0.91 % and class A's +2.47 % (the road-driven forcing adds to the
weighting: docs/driveby.md, "The matched survey").

But the shape and each pass's speed are known: the bridge's geometry and the vehicle's
speedometer are inputs, not the answer. So for a candidate f the record's
expected form is known up to an amplitude and a phase, the span of

    g_c(t) = d^2/dt^2 [phi(x(t)) cos(w t)],    g_s(t) = d^2/dt^2 [phi(x(t)) sin(w t)],

and the least-squares projection of the record on that span, E(f) = b^T G^-1 b (b the record's
products with g_c and g_s, G their Gram matrix), is the share of the record the mode at f
explains: the generalized likelihood ratio statistic of a signal of known form and unknown
amplitude and phase in white noise, a linear model's projection (Kay 1998, "Fundamentals of
Statistical Signal Processing, Vol. II: Detection Theory", Prentice Hall, ch. 7, deterministic
signals with unknown parameters). It peaks at the
mode's f, not at a line, because the demodulation by phi folds the two lines back onto f. The
residual of two contact points keeps the form: front(t) minus rear(t + tau) is
d^2/dt^2 [phi(x(t)) (q(t) - q(t + tau))], one sinusoid at f times phi at the front tyre's x.

Stacking. Each pass's E_k(f) is scaled to unit mean over the search band (as the survey's
spectra are, ``methods.average_spectrum``, so that a loud pass does not outweigh the others)
and the passes' scaled E_k are averaged: the passes' own lines move with their speeds, the f
they share stays. The frequency is the stack's largest value in the band, refined by a
parabola (``identify.pick_peak``).

What the model leaves out, and what then carries the error: the damping (q decays, a real
envelope: symmetric, so no bias to first order), the vibration's build-up and the road-driven
forcing during the crossing (q is a narrow-band random process, not one sinusoid: its wandering
phase scatters each pass's peak, which the stack averages and the ``spread`` flag weighs), and
the forced response at the forcing's frequencies.

Flags (``quality``): ``edge``, ``snr`` (for white noise E is chi-square with two degrees of
freedom, as a periodogram bin, so the stack, a mean of N such draws per frequency, is
chi-square with 2 N degrees of freedom over 2 N, and its outlier test is the averaged
spectrum's with the passes' effective number, ``outliers.averaged_probability``), ``vehicle``,
``road`` (the road-only part through the same estimator), ``spread``, ``blind`` (``runs``),
``imprecise``. ``split`` does not apply: the split is the model, so its bias is taken as 0; the
uncertainty is the averaged spectrum's over the shortest pass, with the demodulated record's
factor for the mode's own shape (``matched_kappa``): the noise's part only, a floor.

``spread``: the flag must bound what the passes' disagreement does to the stack's answer, not to
a pass's. The stack's frequency is not the mean of the passes' own peaks (a pass whose peak the
noise moved, or whose road drive set it elsewhere, still adds its E_k at the stack's f), so its
scatter is that of the stack's own peak over the passes, the bootstrap's (``stack_spread``:
the passes resampled, the stack re-picked; Efron 1979), which sees a rival peak that some
passes favour as well as the wander about one peak. Flagged when Student's t_0.975 with N - 1
degrees of freedom times that standard error exceeds ``tolerance`` of f (the survey's rule,
``quality.average_spread``, on the stack's own standard error). Chosen on fresh roads
(roughness samples 1-3, ``benchmarks/driveby_spread.py``, docs/driveby.md): there the
bootstrap's 95 % interval covered 96 % of the right answers' errors, where the jackknife's
(Efron & Stein 1981) covered 77 % and the sandwich's (its linearisation) 62 %, and it let no
answer in a band without a bridge mode through unflagged; on samples 4-6, held out from that
choice, it covered 97 % and let 1 of 126 through (the passes' own peaks' test: 2). Cochran's Q (Cochran 1954) of the
passes' own peaks against their own noise bounds rejected 138 of the 180 right answers: the
road-driven forcing moves each pass's peak far beyond its noise, so heterogeneity is the rule,
not the sign of a wrong peak.
"""

from __future__ import annotations

import numpy as np
from scipy import signal as sps
from scipy.interpolate import CubicSpline
from scipy.stats import t as student

from bridge_ffrf import validation as v

from .identify import DEFAULT_GRID, pick_peak
from .outliers import DEFAULT_OUTLIER_LEVEL, effective_passes
from .quality import (
    DEFAULT_TOLERANCE,
    Identification,
    context_flags,
    peak_flags,
    value_at,
    warn_untrusted,
)
from .uncertainty import frequency_uncertainty, peak_uncertainty_factor

#: The method's name in the study's ``method`` column.
MATCHED_METHOD = "matched"
#: Draws of the passes' bootstrap (``stack_spread``) [-] (ours: the standard error of a bootstrap
#: standard error from B draws is about 1 / sqrt(2 B) of it, 3.5 % at 400; Efron & Tibshirani
#: 1993, ch. 6.4, find 25-200 enough).
BOOTSTRAP_DRAWS = 400
#: The bootstrap's seed [-] (fixed: the same passes give the same flag).
BOOTSTRAP_SEED = 0
#: The decimated record's rate, this many times the band's top edge [-] (ours: 8 keeps the mode's
#: band far below the Nyquist frequency and the basis well sampled; the cost is the projection's).
MATCHED_RATE = 8.0


def matched_kappa(shape) -> float:
    """kappa [-] of ``uncertainty`` for the mode's demodulated record: the window and the envelope
    are both the mode's ``shape`` along the path ((x [m], phi [-]); the estimator weighs the record
    by the shape it expects, ``uncertainty.peak_uncertainty_factor``'s ``"matched"``), with t the
    position over the path's length (a constant speed). Per mode: 1.96 for one half-wave of a
    sine, 1.33 for two (a shape that changes sign puts more of the record's weight near its ends,
    far from its centroid, where a frequency error shows most as a phase error, so its frequency
    is fixed better). It counts the shape's phi q'' part of the record only; the v^2 phi'' q and
    2 v phi' q' parts are smaller by about (v / (2 L_k f))^2 and v / (L_k f) (L_k the half-wave's
    length: at 10-15 m/s on the study's bridges the second is 16-24 % of the record)."""
    x, phi = (np.asarray(a, float) for a in shape)
    return peak_uncertainty_factor(lambda t: np.interp(x[0] + t * (x[-1] - x[0]), x, phi), window="matched")


def shape_terms(shape, position) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """phi, phi' [1/m] and phi'' [1/m^2] of ``shape`` ((x [m], phi [-]) along the path,
    ``bridges.path_shapes``) at ``position`` [m] (a cubic spline through the table)."""
    x, phi = (np.asarray(a, float) for a in shape)
    spline = CubicSpline(x, phi)
    p = np.asarray(position, float)
    return spline(p), spline(p, 1), spline(p, 2)


def matched_power(x, fs: float, position, speed: float, shape, grid: float = DEFAULT_GRID):
    """Frequencies [Hz] (0 up to a quarter of ``fs``, about ``grid`` [Hz] apart) and E(f)
    [unit^2]: the energy of the record ``x`` ((n,), sampled at ``fs`` [Hz]) that the mode at f
    explains, seen from a sensor at ``position`` ((n,) [m] along the path, moving at ``speed``
    [m/s]) through ``shape`` (module docstring).

    With G(t) = (A + i w B - w^2 C) exp(i w t), A = v^2 phi'', B = 2 v phi', C = phi (so that
    g_c = Re G, g_s = Im G), every sum the projection needs is a Fourier sum: the sum of x G of
    x A, x B and x C at w; the sum of G squared of A^2, A C, C^2, B^2, A B and B C at 2 w; and
    the sum of G times its conjugate of plain sums; so one zero-padded FFT per product gives
    every frequency of the grid at once.
    """
    v.positive("matched_power", "fs", fs, "Hz")
    v.positive("matched_power", "speed", speed, "m/s")
    v.positive("matched_power", "grid", grid, "Hz")
    x = v.array("matched_power", "x", x, shape=(None,))
    position = v.array("matched_power", "position", position, shape=(len(x),))
    _check_on_shape("matched_power", shape, position)
    phi, d1, d2 = shape_terms(shape, position)
    a, b, c = speed**2 * d2, 2 * speed * d1, phi
    nfft = max(len(x), int(np.ceil(fs / grid)))
    n_f = nfft // 4  # 2 w stays below the Nyquist frequency
    f = np.arange(n_f) * fs / nfft
    w = 2 * np.pi * f

    def at_w(y):  # sum of y(t) exp(i w t) at each w of the grid
        return np.conj(np.fft.rfft(y, nfft))[:n_f]

    def at_2w(y):  # the same at 2 w
        return np.conj(np.fft.rfft(y, nfft))[: 2 * n_f : 2]

    xg = at_w(x * a) + 1j * w * at_w(x * b) - w**2 * at_w(x * c)
    gg = (at_2w(a * a) - 2 * w**2 * at_2w(a * c) + w**4 * at_2w(c * c) - w**2 * at_2w(b * b)
          + 2j * (w * at_2w(a * b) - w**3 * at_2w(b * c)))  # fmt: skip
    g2 = np.sum(a * a) - 2 * w**2 * np.sum(a * c) + w**4 * np.sum(c * c) + w**2 * np.sum(b * b)
    cc, ss, cs = 0.5 * (g2 + gg.real), 0.5 * (g2 - gg.real), 0.5 * gg.imag
    bc, bs = xg.real, xg.imag
    det = cc * ss - cs**2
    with np.errstate(divide="ignore", invalid="ignore"):  # f = 0: the sine's basis vanishes
        e = (ss * bc**2 - 2 * cs * bc * bs + cc * bs**2) / det
    return f, np.where(det > 1e-12 * g2**2, e, 0.0)


def _check_on_shape(owner: str, shape, position) -> None:
    """The positions [m] lie on the shape's table (x ascending): the spline is not extrapolated."""
    xs = v.array(owner, "shape[0] (x)", shape[0], shape=(None,))
    if len(xs) < 2 or np.any(np.diff(xs) <= 0):
        raise ValueError(f"{owner}.shape: x [m] must hold two or more ascending points, got {xs[:4]}...")
    slack = 1e-9 * max(1.0, xs[-1] - xs[0])
    if position.size and (position.min() < xs[0] - slack or position.max() > xs[-1] + slack):
        raise ValueError(f"{owner}.position: the sensor's positions {position.min():g} .. {position.max():g} m "
                         f"leave the shape's x = {xs[0]:g} .. {xs[-1]:g} m; give the record on the deck "
                         "only")  # fmt: skip


def _check_band(owner: str, band) -> tuple[float, float]:
    edges = v.numbers_(owner, "band", band, low=0.0, low_open=True, unit="Hz")
    if len(edges) != 2 or not edges[0] < edges[1]:
        raise ValueError(f"{owner}.band must be (low, high) [Hz] with low < high, got {tuple(band)!r}")
    return edges


def _decimated(x, position, fs: float, band):
    """``x`` and ``position`` at about ``MATCHED_RATE`` times the band's top edge (an integer
    factor; ``x`` anti-alias filtered, ``position`` sampled), and the rate [Hz]."""
    q = max(int(fs // (MATCHED_RATE * band[1])), 1)
    if q == 1:
        return np.asarray(x, float), np.asarray(position, float), fs
    return sps.resample_poly(np.asarray(x, float), 1, q), np.asarray(position, float)[::q], fs / q


def common_grid(records, fs: float, band, grid: float = DEFAULT_GRID) -> float:
    """[Hz] the grid step, at most ``grid``, at which every pass of ``records`` (as
    ``matched_stack``), decimated for ``band``, pads to one FFT length: one grid for all."""
    fd = _decimated(np.zeros(2), np.zeros(2), fs, band)[2]
    q = int(round(fs / fd))
    longest = max(-(-len(x) // q) for x, _, _ in records)
    return min(grid, fd / longest)


def matched_stack(records, fs: float, band, shape, grid: float = DEFAULT_GRID):
    """The passes' stacked matched spectrum: frequencies [Hz] (``matched_power``'s grid,
    ``common_grid``, the passes decimated alike), the mean of the passes' E_k each scaled to unit mean over ``band``
    [Hz] [-], the scaled E_k (passes x frequencies) and the scales [1/unit^2]. ``records``: per
    pass (x (n,), position (n,) [m], speed [m/s]), padded alike to the longest."""
    if len(records) < 1:
        raise ValueError("matched_stack: needs one or more passes")
    band = _check_band("matched_stack", band)
    step = common_grid(records, fs, band, grid)
    each, scales = [], []
    for x, position, speed in records:
        y, p, fd = _decimated(x, position, fs, band)
        f, e = matched_power(y, fd, p, speed, shape, step)
        inside = (f >= band[0]) & (f <= band[1])
        scale = 1.0 / np.mean(e[inside]) if np.mean(e[inside]) > 0 else 0.0
        each.append(e * scale)
        scales.append(scale)
    each = np.array(each)
    return f, each.mean(axis=0), each, scales


def stack_spread(frequency, each, band, draws: int = BOOTSTRAP_DRAWS, seed: int = BOOTSTRAP_SEED) -> float:
    """[Hz] the bootstrap standard error of the stack's peak (``spread``): the passes' scaled
    spectra ``each`` (passes x ``frequency`` [Hz], ``matched_stack``) drawn ``draws`` times with
    replacement, each draw's stack averaged and its peak in ``band`` [Hz] picked as
    ``identify_matched`` does, and the draws' standard deviation (Efron 1979, "Bootstrap
    methods: another look at the jackknife", Ann. Statist. 7(1), 1-26; Efron & Tibshirani 1993,
    "An Introduction to the Bootstrap", Chapman & Hall, ch. 6). NaN for fewer than two passes;
    ``draws`` below 2 (no standard deviation) and a band holding no frequency are refused."""
    v.integer("stack_spread", "draws", draws, low=2)
    each = np.asarray(each, float)
    if len(each) < 2:
        return float("nan")
    f = np.asarray(frequency, float)
    inside = np.nonzero((f >= band[0]) & (f <= band[1]))[0]
    if not inside.size:
        raise ValueError(f"stack_spread: band {tuple(band)} [Hz] holds none of the frequencies "
                         f"{f[0]:.4g}-{f[-1]:.4g} Hz; give a band inside them")  # fmt: skip
    near = slice(max(inside[0] - 1, 0), inside[-1] + 2)  # the band and a neighbour each side (the parabola)
    rng = np.random.default_rng(seed)
    picks = [pick_peak(f[near], np.sqrt(each[rng.integers(0, len(each), len(each)), near].mean(axis=0)), band)
             for _ in range(draws)]  # fmt: skip
    return float(np.std(picks, ddof=1))


def identify_matched(records, fs: float, band, shape, vehicle_hz=(), roads=None,
                     tolerance: float = DEFAULT_TOLERANCE, outlier_level: float = DEFAULT_OUTLIER_LEVEL,
                     warn: bool = True, stacked=None) -> Identification:  # fmt: skip
    """The flagged frequency [Hz] of one mode from a survey's passes by the matched stack.

    Parameters
    ----------
    records : sequence of tuple
        Per pass (record, position, speed): the record (n,) [m/s^2], the sensor's position on
        the path (n,) [m] from the deck's start, and its speed [m/s].
    fs : float
        Sampling rate [Hz].
    band : tuple of float
        The mode's search band (low, high) [Hz].
    shape : tuple of array
        The mode's shape along the path (x [m], phi [-]), ``bridges.path_shapes``.
    vehicle_hz : sequence of float
        The sensor vehicle's natural frequencies [Hz] (flag ``"vehicle"``).
    roads : sequence of (n,) arrays, optional
        The records' road-only parts (flag ``"road"``).
    tolerance, outlier_level : float
        As ``methods.identify_flagged`` [-].
    warn : bool
        Warn (``quality.UntrustedIdentification``) when the mode is flagged.
    stacked : tuple, optional
        ``matched_stack(records, fs, band, shape)``, where the caller has made it already (it is
        not made again); None: made here.
    """
    f, stack, each, scales = matched_stack(records, fs, band, shape) if stacked is None else stacked
    inside = np.nonzero((f >= band[0]) & (f <= band[1]))[0]
    if len(inside) < 3:
        raise ValueError(f"identify_matched.band {tuple(band)!r} Hz holds {len(inside)} of the stack's frequencies "
                         f"({f[1] - f[0]:.3g} Hz apart, up to {f[-1]:.3g} Hz): widen it or sample faster")  # fmt: skip
    k = inside[np.argmax(stack[inside])]
    f_id = pick_peak(f, np.sqrt(stack), band)
    edge = bool(k in (inside[0], inside[-1]))
    duration = min(len(x) for x, _, _ in records) / fs
    rf = 1.0 / duration
    levels = [np.median(e[inside]) for e in each]
    snr, flags = peak_flags(f, np.sqrt(stack), band, f_id, edge, rf, outlier_level, effective_passes(levels))
    uncertainty = frequency_uncertainty(snr, duration, matched_kappa(shape)) / np.sqrt(len(records))
    share = None
    if roads is not None and np.isfinite(f_id):
        power, step = [], common_grid(records, fs, band)  # the stack's grid, once
        for r, (_, p, speed), scale in zip(roads, records, scales, strict=True):
            y, pd, fd = _decimated(r, p, fs, band)
            _, e_r = matched_power(y, fd, pd, speed, shape, step)
            power.append(e_r * scale)
        # the road's amplitude over the record's at the peak, as the spectra's share (``methods``)
        share = float(np.sqrt(value_at(f, np.mean(power, axis=0), f_id) / value_at(f, stack, f_id)))
    ident = Identification(f_id, snr, flags, uncertainty)
    ident = context_flags(ident, rf, vehicle_hz, share, 0.0, tolerance)
    if len(records) >= 2 and student.ppf(0.975, len(records) - 1) * stack_spread(f, each, band) > tolerance * f_id:
        ident = ident.with_flags("spread")
    if warn:
        warn_untrusted([ident], "identify_matched")
    return ident
