"""The road the wheels see: two wheel-track profiles on a longitudinal grid, plus bumps.

x is the bridge coordinate [m] (0 at the A1 expansion joint, increasing towards A2);
elevations are upward positive [m]. The random profile lives on a uniform grid with its
exact slopes and is read by C1 cubic Hermite interpolation, so elevation and slope are
consistent; bumps are evaluated analytically on top, so their geometry is exact.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy.interpolate import CubicHermiteSpline

import bridge_ffrf.validation as validation

from .bumps import TRACK_NAMES, Bump, paper_bumps
from .io import read_profile_csv
from .psd import DEFAULT_BAND, DEFAULT_COMPONENTS, TRACKS
from .psd import psd as make_psd
from .synthesis import sample_components, synthesize_grid

#: Largest road grid [points]: 200 km at the default 2 cm (the paper's road has 15,601 points).
MAX_GRID_POINTS = 10_000_000
#: Largest synthesis (grid points x components): about 2-3 s on one core here, 64 times the
#: paper's road (15,601 points x 2000 components).
MAX_SYNTHESIS = 2_000_000_000
PAPER_TREAD = 1.86  # [m] Table 3: distance between the wheel tracks


@dataclass(frozen=True, eq=False)
class Road:
    """Left and right wheel-track profiles on a uniform grid, plus bumps.

    Attributes
    ----------
    x0, dx : float
        First grid point and spacing [m]; the grid covers x0 .. x0 + (n - 1) dx.
    elevation_grid, slope_grid : (2, n) arrays
        Random (or measured) profile of the left and right tracks [m] and its slope [-].
    bumps : tuple of Bump
        Superposed analytically.
    description : dict
        How the profile was made (generator, parameters, seed): for reproduction.
    """

    x0: float
    dx: float
    elevation_grid: np.ndarray
    slope_grid: np.ndarray
    bumps: tuple[Bump, ...] = ()
    description: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        e = np.array(self.elevation_grid, float)
        s = np.array(self.slope_grid, float)
        if e.ndim != 2 or e.shape[0] != 2 or e.shape[1] < 2 or s.shape != e.shape:
            raise ValueError(f"Road grids must have shape (2, n >= 2), got {e.shape} and {s.shape}")
        if not (np.all(np.isfinite(e)) and np.all(np.isfinite(s))):
            raise ValueError("Road grids contain non-finite values")
        if not (math.isfinite(self.dx) and self.dx > 0):
            raise ValueError(f"Road.dx must be positive, got {self.dx!r}")
        e.setflags(write=False)
        s.setflags(write=False)
        object.__setattr__(self, "elevation_grid", e)
        object.__setattr__(self, "slope_grid", s)
        object.__setattr__(self, "bumps", tuple(self.bumps))
        x = self.x
        splines = tuple(CubicHermiteSpline(x, e[i], s[i], extrapolate=False) for i in range(2))
        object.__setattr__(self, "_splines", splines)

    # ------------------------------------------------------------------ geometry
    @property
    def x(self) -> np.ndarray:
        """Grid positions [m]."""
        return self.x0 + self.dx * np.arange(self.elevation_grid.shape[1])

    @property
    def x_range(self) -> tuple[float, float]:
        return float(self.x0), float(self.x0 + self.dx * (self.elevation_grid.shape[1] - 1))

    def _check(self, x: np.ndarray, track: str) -> int:
        if track not in TRACK_NAMES:
            raise ValueError(f"unknown track {track!r}; valid: {TRACK_NAMES}")
        lo, hi = self.x_range
        tol = 1e-9 * max(1.0, abs(hi))
        if x.size and (np.nanmin(x) < lo - tol or np.nanmax(x) > hi + tol or not np.all(np.isfinite(x))):
            raise ValueError(f"x outside the road profile [{lo:g}, {hi:g}] m: got [{np.nanmin(x):g}, {np.nanmax(x):g}]")
        return TRACK_NAMES.index(track)

    def elevation(self, x, track: str = "left") -> np.ndarray:
        """Road elevation [m] (upward positive) of a wheel track at bridge coordinate x [m]."""
        x = np.asarray(x, float)
        i = self._check(x, track)
        lo, hi = self.x_range
        z = self._splines[i](np.clip(x, lo, hi))
        for b in self.bumps:
            if b.applies_to(track):
                z = z + b.evaluate(x)[0]
        return z

    def slope(self, x, track: str = "left") -> np.ndarray:
        """Road slope dz/dx [-] of a wheel track at x [m]."""
        x = np.asarray(x, float)
        i = self._check(x, track)
        lo, hi = self.x_range
        d = self._splines[i](np.clip(x, lo, hi), 1)
        for b in self.bumps:
            if b.applies_to(track):
                d = d + b.evaluate(x)[1]
        return d

    def with_bumps(self, bumps) -> Road:
        """A copy with these bumps instead of the current ones."""
        return dataclasses.replace(self, bumps=tuple(bumps))

    def without_bumps(self) -> Road:
        return dataclasses.replace(self, bumps=())

    # ------------------------------------------------------------------ constructors
    @classmethod
    def random(
        cls,
        generator: str = "paper",
        seed: int | np.random.Generator | None = 0,
        start: float = -100.0,
        length: float = 312.0,
        step: float = 0.02,
        band: tuple[float, float] = DEFAULT_BAND,
        tracks: str = "isotropic",
        track_width: float = PAPER_TREAD,
        sided: str = "one",
        n_components: int = DEFAULT_COMPONENTS,
        tyre_patch: float | None = None,
        bumps=(),
        **psd_params,
    ) -> Road:
        """A random profile from a named PSD (see ``scenarios.road.psd.GENERATORS``).

        Parameters
        ----------
        generator : str
            ``"paper"``, ``"iso8608"`` or ``"smooth"``.
        seed : int or numpy.random.Generator
            Same seed, same profile (bit-identical).
        start, length, step : float
            Grid start [m], length [m] and spacing [m] (default 0.02 m resolves 10 c/m).
        band : (float, float)
            Spatial-frequency band [c/m], default 0.01-10.
        tracks : str
            ``"identical"``, ``"independent"`` or ``"isotropic"`` (coherence z K1(z)).
        track_width : float
            Distance between the tracks [m] for the isotropic model (Table 3 tread).
        sided : str
            Whether the PSD parameters describe a one-sided (default) or two-sided PSD.
        n_components : int
            Number of harmonic components (log-spaced bins, jittered).
        tyre_patch : float, optional
            Length [m] of a moving-average tyre-contact filter on the roughness (bumps
            are not filtered).
        **psd_params
            Passed to the PSD model (``alpha``, ``beta``, ``n``; ``road_class``).
        """
        start, length, step = _grid("Road.random", start, length, step)
        if not isinstance(tracks, str) or tracks not in TRACKS:
            raise ValueError(f"Road.random.tracks: unknown tracks option {tracks!r}; valid: {TRACKS}")
        validation.positive("Road.random", "track_width", track_width, "m")
        validation.choice("Road.random", "sided", sided, ("one", "two"))
        validation.integer("Road.random", "n_components", n_components, low=1, high=1_000_000)
        band = validation.numbers_("Road.random", "band", band, low=0.0, low_open=True, unit="c/m")
        if len(band) != 2 or not band[0] < band[1]:
            raise ValueError(f"Road.random.band must be (low, high) with low < high [c/m], got {band!r}")
        if tyre_patch is not None:
            validation.positive("Road.random", "tyre_patch", tyre_patch, "m")
        bumps = validation.sequence("Road.random", "bumps", bumps, kind=Bump)
        spectrum = make_psd(generator, **psd_params)
        if not isinstance(seed, np.random.Generator) and seed is not None:
            seed = validation.seed("Road.random", "seed", seed)
        rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        n = int(round(length / step)) + 1
        validation.size("Road.random", "the road grid (length / step)", n, MAX_GRID_POINTS)
        # the synthesis costs (grid points x components) multiply-adds per track
        validation.size("Road.random", "the synthesis (grid points x n_components)", n * n_components, MAX_SYNTHESIS)
        nyquist = 0.5 / step
        if band[1] > nyquist:
            raise ValueError(f"band upper limit {band[1]} c/m exceeds the grid's Nyquist {nyquist:g} c/m")
        comps = sample_components(spectrum, band, n_components, rng, tracks, track_width, sided, tyre_patch)
        grids = [synthesize_grid(comps, start, step, n, t) for t in TRACK_NAMES]
        description = {
            "generator": generator,
            "psd": {k: v for k, v in dataclasses.asdict(spectrum).items()},
            "seed": seed if isinstance(seed, int) or seed is None else "Generator",
            "band": list(band),
            "tracks": tracks,
            "track_width": track_width,
            "sided": sided,
            "n_components": n_components,
            "tyre_patch": tyre_patch,
            "variance_target": spectrum.variance(band) * (2.0 if sided == "two" else 1.0),
        }
        return cls(
            x0=float(start),
            dx=float(step),
            elevation_grid=np.vstack([g[0] for g in grids]),
            slope_grid=np.vstack([g[1] for g in grids]),
            bumps=tuple(bumps),
            description=description,
        )

    @classmethod
    def paper(cls, seed: int | np.random.Generator | None = 0, bumps: bool = True, **options) -> Road:
        """The paper's road: its PSD (alpha 1e-7 m^2 c/m, beta 0.05 c/m, n 2), both tracks
        (isotropic coherence over the 1.86 m tread), and the A1-joint bumps."""
        validation.flag("Road.paper", "bumps", bumps)
        return cls.random("paper", seed=seed, bumps=paper_bumps() if bumps else (), **options)

    @classmethod
    def iso8608(cls, road_class: str, seed: int | np.random.Generator | None = 0, **options) -> Road:
        """A random profile of ISO 8608 class ``road_class`` (A-H, geometric-mean Gd(n0))."""
        return cls.random("iso8608", seed=seed, road_class=road_class, **options)

    @classmethod
    def smooth(cls, start: float = -100.0, length: float = 312.0, step: float = 0.02, bumps=()) -> Road:
        """A perfectly smooth road (bumps optional)."""
        start, length, step = _grid("Road.smooth", start, length, step)
        bumps = validation.sequence("Road.smooth", "bumps", bumps, kind=Bump)
        n = validation.size(
            "Road.smooth", "the road grid (length / step)", int(round(length / step)) + 1, MAX_GRID_POINTS
        )
        zero = np.zeros((2, n))
        return cls(float(start), float(step), zero, zero, tuple(bumps), {"generator": "smooth"})

    @classmethod
    def from_csv(cls, path: str | Path, bumps=()) -> Road:
        """A measured profile from a CSV file with header ``x,left,right`` (metres).

        ``x`` must be uniformly spaced and increasing; slopes are taken by second-order
        central differences (``numpy.gradient``). See ``scenarios.road.io``.
        """
        x0, dx, elev, slope = read_profile_csv(path)
        return cls(x0, dx, elev, slope, tuple(bumps), {"generator": "csv", "path": str(path)})


def _grid(owner: str, start, length, step) -> tuple[float, float, float]:
    """Checked grid start [m], length [m] and step [m] (0 < step < length)."""
    start = validation.number(owner, "start", start, unit="m")
    length = validation.positive(owner, "length", length, "m")
    step = validation.number(owner, "step", step, low=0.0, low_open=True, high=length, high_open=True, unit="m")
    return start, length, step
