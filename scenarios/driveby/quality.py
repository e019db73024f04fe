"""Quality flags on identified frequencies, and the warning when an answer is not to be trusted.

Every identified frequency carries a tuple of flags (empty: trusted) and its standard
uncertainty [Hz]. The flags that weigh precision compare it with the error the user accepts,
``tolerance`` (a share of the frequency; ``DEFAULT_TOLERANCE``, 5 %, the issue's worst case):

- ``"none"``: no peak or stable pole in the search band at all;
- ``"edge"``: the largest value of the band is at one of its ends (a slope, not a peak);
- ``"snr"``: the peak does not stand far enough above the background of the method's spectrum
  (the median over the band, widened to at least ``BACKGROUND`` / T either side of the peak,
  without the peak's own main lobe, +-2 / T of a Hann-windowed record of T seconds) for the
  probability that a noise bin of the band exceeds it to be below ``level``, at the weakest mode
  the peak supports (``outliers.snr_threshold``; Rife & Boorstyn 1974);
- ``"vehicle"``: within one resolution 1 / T of a natural frequency of the sensor vehicle;
- ``"road"``: the road alone (the road-only part of the same signal, from a measured profile)
  explains at least ``ROAD_SHARE`` of the amplitude at the identified frequency;
- ``"spread"``: the passes of one group disagree by more than the accepted error
  (``spread_flags``);
- ``"blind"``: the two-point residual keeps less than ``BLIND_MIN`` of the mode
  (``residual.blind_factor``);
- ``"split"`` and ``"imprecise"``: the error budget, the method's bias from the moving
  sensor's split of the mode into f -+ v / (2 L_k) (``split.split_bias``; Yang, Lin & Yau 2004)
  plus ``COVERAGE`` times the frequency's standard uncertainty (``uncertainty``: the noise about
  the peak over the record's length, the Cramer-Rao reasoning of Rife & Boorstyn 1974), is more
  than the accepted error; named ``"split"`` where the bias is the larger part, ``"imprecise"``
  where the noise is.

A flagged result never counts as a success (``report``). ``warn_untrusted`` issues an
``UntrustedIdentification`` warning naming each flagged mode and why.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from .outliers import DEFAULT_OUTLIER_LEVEL, snr_threshold

#: Least half-width of the background about the peak, in resolutions 1 / T [-] (ours: the peak's
#: neighbourhood; 12 / T fixes the median of white noise better, but lets road and vehicle lines
#: into it: on the study's passes it left 4 silent wrong answers on beam40, class A; docs/driveby.md).
BACKGROUND = 4
#: Share of the amplitude the road alone may explain before the peak is the road's [-] (ours).
ROAD_SHARE = 0.5
#: Smallest residual gain 2 abs(sin(pi f tau)) of a trusted residual [-] (ours: below it the
#: residual holds less than half of the single contact point's bridge vibration).
BLIND_MIN = 0.5
#: The error a user accepts by default, a share of the frequency [-] (the issue's worst case, 5 %).
DEFAULT_TOLERANCE = 0.05
#: Coverage factor of the standard uncertainty [-]: a normal error is within 1.96 standard
#: deviations 95 % of the time (ISO/IEC Guide 98-3, GUM, 6.3).
COVERAGE = 1.96
FLAGS = ("none", "edge", "snr", "vehicle", "road", "spread", "blind", "imprecise", "split")


class UntrustedIdentification(UserWarning):
    """An identified frequency carries a quality flag (``quality``): not to be trusted."""


@dataclass(frozen=True)
class Identification:
    """One identified frequency [Hz] (NaN if none), its peak-to-median ratio [-], its flags and
    its standard uncertainty [Hz] (``uncertainty.frequency_uncertainty``; NaN if not known)."""

    frequency: float
    snr: float
    flags: tuple[str, ...] = ()
    uncertainty: float = float("nan")

    def __post_init__(self) -> None:
        for f in self.flags:
            if f not in FLAGS:
                raise ValueError(f"Identification.flags: unknown flag {f!r}; valid: {', '.join(FLAGS)}")

    @property
    def trusted(self) -> bool:
        return not self.flags

    @property
    def flag(self) -> str:
        """The flags joined by ``+``, or ``"ok"``."""
        return "+".join(self.flags) or "ok"

    def with_flags(self, *more: str) -> Identification:
        flags = tuple(dict.fromkeys(self.flags + more))
        return Identification(self.frequency, self.snr, flags, self.uncertainty)


def value_at(frequency, amplitude, f: float) -> float:
    """``amplitude`` at ``f`` [Hz] (linear interpolation on the grid)."""
    return float(np.interp(f, frequency, amplitude))


def peak_flags(
    frequency, amplitude, band, f_id: float, at_edge: bool, resolution: float, level: float = DEFAULT_OUTLIER_LEVEL
):
    """(peak-to-background ratio, flags "none", "edge", "snr") of ``f_id`` in ``band`` of a
    spectrum (module docstring); ``resolution`` 1 / T [Hz]; ``level`` the accepted outlier
    probability [-] (``outliers``)."""
    if not np.isfinite(f_id):
        return float("nan"), ("none",)
    f, a = np.asarray(frequency), np.asarray(amplitude)
    lo, hi = min(band[0], f_id - BACKGROUND * resolution), max(band[1], f_id + BACKGROUND * resolution)
    inside = (f >= lo) & (f <= hi) & (np.abs(f - f_id) > 2 * resolution)
    floor = float(np.median(a[inside])) if inside.any() else 0.0
    snr = value_at(f, a, f_id) / floor if floor > 0 else float("inf")
    low = snr < snr_threshold((band[1] - band[0]) / resolution, level)
    flags = (("edge",) if at_edge else ()) + (("snr",) if low else ())
    return snr, flags


def context_flags(
    ident: Identification,
    resolution: float,
    vehicle_hz=(),
    road_share: float | None = None,
    bias: float = 0.0,
    tolerance: float = DEFAULT_TOLERANCE,
):
    """``ident`` with ``"vehicle"``, ``"road"``, ``"split"`` or ``"imprecise"`` added where they apply.

    Parameters
    ----------
    resolution : float
        1 / T of the method's window (the record; FDD: its segments) [Hz].
    vehicle_hz : sequence of float
        The sensor vehicle's natural frequencies [Hz].
    road_share : float, optional
        Road-only amplitude over the signal's amplitude at the identified frequency [-].
    bias : float
        The method's bias from the driving split [Hz] (``split.split_bias``; 0: none, NaN: the
        method loses the mode on the split's model, so flagged).
    tolerance : float
        The error the user accepts, a share of the frequency [-].
    """
    f = ident.frequency
    if not np.isfinite(f):
        return ident
    more = []
    if any(abs(f - fv) <= resolution for fv in vehicle_hz):
        more.append("vehicle")
    if road_share is not None and road_share >= ROAD_SHARE:
        more.append("road")
    shift = abs(bias) if np.isfinite(bias) else float("inf")
    noise = COVERAGE * ident.uncertainty if np.isfinite(ident.uncertainty) else 0.0
    if shift + noise > tolerance * f:
        more.append("split" if shift > noise else "imprecise")
    return ident.with_flags(*more)


def spread_flags(idents: list[Identification], tolerance: float = DEFAULT_TOLERANCE) -> bool:
    """True when the passes of a group disagree by more than the accepted error: their
    frequencies span more than ``tolerance`` of their median, so that they cannot all be within
    half of it of one frequency, and which of them is off cannot be told; or some passes find
    the mode and others do not."""
    f = np.array([i.frequency for i in idents], float)
    found = f[np.isfinite(f)]
    if found.size < len(f):
        return found.size > 0
    return bool(found.size >= 2 and found.max() - found.min() > tolerance * float(np.median(found)))


def warn_untrusted(idents, where: str = "drive-by identification", stacklevel: int = 2) -> None:
    """``UntrustedIdentification`` listing each flagged mode (1-based) and its flags."""
    bad = [f"mode {k + 1} at {i.frequency:.4g} Hz ({i.flag})" for k, i in enumerate(idents) if not i.trusted]
    if bad:
        warnings.warn(
            f"{where}: not to be trusted: {'; '.join(bad)} (flags: docs/driveby.md, 'Quality flags')",
            UntrustedIdentification,
            stacklevel=stacklevel + 1,
        )
