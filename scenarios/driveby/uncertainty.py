"""How well a record fixes a frequency: the standard uncertainty of a spectral peak in noise.

A sinusoid of amplitude A in white noise of one-sided PSD N0, seen for T seconds, cannot have
its frequency estimated with a standard deviation below the Cramer-Rao bound

    sigma_f >= sqrt(3 N0) / (pi A T^(3/2))    [Hz]

(Rife & Boorstyn 1974, "Single-tone parameter estimation from discrete-time observations", IEEE
Trans. Inf. Theory 20(5), 591-598; Kay 1993, "Fundamentals of Statistical Signal Processing:
Estimation Theory", Example 3.14). Written with the quantities a spectrum shows, the peak's
amplitude over the noise's RMS amplitude in the same spectrum, s, it is sqrt(3/2) / (pi s T)
for the record as it is (no window).

Drive-by picks the peak of a Hann-windowed, zero-padded spectrum, and the moving sensor sees the
mode through its shape: the sinusoid's amplitude follows an envelope a(t). Linearising the
condition that the windowed periodogram is stationary at its peak gives the estimator's own
standard deviation (the same steps as the bound, with the window w and the envelope a; t in
units of T, u = t - 1/2):

    sigma_f = kappa / (pi s T),
    kappa = 1/2 sqrt( (int w a)^2 int w^2 u^2 / (2 int w^2 (int w a u^2)^2) )

(``peak_uncertainty_factor``): kappa = sqrt(3/2) = 1.22 for no window and a constant amplitude
(the bound itself), 1.53 for the Hann window, 2.01 for the Hann window and a half-sine envelope, the mode
seen through one half-wave of its shape (``PEAK_KAPPA``; tests/test_driveby_flags.py checks
both against a Monte Carlo of ``identify``'s own peak picking). The flags measure s as the peak
over the median of the spectrum's background (``quality.peak_flags``); the median of a Rayleigh
amplitude is sqrt(ln 2) times its RMS, so s = sqrt(ln 2) snr.

The bound is a floor: it holds where the peak stands clear of the noise (above the threshold
that the ``"snr"`` flag's outlier test keeps, ``outliers``), and it counts only noise, not a shifted line (``"split"``),
a road line (``"road"``) or the vehicle (``"vehicle"``), which have flags of their own.
"""

from __future__ import annotations

import numpy as np

from bridge_ffrf import validation as v


def peak_uncertainty_factor(envelope=None, window: str = "hann", points: int = 4001) -> float:
    """kappa [-] of the module docstring: the peak estimator's standard deviation in units of
    1 / (pi s T), for a ``window`` (``"hann"``, ``"sine"``: sin(pi t), ``"boxcar"``, or
    ``"matched"``: the envelope itself, the window of an estimator that weighs the record by the
    shape it expects, ``matched``) and an amplitude ``envelope`` (a function of t in [0, 1];
    None: constant).

    With ``"matched"`` (w = a) kappa is 1/2 sqrt(int a^2 / (2 int a^2 u^2)), u = t - t_bar from the
    centroid t_bar = int a^2 t / int a^2: the Cramer-Rao bound of a tone of envelope a with unknown
    phase (Rife & Boorstyn 1974; Kay 1993, Fundamentals of Statistical Signal Processing:
    Estimation Theory, ch. 3, for a known amplitude modulation); a ramp a = t gives
    1/2 sqrt(40/3) = 1.83 (t_bar = 3/4; about the middle it would be 1.12). For n
    half-waves of a sine, a = sin(n pi t), int a^2 u^2 = 1/24 - 1/(4 pi^2 n^2), so
    kappa_n = 1/2 sqrt(6 pi^2 n^2 / (pi^2 n^2 - 6)): 1.96 for one half-wave, 1.33 for two, and
    sqrt(3/2) = 1.22 (the constant amplitude) as n grows."""
    v.choice("peak_uncertainty_factor", "window", window, ("hann", "sine", "boxcar", "matched"))
    t = np.linspace(0.0, 1.0, points)
    a = np.ones_like(t) if envelope is None else np.asarray(envelope(t), float)
    w = a if window == "matched" else {"hann": np.sin(np.pi * t) ** 2, "sine": np.sin(np.pi * t),
                                       "boxcar": np.ones_like(t)}[window]  # fmt: skip

    def integral(y):
        return float(np.trapezoid(y, t))

    # time from the record's weighted centroid (with the phase unknown, the frequency's error
    # is about it: the Cramer-Rao bound's sum of a^2 (t - t_bar)^2); 1/2 for a symmetric record
    u = t - integral(w * a * t) / integral(w * a)

    ratio = integral(w * a) ** 2 * integral(w**2 * u**2) / (2 * integral(w**2) * integral(w * a * u**2) ** 2)
    return 0.5 * float(np.sqrt(ratio))


#: kappa of the Hann-windowed peak of a mode seen through one half-wave of its shape [-].
PEAK_KAPPA = peak_uncertainty_factor(lambda t: np.sin(np.pi * t))


def frequency_uncertainty(snr: float, duration: float, kappa: float = PEAK_KAPPA) -> float:
    """Standard uncertainty [Hz] of a peak standing ``snr`` times above the median of its
    spectrum's background, in a record of ``duration`` [s] (module docstring); 0 for an
    infinite ``snr`` (no background), NaN for a NaN one."""
    v.positive("frequency_uncertainty", "duration", duration, "s")
    if not np.isfinite(snr):
        return float("nan") if np.isnan(snr) else 0.0
    if snr <= 0:
        return float("inf")
    return kappa / (np.pi * np.sqrt(np.log(2.0)) * snr * duration)
