"""``paper_bridge``: the two-span 53 m + 53 m two-girder steel bridge of the paper.

Mesh (Fig. 4): 33 x 7 deck nodes (231) and 32 x 6 shell elements (192) on the deck
mid-surface; girders, cross beams and curbs/guard rails are eccentric beam elements on
the deck nodes; bearings act under the girders' bottom flanges. What the paper does
not say is taken from ``bridge_ffrf.assumptions``.
"""

from __future__ import annotations

import numpy as np

from . import validation
from .assumptions import GRAVITY, NAMED_POINTS, PAPER_ASSUMPTIONS, PaperBridgeAssumptions
from .model import BridgeModel
from .parts import FIXED, FREE, BeamSection, Material, ShellSection, Support
from .sections import SectionProperties, i_section, rectangle

# Table 1 of the paper
SPAN = 53.0  # [m], two spans
WIDTH = 11.4  # [m]
DECK_THICKNESS = 0.31  # [m]
DECK_THICKNESS_END = 0.45  # [m]
WEIGHT_PER_LENGTH = 175e3  # [N/m], superstructure (WO)
GIRDER = dict(web_h=3.0, web_t=0.023, top_w=0.96, top_t=0.044, bot_w=0.97, bot_t=0.040)
N_ALONG = 33  # deck node stations (32 elements)
# Table 2, per bearing [kN/m] -> [N/m]: (longitudinal, transverse, vertical)
ELASTOMERIC = {
    "A1": (4.4718e2 * 1e3, 6.4332e2 * 1e3, 1.4834e6 * 1e3),
    "P1": (9.8067e2 * 1e3, 7.3746e2 * 1e3, 1.0564e7 * 1e3),
    "A2": (4.4718e2 * 1e3, 6.0409e2 * 1e3, 5.5547e6 * 1e3),
}
BEARINGS = ("elastomeric", "pin")
SECTIONS = ("WO", "WR")


def _beam_section(material: str, props: SectionProperties, extra_mass: float = 0.0) -> BeamSection:
    return BeamSection(
        material=material,
        area=props.area,
        Iy=props.Iy,
        Iz=props.Iz,
        J=props.J,
        shear_area_z=props.shear_area,
        extra_mass_per_length=extra_mass,
    )


def paper_bridge(
    bearings: str = "elastomeric",
    section: str = "WO",
    assumptions: PaperBridgeAssumptions = PAPER_ASSUMPTIONS,
) -> BridgeModel:
    """The paper's bridge as a ``BridgeModel``.

    Parameters
    ----------
    bearings : "elastomeric" or "pin"
        Elastomeric: Table 2 springs in all three directions at every bearing. Pin:
        fixed vertically and transversely everywhere, longitudinally only at
        ``assumptions.bearing_x_fixed`` (P1); rotations free.
    section : "WO" or "WR"
        End cross beams as built (WO) or reinforced with 50 cm concrete blocks at A1, A2
        and on P1 (WR), which adds their stiffness and mass.
    assumptions : PaperBridgeAssumptions
        What the paper leaves open.

    Returns
    -------
    BridgeModel
        Deck nodes ``"Node1"`` ... ``"Node231"`` (1-based, 7 per station from A1);
        one-node sets ``"V1"``, ``"V2"``; bearings ``"A1_G1"``, ``"A1_G2"``, ``"P1_G1"``,
        ... ; node sets ``"deck"``, ``"girder_G1"``, ``"girder_G2"``, ``"centreline"``.
    """
    validation.choice("paper_bridge", "bearings", bearings, BEARINGS)
    validation.choice("paper_bridge", "section", section, SECTIONS)
    if not isinstance(assumptions, PaperBridgeAssumptions):
        raise TypeError(f"paper_bridge.assumptions must be a PaperBridgeAssumptions, got {type(assumptions).__name__}")
    a = assumptions
    ys = np.asarray(a.deck_y, float)
    if len(ys) != 7 or not np.all(np.diff(ys) > 0) or not np.isclose(ys[-1] - ys[0], WIDTH):
        raise ValueError(f"assumptions.deck_y must be 7 increasing positions spanning {WIDTH} m, got {a.deck_y}")
    nj = len(ys)
    xs = np.linspace(0.0, 2 * SPAN, N_ALONG)

    def node(i: int, j: int) -> int:
        return i * nj + j

    xyz = np.array([[x, y, 0.0] for x in xs for y in ys])
    names = tuple(f"Node{k + 1}" for k in range(len(xyz)))

    materials = {
        "steel": Material(a.steel_E, a.steel_nu, a.steel_density),
        "concrete": Material(a.concrete_E, a.concrete_nu, a.concrete_density),
    }
    shell_sections = {
        "deck": ShellSection("concrete", DECK_THICKNESS),
        "deck_end": ShellSection("concrete", DECK_THICKNESS_END),
    }
    shells, shell_sec, shell_names = [], [], []
    for i in range(N_ALONG - 1):
        end_zone = xs[i] < a.end_thick_length - 1e-9 or xs[i + 1] > 2 * SPAN - a.end_thick_length + 1e-9
        for j in range(nj - 1):
            shells.append([node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)])
            shell_sec.append("deck_end" if end_zone else "deck")
            shell_names.append(f"P{len(shells)}")

    top = DECK_THICKNESS / 2 + a.haunch  # deck mid-surface to top of steel [m]
    girder = i_section(**GIRDER)
    k = a.pier_flange_factor
    if not k > 0:
        raise ValueError(f"assumptions.pier_flange_factor must be positive, got {k!r}")
    girder_pier = i_section(
        GIRDER["web_h"],
        GIRDER["web_t"],
        GIRDER["top_w"],
        GIRDER["top_t"] * k,
        GIRDER["bot_w"],
        GIRDER["bot_t"] * k,
    )
    inter = i_section(
        a.intermediate_cross_beam[0],
        a.intermediate_cross_beam[1],
        a.intermediate_cross_beam[2],
        a.intermediate_cross_beam[3],
        a.intermediate_cross_beam[2],
        a.intermediate_cross_beam[3],
    )
    endcb = i_section(
        a.end_cross_beam[0],
        a.end_cross_beam[1],
        a.end_cross_beam[2],
        a.end_cross_beam[3],
        a.end_cross_beam[2],
        a.end_cross_beam[3],
    )
    curb = rectangle(a.curb_width, a.curb_height)
    block = rectangle(a.block_thickness, a.block_height)
    beam_sections = {
        "girder": _beam_section("steel", girder),
        "girder_pier": _beam_section("steel", girder_pier),
        "cross_beam": _beam_section("steel", inter),
        "end_cross_beam": _beam_section("steel", endcb),
        "curb": _beam_section("concrete", curb),
        "block": _beam_section("concrete", block),
    }
    girder_off = (0.0, 0.0, -(top + girder.centroid_from_top))
    girder_pier_off = (0.0, 0.0, -(top + girder_pier.centroid_from_top))
    inter_off = (0.0, 0.0, -(top + girder.depth / 2))
    end_off = (0.0, 0.0, -(top + endcb.centroid_from_top))
    block_off = (0.0, 0.0, -(DECK_THICKNESS / 2 + a.block_height / 2))
    curb_off = (0.0, 0.0, DECK_THICKNESS / 2 + a.curb_height / 2)

    beams: list[tuple[int, int, str, tuple, str]] = []
    g1, g2 = a.girder_lines
    for label, j in (("G1", g1), ("G2", g2)):
        for i in range(N_ALONG - 1):
            mid = 0.5 * (xs[i] + xs[i + 1])
            sec = "girder_pier" if abs(mid - SPAN) < a.pier_zone_length and k != 1.0 else "girder"
            off = girder_off if sec == "girder" else girder_pier_off
            beams.append((node(i, j), node(i + 1, j), sec, off, f"{label}_{i + 1}"))
    for label, j in (("rail_right", 0), ("rail_left", nj - 1)):
        for i in range(N_ALONG - 1):
            beams.append((node(i, j), node(i + 1, j), "curb", curb_off, f"{label}_{i + 1}"))
    support_stations = {"A1": 0, "P1": (N_ALONG - 1) // 2, "A2": N_ALONG - 1}
    for label, i in support_stations.items():
        for j in range(g1, g2):
            beams.append((node(i, j), node(i, j + 1), "end_cross_beam", end_off, f"CB_{label}_{j - g1 + 1}"))
        if section == "WR":
            for j in range(g1, g2):
                beams.append((node(i, j), node(i, j + 1), "block", block_off, f"block_{label}_{j - g1 + 1}"))
    for i in range(a.cross_beam_every, N_ALONG - 1, a.cross_beam_every):
        if i not in support_stations.values():
            beams.append((node(i, g1), node(i, g2), "cross_beam", inter_off, f"CB_{i}"))

    orientation = np.tile([0.0, 0.0, 1.0], (len(beams), 1))
    beam_nodes = np.array([[b[0], b[1]] for b in beams])
    offsets = np.array([[b[3], b[3]] for b in beams], float)

    # non-structural mass (pavement, rails, fittings) closes the WO weight of 175 kN/m
    structural = _structural_mass(
        xyz,
        shells,
        shell_sec,
        shell_sections,
        beam_nodes,
        [b[2] for b in beams],
        offsets,
        beam_sections,
        materials,
    )
    if section == "WR":
        block_mass = sum(
            materials["concrete"].density * block.area * np.linalg.norm(xyz[b[1]] - xyz[b[0]])
            for b in beams
            if b[2] == "block"
        )
        structural_wo = structural - block_mass
    else:
        structural_wo = structural
    total_wo = WEIGHT_PER_LENGTH * 2 * SPAN / GRAVITY
    extra = total_wo - structural_wo
    if extra < 0:
        raise ValueError(
            f"assumed members weigh {structural_wo * GRAVITY / 2 / SPAN / 1e3:.1f} kN/m, more than the "
            f"paper's {WEIGHT_PER_LENGTH / 1e3:.0f} kN/m"
        )
    tributary = np.zeros(len(xyz))
    for quad in shells:
        p = xyz[quad]
        area = 0.5 * np.linalg.norm(np.cross(p[2] - p[0], p[3] - p[1]))
        tributary[quad] += area / 4
    pavement = a.pavement_thickness * a.pavement_density * tributary
    rest = extra - pavement.sum()
    if rest < 0:
        raise ValueError("assumed pavement makes the bridge heavier than the paper's 175 kN/m")
    girder_nodes = [node(i, j) for j in (g1, g2) for i in range(N_ALONG)]
    girder_share = np.zeros(len(xyz))
    girder_share[girder_nodes] = np.tile(np.r_[0.5, np.ones(N_ALONG - 2), 0.5], 2)
    lumped = pavement + rest * girder_share / girder_share.sum()

    bearing_drop = top + girder.depth  # deck mid-surface to the underside of the girder
    supports = []
    for label, i in support_stations.items():
        for glabel, j in (("G1", g1), ("G2", g2)):
            if bearings == "elastomeric":
                kx, ky, kz = ELASTOMERIC[label]
            else:
                kx = FIXED if label == a.bearing_x_fixed else FREE
                ky, kz = FIXED, FIXED
            supports.append(Support(f"{label}_{glabel}", node(i, j), (0.0, 0.0, -bearing_drop), kx, ky, kz))

    node_sets = {
        "deck": tuple(range(len(xyz))),
        "girder_G1": tuple(node(i, g1) for i in range(N_ALONG)),
        "girder_G2": tuple(node(i, g2) for i in range(N_ALONG)),
        "centreline": tuple(node(i, nj // 2) for i in range(N_ALONG)),
    }
    for label, (i, j) in NAMED_POINTS.items():
        node_sets[label] = (node(i, j),)

    return BridgeModel(
        name=f"paper_{bearings}_{section}",
        node_names=names,
        node_xyz=xyz,
        materials=materials,
        beam_sections=beam_sections,
        shell_sections=shell_sections,
        beam_nodes=beam_nodes,
        beam_section=tuple(b[2] for b in beams),
        beam_offsets=offsets,
        beam_orientation=orientation,
        beam_names=tuple(b[4] for b in beams),
        shell_nodes=np.array(shells),
        shell_section=tuple(shell_sec),
        shell_names=tuple(shell_names),
        lumped_mass_nodes=np.arange(len(xyz)),
        lumped_mass_values=lumped,
        supports=tuple(supports),
        node_sets=node_sets,
        gravity=GRAVITY,
    )


def _structural_mass(
    xyz, shells, shell_sec, shell_sections, beam_nodes, beam_sec, offsets, beam_sections, materials
) -> float:
    total = 0.0
    for quad, sec in zip(shells, shell_sec, strict=False):
        p = xyz[quad]
        area = 0.5 * np.linalg.norm(np.cross(p[2] - p[0], p[3] - p[1]))
        s = shell_sections[sec]
        total += materials[s.material].density * s.thickness * area
    for (i, j), sec, off in zip(beam_nodes, beam_sec, offsets, strict=False):
        s = beam_sections[sec]
        length = np.linalg.norm(xyz[j] + off[1] - xyz[i] - off[0])
        total += (materials[s.material].density * s.area + s.extra_mass_per_length) * length
    return total
