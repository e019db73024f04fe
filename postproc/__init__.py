"""From accelerations to vibration levels: spectra, weightings, 1/3-octave bands, OVL,
bearing reactions. Arrays in, arrays out; plotting lives in ``postproc.plots``."""

from .bands import band_levels, third_octave_bands
from .levels import (
    ISO_REFERENCE,
    JIS_REFERENCE,
    overall_level,
    overall_level_along,
    running_vibration_level,
    vibration_level,
)
from .reactions import ReactionSummary, reaction_summary
from .spectra import fourier_spectrum, welch_psd
from .weighting import WEIGHTINGS, frequency_response, weighting, weighting_sos

__all__ = [
    "ISO_REFERENCE",
    "JIS_REFERENCE",
    "ReactionSummary",
    "WEIGHTINGS",
    "band_levels",
    "fourier_spectrum",
    "frequency_response",
    "overall_level",
    "overall_level_along",
    "reaction_summary",
    "running_vibration_level",
    "third_octave_bands",
    "vibration_level",
    "weighting",
    "weighting_sos",
    "welch_psd",
]
