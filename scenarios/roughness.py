"""Road roughness: PSD models chosen by name, and their spectral representation.

Conventions (REFERENCES.md, "Road roughness"): spatial frequency Omega in cycles/m;
a PSD is *one-sided* unless stated (``sided="two"`` doubles it into the one-sided G used
below, so that the variance is the integral of G over Omega > 0). A profile is

    r(x) = sum_k sqrt(2 G(Omega_k) dOmega_k) cos(2 pi Omega_k x + phi_k),

with phi_k uniform on [0, 2 pi) and Omega_k drawn uniformly inside logarithmically
spaced bins (frequency jitter): the low band is resolved with few components and no
two components share a period, so the profile has no artificial periodicity. The right
track is gamma_k times the left track's component plus sqrt(1 - gamma_k^2) times a
component of an independent draw (its own frequencies as well as phases).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.special import k1

DEFAULT_BAND = (0.01, 10.0)  # [c/m], ISO 8608:2016 useful range
DEFAULT_COMPONENTS = 2000
ISO_CLASSES = {  # ISO 8608 Gd(n0 = 0.1 c/m), geometric mean of each class [m^3]
    "A": 16e-6,
    "B": 64e-6,
    "C": 256e-6,
    "D": 1024e-6,
    "E": 4096e-6,
    "F": 16384e-6,
    "G": 65536e-6,
    "H": 262144e-6,
}


@dataclass(frozen=True)
class PaperPSD:
    """S(Omega) = alpha / (Omega^n + beta^n) (paper Eq. 11; Honda, Kajikawa & Kobori 1982).

    Defaults from the paper: alpha = 0.001 cm^2 (c/m) = 1e-7 m^2 (c/m), beta = 0.05 c/m,
    n = 2 (Meishin expressway). Returns [m^2 / (c/m)].
    """

    alpha: float = 1e-7
    beta: float = 0.05
    n: float = 2.0
    name: str = "paper"

    def __post_init__(self) -> None:
        for f in ("alpha", "beta", "n"):
            v = getattr(self, f)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"PaperPSD.{f} must be positive, got {v!r}")

    def __call__(self, omega: np.ndarray) -> np.ndarray:
        omega = np.asarray(omega, float)
        return self.alpha / (omega**self.n + self.beta**self.n)

    def variance(self, band: tuple[float, float]) -> float:
        """Integral of S over the band [m^2] (closed form for n = 2)."""
        lo, hi = band
        if self.n == 2:
            return self.alpha / self.beta * (math.atan(hi / self.beta) - math.atan(lo / self.beta))
        from scipy.integrate import quad

        return quad(self, lo, hi, limit=200)[0]


@dataclass(frozen=True)
class ISO8608PSD:
    """ISO 8608 displacement PSD Gd(n) = Gd(n0) (n / n0)^-w, n0 = 0.1 c/m, w = 2.

    ``road_class`` A-H takes the class's geometric mean Gd(n0) [m^3].
    """

    road_class: str = "A"
    waviness: float = 2.0
    name: str = "iso8608"
    gd0: float = field(init=False)

    def __post_init__(self) -> None:
        if self.road_class not in ISO_CLASSES:
            raise ValueError(f"unknown ISO 8608 road class {self.road_class!r}; valid: {sorted(ISO_CLASSES)}")
        object.__setattr__(self, "gd0", ISO_CLASSES[self.road_class])

    def __call__(self, omega: np.ndarray) -> np.ndarray:
        return self.gd0 * (np.asarray(omega, float) / 0.1) ** (-self.waviness)

    def variance(self, band: tuple[float, float]) -> float:
        lo, hi = band
        w = self.waviness
        if w == 1:
            return self.gd0 * 0.1 * math.log(hi / lo)
        return self.gd0 * 0.1**w * (lo ** (1 - w) - hi ** (1 - w)) / (w - 1)


@dataclass(frozen=True)
class SmoothPSD:
    """A perfectly smooth road (zero roughness)."""

    name: str = "smooth"

    def __call__(self, omega: np.ndarray) -> np.ndarray:
        return np.zeros_like(np.asarray(omega, float))

    def variance(self, band: tuple[float, float]) -> float:
        return 0.0


#: Road generators by name (STYLE.md: strategies from a registry).
GENERATORS = {"paper": PaperPSD, "iso8608": ISO8608PSD, "smooth": SmoothPSD}
TRACKS = ("identical", "independent", "isotropic")


def psd(name: str, **params) -> PaperPSD | ISO8608PSD | SmoothPSD:
    """A PSD model by registry name."""
    if name not in GENERATORS:
        raise ValueError(f"unknown road generator {name!r}; valid: {sorted(GENERATORS)} (or Road.from_csv)")
    return GENERATORS[name](**params)


def isotropic_coherence(omega: np.ndarray, track_width: float) -> np.ndarray:
    """gamma(Omega) = z K1(z), z = 2 pi Omega B: the left/right cross-spectral ratio of an
    isotropic surface with PSD ~ Omega^-2 (Dodds & Robson 1973). gamma -> 1 as z -> 0."""
    z = 2 * np.pi * np.asarray(omega, float) * track_width
    with np.errstate(invalid="ignore"):
        out = np.where(z > 1e-12, z * k1(np.maximum(z, 1e-300)), 1.0)
    return out


@dataclass(frozen=True)
class Components:
    """A sampled spectral representation: frequencies [c/m], amplitudes [m], phases [rad]
    of the left track, and the right track as a mix of the left and an independent set."""

    omega: np.ndarray
    amplitude: np.ndarray
    phase_left: np.ndarray
    omega_independent: np.ndarray  # own jittered frequencies: equal-frequency sinusoids
    amplitude_independent: np.ndarray  # would stay coherent whatever their phases
    phase_independent: np.ndarray
    right_coherent_weight: np.ndarray  # gamma_k: right = gamma*left + sqrt(1-gamma^2)*indep


def sample_components(
    spectrum,
    band: tuple[float, float],
    n_components: int,
    rng: np.random.Generator,
    tracks: str,
    track_width: float,
    sided: str = "one",
    tyre_patch: float | None = None,
) -> Components:
    """Draw the random frequencies and phases of a profile (see the module docstring)."""
    lo, hi = band
    if not (0 < lo < hi and math.isfinite(hi)):
        raise ValueError(f"band must satisfy 0 < low < high, got {band!r}")
    if int(n_components) != n_components or n_components < 1:
        raise ValueError(f"n_components must be a positive integer, got {n_components!r}")
    if sided not in ("one", "two"):
        raise ValueError(f"sided must be 'one' or 'two', got {sided!r}")
    if tracks not in TRACKS:
        raise ValueError(f"unknown tracks option {tracks!r}; valid: {TRACKS}")
    if tyre_patch is not None and not tyre_patch > 0:
        raise ValueError(f"tyre_patch must be a positive length [m] or None, got {tyre_patch!r}")
    edges = np.geomspace(lo, hi, int(n_components) + 1)
    width = np.diff(edges)
    scale = 2.0 if sided == "two" else 1.0

    def draw() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        omega = edges[:-1] + rng.random(len(width)) * width
        amplitude = np.sqrt(2.0 * scale * spectrum(omega) * width)
        if tyre_patch is not None:  # moving average over the contact length: sinc in frequency
            amplitude = amplitude * np.sinc(omega * tyre_patch)
        return omega, amplitude, rng.uniform(0.0, 2 * np.pi, len(omega))

    omega, amplitude, phase_left = draw()
    omega_other, amplitude_other, phase_other = draw()
    if tracks == "identical":
        gamma = np.ones_like(omega)
    elif tracks == "independent":
        gamma = np.zeros_like(omega)
    else:
        if not track_width > 0:
            raise ValueError(f"track_width must be positive for isotropic tracks, got {track_width!r}")
        gamma = isotropic_coherence(omega, track_width)
    return Components(omega, amplitude, phase_left, omega_other, amplitude_other, phase_other, gamma)


def synthesize_grid(
    components: Components, x0: float, dx: float, n: int, track: str, block: int = 256
) -> tuple[np.ndarray, np.ndarray]:
    """Elevation [m] and slope [-] of one track at x = x0 + j dx, j = 0..n-1.

    Angle addition makes this one matrix product: with theta_b the phase at the start of
    block b, cos(theta_b + k j dx) = cos(theta_b) cos(k j dx) - sin(theta_b) sin(k j dx),
    and the (block x components) tables of cos(k j dx), sin(k j dx) are shared by all blocks.
    """
    c = components
    if track == "left":
        parts = [(c.omega, c.amplitude, c.phase_left)]
    else:
        g = c.right_coherent_weight
        parts = [
            (c.omega, c.amplitude * g, c.phase_left),
            (c.omega_independent, c.amplitude_independent * np.sqrt(1 - g**2), c.phase_independent),
        ]
    n_blocks = -(-n // block)
    starts = x0 + dx * block * np.arange(n_blocks)
    local = dx * np.arange(block)
    z = np.zeros((block, n_blocks))
    dz = np.zeros((block, n_blocks))
    for omega, amp, phase in parts:
        keep = amp != 0
        if not keep.any():
            continue
        k, amp, phase = 2 * np.pi * omega[keep], amp[keep], phase[keep]
        C = np.cos(np.outer(local, k))
        S = np.sin(np.outer(local, k))
        theta = np.outer(k, starts) + phase[:, None]  # (components, blocks)
        ac, as_ = amp[:, None] * np.cos(theta), amp[:, None] * np.sin(theta)
        z += C @ ac - S @ as_
        dz -= S @ (ac * k[:, None]) + C @ (as_ * k[:, None])
    return z.T.ravel()[:n], dz.T.ravel()[:n]
