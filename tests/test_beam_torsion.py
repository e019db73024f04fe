"""A beam bridge with a deck width and torsion: eccentric wheels twist it, centred ones do not,
and its torsional frequency is the closed form of a fork-supported span."""

import math

import numpy as np
import pytest

from bridge_ffrf import beam_bridge, reduce_bridge
from scenarios import Road, Scenario, VehiclePass, run
from vehicles import MovingForce, paper_truck

EI, MASS, L = 1e10, 1e4, 20.0  # [N m^2], [kg/m], [m]
WIDTH = 8.0  # [m]
GJ = 5e9  # [N m^2]
POLAR = MASS * WIDTH**2 / 12  # [kg m^2/m], a uniform deck of that width


@pytest.fixture(scope="module")
def twisting():
    model = beam_bridge([L], EI, MASS, 20, width=WIDTH, torsion=(GJ, POLAR))
    return reduce_bridge(model, n_modes=8, cache=False)


def torsion_modes(modal) -> list[int]:
    """0-based modes whose shape is mostly twist (rx) rather than deflection."""
    phi = modal.mode_shapes
    twist = np.abs(phi[:, 3, :]).max(axis=0) * WIDTH / 2
    return [k for k in range(modal.n_modes) if twist[k] > 10 * np.abs(phi[:, 2, k]).max()]


def test_the_torsional_frequency_is_the_fork_supported_closed_form(twisting):
    """f_n = (n / 2L) sqrt(GJ / (rho Ip)) (fork supports: twist held, warping free; Timoshenko &
    Young, Vibration Problems in Engineering, torsional vibration of shafts). The 20 elements
    lump the rotary inertia: a chain of N springs GJ/h and inertias rho Ip h between held ends
    has exactly f_n = (N / pi L) sqrt(GJ / rho Ip) sin(n pi / 2N), low by 1 - sin(x)/x."""
    modes = torsion_modes(twisting)
    assert len(modes) >= 2
    f = twisting.frequencies_hz[modes[:2]]
    n, N = np.array([1, 2]), 20
    continuum = n / (2 * L) * math.sqrt(GJ / POLAR)
    chain = N / (math.pi * L) * math.sqrt(GJ / POLAR) * np.sin(n * np.pi / (2 * N))
    np.testing.assert_allclose(f, chain, rtol=1e-8)  # the discrete model, to the eigensolver's accuracy
    lumping = 1 - chain / continuum  # 0.10 % and 0.41 %
    np.testing.assert_allclose(f, continuum, rtol=1.01 * lumping.max())


def _force_run(modal, lateral):
    sc = Scenario(
        bridge=modal,
        road=Road.smooth(),
        passes=[VehiclePass(MovingForce(1e5), speed=20.0, lateral_position=lateral, name="f")],
        step_size=2e-3,
        observe=[("left", L / 2, WIDTH / 2), ("right", L / 2, -WIDTH / 2)],
        record_modal=True,
    )
    return run(sc, "reference")


def test_an_eccentric_force_twists_the_beam_and_a_centred_one_does_not(twisting):
    modes = torsion_modes(twisting)
    centred, eccentric = _force_run(twisting, 0.0), _force_run(twisting, 2.5)
    twist = max(np.abs(eccentric[f"modal.{k + 1}.displacement"]).max() for k in modes)
    assert twist > 1e-6
    for k in modes:  # a pure twist mode has no deflection on the axis: a centred force cannot excite it
        assert np.abs(centred[f"modal.{k + 1}.displacement"]).max() < 1e-9 * twist  # round-off of the shapes
    np.testing.assert_allclose(centred["left.displacement"], centred["right.displacement"], rtol=1e-9)
    # the force at y = +2.5 m pushes the left edge down more than the right
    assert eccentric["left.displacement"].max() > 1.2 * eccentric["right.displacement"].max()


def test_a_truck_crosses_a_beam_with_a_width_and_the_reactions_are_exact():
    model = beam_bridge([L, L], EI, MASS, 4, width=WIDTH, torsion=(GJ, POLAR))
    modal = reduce_bridge(model, n_modes=28, cache=False)  # all but one of the 29 DOFs: no truncation
    assert modal.metadata["guyan"] is False  # a beam bridge is kept whole by default
    sc = Scenario(
        bridge=modal,
        road=Road.smooth(),
        passes=[VehiclePass(paper_truck(), speed=0.5, lateral_position=-1.5, start_position=15.0, name="t")],
        step_size=5e-3,
        duration=1.0,
    )
    r = run(sc)
    truck = sum(r.metadata["static_wheel_loads"].values())
    weight = modal.reaction_static[:, 2].sum() + truck
    quasi = sum(r[f"{b}.reaction_quasistatic"] for b in modal.bearing_names)
    # wheels inside 10 m elements: the full model's quasi-static reactions carry the truck exactly
    np.testing.assert_allclose(quasi, weight, rtol=1e-9)
    condensed = reduce_bridge(model, n_modes=13, guyan=True, cache=False)  # every master DOF but one
    r = run(sc.with_(bridge=condensed))
    carried = (
        sum(r[f"{b}.reaction_quasistatic"] for b in condensed.bearing_names) - condensed.reaction_static[:, 2].sum()
    )
    assert np.abs(carried / truck - 1).max() > 0.01  # what Guyan loses: the load terms on the condensed rotations


def test_bad_torsion_and_width_are_named():
    with pytest.raises(ValueError, match=r"beam_bridge\.torsion must be \(GJ"):
        beam_bridge([L], EI, MASS, torsion=5e9)
    with pytest.raises(ValueError, match=r"beam_bridge\.torsion GJ"):
        beam_bridge([L], EI, MASS, torsion=(-1.0, POLAR))
    with pytest.raises(ValueError, match=r"beam_bridge\.width"):
        beam_bridge([L], EI, MASS, width=-1.0)
    modal = reduce_bridge(beam_bridge([L], EI, MASS, 10), n_modes=4, cache=False)  # a line: no width
    with pytest.raises(ValueError, match=r"tyre axle1_left at y = .* is off the deck"):
        run(Scenario(bridge=modal, road=Road.smooth(), passes=[VehiclePass(paper_truck(), speed=10.0)], step_size=5e-3))
