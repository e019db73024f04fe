"""The road the wheels see: roughness PSD models (``psd``), their spectral synthesis
(``synthesis``), analytic bumps (``bumps``), the profile object ``Road`` (``profile``),
CSV input and output (``io``) and plots (``plots``).

The road imports nothing from the rest of ``scenarios``: it is a layer below the crossing.
"""

from .bumps import BUMP_SHAPES, TRACK_NAMES, Bump, paper_bumps
from .profile import PAPER_TREAD, Road
from .psd import GENERATORS, ISO8608PSD, PaperPSD, SmoothPSD, isotropic_coherence

__all__ = [
    "BUMP_SHAPES",
    "GENERATORS",
    "ISO8608PSD",
    "PAPER_TREAD",
    "TRACK_NAMES",
    "Bump",
    "PaperPSD",
    "Road",
    "SmoothPSD",
    "isotropic_coherence",
    "paper_bumps",
]
