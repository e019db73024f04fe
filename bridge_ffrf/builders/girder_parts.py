"""The members ``girder_bridge`` is described with: plate girders, cross beams, barriers, the
overlay and concrete blocks at the support lines (its deck, girders, bearings, masses and mesh
are in ``girder_arrangement``). Frozen, in SI units, checked on creation."""

from __future__ import annotations

from dataclasses import dataclass

from .. import validation
from ..fe.sections import SectionProperties, i_section

#: [m] the largest plate size (a web's height, a flange's width) and plate thickness taken: a
#: plate girder given in millimetres is refused where it is given.
MAX_PLATE_SIZE, MAX_PLATE_THICKNESS = 10.0, 0.25
PLATE_REASONS = ("a plate girder's web and flanges are a few metres at most",
                 "steel plates of bridge girders are at most some 0.15 m thick")  # fmt: skip


def _plate(owner: str, name: str, value) -> tuple[float, float]:
    """A (width or height, thickness) pair [m], both > 0 and at most ``MAX_PLATE_SIZE``,
    ``MAX_PLATE_THICKNESS``."""
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        raise TypeError(f"{owner}.{name} must be a (size, thickness) pair [m], got {value!r}")
    size, thickness = (
        validation.metres(owner, f"{name}[{i}]", v, most=most, reason=reason)
        for i, (v, most, reason) in enumerate(
            zip(value, (MAX_PLATE_SIZE, MAX_PLATE_THICKNESS), PLATE_REASONS, strict=True)
        )
    )
    if thickness >= size:
        raise ValueError(f"{owner}.{name}: thickness {thickness!r} m must be less than the plate's size {size!r} m")
    return float(size), float(thickness)


@dataclass(frozen=True)
class PlateGirder:
    """A welded steel I-girder.

    Parameters
    ----------
    web : (height, thickness)
        [m], the web plate between the flanges.
    top_flange, bottom_flange : (width, thickness)
        [m].
    """

    web: tuple[float, float]
    top_flange: tuple[float, float]
    bottom_flange: tuple[float, float]

    def __post_init__(self) -> None:
        for name in ("web", "top_flange", "bottom_flange"):
            object.__setattr__(self, name, _plate("PlateGirder", name, getattr(self, name)))

    def properties(self) -> SectionProperties:
        """Area, second moments, St-Venant J (thin-walled), shear area (the web), centroid."""
        (h, tw), (bt, tt), (bb, tb) = self.web, self.top_flange, self.bottom_flange
        return i_section(h, tw, bt, tt, bb, tb)

    @property
    def depth(self) -> float:
        """Overall depth [m]."""
        return self.web[0] + self.top_flange[1] + self.bottom_flange[1]


@dataclass(frozen=True)
class CrossBeams:
    """Intermediate cross beams between adjacent girders.

    Parameters
    ----------
    spacing : float
        [m] target spacing along each span: a span of length L gets round(L / spacing) equal
        bays, each cross beam at the deck station nearest its position.
    section : PlateGirder
        At girder mid-depth, one element from girder to girder, not composite with the deck.
    """

    spacing: float = 6.625
    section: PlateGirder = PlateGirder(web=(1.2, 0.012), top_flange=(0.30, 0.019), bottom_flange=(0.30, 0.019))

    def __post_init__(self) -> None:
        validation.positive("CrossBeams", "spacing", self.spacing, "m")
        if not isinstance(self.section, PlateGirder):
            raise TypeError(f"CrossBeams.section must be a PlateGirder, got {type(self.section).__name__}")


@dataclass(frozen=True)
class Barrier:
    """A concrete curb or barrier on each deck edge, a beam above the deck on the edge nodes:
    ``width`` x ``height`` [m]. Its width also bounds the carriageway for the lanes."""

    width: float = 0.5
    height: float = 0.6

    def __post_init__(self) -> None:
        validation.positive("Barrier", "width", self.width, "m")
        validation.positive("Barrier", "height", self.height, "m")


@dataclass(frozen=True)
class Overlay:
    """Pavement on the deck (mass only), spread over the deck nodes by tributary area:
    ``thickness`` [m] at ``density`` [kg/m^3]."""

    thickness: float = 0.08
    density: float = 2300.0

    def __post_init__(self) -> None:
        validation.positive("Overlay", "thickness", self.thickness, "m")
        validation.positive("Overlay", "density", self.density, "kg/m^3")


@dataclass(frozen=True)
class SupportBlocks:
    """Concrete blocks bonded to the deck along the cross-beam line at support lines (a
    retrofit: the paper's "WR" reinforcement), beams below the deck between the girders:
    ``thickness`` along the bridge and ``height`` below the deck soffit [m]; ``lines`` the
    support lines that get them (default every line). Added to the bridge as built: their
    mass does not count towards ``target_weight_per_length``."""

    thickness: float = 0.5
    height: float = 2.5
    lines: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        validation.positive("SupportBlocks", "thickness", self.thickness, "m")
        validation.positive("SupportBlocks", "height", self.height, "m")
        if self.lines is not None:
            object.__setattr__(self, "lines", tuple(self.lines))
