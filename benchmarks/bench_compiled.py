"""Benchmark: the compiled engine on the paper crossing (120 modes, 8-DOF truck, paper road
with the A1-joint bumps, 100 km/h, 1 ms steps, about 5000 steps), all in one process, BLAS
pinned to one thread, medians of interleaved repeats:

- a whole ``run(scenario, engine="compiled")`` (prepare, the loop, make_result) over its bare
  compiled time-stepping loop (``newmark_loop.integrate`` on arrays made beforehand): the
  crossing issue's target is at most 2x;
- the Exudyn engine's ``run`` over the compiled engine's, per crossing.

Run: ``python benchmarks/bench_compiled.py [--repeat 7] [--exudyn-repeat 3]``. Other processes
on the machine slow every line alike only on average: read the ratios, and the load average
printed with them.

``--compile`` instead measures numba's compilation: the first compiled run of a small crossing in
a process with an empty ``NUMBA_CACHE_DIR`` (compiles), in a second process (loads the cached
machine code), and the compilation of a trivial function beside them for scale.

``--strict`` instead times the loop against a copy compiled in strict IEEE order (no
``newmark_loop.FASTMATH`` licences), side by side, and prints the largest difference of the
modal states relative to their peak.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
import warnings
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

from scenarios import run
from scenarios.crossing import Reuse, prepare
from scenarios.engines import compiled, newmark_loop
from scenarios.paper import paper_crossing


def bare_loop(scenario, loop=newmark_loop, states: list | None = None) -> float:
    """Wall time [s] of the compiled loop alone (``loop.integrate``), on arrays prepared
    outside the timing; the histories are appended to ``states`` if given."""
    prepared = prepare(scenario, layout="linear", modal_rows=False)
    modal, h, nt = scenario.bridge, prepared.step_size, prepared.n_steps + 1
    rows = compiled.loop_rows(prepared, Reuse(0))
    vehicle = compiled.vehicle_arrays(scenario, prepared, h, Reuse(0))
    ny, nw = vehicle["B"].shape[1], len(prepared.wheels.names)
    out = tuple(np.zeros((nt, modal.n_modes)) for _ in range(3)) + tuple(np.zeros((nt, ny)) for _ in range(3))
    out[3][0] = vehicle["y0"]
    out += (np.zeros((nt, nw)),)
    modes = compiled._modes(modal, h)  # the kernel's modes, with the footings' (none here) Woodbury factors
    arrays = tuple(vehicle[k] for k in compiled.VEHICLE_ARRAYS)
    t0 = time.perf_counter()
    status, _, _ = loop.integrate(h, modes, rows, arrays, scenario.tyre_lift_off, 32, out)
    wall = time.perf_counter() - t0
    assert status == newmark_loop.OK
    if states is not None:
        states.append(out)
    return wall


def strict_against_licensed(scenario, repeat: int) -> None:
    """The loop in strict IEEE order (a copy of ``newmark_loop`` with ``FASTMATH = False``,
    compiled here without a cache) against the module's, side by side."""
    import importlib.util
    import types

    source = Path(newmark_loop.__file__).read_text()
    source = source.replace('FASTMATH = {"reassoc", "contract"}', "FASTMATH = False")
    source = source.replace("cache=True", "cache=False")
    strict = types.ModuleType("newmark_loop_strict")
    strict.__package__ = "scenarios.engines"  # its relative import of the Newmark factors
    exec(compile(source, "newmark_loop_strict", "exec"), strict.__dict__)
    assert importlib.util.find_spec("numba") is not None
    states: list = []
    bare_loop(scenario, strict, states)  # compiles the strict copy
    licensed, plain = [], []
    for _ in range(repeat):
        plain.append(bare_loop(scenario, strict, states if len(states) < 2 else None))
        licensed.append(bare_loop(scenario, newmark_loop, states if len(states) < 3 else None))
    q_strict, q_licensed = states[1][0], states[2][0]
    diff = np.abs(q_licensed - q_strict).max() / np.abs(q_strict).max()
    a, b = statistics.median(licensed), statistics.median(plain)
    print(f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}")
    print(f"loop, strict IEEE order   {1e3 * b:8.1f} ms")
    print(f"loop, FASTMATH licences   {1e3 * a:8.1f} ms  ({a / b:.2f} x the strict loop)")
    print(f"modal states: largest difference {diff:.2g} of their peak")


def timed(f) -> float:
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


FIRST_RUN = """
import time
t0 = time.perf_counter()
from bridge_ffrf import beam_bridge, reduce_bridge
from scenarios import Road, Scenario, VehiclePass, run
from vehicles import SprungMass
sc = Scenario(bridge=reduce_bridge(beam_bridge([20.0], 1e10, 1e4, 10), n_modes=6, cache=False),
              road=Road.smooth(start=-10.0, length=60.0), passes=[VehiclePass(SprungMass(2e3, 2e6, 1e4), 15.0)])
run(sc, engine="reference")
t1 = time.perf_counter()
run(sc, engine="compiled")
print(time.perf_counter() - t1)
"""
TRIVIAL = """
import time, numba, numpy as np
t0 = time.perf_counter()
numba.njit(lambda a: a.sum())(np.zeros(3))
print(time.perf_counter() - t0)
"""


def compile_times() -> None:
    import subprocess
    import sys
    import tempfile

    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        load = os.getloadavg()[0]
        seconds = [
            subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
            for code in (FIRST_RUN, FIRST_RUN, TRIVIAL)
        ]
        first, second, trivial = (float(x) for x in seconds)
        load = (load + os.getloadavg()[0]) / 2
    print(f"{os.cpu_count()} cores, load average {load:.1f}")
    print(f"first compiled run, empty cache (compiles)     {first:7.2f} s ({first / trivial:.0f} x a trivial function)")
    print(f"first compiled run, second process (cached)    {second:7.2f} s")
    print(f"compiling a trivial function                   {trivial:7.2f} s")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--exudyn-repeat", type=int, default=3)
    parser.add_argument("--compile", action="store_true", help="measure numba's compilation and its cache instead")
    parser.add_argument("--strict", action="store_true", help="time the loop against strict IEEE order instead")
    args = parser.parse_args()
    if args.compile:
        compile_times()
        return
    if args.strict:
        warnings.simplefilter("ignore")
        with threadpool_limits(limits=1, user_api="blas"):
            strict_against_licensed(paper_crossing(120), args.repeat)
        return
    warnings.simplefilter("ignore")  # the paper crossing lifts a wheel off: one warning per run
    scenario = paper_crossing(120)
    with threadpool_limits(limits=1, user_api="blas"):
        run(scenario, engine="compiled")  # numba's cached machine code loaded, the modal cache read
        run(scenario, engine="exudyn")  # and the Exudyn engine's compiled contact kernel
        n_steps = run(scenario, engine="compiled").metadata["n_steps"]
        loops, runs, exudyn = [], [], []
        load = os.getloadavg()[0]
        for i in range(args.repeat):
            loops.append(bare_loop(scenario))
            runs.append(timed(lambda: run(scenario, engine="compiled")))
            if i < args.exudyn_repeat:
                exudyn.append(timed(lambda: run(scenario, engine="exudyn")))
        load = (load + os.getloadavg()[0]) / 2
    loop, whole, exu = (statistics.median(x) for x in (loops, runs, exudyn))
    print(f"paper crossing, 120 modes, {n_steps} steps; {os.cpu_count()} cores, load average {load:.1f} during the run")
    print(f"bare compiled loop      {1e3 * loop:8.1f} ms  ({1e6 * loop / n_steps:.2f} us/step)")
    print(f"compiled run()          {1e3 * whole:8.1f} ms  ({whole / loop:.2f} x the bare loop; target <= 2)")
    print(f"Exudyn run()            {1e3 * exu:8.1f} ms  ({exu / whole:.1f} x the compiled run())")


if __name__ == "__main__":
    main()
