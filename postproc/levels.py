"""Vibration level (JIS C 1510 / ISO 8041), overall level, and the level along a line of nodes."""

from __future__ import annotations

import numpy as np

import bridge_ffrf.validation as validation

from ._checks import as_rate, as_reference, as_signal
from .averaging import running_mean_square
from .bands import DEFAULT_BANDS, band_levels, weighted_record
from .weighting import get_weighting, weighting_sos  # noqa: F401  (re-exported for users)

JIS_REFERENCE = 1e-5  # [m/s^2], a0 of JIS C 1510 (paper Eq. 12: 0.001 Gal)
ISO_REFERENCE = 1e-6  # [m/s^2], a0 of ISO 8041 / ISO 1683 (0.0001 Gal)
METER_TIME_CONSTANT = 0.63  # [s], JIS C 1510 vibration level meter


def vibration_level(
    signal_,
    fs: float,
    weighting: str = "jis-vertical",
    reference: float = JIS_REFERENCE,
    time_constant: float | None = None,
) -> float:
    """Vibration level VL = 20 log10(a_w / a0) [dB] of an acceleration record [m/s^2].

    ``time_constant=None``: a_w is the energy RMS of the whole weighted record.
    A number [s] (JIS: 0.63): the maximum of the exponential running RMS (a meter's
    reading), computed over the record followed by 5 time constants of silence.
    """
    x = as_signal(signal_)
    fs = as_rate(fs)
    a0 = as_reference(reference)
    get_weighting(weighting)
    if time_constant is None:
        y = weighted_record(x, fs, weighting)
        return float(10 * np.log10(np.mean(y**2) / a0**2))
    validation.positive("vibration_level", "time_constant", time_constant, "s")
    _, levels = running_vibration_level(x, fs, weighting, reference, time_constant)
    return float(levels.max())


def running_vibration_level(
    signal_,
    fs: float,
    weighting: str = "jis-vertical",
    reference: float = JIS_REFERENCE,
    time_constant: float = METER_TIME_CONSTANT,
) -> tuple[np.ndarray, np.ndarray]:
    """The running vibration level VL(t) = 10 log10(a_w,tau^2(t) / a0^2) [dB] a level meter
    shows (JIS C 1510: exponential averaging, tau = 0.63 s), over the record followed by 5
    time constants of silence.

    Returns
    -------
    t : (n,) array
        [s] from the first sample, at the sampling interval 1/fs.
    levels : (n,) array
        [dB re ``reference``]; -inf where the running mean square is still zero.
    """
    x = as_signal(signal_)
    fs = as_rate(fs)
    a0 = as_reference(reference)
    get_weighting(weighting)
    validation.positive("running_vibration_level", "time_constant", time_constant, "s")
    y = weighted_record(x, fs, weighting, tail=5 * time_constant)
    ms = running_mean_square(y, fs, time_constant)
    with np.errstate(divide="ignore"):
        levels = 10 * np.log10(ms / a0**2)
    return np.arange(len(levels)) / fs, levels


def overall_level(levels_db) -> float:
    """OVL = 10 log10 sum 10^(VL_i / 10) [dB] (paper Eq. 13)."""
    levels = np.asarray(validation.array("overall_level", "levels_db", levels_db, shape=(None,), finite=False))
    if levels.size == 0 or np.any(np.isnan(levels)) or np.any(levels == np.inf):
        raise ValueError(
            f"overall_level.levels_db must be a non-empty array of levels [dB] (-inf for an empty band), got {levels}"
        )
    with np.errstate(divide="ignore"):  # every band empty (a node held still): -inf dB, silence
        return float(10 * np.log10(np.sum(10 ** (levels / 10))))


def overall_level_along(
    records,
    fs: float,
    weighting: str = "jis-vertical",
    reference: float = JIS_REFERENCE,
    bands: tuple[float, float] = DEFAULT_BANDS,
    method: str = "fft",
) -> np.ndarray:
    """OVL [dB] of each record in ``records`` (n_points, n_samples), e.g. the deck nodes
    along the span (paper Fig. 11)."""
    arr = validation.array("overall_level_along", "records", records, shape=(None, None))
    return np.array([overall_level(band_levels(r, fs, weighting, reference, bands, method)[1]) for r in arr])
