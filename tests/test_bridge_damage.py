"""A damaged FE bridge (bridge_ffrf.fe.damage.weakened) and the deck's static flexibility at
arbitrary points (scenarios.driveby.damage_zones.deck_flexibility): against virtual work on a beam, against
first-order eigenvalue perturbation and against the modal model's static flexibility on the
paper bridge's plate deck."""

from __future__ import annotations

import numpy as np
import pytest

from bridge_ffrf import beam_bridge, reduce_bridge
from bridge_ffrf.deck import DeckInterpolator
from bridge_ffrf.fe.assembly import assemble
from bridge_ffrf.fe.damage import SUFFIX, weakened
from bridge_ffrf.fe.elements import beam_matrices
from scenarios.driveby.bridges import BEAM
from scenarios.driveby.damage_zones import closed_form_flexibility_change, deck_flexibility
from scenarios.paper.bridge import paper_bridge

L, EI = BEAM["span"], BEAM["EI"]
ZONE = (13.25, 26.5)  # [m] a quarter to a half of the paper bridge's first 53 m span


def _beam():
    return beam_bridge([L], EI, BEAM["mass_per_length"], 40, width=BEAM["width"])


def test_weakened_beam_flexibility_matches_virtual_work():
    # the beam is statically determinate: the change of its flexibility is virtual work with the
    # sound moments, loss / (1 - loss) / EI times the integral of m m over the zone (its elements
    # are Euler-Bernoulli: scaling E scales EI, the other stiffnesses do not bend it); the points
    # are the nodes, where the cubic elements are exact; 1e-4: the closed form's trapezoid rule
    model = _beam()
    x = np.linspace(0.0, L, 41)
    f0 = deck_flexibility(model, x, 0.0)
    assert np.diag(f0)[1:-1] == pytest.approx(x[1:-1] ** 2 * (L - x[1:-1]) ** 2 / (3 * EI * L), rel=1e-9)
    for loss, zone in ((0.2, (6.25, 12.5)), (0.5, (15.0, 20.0))):
        df = deck_flexibility(weakened(model, loss, zone, ["beam"]), x, 0.0) - f0
        closed = closed_form_flexibility_change(x, L, EI, loss, zone)
        assert np.max(np.abs(df - closed)) < 1e-4 * np.max(closed)


def test_weakened_changes_only_the_named_elements_in_the_zone_and_no_mass():
    model = paper_bridge("pin", "WO")
    damaged = weakened(model, 0.3, ZONE, ["girder"])
    mid = model.node_xyz[model.beam_nodes, 0].mean(axis=1)
    inside = np.array([s == "girder" for s in model.beam_section]) & (mid >= ZONE[0]) & (mid <= ZONE[1])
    assert inside.sum() == 8  # two girders, four 3.3125 m elements each
    assert [s == "girder" + SUFFIX for s in damaged.beam_section] == list(inside)
    assert damaged.shell_section == model.shell_section
    steel = damaged.materials["steel" + SUFFIX]
    assert steel.E == pytest.approx(0.7 * model.materials["steel"].E, rel=1e-15)
    assert steel.density == model.materials["steel"].density
    sound, weak = assemble(model), assemble(damaged)
    assert abs(weak.M - sound.M).max() == 0.0  # the mass is not touched



def test_weakened_twice_keeps_each_zones_loss():
    # two zones weakened one after the other: each zone's elements keep their own loss (the second
    # call wrote over the first zone's weakened material before: its 0.2 became 0.5); E exactly
    # (1 - loss) times the sound one, so to round-off of one product
    model = _beam()
    twice = weakened(weakened(model, 0.2, (2.0, 8.0), ["beam"]), 0.5, (15.0, 20.0), ["beam"])
    mid = model.node_xyz[model.beam_nodes, 0].mean(axis=1)
    E = model.materials[model.beam_sections["beam"].material].E
    e_of = np.array([twice.materials[twice.beam_sections[s].material].E for s in twice.beam_section])
    first, second = (mid >= 2.0) & (mid <= 8.0), (mid >= 15.0) & (mid <= 20.0)
    assert first.any() and second.any()
    assert e_of[first] == pytest.approx(0.8 * E, rel=1e-15) and e_of[second] == pytest.approx(0.5 * E, rel=1e-15)
    assert e_of[~(first | second)] == pytest.approx(E, rel=0.0)


def test_weakened_rejects_bad_input():
    model = paper_bridge("pin", "WO")
    with pytest.raises(ValueError, match="loss must be below 1"):
        weakened(model, 1.0, ZONE, ["girder"])
    with pytest.raises(ValueError, match="sections must be one of"):
        weakened(model, 0.2, ZONE, ["girders"])
    with pytest.raises(ValueError, match="holds no element"):
        weakened(model, 0.2, (20.0, 21.0), ["girder"])
    with pytest.raises(ValueError, match="start < end"):
        weakened(model, 0.2, (26.5, 13.25), ["girder"])


def test_paper_frequency_drop_matches_first_order_perturbation():
    # a small stiffness change dK lowers an eigenvalue by phi^T dK phi (mass-normalised phi; Rayleigh's
    # first-order perturbation), here the loss times mode 1's strain energy in the zone's girder
    # elements over its whole (15 %), from the element matrices (not the weakened model's
    # assembly); the exact drop of the weakened model's eigenvalue differs by the second order,
    # measured 0.87 times the loss relative to the drop (8.7e-4 at 0.1 %, 8.8e-3 at 1 %); 5e-3 at 0.1 %
    model, loss = paper_bridge("pin", "WO"), 0.001
    sound = reduce_bridge(model, n_modes=3, guyan=False, cache=False)
    damaged = reduce_bridge(weakened(model, loss, ZONE, ["girder"]), n_modes=3, guyan=False, cache=False)
    exact = 1 - damaged.frequencies_hz[0] / sound.frequencies_hz[0]
    phi = sound.mode_shapes[:, :, 0]
    lam = (2 * np.pi * sound.frequencies_hz[0]) ** 2
    energy = 0.0
    for e, (i, j) in enumerate(model.beam_nodes):
        mid = model.node_xyz[[i, j], 0].mean()
        if model.beam_section[e] == "girder" and ZONE[0] <= mid <= ZONE[1]:
            sec = model.beam_sections["girder"]
            ends = (model.node_xyz[i], model.node_xyz[j], model.beam_orientation[e], *model.beam_offsets[e])
            k, _ = beam_matrices(*ends, sec, model.materials[sec.material])
            u = np.r_[phi[i], phi[j]]
            energy += u @ k @ u
    system = assemble(model)
    flat = phi.ravel()
    share = energy / (flat @ system.K @ flat)
    assert flat @ system.K @ flat == pytest.approx(lam, rel=1e-6)  # mass-normalised modes
    assert exact == pytest.approx(1 - np.sqrt(1 - loss * share), rel=5e-3)


def test_paper_deck_flexibility_matches_the_modal_models_static_flexibility():
    # the crossing's path: the modal model's static flexibility at deck points is the sum over its
    # modes of w_k(p) w_k(q) / omega_k^2 (mass-normalised; the Guyan reduction is exact for static
    # loads on its translations), read through the same deck rows; with 400 of its ~690 modes the
    # rest's share is measured 2.6e-5 of the change; 1e-4
    model = paper_bridge("pin", "WO")
    damaged = weakened(model, 0.2, ZONE, ["girder"])
    x, y = np.linspace(0.0, 106.0, 33)[1:-1], -2.75
    df = deck_flexibility(damaged, x, y) - deck_flexibility(model, x, y)
    assert np.max(np.abs(df - df.T)) < 1e-12 * np.max(np.abs(df))  # Maxwell-Betti

    def modal(m):
        r = reduce_bridge(m, n_modes=400, cache=False)
        w, _ = DeckInterpolator(r).rows(x, y).modal(r.mode_shapes)
        return (w / (2 * np.pi * r.frequencies_hz) ** 2) @ w.T

    assert np.max(np.abs((modal(damaged) - modal(model)) - df)) < 1e-4 * np.max(np.abs(df))


def test_the_zones_refuse_what_they_would_ignore():
    # a deck point off the deck's width, a zero step, a weaken given to a beam (which
    # bridges.damaged_beam weakens): each a ValueError, where they were accepted or ignored
    from scenarios.driveby.damage_zones import candidate_centres, zone_changes

    model = _beam()
    with pytest.raises(ValueError, match="off the deck's width"):
        deck_flexibility(model, [5.0, 10.0], 50.0)
    with pytest.raises(ValueError, match="step"):
        candidate_centres(L, 6.25, 0.0)
    with pytest.raises(ValueError, match="give no weaken"):
        zone_changes(model, 6.25, weaken=lambda m, loss, zone: m)
