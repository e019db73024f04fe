"""``girder_bridge``: multi-girder composite bridges with any number of spans.

A concrete deck of 4-node shells on its mid-surface; steel plate girders, cross beams and
barriers as eccentric beams on the deck nodes (rigid offsets to their centroids); bearings
under the girders' bottom flanges.

It is described by parts: the ``Deck``, the ``Girders``, their ``Bearings``, the ``AddedMass``
and the ``Mesh`` (``girder_arrangement``), and the members they carry (``girder_parts``). Mesh
(``girder_mesh``): ``Mesh.elements_per_span`` shell elements along each span; deck node lines
across at the deck edges, at every girder, and between them so that no element is wider than
``Mesh.element_width`` (or at ``Mesh.deck_lines``). The builder checks what depends on the
whole bridge, lays the grid, puts the members on it, and lumps the masses (``girder_mass``).

Names: deck nodes ``"Node1"`` ... (1-based, station by station from the first abutment, line
by line from the right edge, y most negative); support lines ``"A1"``, ``"P1"`` ... ``"A2"``
(abutments and piers); bearings ``"<line>_G<k>"``; girders ``G1`` (right) ... ``G<n>``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from .. import validation
from ..constants import GRAVITY
from ..fe.model import BridgeModel
from ..fe.parts import BeamSection, ShellSection, Support
from ..fe.sections import SectionProperties, rectangle
from . import girder_layout as layout
from .girder_arrangement import CONCRETE, STEEL, AddedMass, Bearings, Deck, Girders, Mesh  # noqa: F401
from .girder_mass import lumped_mass, structural_mass  # noqa: F401  (structural_mass: re-exported)
from .girder_mesh import (
    GirderMesh,
    barrier_members,
    cross_beam_members,
    deck_shells,
    girder_members,
    girder_mesh,
    support_line_members,
)
from .girder_parts import Barrier, CrossBeams, PlateGirder, SupportBlocks

#: Intermediate and support cross beams of ``girder_bridge`` by default [m].
END_CROSS_BEAM = PlateGirder(web=(2.0, 0.012), top_flange=(0.40, 0.022), bottom_flange=(0.40, 0.022))
DEFAULT_CROSS_BEAMS = CrossBeams()
DEFAULT_BARRIER = Barrier()
PIN_BEARINGS = Bearings()
NO_ADDED_MASS = AddedMass()
DEFAULT_MESH = Mesh()
OWNER = "girder_bridge"
#: [m] the longest span taken: spans in millimetres are refused where they are given.
MAX_SPAN = 1000.0


def _section(material: str, props: SectionProperties) -> BeamSection:
    """The beam section of a shape, with its top and bottom fibres (z up from the centroid)."""
    return BeamSection(
        material=material,
        area=props.area,
        Iy=props.Iy,
        Iz=props.Iz,
        J=props.J,
        shear_area_z=props.shear_area,
        fibres={"top": (0.0, props.centroid_from_top), "bottom": (0.0, props.centroid_from_top - props.depth)},
    )


def girder_bridge(
    spans: Sequence[float],
    deck: Deck,
    girders: Girders,
    *,
    cross_beams: CrossBeams | None = DEFAULT_CROSS_BEAMS,
    support_cross_beam: PlateGirder = END_CROSS_BEAM,
    barriers: Barrier | None = DEFAULT_BARRIER,
    bearings: Bearings = PIN_BEARINGS,
    added_mass: AddedMass = NO_ADDED_MASS,
    support_blocks: SupportBlocks | None = None,
    mesh: Mesh = DEFAULT_MESH,
    gravity: float = GRAVITY,
    name: str | None = None,
) -> BridgeModel:
    """A multi-girder composite bridge as a ``BridgeModel``.

    Parameters
    ----------
    spans : sequence of float
        Span lengths [m]; support lines A1, P1, ..., A2 at their ends.
    deck : Deck
        The slab: width, thickness (thicker ends), haunch, concrete, lane width.
    girders : Girders
        The main girders: how many, their section (another over the piers), spacing, steel.
    cross_beams : CrossBeams or None
        Intermediate cross beams (at girder mid-depth).
    support_cross_beam : PlateGirder
        Cross beams on every support line, directly under the deck and tied to every deck
        node between the outer girders.
    barriers : Barrier or None
        On both deck edges.
    bearings : Bearings
        By support line (default pins, fixed longitudinally on P1, or A1 for one span).
    added_mass : AddedMass
        The overlay and the non-structural mass on the girder lines (default none).
    support_blocks : SupportBlocks or None
        Concrete blocks on the support lines (a retrofit).
    mesh : Mesh
        The deck's elements along each span and its node lines across.
    gravity : float
        [m/s^2].
    name : str, optional

    Returns
    -------
    BridgeModel
        Node sets ``"deck"``, ``"girder_G<k>"``, ``"centreline"`` (the deck line nearest
        y = 0), ``"span<s>_q1"``, ``"span<s>_mid"``, ``"span<s>_q3"`` (on the centreline at
        the station nearest each quarter point); lanes ``"lane1"`` (rightmost) ...
    """
    spans = validation.numbers_(OWNER, "spans", spans, low=0.0, low_open=True, unit="m")
    if not spans:
        raise ValueError(f"{OWNER}.spans must name at least one span")
    for k, span in enumerate(spans):  # a span in millimetres is refused here, not by the eigensolver
        validation.metres(OWNER, f"spans[{k}]", span, most=MAX_SPAN, reason="girder bridges span some 300 m at most")
    _check_parts(deck, girders, cross_beams, support_cross_beam, barriers, bearings, added_mass, support_blocks, mesh)
    spacing = _girder_spacing(deck.width, girders)
    per_span = mesh.per_span(len(spans))
    lines = layout.support_line_names(len(spans))
    table = layout.bearing_table(bearings, lines, girders.count)
    _check_block_lines(support_blocks, lines)

    girders_y = [(g - (girders.count - 1) / 2) * spacing for g in range(girders.count)]
    grid = girder_mesh(spans, per_span, deck.width, girders_y, mesh.deck_lines, mesh.element_width)
    shells, shell_sec = deck_shells(grid, deck.end_length)
    top = deck.thickness / 2 + deck.haunch  # deck mid-surface to top of steel [m]
    beam_sections, props = _beam_sections(girders, cross_beams, support_cross_beam, barriers, support_blocks)
    pier = props["girder_pier"] if girders.over_piers is not None else None
    members = [
        *girder_members(grid, top, props["girder"], pier, girders.pier_zone_length),
        *barrier_members(grid, barriers, deck.thickness),
        *support_line_members(
            grid, lines, top + props["end_cross_beam"].centroid_from_top, support_blocks, deck.thickness
        ),
        *cross_beam_members(grid, cross_beams, top + props["girder"].depth / 2),
    ]
    xyz = grid.xyz
    model = BridgeModel(
        name=name or f"girder_{len(spans)}span_{girders.count}girders",
        node_names=tuple(f"Node{k + 1}" for k in range(len(xyz))),
        node_xyz=xyz,
        materials={"steel": girders.steel, "concrete": deck.concrete},
        beam_sections=beam_sections,
        shell_sections={
            "deck": ShellSection("concrete", deck.thickness),
            "deck_end": ShellSection("concrete", deck.thickness_at_ends),
        },
        beam_nodes=np.array([[b.first, b.second] for b in members]),
        beam_section=tuple(b.section for b in members),
        beam_offsets=np.array([[b.offset, b.offset] for b in members], float),
        beam_orientation=np.tile([0.0, 0.0, 1.0], (len(members), 1)),
        beam_names=tuple(b.name for b in members),
        shell_nodes=np.array(shells),
        shell_section=tuple(shell_sec),
        shell_names=tuple(f"P{k + 1}" for k in range(len(shells))),
        lumped_mass_nodes=np.arange(len(xyz)),
        lumped_mass_values=np.zeros(len(xyz)),
        supports=_supports(grid, lines, table, top, girders),
        node_sets=_node_sets(grid),
        lanes=layout.lanes(deck.width, barriers, deck.lane_width),
        carriageway=layout.carriageway(deck.width, barriers),
        gravity=gravity,
    )
    lumped = lumped_mass(model, grid, added_mass)
    return dataclasses.replace(model, lumped_mass_values=lumped)


#: The part arguments of ``girder_bridge`` in order, with the type each must have.
PART_TYPES = (
    ("deck", Deck),
    ("girders", Girders),
    ("cross_beams", (CrossBeams, type(None))),
    ("support_cross_beam", PlateGirder),
    ("barriers", (Barrier, type(None))),
    ("bearings", Bearings),
    ("added_mass", AddedMass),
    ("support_blocks", (SupportBlocks, type(None))),
    ("mesh", Mesh),
)


def _check_parts(*parts) -> None:
    for (field, kind), value in zip(PART_TYPES, parts, strict=True):
        if not isinstance(value, kind):
            raise TypeError(f"{OWNER}.{field} must be a {getattr(kind, '__name__', kind)}, got {value!r}")


def _girder_spacing(width: float, girders: Girders) -> float:
    """[m] the given spacing, checked to fit the deck, or ``width / count``."""
    n = girders.count
    spacing = width / n if girders.spacing is None else girders.spacing
    if spacing * (n - 1) >= width:
        raise ValueError(
            f"Girders.spacing: {n} girders at {spacing} m span {spacing * (n - 1)} m, not inside the {width} m deck"
        )
    return spacing


def _check_block_lines(support_blocks: SupportBlocks | None, lines: Sequence[str]) -> None:
    if support_blocks is not None and support_blocks.lines is not None:
        bad = [k for k in support_blocks.lines if k not in lines]
        if bad:
            raise ValueError(f"{OWNER}.support_blocks.lines: support line {bad[0]!r} does not exist ({list(lines)})")


def _beam_sections(girders: Girders, cross_beams, support_cross_beam, barriers, support_blocks):
    """The beam sections by name and the section properties of the steel members."""
    props = {
        "girder": girders.section.properties(),
        "girder_pier": (girders.over_piers or girders.section).properties(),
        "end_cross_beam": support_cross_beam.properties(),
    }
    if cross_beams is not None:
        props["cross_beam"] = cross_beams.section.properties()
    sections = {name: _section("steel", p) for name, p in props.items()}
    if barriers is not None:
        sections["curb"] = _section("concrete", rectangle(barriers.width, barriers.height))
    if support_blocks is not None:
        sections["block"] = _section("concrete", rectangle(support_blocks.thickness, support_blocks.height))
    return sections, props


def _supports(mesh: GirderMesh, lines, table, top: float, girders: Girders) -> tuple[Support, ...]:
    """A bearing under every girder on every support line (``"<line>_G<k>"``), at the girder's
    bottom flange (over a pier, the pier section's)."""
    out = []
    for label, i in zip(lines, mesh.support_stations, strict=True):
        for g, j in enumerate(mesh.girder_lines):
            kx, ky, kz = table[label][g]
            over_pier = label.startswith("P") and girders.over_piers is not None
            drop = top + (girders.over_piers if over_pier else girders.section).depth
            out.append(Support(f"{label}_G{g + 1}", mesh.node(i, j), (0.0, 0.0, -drop), kx, ky, kz))
    return tuple(out)


def _node_sets(mesh: GirderMesh) -> dict[str, tuple[int, ...]]:
    """``"deck"``, ``"girder_G<k>"``, ``"centreline"`` and each span's ``q1``/``mid``/``q3``."""
    node, centre, n_along = mesh.node, mesh.centre_line, mesh.n_along
    sets = {"deck": tuple(range(n_along * mesh.nj))}
    sets.update(
        {f"girder_G{g + 1}": tuple(node(i, j) for i in range(n_along)) for g, j in enumerate(mesh.girder_lines)}
    )
    sets["centreline"] = tuple(node(i, centre) for i in range(n_along))
    for s, span in enumerate(mesh.spans):
        for tag, frac in (("q1", 0.25), ("mid", 0.5), ("q3", 0.75)):
            station = int(np.argmin(np.abs(mesh.xs - mesh.support_x[s] - frac * span)))
            sets[f"span{s + 1}_{tag}"] = (node(station, centre),)
    return sets
