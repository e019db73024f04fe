"""What a traffic stream's window no longer computes, without changing a number: no reuse entry
for its wheel positions (``Reuse(geometry=False)``), no channel it does not choose, no static
start for a vehicle handed on, a vehicle's parameters described once, each tyre's road path found
once per road and position, and a window's rainflow reversals found once for the whole count and
its hour's."""

import dataclasses
import math

import numpy as np
import pytest

from postproc.rainflow_merge import RainflowCount
from scenarios import Road, run
from scenarios.crossing import Reuse, prepare
from scenarios.crossing.channels import vehicle_parameters
from scenarios.crossing.prepare import initial_vehicle
from scenarios.crossing.wheels import _path
from scenarios.paper import paper_crossing
from scenarios.road.paths import path_of
from scenarios.streams.reductions import HOUR, FatigueCounts
from vehicles import paper_truck

WHEEL = (
    "truck.axle1_left.load",
    "truck.axle2_right.contact",
    "truck.body.z.displacement",
    "G1@span1_mid.bottom.stress",
)


@pytest.fixture(scope="module")
def crossing():
    return paper_crossing().with_(forces=("G1@span1_mid",), duration=0.5)


def _same(a, b) -> None:
    assert a.channels.keys() == b.channels.keys()
    for c in a.channels:
        assert np.array_equal(a[c], b[c]), c


def test_a_reuse_without_geometry_keeps_no_wheel_positions_and_changes_no_number(crossing):
    alone = run(crossing, engine="compiled")
    reuse = Reuse(geometry=False)
    first, again = (run(crossing, engine="compiled", reuse=reuse) for _ in range(2))
    _same(alone, first)
    _same(alone, again)
    kinds = {key[0] for key in reuse._entries}
    assert kinds and not kinds & {"rows", "longitudinal rows", "static response", "loop rows"}, kinds
    assert "deck" in kinds and "vehicles" in kinds  # what does not depend on the wheel positions stays
    assert Reuse().keeps("geometry") and not reuse.keeps("geometry") and reuse.keeps("bridge")
    with pytest.raises(ValueError, match="kind"):
        reuse.keeps("geometery")


def test_the_channels_chosen_alone_are_those_of_every_channel(crossing):
    """Vehicle, wheel-load and contact channels chosen: the others not made, these bit for bit."""
    every = run(crossing, engine="compiled")
    chosen = run(crossing.with_(channels=WHEEL), engine="compiled")
    assert set(chosen.channels) == set(WHEEL) == set(chosen.units)
    for c in WHEEL:
        assert np.array_equal(chosen[c], every[c]) and chosen.units[c] == every.units[c], c


def test_a_handed_on_vehicle_is_not_started_again(crossing):
    prepared = prepare(crossing, layout="linear")
    both = initial_vehicle(crossing, prepared.tables, prepared.vehicles)
    assert any(k.startswith("truck.") for k in both)
    assert initial_vehicle(crossing, prepared.tables, prepared.vehicles, skip={"truck"}) == {}


def test_a_vehicles_parameters_are_asdicts_and_a_fresh_copy_each_time():
    truck = paper_truck()
    first = vehicle_parameters(truck)
    assert first == dataclasses.asdict(truck)
    first[next(iter(first))] = "changed"
    assert vehicle_parameters(truck) == dataclasses.asdict(truck)  # the kept one is not the caller's


def test_a_tyres_path_is_path_of_and_an_off_path_tyre_is_named(crossing):
    road = crossing.road
    for y, side in ((2.0, -0.9), (2.0, 0.9), (5.5, 0.9)):
        assert _path(road, y, side, "truck", "axle1_left") == path_of(road, y, side, "x")
    lanes = crossing.bridge.lanes  # a path per wheel of each lane
    paths = Road.random("iso8608", road_class="A", seed=1, lanes=lanes, start=-50.0, length=100.0, synthesis="fft")
    with pytest.raises(ValueError, match="VehiclePass 'car': tyre rear_left at y = 99.000 m"):
        _path(paths, 99.0, 0.8, "car", "rear_left")
    y = paths.path_y[0]
    assert _path(paths, y, 0.8, "car", "a") == path_of(paths, y, 0.8, "x") == paths.paths[0]


def test_a_windows_reversals_counted_once_are_the_histories_count():
    """Oracle: ``RainflowCount`` of the raw samples, whole and hour by hour (a window across an hour)."""
    rng = np.random.default_rng(3)
    counts = FatigueCounts({"s": 71}, start=0.0, hours=2)
    whole, hours = RainflowCount(71), {0: RainflowCount(71, histogram=False), 1: RainflowCount(71, histogram=False)}
    t0 = HOUR - 5.0
    for k in range(4):  # 4 windows of 4 s, the second across the hour
        t = t0 + 4.0 * k + np.arange(0, 4.0, 0.01)
        x = 1e7 * np.cumsum(rng.standard_normal(t.size)) * 0.1
        x[10:14] = x[10]  # a plateau

        class Window:
            channels = {"s": x}

        counts.add(t, Window())
        whole.add(x)
        hour = np.clip(np.floor(t / HOUR), 0, 1).astype(int)
        for h in np.unique(hour):
            hours[int(h)].add(x[hour == h])
    assert counts.whole["s"].residue == whole.residue
    assert counts.whole["s"].closed_cycles == whole.closed_cycles
    assert math.isclose(counts.whole["s"].closed_damage, whole.closed_damage, rel_tol=0, abs_tol=0)
    for h, part in hours.items():
        assert counts.by_hour["s"][h].residue == part.residue
        assert counts.by_hour["s"][h].closed_damage == part.closed_damage


def test_a_bridges_channels_made_once_are_those_of_each_scenarios_requests(crossing):
    """The bridge's part of ``all_channels`` is kept per bridge and requests: scenarios of one bridge
    with other points, forces and speeds each get their own (their runs' units are the oracle)."""
    from scenarios.crossing import SpeedChange, VehiclePass, all_channels

    braking = crossing.with_(passes=[VehiclePass(paper_truck(), SpeedChange(20.0, -3.0, position=-5.0), name="t")])
    for scenario in (crossing, crossing.with_(observe=("Node11",), forces=()), braking, crossing):
        assert all_channels(scenario) == run(scenario, engine="compiled").units
    assert "A1_G1.reaction_x" in all_channels(braking) and "A1_G1.reaction_x" not in all_channels(crossing)
