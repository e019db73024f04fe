"""The frequency drop by the matched survey: the sound and the damaged state surveyed over one
road at the same speeds, each state's passes stacked by the matched estimator (``matched``) on
the sound bridge's mode shape, the drop 1 - f_damaged / f_sound of the two stacks' peaks, and its
uncertainty from a paired jackknife over the passes (column group ``matched_*`` of the damage study).

What cancels in the difference, and what does not. Both surveys drive the same vehicle over the
same road at the same speeds along the same path, and both project on the same shape (the sound
bridge's: the user knows the bridge, not the damage). So the parts of each state's error that
depend on those alone are common: the moving sensor's split (modelled by the matched record, its
bias 0), the shape's weighting, and the smooth part of the road-driven forcing's spectrum (its
slope under the peak pulls both peaks alike). What does not cancel:

- the sensor noise: the damaged survey is another day's, its noise independent of the sound
  one's (correlation 0);
- the random part of the road-driven forcing: on one road and at one speed the vehicle's dynamic
  axle loads are the same in both states, but their spectrum has detail about one over the
  crossing's duration wide, and the drop moves the peak across it: a 20 % loss of the 25 m beam's
  EI moves mode 1 by 0.12 Hz, about half of 1 / 5 s at 5 m/s. The two states' road-driven errors
  are therefore correlated, but not fully, and by an amount no closed form gives;
- the changed mode shape, projected on the sound one: on the smooth road without sensor noise
  (the beam, 11 passes about 5 m/s, sound and 10-30 % loss) each stack's error is at most 0.072 %
  of its f (sound +0.046 %, 30 % loss -0.072 %; ``tests/test_driveby_damage_drop.py``, slow), so
  its part of a drop is about 0.1 points, small beside the others.

The uncertainty (GUM, ISO/IEC Guide 98-3). The drop d = 1 - f_d / f_s has the sensitivities
c_s = f_d / f_s^2 and c_d = -1 / f_s. With the sensor noise alone (each stack's ``uncertainty``,
``matched``), the inputs are uncorrelated, u_noise^2 = c_s^2 u_s^2 + c_d^2 u_d^2 (5.1.2). The
road-driven parts are correlated (5.2.2, the term 2 c_s c_d r(f_s, f_d) u_s u_d) with an r that is
not known; so the drop's variance is evaluated as a whole from the survey's own passes (Type A,
4.2): the paired delete-one jackknife (Quenouille 1956, Tukey 1958; Efron, B. & Stein, C., 1981,
"The jackknife estimate of variance", Ann. Statist. 9(3), 586-596) leaves pass i out of both
states at once (the pair shares its road and speed), stacks the rest, and takes the drop d_(i);
u_jack^2 = (n - 1) / n * sum (d_(i) - mean)^2. Left out of both states together, each replicate
carries the two states' covariance, so r need not be estimated. The jackknife of a peak's
position is not smooth (as the median's, whose jackknife variance is not consistent: Efron, B.,
1982, "The Jackknife, the Bootstrap and Other Resampling Plans", SIAM, ch. 3), and on fresh class B
and C roads (a scratch trial before ``damage_plans``) it came out below the error more often
than its 95 % claim allows and left drops unflagged that were more than 25 % off; so the drop's
standard uncertainty is u^2 = u_jack^2 + u_noise^2 (the noise, already in the replicates, counted
twice at most: u at most sqrt(2) too large), as ``damage_plans`` then ran it; its coverage factor
is Student's t at ``DROP_LEVEL`` with n - 1 degrees of freedom (GUM G.3).

Flags. A drop is flagged ``drop uncertain`` where the coverage factor times u exceeds
``DROP_TOLERANCE`` of the drop or the drop is not positive, and carries the states' flags that
say the peak is not the mode (``HARD_FLAGS``: ``edge``, ``snr``, ``vehicle``, ``road``, ``blind``);
a state's ``spread`` and ``imprecise`` weigh its own frequency, whose common part the difference
removes, so the drop's own bound replaces them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import stats

from bridge_ffrf import validation as v

from .identify import pick_peak
from .matched import identify_matched, matched_stack
from .quality import Identification

#: The method's name in the damage study's columns (``matched_*``).
DROP_METHOD = "matched"
#: The largest accepted bound of a drop, a share of the drop [-] (the issue's damage target: the
#: drop within 25 % of the true drop).
DROP_TOLERANCE = 0.25
#: The two-sided coverage probability of the drop's bound [-].
DROP_LEVEL = 0.95
#: The states' flags a drop keeps: those that say a state's peak is not the mode.
HARD_FLAGS = ("edge", "snr", "vehicle", "road", "blind")


@dataclass(frozen=True, eq=False)  # it holds arrays: compared by identity, not by an ambiguous ==
class StateStack:
    """One state's matched survey of one mode: its identification (``matched.identify_matched``),
    the stack's frequencies [Hz] and the passes' scaled matched spectra (passes x frequencies) [-],
    the passes' speeds [m/s]."""

    ident: Identification
    f: np.ndarray
    each: np.ndarray
    speeds: tuple[float, ...]


@dataclass(frozen=True)
class DropEstimate:
    """A matched drop [-] (``matched_drop``): the drop, its standard uncertainty [-] (the
    jackknife's and the noise's in quadrature), the two parts [-], the coverage factor [-], the
    passes and the flags."""

    drop: float
    uncertainty: float
    u_jackknife: float
    u_noise: float
    coverage: float
    passes: int
    flags: tuple[str, ...]

    @property
    def flag(self) -> str:
        """The flags joined by ``; ``, or ``"ok"``."""
        return "; ".join(self.flags) or "ok"


def state_stack(records, fs: float, band, shape, vehicle_hz=(), roads=None, outlier_level=None) -> StateStack:
    """One state's ``StateStack`` of a mode: ``records`` per pass (record (n,) [m/s^2], position
    (n,) [m], speed [m/s]) as ``matched.identify_matched`` takes them, its ``band`` [Hz] and
    ``shape`` (the sound bridge's), ``vehicle_hz`` [Hz] and ``roads`` (the records' road-only
    parts) for its flags; ``outlier_level`` [-] as ``identify_matched`` (``None``: its default)."""
    options = {} if outlier_level is None else {"outlier_level": outlier_level}
    stacked = matched_stack(records, fs, band, shape)  # made once: the identification reads it too
    ident = identify_matched(records, fs, band, shape, vehicle_hz, roads, warn=False, stacked=stacked, **options)
    f, _, each, _ = stacked
    return StateStack(ident, f, each, tuple(float(s) for _, _, s in records))


def _left_out(stack: StateStack, band) -> np.ndarray:
    """[Hz] the peak of the stack without each pass in turn (the stack's own peak picking)."""
    n, total = len(stack.each), stack.each.sum(axis=0)
    return np.array([pick_peak(stack.f, np.sqrt((total - e) / (n - 1)), band) for e in stack.each])


def matched_drop(sound: StateStack, damaged: StateStack, band, tolerance: float = DROP_TOLERANCE,
                 level: float = DROP_LEVEL) -> DropEstimate:  # fmt: skip
    """The drop [-] of one mode from the sound and the damaged state's stacks (``state_stack``,
    each the same passes' speeds, three or more) with ``band`` [Hz] the mode's search band (module
    docstring): its uncertainty and flags for ``tolerance`` [-] at coverage probability ``level`` [-]."""
    v.number("matched_drop", "tolerance", tolerance, low=0.0, low_open=True)
    v.number("matched_drop", "level", level, low=0.0, high=1.0, low_open=True, high_open=True)
    n = len(sound.speeds)
    if n < 3 or len(damaged.speeds) != n or not np.allclose(sound.speeds, damaged.speeds, rtol=1e-9, atol=0.0):
        raise ValueError(f"matched_drop: the two states need the same three or more passes' speeds, got "
                         f"{sound.speeds} and {damaged.speeds} m/s: survey both at the same speeds")  # fmt: skip
    fs_, fd_ = sound.ident.frequency, damaged.ident.frequency
    drop = 1 - fd_ / fs_
    u_noise = float(np.hypot(fd_ / fs_**2 * sound.ident.uncertainty, damaged.ident.uncertainty / fs_))
    replicates = 1 - _left_out(damaged, band) / _left_out(sound, band)
    u_jack = float(np.sqrt((n - 1) / n * np.sum((replicates - replicates.mean()) ** 2)))
    u = float(np.hypot(u_jack, u_noise))
    k = float(stats.t.ppf(0.5 + level / 2, n - 1))
    hard = [f"{name} {'+'.join(f for f in s.ident.flags if f in HARD_FLAGS)}" for name, s in
            (("sound", sound), ("damaged", damaged)) if set(s.ident.flags) & set(HARD_FLAGS)]  # fmt: skip
    uncertain = not (drop > 0 and np.isfinite(u) and k * u <= tolerance * drop)
    return DropEstimate(float(drop), u, u_jack, u_noise, k, n, tuple(hard + (["drop uncertain"] if uncertain else [])))
