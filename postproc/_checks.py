"""Input validation shared by the post-processing functions."""

from __future__ import annotations

import numpy as np

import bridge_ffrf.validation as validation


def as_signal(values, name: str = "signal") -> np.ndarray:
    """A 1-D float array with at least two finite samples, or an error naming the problem."""
    x = validation.array("", name, values, shape=(None,))
    if x.size < 2:
        raise ValueError(f"{name} is empty or has a single sample (length {x.size})")
    return x


#: Highest sampling rate accepted [Hz]: far above any structural record (the paper's 1 kHz);
#: the band analysis pads a record to resolve the 1 Hz band, so a higher rate means a
#: proportionally larger transform.
MAX_RATE = 1e6


def as_rate(fs) -> float:
    """A sampling rate in (0, MAX_RATE] Hz."""
    return validation.number("", "fs", fs, low=0.0, low_open=True, high=MAX_RATE, unit="Hz")


def as_reference(reference) -> float:
    """A reference acceleration a0 > 0 [m/s^2]."""
    return validation.positive("", "reference", reference, "m/s^2")
