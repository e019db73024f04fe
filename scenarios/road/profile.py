"""The road the wheels see: wheel-path profiles on a longitudinal grid, plus bumps.

x is the bridge coordinate [m] (0 at the A1 expansion joint, increasing towards A2);
elevations are upward positive [m]. The random profile lives on a uniform grid with its
exact slopes and is read by C1 cubic Hermite interpolation, so elevation and slope are
consistent; bumps are evaluated analytically on top, so their geometry is exact.

A road has either two *tracks* ``left``/``right`` that every vehicle reads by the side of its
tyre (the paper's road), or *wheel paths* at lateral positions on the deck (``path_y``): each
lane's two paths (``Road.random(lanes=...)``) or measured ones (``Road.from_csv``), and a
tyre reads the path nearest to it (``scenarios.road.paths``).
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
from .methods import SYNTHESES
from .paths import check_paths
from .paths import field_paths as _field_paths
from .psd import DEFAULT_BAND, DEFAULT_COMPONENTS, TRACKS
from .psd import psd as make_psd

#: Largest road grid [points]: 200 km at the default 2 cm (the paper's road has 15,601 points).
MAX_GRID_POINTS = 10_000_000
#: Largest synthesis (grid points x components): about 2-3 s on one core here, 64 times the
#: paper's road (15,601 points x 2000 components).
MAX_SYNTHESIS = 2_000_000_000
PAPER_TREAD = 1.86  # [m] Table 3: distance between the wheel tracks


@dataclass(frozen=True, eq=False)
class Road:
    """Wheel-track or wheel-path profiles on a uniform grid, plus bumps.

    Attributes
    ----------
    x0, dx : float
        First grid point and spacing [m]; the grid covers x0 .. x0 + (n - 1) dx.
    elevation_grid, slope_grid : (n_paths, n) arrays
        Random (or measured) profile of each path [m] and its slope [-].
    bumps : tuple of Bump
        Superposed analytically; a bump's ``track`` is ``"both"`` (every path), a path's name,
        or ``"left"``/``"right"``, the paths of that name or named ``<lane>.left``/``.right``.
    description : dict
        How the profile was made (generator, parameters, seed): for reproduction.
    paths : tuple of str
        Names of the rows: ``("left", "right")`` (tracks, read by the tyre's side) or wheel paths.
    path_y : tuple of float, optional
        Lateral position of each wheel path on the deck [m]; ``None`` for the two tracks.
    path_tolerance : float
        Largest lateral distance [m] between a tyre and the path it reads (wheel paths only).
        Default 0.5 m: a wheel path is the strip the tyres of a lane's traffic run in, and the
        treads of cars and trucks (about 1.5-2.1 m) put their tyres within about 0.3 m of paths
        1.8 m apart; a tyre further from every path is placed outside them, an input error.
    arguments : dict, optional
        The arguments of ``Road.random`` that drew the profile, bar its seed and bumps (the
        generator and its PSD parameters, the grid, the lanes, tread or paths, ...): ``with_seed``
        draws the same road again from them. ``None`` for a measured or smooth road.
    """

    x0: float
    dx: float
    elevation_grid: np.ndarray
    slope_grid: np.ndarray
    bumps: tuple[Bump, ...] = ()
    description: dict[str, Any] = field(default_factory=dict)
    paths: tuple[str, ...] = TRACK_NAMES
    path_y: tuple[float, ...] | None = None
    path_tolerance: float = 0.5
    arguments: dict[str, Any] | None = None

    def __post_init__(self) -> None:
        e = np.array(self.elevation_grid, float)
        s = np.array(self.slope_grid, float)
        paths, path_y = check_paths(self.paths, self.path_y)
        object.__setattr__(self, "paths", paths)
        object.__setattr__(self, "path_y", path_y)
        validation.positive("Road", "path_tolerance", self.path_tolerance, "m")
        if e.ndim != 2 or e.shape[0] != len(paths) or e.shape[1] < 2 or s.shape != e.shape:
            raise ValueError(f"Road grids must have shape ({len(paths)} paths, n >= 2), got {e.shape} and {s.shape}")
        if not (np.all(np.isfinite(e)) and np.all(np.isfinite(s))):
            raise ValueError("Road grids contain non-finite values")
        if not (math.isfinite(self.dx) and self.dx > 0):
            raise ValueError(f"Road.dx must be positive, got {self.dx!r}")
        e.setflags(write=False)
        s.setflags(write=False)
        object.__setattr__(self, "elevation_grid", e)
        object.__setattr__(self, "slope_grid", s)
        object.__setattr__(self, "bumps", tuple(self.bumps))
        for i, b in enumerate(self.bumps):
            if not any(b.applies_to(p) for p in paths):
                raise ValueError(f"Road.bumps[{i}].track {b.track!r} names no path of the road; paths: {list(paths)}")
        x = self.x
        splines = tuple(CubicHermiteSpline(x, e[i], s[i], extrapolate=False) for i in range(len(paths)))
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
        if track not in self.paths:
            raise ValueError(f"unknown path {track!r} of the road; its paths: {list(self.paths)}")
        lo, hi = self.x_range
        tol = 1e-9 * max(1.0, abs(hi))
        if x.size and (np.nanmin(x) < lo - tol or np.nanmax(x) > hi + tol or not np.all(np.isfinite(x))):
            raise ValueError(f"x outside the road profile [{lo:g}, {hi:g}] m: got [{np.nanmin(x):g}, {np.nanmax(x):g}]")
        return self.paths.index(track)

    def elevation(self, x, track: str = "left") -> np.ndarray:
        """Road elevation [m] (upward positive) of a wheel track or path at bridge coordinate x [m]."""
        return self._evaluate("Road.elevation", x, track, (0,))[0]

    def slope(self, x, track: str = "left") -> np.ndarray:
        """Road slope dz/dx [-] of a wheel track or path at x [m]."""
        return self._evaluate("Road.slope", x, track, (1,))[0]

    def surface(self, x, track: str = "left") -> tuple[np.ndarray, np.ndarray]:
        """(``elevation``, ``slope``) at x [m], the same numbers with x checked once: for the contact
        tables, which read both at every step of every wheel."""
        return self._evaluate("Road.surface", x, track, (0, 1))

    def spline(self, x, track: str = "left", owner: str = "Road.spline"):
        """The path's cubic Hermite spline (``scipy.interpolate.CubicHermiteSpline``, read at x clipped
        to the grid), once x [m] is checked to lie on the road (``ValueError`` otherwise); no bumps."""
        return self._splines[self._check(validation.positions(owner, "x", x), track)]

    def _evaluate(self, owner: str, x, track: str, orders) -> list[np.ndarray]:
        """The spline's derivatives of ``orders`` (0: elevation, 1: slope) at x, bumps added."""
        x = validation.positions(owner, "x", x)
        spline, (lo, hi) = self._splines[self._check(x, track)], self.x_range
        clipped = np.clip(x, lo, hi)
        out = [spline(clipped, nu) for nu in orders]
        for b in self.bumps:
            if b.applies_to(track):
                bump = b.evaluate(x)
                out = [z + bump[nu] for z, nu in zip(out, orders, strict=True)]
        return out

    def lengthening_hint(self) -> str:
        """How to make this road longer, naming the constructor that made it: for the message of
        a tyre that runs off the profile."""
        gen, psd = self.description.get("generator"), self.description.get("psd", {})
        if gen in ("csv", None):
            return f"give a longer profile than {self.description.get('path', 'this grid')!r} or shorten the run"
        call = {"paper": "Road.paper(seed, ", "iso8608": f"Road.iso8608({psd.get('road_class')!r}, ",
                "smooth": "Road.smooth("}.get(gen, f"Road.random({gen!r}, ")  # fmt: skip
        return f"lengthen the road ({call}start=..., length=...)) or shorten the run"

    def with_bumps(self, bumps) -> Road:
        """A copy with these bumps instead of the current ones."""
        return dataclasses.replace(self, bumps=tuple(bumps))

    def without_bumps(self) -> Road:
        return dataclasses.replace(self, bumps=())

    def with_seed(self, seed: int) -> Road:
        """The same road drawn with another seed: the arguments that drew this one (generator,
        PSD, grid, lanes or paths, tread, coherence), its bumps and its path tolerance."""
        if self.arguments is None:
            raise ValueError(
                "Road.with_seed needs a random road (Road.random, Road.paper, Road.iso8608), "
                f"this one is {self.description.get('generator')!r}"
            )
        road = Road.random(**self.arguments, seed=validation.seed("Road.with_seed", "seed", seed), bumps=self.bumps)
        return dataclasses.replace(road, path_tolerance=self.path_tolerance)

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
        n_components: int | None = None,
        tyre_patch: float | None = None,
        bumps=(),
        lanes=None,
        tread: float = PAPER_TREAD,
        paths=None,
        synthesis: str = "harmonic",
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
            Coherence between the tracks or paths: ``"identical"``, ``"independent"`` or
            ``"isotropic"`` (gamma = z K1(z), z = 2 pi Omega d, d the distance between them).
        track_width : float
            Distance between the two tracks [m] for the isotropic model (Table 3 tread).
        lanes : mapping or bridge, optional
            Lanes name -> (y of the centre, width) [m], or a bridge with ``.lanes``: the road then
            has each lane's two wheel paths ``<lane>.left``/``<lane>.right`` at y +- ``tread``/2
            (left = +y), all mutually coherent by ``tracks``, instead of the two tracks.
        tread : float
            Distance between a lane's two wheel paths [m] (default Table 3's 1.86 m).
        paths : mapping, optional
            Wheel paths name -> lateral position y [m] instead of ``lanes``.
        sided : str
            Whether the PSD parameters describe a one-sided (default) or two-sided PSD.
        n_components : int, optional
            Number of harmonic components of the ``"harmonic"`` synthesis (log-spaced bins,
            jittered; default 2000); the ``"fft"`` synthesis takes one per harmonic of its period.
        tyre_patch : float, optional
            Length [m] of a moving-average tyre-contact filter on the roughness (bumps
            are not filtered).
        synthesis : str
            How the profile is summed (``scenarios.road.methods.SYNTHESES``): ``"harmonic"``
            (default, the paper's) or ``"fft"`` (the same spectrum on a uniform frequency grid by
            inverse FFT, far cheaper for long roads and many paths; other numbers).
        **psd_params
            Passed to the PSD model (``alpha``, ``beta``, ``n``; ``road_class``).
        """
        start, length, step = _grid("Road.random", start, length, step)
        if not isinstance(tracks, str) or tracks not in TRACKS:
            raise ValueError(f"Road.random.tracks: unknown tracks option {tracks!r}; valid: {TRACKS}")
        validation.positive("Road.random", "track_width", track_width, "m")
        validation.choice("Road.random", "sided", sided, ("one", "two"))
        validation.choice("Road.random", "synthesis", synthesis, tuple(SYNTHESES))
        if n_components is not None or synthesis == "harmonic":
            n_components = DEFAULT_COMPONENTS if n_components is None else n_components
            validation.integer("Road.random", "n_components", n_components, low=1, high=1_000_000)
        band = validation.numbers_("Road.random", "band", band, low=0.0, low_open=True, unit="c/m")
        if len(band) != 2 or not band[0] < band[1]:
            raise ValueError(f"Road.random.band must be (low, high) with low < high [c/m], got {band!r}")
        if tyre_patch is not None:
            validation.positive("Road.random", "tyre_patch", tyre_patch, "m")
        bumps = validation.sequence("Road.random", "bumps", bumps, kind=Bump)
        field_paths = _field_paths(lanes, tread, paths)
        spectrum = make_psd(generator, **psd_params)
        if not isinstance(seed, np.random.Generator) and seed is not None:
            seed = validation.seed("Road.random", "seed", seed)
        rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        n = int(round(length / step)) + 1
        validation.size("Road.random", "the road grid (length / step)", n, MAX_GRID_POINTS)
        if synthesis == "harmonic":  # (grid points x components) multiply-adds per path set
            n_sets = 2 if field_paths is None else len(field_paths) * (len(field_paths) + 1) // 2
            what = "the synthesis (grid points x n_components x path sets)"
            validation.size("Road.random", what, n * n_components * n_sets, MAX_SYNTHESIS)
        nyquist = 0.5 / step
        if band[1] > nyquist:
            raise ValueError(f"band upper limit {band[1]} c/m exceeds the grid's Nyquist {nyquist:g} c/m")
        names, ys = (TRACK_NAMES, None) if field_paths is None else (tuple(field_paths), tuple(field_paths.values()))
        y = ys if ys is not None or synthesis == "harmonic" else (track_width / 2, -track_width / 2)
        extra = {"track_width": track_width} if synthesis == "harmonic" else {}
        elevation, slope, n_used = SYNTHESES[synthesis](
            spectrum, band, rng, y, tracks, start, step, n, sided, tyre_patch, n_components, **extra
        )
        description = {
            "generator": generator,
            "psd": {k: v for k, v in dataclasses.asdict(spectrum).items()},
            "seed": seed if isinstance(seed, int) or seed is None else "Generator",
            "band": list(band),
            "tracks": tracks,
            "track_width": track_width,
            "sided": sided,
            "n_components": n_used,
            "tyre_patch": tyre_patch,
            "synthesis": synthesis,
            "variance_target": spectrum.variance(band) * (2.0 if sided == "two" else 1.0),
        }
        if ys is not None:
            description["paths"] = dict(zip(names, ys, strict=True))
        arguments = {
            "generator": generator,
            "start": start,
            "length": length,
            "step": step,
            "band": band,
            "tracks": tracks,
            "track_width": track_width,
            "sided": sided,
            "n_components": n_components,
            "tyre_patch": tyre_patch,
            "lanes": None if lanes is None else dict(getattr(lanes, "lanes", lanes)),
            "tread": tread,
            "paths": None if paths is None else dict(paths),
            "synthesis": synthesis,
            **psd_params,
        }
        return cls(
            x0=float(start),
            dx=float(step),
            elevation_grid=elevation,
            slope_grid=slope,
            bumps=tuple(bumps),
            description=description,
            paths=names,
            path_y=ys,
            arguments=arguments,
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
    def from_csv(cls, path: str | Path, bumps=(), lanes=None, tread: float = PAPER_TREAD, paths=None) -> Road:
        """A measured profile from a CSV file: header ``x,left,right`` (two tracks) or ``x`` and one
        column per wheel path (metres).

        The wheel paths' lateral positions come from ``paths`` (name -> y [m]) or from ``lanes``
        and ``tread`` (columns ``<lane>.left``/``<lane>.right``, as ``Road.random(lanes=...)``);
        every column must have one. ``x`` must be uniformly spaced and increasing; slopes are
        taken by second-order central differences (``numpy.gradient``). See ``scenarios.road.io``.
        """
        x0, dx, elev, slope, names = read_profile_csv(path)
        positions = _field_paths(lanes, tread, paths)
        description = {"generator": "csv", "path": str(path)}
        if positions is None:
            if names != TRACK_NAMES:
                tracks = [n for n in names if "." not in n]  # <lane>.left/right are wheel paths, not tracks
                _misspelt(path, tracks, names, TRACK_NAMES, "a two-track profile's header is 'x,left,right'")
                raise ValueError(
                    f"{path}: wheel-path columns {list(names)} need their lateral positions: give "
                    "Road.from_csv(..., lanes=bridge.lanes) or paths={name: y}"
                )
            return cls(x0, dx, elev, slope, tuple(bumps), description)
        missing = [n for n in names if n not in positions]
        if missing:
            _misspelt(path, missing, names, tuple(positions), f"the wheel paths given are {sorted(positions)}")
            raise ValueError(f"{path}: no lateral position for the columns {missing}; known: {sorted(positions)}")
        description["paths"] = {n: positions[n] for n in names}
        return cls(x0, dx, elev, slope, tuple(bumps), description, names, tuple(positions[n] for n in names))


def _misspelt(path, columns, header, expected, what: str) -> None:
    """``ValueError`` naming one of ``columns`` that is a near miss of an expected name the
    ``header`` lacks (a typo in the header)."""
    import difflib

    for c in columns:
        close = difflib.get_close_matches(c, [e for e in expected if e not in header], n=1, cutoff=0.75)
        if close:
            raise ValueError(
                f"{path}: column {c!r} is not a wheel path of the road (did you mean {close[0]!r}?); {what}: "
                "correct the header of the file"
            )


def _grid(owner: str, start, length, step) -> tuple[float, float, float]:
    """Checked grid start [m], length [m] and step [m] (0 < step < length)."""
    start = validation.number(owner, "start", start, unit="m")
    length = validation.positive(owner, "length", length, "m")
    step = validation.number(owner, "step", step, low=0.0, low_open=True, high=length, high_open=True, unit="m")
    return start, length, step
