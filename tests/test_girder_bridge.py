"""``girder_bridge``: any multi-girder composite bridge, checked against mesh refinement, a hand
calculation of the composite section, statics, and the paper's bridge as one of its parameter sets."""

import csv
from pathlib import Path

import numpy as np
import pytest

from bridge_ffrf import beam_bridge, reduce_bridge
from bridge_ffrf.builders.girder import girder_bridge, structural_mass
from bridge_ffrf.builders.girder_arrangement import CONCRETE, STEEL, AddedMass, Bearings, Deck, Girders, Mesh
from bridge_ffrf.builders.girder_parts import PlateGirder, SupportBlocks
from bridge_ffrf.reduction.modes import label_modes, representative_modes
from scenarios.paper import paper_bridge

ROOT = Path(__file__).resolve().parents[1]
GIRDER = PlateGirder(web=(2.2, 0.014), top_flange=(0.45, 0.025), bottom_flange=(0.55, 0.035))
EXAMPLE = dict(spans=(40.0, 50.0, 40.0), deck=Deck(width=12.0, thickness=0.25), girders=Girders(4, GIRDER))


def first_bending_hz(modal) -> float:
    return float(modal.frequencies_hz[label_modes(modal).index("bending")])


@pytest.fixture(scope="module")
def three_span():
    model = girder_bridge(**EXAMPLE, bearings=Bearings("pin"))  # the README's bridge, at the default mesh
    return model, reduce_bridge(model, n_modes=30, cache=False)


def test_the_three_span_example_has_its_names(three_span):
    model, _ = three_span
    assert [s.name for s in model.supports][:5] == ["A1_G1", "A1_G2", "A1_G3", "A1_G4", "P1_G1"]
    assert len(model.supports) == 16  # 4 support lines x 4 girders
    for s in (1, 2, 3):
        for tag, frac in (("q1", 0.25), ("mid", 0.5), ("q3", 0.75)):
            x, y, _ = model.node_xyz[model.node_index(f"span{s}_{tag}")]
            start = (0.0, 40.0, 90.0)[s - 1]
            assert y == 0.0 and x == pytest.approx(start + frac * (40.0, 50.0, 40.0)[s - 1], abs=50 / 16 / 2)
    assert {f"girder_G{k}" for k in range(1, 5)} <= set(model.node_sets)
    # 12 m deck, 0.5 m barriers: an 11 m carriageway holds three 3.5 m lanes, centred
    assert model.lanes == {"lane1": (-3.5, 3.5), "lane2": (0.0, 3.5), "lane3": (3.5, 3.5)}
    assert three_span[1].lanes == model.lanes  # carried into the modal bridge (and its file)
    assert type(model).from_dict(model.to_dict()).lanes == model.lanes


def test_the_first_bending_mode_converges_with_the_mesh():
    f = [
        first_bending_hz(
            reduce_bridge(girder_bridge(**EXAMPLE, mesh=Mesh(elements_per_span=ne)), n_modes=6, cache=False)
        )
        for ne in (8, 16, 32)
    ]
    # measured: 2.5462, 2.5395, 2.5385 Hz; successive changes must shrink (at least halve: the
    # element's convergence is of order 2 or more), the finest within 0.1 % of the one before
    assert abs(f[2] - f[1]) < 0.5 * abs(f[1] - f[0])
    assert abs(f[2] - f[1]) / f[2] < 1e-3


def test_the_first_bending_mode_agrees_with_a_hand_calculation(three_span):
    """Composite section by transformed areas (n = Es / Ec; deck, four girders, two barriers),
    all of it effective, on a three-span continuous Euler-Bernoulli beam. The 10 % allows what
    the beam theory leaves out: shear lag in the deck, web shear, the deck's own plate action."""
    model, modal = three_span
    n = STEEL.E / CONCRETE.E
    girder = GIRDER.properties()
    width, t = 12.0, 0.25
    parts = [(width * t / n, 0.0, width * t**3 / 12 / n)]  # (steel-equivalent area, z, own I)
    parts += [(girder.area, -(t / 2 + 0.08 + girder.centroid_from_top), girder.Iy)] * 4
    parts += [(0.5 * 0.6 / n, t / 2 + 0.3, 0.5 * 0.6**3 / 12 / n)] * 2
    area = sum(a for a, _, _ in parts)
    zc = sum(a * z for a, z, _ in parts) / area
    EI = STEEL.E * sum(i + a * (z - zc) ** 2 for a, z, i in parts)
    mass = (
        structural_mass(
            model.node_xyz,
            model.shell_nodes,
            model.shell_section,
            model.shell_sections,
            model.beam_nodes,
            model.beam_section,
            model.beam_offsets,
            model.beam_sections,
            model.materials,
        )
        / 130.0
    )  # every member, cross beams included, smeared over the length [kg/m]
    hand = reduce_bridge(beam_bridge(EXAMPLE["spans"], EI, mass, 40), n_modes=3, cache=False).frequencies_hz[0]
    fe = first_bending_hz(modal)
    assert fe == pytest.approx(hand, rel=0.10)  # measured: FE 2.540 Hz, hand 2.647 Hz (-4.1 %)


def test_the_paper_truck_crosses_it(three_span):
    from scenarios import Road, Scenario, VehiclePass, run
    from vehicles import paper_truck

    model, modal = three_span
    sc = Scenario(
        bridge=modal,
        road=Road.paper(seed=1, bumps=False),
        passes=[VehiclePass(paper_truck(), speed=100 / 3.6, lateral_position=model.lanes["lane1"][0], name="truck")],
        step_size=2e-3,
        observe=["span2_mid"],
    )
    r = run(sc)
    static = sum(r.metadata["static_wheel_loads"].values())
    total = sum(r[c] for c in r.channels if c.endswith(".load"))
    # the wheel loads oscillate about the truck's weight: their mean over the run within 1 %
    assert total.mean() == pytest.approx(static, rel=0.01)
    assert np.isfinite(r["span2_mid.acceleration"]).all() and np.abs(r["span2_mid.displacement"]).max() > 1e-4


def test_paper_bridge_is_a_parameter_set_with_the_same_frequencies():
    """paper_bridge now calls girder_bridge; its frequencies equal those in docs/modes/
    frequencies.csv (written by the standalone builder before, at 6 decimals)."""
    with open(ROOT / "docs" / "modes" / "frequencies.csv") as fh:
        rows = [r for r in csv.DictReader(fh) if r["variant"] in ("PIN-WR", "ELASTO-WO")]
    for variant, (bearings, section) in (("PIN-WR", ("pin", "WR")), ("ELASTO-WO", ("elastomeric", "WO"))):
        expected = np.array([float(r["frequency_hz"]) for r in rows if r["variant"] == variant][:40])
        f = reduce_bridge(paper_bridge(bearings, section), n_modes=40, cache=False).frequencies_hz
        np.testing.assert_allclose(f, expected, rtol=0, atol=5e-7)  # the csv's rounding


def test_the_drilling_penalty_barely_touches_the_first_torsional_mode():
    """The deck's drilling penalty (ShellSection.drilling_factor, a fraction of G t) adds
    stiffness only: the first torsional mode rises with it, and the default 1e-3 stays within
    0.15 % of the penalty-free limit (1e-5: measured 2.5676 Hz against 2.5702 Hz)."""
    import dataclasses

    model = paper_bridge("pin", "WO")

    def torsion_hz(factor: float) -> float:
        sections = {k: dataclasses.replace(v, drilling_factor=factor) for k, v in model.shell_sections.items()}
        modal = reduce_bridge(dataclasses.replace(model, shell_sections=sections), n_modes=8, cache=False)
        return float(modal.frequencies_hz[label_modes(modal).index("torsion")])

    f = [torsion_hz(c) for c in (1e-5, 1e-3, 1e-2)]
    assert f[0] < f[1] < f[2]
    assert f[1] / f[0] - 1 < 1.5e-3
    assert f[2] / f[0] - 1 > 5e-3  # a large penalty would stiffen it: the choice matters, and is documented


def test_bearings_by_line_and_per_girder():
    model = girder_bridge(
        **EXAMPLE,
        bearings=Bearings(
            {"A1": "elastomeric", "P1": "pin", "P2": "pin", "A2": [("free", "fixed", "fixed")] * 3 + [(1e8,) * 3]},
            springs=(1e6, 2e6, 3e9),
            fixed_line="P2",
        ),
        support_blocks=SupportBlocks(lines=("A1",)),
    )
    s = {b.name: b for b in model.supports}
    assert (s["A1_G2"].x, s["A1_G2"].z) == (1e6, 3e9)
    assert s["P1_G1"].x == "free" and s["P2_G1"].x == "fixed"
    assert s["A2_G1"].x == "free" and s["A2_G4"].z == 1e8
    assert {n.split("_")[1] for n in model.beam_names if n.startswith("block")} == {"A1"}


def build(**change):
    return girder_bridge(**{**EXAMPLE, **change})


LINES = ("A1", "P1", "P2", "A2")


@pytest.mark.parametrize(
    "make, error, match",
    [
        (lambda: Girders(1, GIRDER), ValueError, r"Girders\.count.*>= 2"),
        (lambda: Girders(4, "I"), TypeError, r"Girders\.section must be a PlateGirder"),
        (lambda: Girders(4, GIRDER, over_piers=GIRDER), ValueError, r"over_piers.*Girders\.pier_zone_length > 0"),
        (
            lambda: build(girders=Girders(4, GIRDER, spacing=4.5)),
            ValueError,
            r"Girders\.spacing: 4 girders at 4\.5 m span 13\.5 m, not inside the 12\.0 m deck",
        ),
        (lambda: Deck(12.0, 0.25, end_thickness=0.3), ValueError, r"Deck\.end_thickness = 0\.3 m needs .*end_length"),
        (
            lambda: build(bearings=Bearings(dict.fromkeys(("A1", "P1", "P3", "A2"), "pin"))),
            ValueError,
            r"'P3' does not",
        ),
        (lambda: Bearings("elastomeric"), ValueError, r"Bearings\.springs: elastomeric bearings need their springs"),
        (lambda: Bearings("pin", springs=(1e6,) * 3), ValueError, r"Bearings\.springs .* no support line is 'elast"),
        (
            lambda: build(bearings=Bearings("elastomeric", springs={"A1": (1e6,) * 3})),
            ValueError,
            r"Bearings\.springs: elastomeric bearings on line 'P1' need",
        ),
        (
            lambda: build(bearings=Bearings({"A1": "pin"})),
            ValueError,
            r"Bearings\.kind: no bearing given for support line\(s\) \['P1', 'P2', 'A2'\]",
        ),
        (lambda: Bearings(dict.fromkeys(LINES, (1.0, 2.0))), ValueError, r"Bearings\.kind\['A1'\] must be"),
        (
            lambda: build(bearings=Bearings({**dict.fromkeys(LINES, "pin"), "A2": [(1e8,) * 3] * 3})),
            ValueError,
            r"Bearings\.kind\['A2'\] has 3 triples \(kx, ky, kz\) for 4 girders",
        ),
        (lambda: build(bearings=Bearings(fixed_line="P7")), ValueError, r"Bearings\.fixed_line must be one of"),
        (lambda: Mesh(elements_per_span=7), ValueError, r"Mesh\.elements_per_span must be even"),
        (lambda: build(mesh=Mesh(elements_per_span=(8, 8))), ValueError, r"Mesh\.elements_per_span: 2 values for 3"),
        (lambda: build(mesh=Mesh(deck_lines=(-6.0, 0.0, 6.0))), ValueError, r"Mesh\.deck_lines must include every"),
        (lambda: build(spans=()), ValueError, r"at least one span"),
        (lambda: build(girders=GIRDER), TypeError, r"girder_bridge\.girders must be a Girders"),
        (
            lambda: build(added_mass=AddedMass(target_weight_per_length=10e3)),
            ValueError,
            r"weigh .* more than AddedMass\.target_weight_per_length = 10\.0",
        ),
        (lambda: AddedMass(per_length=100.0, target_weight_per_length=150e3), ValueError, r"not both"),
        (lambda: build(support_blocks=SupportBlocks(lines=("P9",))), ValueError, r"support_blocks\.lines.*'P9'"),
    ],
)
def test_bad_input_names_the_field(make, error, match):
    with pytest.raises(error, match=match):
        make()


def test_plate_girder_checks_its_plates():
    with pytest.raises(TypeError, match=r"PlateGirder\.web must be a \(size, thickness\) pair"):
        PlateGirder(web=2.2, top_flange=(0.45, 0.025), bottom_flange=(0.55, 0.035))
    with pytest.raises(ValueError, match=r"top_flange: thickness 0\.22 m must be less"):
        PlateGirder(web=(2.2, 0.014), top_flange=(0.2, 0.22), bottom_flange=(0.55, 0.035))
    assert GIRDER.depth == pytest.approx(2.26)


def test_observed_order_and_richardson_recover_a_known_convergence():
    from bridge_ffrf.reduction.refinement import observed_order

    f = [2.0 + 0.3 * h**2 for h in (1.0, 0.5, 0.25)]  # order 2 towards 2.0
    p, limit = observed_order(f)
    assert p == pytest.approx(2.0, rel=1e-12) and limit == pytest.approx(2.0, rel=1e-12)
    assert np.isnan(observed_order([1.0, 1.1, 1.3])[0])  # changes that grow: no order


def test_the_paper_mesh_refines_in_place():
    coarse, fine = paper_bridge("pin", "WO"), paper_bridge("pin", "WO", refine=2)
    assert fine.n_nodes == 65 * 13 and fine.name == "paper_pin_WO_refine2"
    for point in ("V1", "V2"):  # the measured points stay where they are
        np.testing.assert_array_equal(coarse.node_xyz[coarse.node_index(point)], fine.node_xyz[fine.node_index(point)])
    assert len(fine.supports) == len(coarse.supports)
    cross = sorted(n for n in coarse.beam_names if n.startswith("CB_") and n[3].isdigit())
    x = {n: coarse.node_xyz[coarse.beam_nodes[coarse.beam_names.index(n), 0], 0] for n in cross}
    x_fine = sorted(
        fine.node_xyz[fine.beam_nodes[i, 0], 0]
        for i, n in enumerate(fine.beam_names)
        if n.startswith("CB_") and n[3].isdigit()
    )
    assert sorted(x.values()) == x_fine  # the cross beams too


def test_the_modes_shown_for_a_bridge_are_its_own_first_of_each_kind(three_span):
    """``vbi bridge`` shows a bridge's first two bending modes, first torsion and first deck
    bending mode (the paper's Fig. 5 selection, with its mode 19, is the paper's alone)."""
    _, modal = three_span
    labels = label_modes(modal)
    shown = representative_modes(modal)
    assert [labels[k - 1] for k in shown] == ["bending", "torsion", "bending", "deck bending"]
    assert labels.index("deck bending") == shown[-1] - 1 and labels.index("torsion") == shown[1] - 1  # the first
