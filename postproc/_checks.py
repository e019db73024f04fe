"""Input validation shared by the post-processing functions."""

from __future__ import annotations

import math

import numpy as np


def as_signal(values, name: str = "signal") -> np.ndarray:
    """A 1-D float array with at least two finite samples, or ValueError naming the problem."""
    x = np.asarray(values, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {x.shape}")
    if x.size < 2:
        raise ValueError(f"{name} is empty or has a single sample (length {x.size})")
    if not np.all(np.isfinite(x)):
        bad = int(np.argmax(~np.isfinite(x)))
        raise ValueError(f"{name} has non-finite values (first at index {bad}: {x[bad]})")
    return x


def as_rate(fs) -> float:
    if not (isinstance(fs, (int, float, np.floating, np.integer)) and math.isfinite(fs) and fs > 0):
        raise ValueError(f"fs must be a positive sampling rate [Hz], got {fs!r}")
    return float(fs)


def as_reference(reference) -> float:
    if not (math.isfinite(reference) and reference > 0):
        raise ValueError(f"reference must be a positive acceleration [m/s^2], got {reference!r}")
    return float(reference)
