"""What a bridge weigh-in-motion system measures: the strain record at the weighing section and
the axle detections.

``StrainRecord``: the bottom-flange strains [-] of the girders at the weighing section, sampled
uniformly; or at several weighing sections, each column labelled with its section
(``sections``: the weighing then stacks one least-squares block per section, ``moses``).
``AxleDetection``: the times at which each axle of one vehicle passed two axle detectors at
known positions x1, x2 [m] (tape switches, or the peaks that a free-of-axle-detector system
reads from strains near the supports); speed and axle spacings follow from them. This package
takes the detections as given (the study makes them from the simulated axle positions,
quantised to the sampling interval, as a detector sampled with the record would give them).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bridge_ffrf import validation as v

#: [-] Largest strain accepted in a record: 3e-3 is beyond the yield strain of structural steel
#: (355 MPa / 210 GPa = 1.7e-3) and of concrete in compression (2e-3 to 3.5e-3, EN 1992-1-1
#: Table 3.1), so a traffic strain above it is a record in micro-strain given as strain.
MAX_STRAIN = 3e-3
#: Relative tolerance [-] on the uniform sampling of a record: times written to the microsecond at
#: 1 kHz vary by 1e-3 of a step.
UNIFORM_TOLERANCE = 1e-3


@dataclass(frozen=True, eq=False)
class StrainRecord:
    """Strains at the weighing section, one column per girder.

    Parameters
    ----------
    time : (n,) array
        [s], uniform, increasing.
    strains : (n, n_girders) array
        Bottom-flange strains [-] (not micro-strain: 50 µε is 5e-5), tension positive, with the
        unloaded bridge's reading subtracted.
    girders : tuple of str
        One name per column (``("G1", "G2")``).
    sections : tuple of str, optional
        The weighing section of each column (``("span1_q1", "span1_q1", "span1_mid", ...)``):
        Moses' least squares then sums the girders of each section and stacks the sections
        (``moses.design``). None (the default): every column is at one section.
    """

    time: np.ndarray
    strains: np.ndarray
    girders: tuple[str, ...]
    sections: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        t = v.array("StrainRecord", "time", self.time, shape=(None,))
        names = v.sequence("StrainRecord", "girders", self.girders)
        girders = tuple(v.text("StrainRecord", "girders", g) for g in names)
        e = v.array("StrainRecord", "strains", self.strains)
        if e.ndim == 1:
            e = e[:, None]
        if e.shape != (len(t), len(girders)) or not girders:
            raise ValueError(
                f"StrainRecord.strains must have shape (n_time, n_girders) = ({len(t)}, {len(girders)}), got {e.shape}"
            )
        if len(t) < 3:
            raise ValueError(f"StrainRecord.time must hold at least 3 samples, got {len(t)}")
        dt = np.diff(t)
        if np.any(dt <= 0) or np.ptp(dt) > UNIFORM_TOLERANCE * dt.mean():
            raise ValueError("StrainRecord.time must be uniform and increasing (resample the record first)")
        peak = float(np.max(np.abs(e)))
        if peak > MAX_STRAIN:
            raise ValueError(
                f"StrainRecord.strains: the largest strain is {peak:.4g}, beyond any traffic strain (> {MAX_STRAIN:g}, "
                f"past yield); a record in micro-strain? give strain [-]: micro-strain times 1e-6 "
                f"({peak:.4g} µε is {peak * 1e-6:.4g})"
            )
        for name, a in (("time", t), ("strains", e)):
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        object.__setattr__(self, "girders", girders)
        object.__setattr__(self, "sections", section_labels("StrainRecord", self.sections, girders))

    def select(self, sections) -> StrainRecord:
        """The record of the columns at ``sections`` (labels of ``self.sections``) only."""
        cols = selected_columns("StrainRecord", self.sections, self.girders, sections)
        labels = tuple(self.sections[c] for c in cols)
        return StrainRecord(self.time, self.strains[:, cols], tuple(self.girders[c] for c in cols), labels)

    @property
    def step(self) -> float:
        """Sampling interval [s]."""
        return float((self.time[-1] - self.time[0]) / (len(self.time) - 1))

    @property
    def total(self) -> np.ndarray:
        """(n,) the sum over the girders [-] (over every column, whatever its section)."""
        return self.strains.sum(axis=1)

    def section_totals(self) -> list[np.ndarray]:
        """(n,) the sum over the girders of each section [-], in ``section_groups`` order."""
        return [self.strains[:, cols].sum(axis=1) for _, cols in section_groups(self.sections, len(self.girders))]

    def girder_share(self, window: slice | None = None) -> np.ndarray:
        """(n_girders,) each girder's share of the summed strain's integral over ``window``."""
        e = self.strains[window if window is not None else slice(None)]
        area = e.sum(axis=0)
        return area / area.sum()


def section_labels(owner: str, sections, girders: tuple[str, ...]) -> tuple[str, ...] | None:
    """Validated section labels: None, or one non-empty label per column, each (girder, section)
    pair once."""
    if sections is None:
        return None
    labels = tuple(v.text(owner, "sections", s) for s in v.sequence(owner, "sections", sections))
    if len(labels) != len(girders):
        raise ValueError(
            f"{owner}.sections must give one section per column ({len(girders)}: {girders}), got {len(labels)} "
            f"({labels}); or None for one weighing section"
        )
    pairs = list(zip(girders, labels, strict=True))
    if len(set(pairs)) != len(pairs):
        twice = sorted({p for p in pairs if pairs.count(p) > 1})
        raise ValueError(f"{owner}: the columns {twice} (girder, section) are given twice; give each gauge once")
    return labels


def section_groups(sections, n_columns: int) -> list[tuple[str | None, list[int]]]:
    """(section, its column indices) in order of first appearance; one group of every column
    (section None) for a record at one section."""
    if sections is None:
        return [(None, list(range(n_columns)))]
    return [(s, [k for k, x in enumerate(sections) if x == s]) for s in dict.fromkeys(sections)]


def selected_columns(owner: str, sections, girders, wanted) -> list[int]:
    """Indices of the columns at the sections ``wanted`` (raises naming the valid ones)."""
    if sections is None:
        raise ValueError(f"{owner}.select: the columns {girders} are not labelled by section (sections=None)")
    wanted = tuple(v.sequence(f"{owner}.select", "sections", wanted))
    for s in wanted:
        v.choice(f"{owner}.select", "sections", s, dict.fromkeys(sections))
    return [k for k, s in enumerate(sections) if s in wanted]


@dataclass(frozen=True, eq=False)
class AxleDetection:
    """One vehicle's axles as two detectors saw them.

    Parameters
    ----------
    detectors : (2,) array
        Bridge coordinates x1, x2 [m] of the two detectors; the vehicle drives from x1 to x2
        (x2 > x1: towards +x; x2 < x1: towards -x).
    times : (2, n_axles) array
        [s] when each axle (front first) passed detector 1 (row 0) and detector 2 (row 1).
    """

    detectors: np.ndarray
    times: np.ndarray

    def __post_init__(self) -> None:
        x = v.array("AxleDetection", "detectors", self.detectors, shape=(2,))
        t = v.array("AxleDetection", "times", self.times)
        if t.ndim != 2 or t.shape[0] != 2 or t.shape[1] < 1:
            raise ValueError(
                f"AxleDetection.times must have shape (2, n_axles) with at least one axle, got {t.shape}: "
                "one row per detector, one column per axle"
            )
        if x[0] == x[1]:
            raise ValueError(f"AxleDetection.detectors must be two different positions, got {x[0]:g} m twice")
        if np.any(t[1] <= t[0]):
            raise ValueError("AxleDetection.times: every axle must pass detector 2 after detector 1")
        if np.any(np.diff(t, axis=1) < 0):
            raise ValueError("AxleDetection.times: the axles (columns, front first) must pass each detector in turn")
        for name, a in (("detectors", x), ("times", t)):
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    @property
    def n_axles(self) -> int:
        return self.times.shape[1]

    @property
    def direction(self) -> int:
        """+1 towards +x, -1 towards -x."""
        return 1 if self.detectors[1] > self.detectors[0] else -1

    @property
    def speed(self) -> float:
        """[m/s] > 0: the detectors' distance over the mean of the axles' travel times."""
        return float(abs(self.detectors[1] - self.detectors[0]) / np.mean(self.times[1] - self.times[0]))

    @property
    def offsets(self) -> np.ndarray:
        """(n_axles,) each axle's distance behind the front axle [m], from both detectors."""
        return self.speed * np.mean(self.times - self.times[:, :1], axis=0)

    @property
    def spacings(self) -> np.ndarray:
        """(n_axles - 1,) distances between consecutive axles [m]."""
        return np.diff(self.offsets)

    def _intercepts(self) -> np.ndarray:
        """(n_axles,) c_k with x_k(t) = c_k + direction * speed * t, the mean over both detectors."""
        d, v_ = self.direction, self.speed
        return np.mean(self.detectors[:, None] - d * v_ * self.times, axis=0)

    def positions(self, t) -> np.ndarray:
        """(len(t), n_axles) bridge coordinate x [m] of each axle at times ``t`` [s]."""
        t = np.atleast_1d(np.asarray(t, float))
        return self._intercepts()[None, :] + self.direction * self.speed * t[:, None]

    def window(self, x_range: tuple[float, float]) -> tuple[float, float]:
        """(first, last) time [s] with an axle inside ``x_range`` = (lo, hi) [m]: from the front
        axle's arrival at the entry end to the last axle's departure from the exit end."""
        lo, hi = x_range
        entry, leave = (lo, hi) if self.direction > 0 else (hi, lo)
        c, d, v_ = self._intercepts(), self.direction, self.speed
        return float(d * (entry - c[0]) / v_), float(d * (leave - c[-1]) / v_)


def detect_axles(
    offsets, speed: float, front_at_zero: float, detectors, step: float, direction: int = 1
) -> AxleDetection:
    """What two detectors sampled every ``step`` [s] record for a vehicle at constant ``speed``
    [m/s] whose front axle is at x = ``front_at_zero`` [m] at t = 0 and whose axles lie
    ``offsets`` [m] behind it: each passage time rounded up to the next sample (a detector
    reports the first sample after the axle has passed).

    Used by the study to make detections from a simulated crossing; a user gives measured ones.
    """
    offsets = v.array("detect_axles", "offsets", offsets, shape=(None,))
    v.positive("detect_axles", "speed", speed, "m/s")
    v.positive("detect_axles", "step", step, "s")
    x = v.array("detect_axles", "detectors", detectors, shape=(2,))
    exact = (direction * (x[:, None] - front_at_zero) + offsets[None, :]) / speed
    return AxleDetection(x, np.ceil(exact / step - 1e-9) * step)
