"""What the moving sensor's split does to an identified frequency: the bias of a method on the
model of a mode seen from a moving vehicle.

A mode of frequency f vibrating as cos(2 pi f t), seen from a point moving at v along its shape
sin(pi x / L_k), is the product sin(2 pi s t) cos(2 pi f t), s = v / (2 L_k) the driving split:
the two lines f -+ s of Yang, Lin & Yau (2004; ``closed_form``, their free-vibration term). The
sensors measure acceleration, the second derivative of the product,

    -(W^2 + w^2) sin(W t) cos(w t) - 2 W w cos(W t) sin(w t),    W = 2 pi s, w = 2 pi f,

in which the upper line, (w + W)^2, outweighs the lower, (w - W)^2: a peak that merges the two
sits above f, by about 2 s^2 / f (their centroid), and where the shape changes sign along the
path (two half-waves or more) the spectrum has a dip at f and the peak sits on a line, f + s.
``split_bias`` puts this model record, as long as the measured one, with the mode seen while the
sensor is on the deck (round(2 s T) half-waves, at least one, centred in the record), through a
method's own spectrum and peak picking: the frequency it returns less f is the method's bias.
The contact-point residual keeps the same envelope (its two points see one deck position), so
the same bias. The model leaves out the bridge's forced response and the vibration's build-up
during the crossing; on the study's beams it gives the smooth road's systematic error of mode 1
at 10-20 m/s to within about the passes' scatter (docs/driveby.md, "Quality flags").
"""

from __future__ import annotations

import numpy as np

from bridge_ffrf import validation as v


def moving_mode(frequency: float, split: float, duration: float, fs: float) -> np.ndarray:
    """(n,) acceleration [per unit modal displacement] of a mode of ``frequency`` [Hz] seen from
    a sensor whose driving split is ``split`` [Hz], over a record of ``duration`` [s] sampled at
    ``fs`` [Hz] (module docstring); zero before and after the deck."""
    for name, x in (("frequency", frequency), ("split", split), ("duration", duration), ("fs", fs)):
        v.positive("moving_mode", name, x, "Hz" if name != "duration" else "s")
    t = np.arange(int(round(duration * fs))) / fs
    half_waves = max(1, round(2 * split * duration))
    on_deck = half_waves / (2 * split)
    tau = t - 0.5 * (duration - on_deck)
    big_w, w = 2 * np.pi * split, 2 * np.pi * frequency
    x = -(big_w**2 + w**2) * np.sin(big_w * tau) * np.cos(w * tau) - 2 * big_w * w * np.cos(big_w * tau) * np.sin(
        w * tau
    )
    return np.where((tau >= 0) & (tau <= on_deck), x, 0.0)


def split_bias(pick, frequency: float, split: float, duration: float, fs: float) -> float:
    """[Hz] the bias of a method whose peak picking is ``pick`` (a function of an (n, 1) record
    and ``fs``, returning a frequency [Hz]) on the ``moving_mode`` model; 0 without a split,
    NaN where the method finds nothing on the model."""
    if split <= 0 or not np.isfinite(frequency):
        return 0.0
    found = pick(moving_mode(frequency, split, duration, fs)[:, None], fs)
    return float(found - frequency)
