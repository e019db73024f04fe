"""A small sweep: a sprung mass over a 20 m beam at three speeds and four roughness seeds.

Run: ``vbi sweep examples/sweep_speed.py`` (store: vbi-output/sweeps/speed_seed).
"""

from bridge_ffrf import beam_bridge, reduce_bridge
from scenarios import Road, Scenario, VehiclePass
from scenarios.sweep import SweepSpec
from vehicles import SprungMass

base = Scenario(
    bridge=reduce_bridge(beam_bridge([20.0], 1e10, 1e4, 20), n_modes=8),
    road=Road.paper(seed=0, bumps=False, start=-10.0, length=80.0),
    passes=[VehiclePass(SprungMass(2e3, 2e6, 1e4), speed=15.0, name="car")],
    step_size=5e-4,
    observe=["span1_mid"],
)
spec = SweepSpec(
    base=base,
    grid={"speed": [10.0, 15.0, 20.0], "road_seed": [1, 2, 3, 4]},
    metrics=("peak:span1_mid.acceleration", "max:car.wheel.load", "rms:span1_mid.displacement"),
    name="speed_seed",
)
