"""Benchmark: a 16-case sweep (sprung mass over a 20 m beam, 4 speeds x 4 roughness seeds,
0.25 ms steps) on the local process pool with 1 and with 2 workers, side by side.

Run: ``python benchmarks/bench_sweep.py``. Prints both wall times and the throughput ratio,
against the sweep issue's target of 1.8x.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from bridge_ffrf import beam_bridge, reduce_bridge
from scenarios import Road, Scenario, VehiclePass
from scenarios.sweep import SweepSpec, sweep
from vehicles import SprungMass


def spec() -> SweepSpec:
    base = Scenario(
        bridge=reduce_bridge(beam_bridge([20.0], 1e10, 1e4, 20), n_modes=10, cache=False),
        road=Road.paper(seed=0, bumps=False, start=-10.0, length=90.0),
        passes=[VehiclePass(SprungMass(2e3, 2e6, 1e4), speed=15.0, name="car")],
        step_size=2.5e-4,
        observe=["span1_mid"],
    )
    return SweepSpec(
        base=base,
        grid={"speed": [10.0, 13.0, 16.0, 19.0], "road_seed": [1, 2, 3, 4]},
        metrics=("peak:span1_mid.acceleration", "max:car.wheel.load"),
        name="bench",
    )


def timed(workers: int) -> float:
    s = spec()
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        records = sweep(s, Path(d), executor="process", workers=workers, save_results=False, progress=lambda *_: None)
        wall = time.perf_counter() - t0
    assert len(records) == 16
    return wall


def main() -> None:
    one = timed(1)
    two = timed(2)
    print(f"16 cases, 1 worker: {one:.2f} s ({16 / one:.2f} cases/s)")
    print(f"16 cases, 2 workers: {two:.2f} s ({16 / two:.2f} cases/s)")
    print(f"throughput ratio 2/1 workers: {one / two:.2f}x (target >= 1.8x)")


if __name__ == "__main__":
    main()
