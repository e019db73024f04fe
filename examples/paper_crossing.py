"""The paper's truck at 100 km/h over the elastomeric WO bridge, one roughness sample.

Run: ``vbi run examples/paper_crossing.py`` (writes vbi-output/paper_crossing.npz).

A scenario composed by hand, with the first 120 modes: the paper study keeps every mode up to
102.65 Hz (``StudySettings.cutoff_hz``: 205 modes on this bridge), so this crossing's levels are not the
study's ELASTO-WO-B row. That row's own scenario is
``scenarios.paper.scenario("ELASTO-WO-B", StudySettings(), seed=0)``.
"""

from bridge_ffrf import reduce_bridge
from scenarios import Road, Scenario, VehiclePass
from scenarios.paper import paper_bridge
from vehicles import paper_truck

scenario = Scenario(
    bridge=reduce_bridge(paper_bridge(bearings="elastomeric", section="WO"), n_modes=120),
    road=Road.paper(seed=0, bumps=True),
    passes=[VehiclePass(paper_truck(), speed=100 / 3.6, lateral_position=-1.5, name="truck")],
    step_size=1e-3,
    observe=["Node11", "Node74", "V1", "V2", "A1_G1", "A1_G2"],
)
