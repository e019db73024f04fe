"""Exponential time averaging, the time weighting of a vibration level meter (JIS C 1510,
IEC 61672-1's exponential averaging applied to vibration)."""

from __future__ import annotations

import numpy as np


def running_mean_square(x_w: np.ndarray, fs: float, time_constant: float) -> np.ndarray:
    """Exponential running mean square (1/tau) int x^2(xi) exp(-(t - xi)/tau) dxi, discretised
    exactly for a piecewise-constant x^2: y_n = e^(-dt/tau) y_(n-1) + (1 - e^(-dt/tau)) x_n^2."""
    from scipy.signal import lfilter

    a = np.exp(-1.0 / (fs * time_constant))
    return lfilter([1 - a], [1, -a], x_w**2)
