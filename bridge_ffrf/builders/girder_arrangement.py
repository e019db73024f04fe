"""The arrangement of a ``girder_bridge``: its deck, main girders, bearings, added masses and
mesh, each a part (the members they carry are in ``girder_parts``). Frozen, in SI units,
checked on creation; what depends on the whole bridge (the support lines, the number of spans)
is checked by ``girder_bridge``."""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from dataclasses import dataclass

from .. import validation
from ..fe.parts import FIXED, FREE, Material
from .girder_parts import Overlay, PlateGirder

#: Structural steel (200 GPa, 0.3, 7850 kg/m^3) and deck concrete (31 GPa, 1/6, 2500 kg/m^3):
#: Japan Road Association, Specifications for Highway Bridges (see docs/references.md).
STEEL = Material(2.0e11, 0.3, 7850.0)
CONCRETE = Material(3.1e10, 1.0 / 6.0, 2500.0)


#: [m] Thickest deck slab accepted. A concrete slab on steel girders is a few tenths of a metre
#: thick (at least 0.175 m, AASHTO LRFD Bridge Design Specifications, Art. 9.7.1.1; the paper's
#: is 0.22 m): 2 m is far above any, and a slab given in millimetres reads 100 or more.
MAX_DECK_THICKNESS = 2.0
DECK_REASON = "a deck slab on girders is a few tenths of a metre thick"
#: [m] the widest deck and lane taken: a width in millimetres is refused where it is given.
MAX_DECK_WIDTH, MAX_LANE_WIDTH = 100.0, 10.0
WIDTH_REASONS = ("the widest road bridges carry some 60 m of deck", "a traffic lane is some 3 to 4 m wide")


def _is(owner: str, field: str, value, kind, what: str):
    """``value`` if it is a ``kind``, else ``TypeError`` naming ``owner.field`` and ``what`` to give."""
    if not isinstance(value, kind):
        raise TypeError(f"{owner}.{field} must be {what}, got {type(value).__name__} {value!r:.80}")
    return value


@dataclass(frozen=True)
class Deck:
    """The concrete deck slab, 4-node shells on its mid-surface.

    Parameters
    ----------
    width : float
        [m] edge to edge.
    thickness : float
        [m] of the slab (at most ``MAX_DECK_THICKNESS``: a slab in millimetres is refused).
    end_thickness : float, optional
        [m] of the slab within ``end_length`` of either end (default ``thickness``).
    end_length : float
        [m] of the thickened ends; > 0 when ``end_thickness`` is given.
    haunch : float
        [m] from the deck soffit to the top of the girders' top flanges.
    concrete : Material
        Of the deck, the barriers and the support blocks.
    lane_width : float
        [m] lanes of this width fill the carriageway between the barriers, centred.
    """

    width: float
    thickness: float
    end_thickness: float | None = None
    end_length: float = 0.0
    haunch: float = 0.08
    concrete: Material = CONCRETE
    lane_width: float = 3.5

    def __post_init__(self) -> None:
        validation.metres("Deck", "width", self.width, most=MAX_DECK_WIDTH, reason=WIDTH_REASONS[0])
        validation.metres("Deck", "lane_width", self.lane_width, most=MAX_LANE_WIDTH, reason=WIDTH_REASONS[1])
        for field in ("thickness", "end_thickness"):
            if getattr(self, field) is not None:
                t = validation.metres("Deck", field, getattr(self, field), most=MAX_DECK_THICKNESS, reason=DECK_REASON)
                object.__setattr__(self, field, t)
        validation.nonnegative("Deck", "end_length", self.end_length, "m")
        if self.end_thickness is not None:
            if self.end_length == 0:
                raise ValueError(
                    f"Deck.end_thickness = {self.end_thickness!r} m needs the length of the thickened ends: "
                    "give Deck.end_length > 0 [m]"
                )
        validation.nonnegative("Deck", "haunch", self.haunch, "m")
        _is("Deck", "concrete", self.concrete, Material, "a Material")

    @property
    def thickness_at_ends(self) -> float:
        """[m] the slab within ``end_length`` of either end."""
        return self.thickness if self.end_thickness is None else self.end_thickness


@dataclass(frozen=True)
class Girders:
    """The main steel girders, symmetric about the deck's centreline.

    Parameters
    ----------
    count : int
        How many, 2 to 50.
    section : PlateGirder
        Their section.
    spacing : float, optional
        [m] centre to centre (default ``Deck.width / count``: equal overhangs of half a spacing).
    over_piers : PlateGirder, optional
        Their section within ``pier_zone_length`` of a pier (default ``section`` everywhere).
    pier_zone_length : float
        [m] either side of a pier where ``over_piers`` applies; > 0 when it is given.
    steel : Material
        Of the girders and the cross beams.
    """

    count: int
    section: PlateGirder
    spacing: float | None = None
    over_piers: PlateGirder | None = None
    pier_zone_length: float = 0.0
    steel: Material = STEEL

    def __post_init__(self) -> None:
        validation.integer("Girders", "count", self.count, low=2, high=50)
        _is("Girders", "section", self.section, PlateGirder, "a PlateGirder")
        if self.spacing is not None:
            validation.positive("Girders", "spacing", self.spacing, "m")
        validation.nonnegative("Girders", "pier_zone_length", self.pier_zone_length, "m")
        if self.over_piers is not None:
            _is("Girders", "over_piers", self.over_piers, PlateGirder, "a PlateGirder or None")
            if self.pier_zone_length == 0:
                raise ValueError(
                    "Girders.over_piers needs the zone it applies in: give Girders.pier_zone_length > 0 [m]"
                )
        _is("Girders", "steel", self.steel, Material, "a Material")


#: The kinds of bearing a support line may have by name (or give its springs).
BEARING_KINDS = ("pin", "elastomeric")
SPRINGS_TEXT = "(kx, ky, kz), each a stiffness [N/m], 'fixed' or 'free'"


def _springs(field: str, value, what: str = SPRINGS_TEXT) -> tuple:
    """A bearing's (kx, ky, kz): each a stiffness > 0 [N/m], ``"fixed"`` or ``"free"``."""
    if isinstance(value, str) or not isinstance(value, (tuple, list)) or len(value) != 3:
        raise ValueError(f"Bearings.{field} must be {what}; got {value!r}")
    out = []
    for axis, k in zip("xyz", value, strict=True):
        if isinstance(k, str):
            out.append(validation.choice("Bearings", f"{field}.{axis}", k, (FIXED, FREE)))
        else:
            out.append(validation.positive("Bearings", f"{field}.{axis}", k, "N/m"))
    return tuple(out)


def _line_bearing(field: str, spec):
    """One support line's bearings: a kind by name, one (kx, ky, kz) for every girder, or one
    triple per girder (a tuple of triples)."""
    what = f"'pin', 'elastomeric', {SPRINGS_TEXT}, or one such triple per girder"
    if isinstance(spec, str):
        if spec not in BEARING_KINDS:
            raise ValueError(f"Bearings.{field} must be {what}; got {spec!r}")
        return spec
    if isinstance(spec, (tuple, list)) and spec and all(isinstance(s, (tuple, list)) for s in spec):
        return tuple(_springs(f"{field}[{g}]", s, what) for g, s in enumerate(spec))
    return _springs(field, spec, what)


@dataclass(frozen=True)
class Bearings:
    """The bearings under the girders' bottom flanges, one per girder on every support line
    (``"A1"``, ``"P1"``, ..., ``"A2"``).

    Parameters
    ----------
    kind : "pin", "elastomeric" or mapping
        For every line, or by line (every line named): ``"pin"`` (vertical and transverse fixed,
        longitudinal fixed on ``fixed_line`` only), ``"elastomeric"`` (the ``springs``),
        ``(kx, ky, kz)`` (each a stiffness [N/m], ``"fixed"`` or ``"free"``), or one such triple
        per girder.
    springs : (kx, ky, kz) or mapping by support line, optional
        [N/m] per bearing, for the elastomeric ones (and only when there are some).
    fixed_line : str, optional
        The line whose pins are fixed longitudinally (default P1, or A1 for one span).
    """

    kind: str | Mapping = "pin"
    springs: tuple | Mapping | None = None
    fixed_line: str | None = None

    def __post_init__(self) -> None:
        kind = self.kind
        if isinstance(kind, Mapping):
            kind = {
                validation.text("Bearings", "kind line", k): _line_bearing(f"kind[{k!r}]", v) for k, v in kind.items()
            }
            elastic = "elastomeric" in kind.values()
        elif isinstance(kind, str):
            elastic = validation.choice("Bearings", "kind", kind, BEARING_KINDS) == "elastomeric"
        else:
            raise TypeError(f"Bearings.kind must be 'pin', 'elastomeric' or a mapping by support line, got {kind!r}")
        object.__setattr__(self, "kind", kind)
        springs = self.springs
        if isinstance(springs, Mapping):
            springs = {k: _springs(f"springs[{k!r}]", v) for k, v in springs.items()}
        elif springs is not None:
            springs = _springs("springs", springs)
        object.__setattr__(self, "springs", springs)
        if springs is None and elastic:
            raise ValueError(
                f"Bearings.springs: elastomeric bearings need their springs {SPRINGS_TEXT}, for every line or by line"
            )
        if springs is not None and not elastic:
            raise ValueError(f"Bearings.springs = {self.springs!r} given, but no support line is 'elastomeric'")
        if self.fixed_line is not None:
            validation.text("Bearings", "fixed_line", self.fixed_line)


@dataclass(frozen=True)
class AddedMass:
    """Mass that the members do not carry: the pavement, and the rest (stiffeners, bracing,
    fittings) along the girder lines.

    Parameters
    ----------
    overlay : Overlay, optional
        Pavement over the deck, by tributary area.
    per_length : float
        [kg/m] along the girder lines, shared equally.
    target_weight_per_length : float, optional
        [N/m] the superstructure's weight as built (without ``SupportBlocks``): the mass the
        members and the overlay do not account for goes on the girder lines (the paper gives
        175 kN/m). Either this or ``per_length``, not both.
    """

    overlay: Overlay | None = None
    per_length: float = 0.0
    target_weight_per_length: float | None = None

    def __post_init__(self) -> None:
        if self.overlay is not None:
            _is("AddedMass", "overlay", self.overlay, Overlay, "an Overlay or None")
        validation.nonnegative("AddedMass", "per_length", self.per_length, "kg/m")
        if self.target_weight_per_length is not None:
            validation.positive("AddedMass", "target_weight_per_length", self.target_weight_per_length, "N/m")
            if self.per_length:
                raise ValueError(
                    "AddedMass: give per_length [kg/m] or target_weight_per_length [N/m], not both "
                    "(the target sets the mass along the girder lines)"
                )


@dataclass(frozen=True)
class Mesh:
    """The deck's grid of shells.

    Parameters
    ----------
    elements_per_span : int or sequence of int
        Along each span (the same for every span, or one per span), even: every midspan is a node.
    deck_lines : sequence of float, optional
        y [m] of the node lines across, from the right edge; they must hold both edges and every
        girder. By default the edges, the girders and lines between them.
    element_width : float
        [m] the widest element across when ``deck_lines`` is not given.
    """

    elements_per_span: int | tuple[int, ...] = 16
    deck_lines: tuple[float, ...] | None = None
    element_width: float = 1.5

    def __post_init__(self) -> None:
        one = isinstance(self.elements_per_span, numbers.Integral)
        per_span = (
            (self.elements_per_span,)
            if one
            else validation.sequence("Mesh", "elements_per_span", self.elements_per_span)
        )
        for s, ne in enumerate(per_span):
            field = "elements_per_span" + ("" if one else f"[{s}]")
            validation.integer("Mesh", field, ne, low=2, high=2000)
            if ne % 2:
                raise ValueError(f"Mesh.{field} must be even (a node at midspan), got {ne}")
        object.__setattr__(self, "elements_per_span", int(per_span[0]) if one else tuple(int(n) for n in per_span))

    def per_span(self, n_spans: int) -> tuple[int, ...]:
        """Elements along each of ``n_spans`` spans, or ``ValueError`` when one per span was given
        for another number of spans."""
        if isinstance(self.elements_per_span, int):
            return (self.elements_per_span,) * n_spans
        if len(self.elements_per_span) != n_spans:
            raise ValueError(f"Mesh.elements_per_span: {len(self.elements_per_span)} values for {n_spans} spans")
        return self.elements_per_span
        if self.deck_lines is not None:
            object.__setattr__(self, "deck_lines", validation.numbers_("Mesh", "deck_lines", self.deck_lines, unit="m"))
        validation.positive("Mesh", "element_width", self.element_width, "m")
