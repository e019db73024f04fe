"""The compiled engine's first compilation, announced: numba compiles the kernels on their first
call in a fresh checkout (cached on disk afterwards, ``newmark_loop``, ``block_loop``), which takes tens of
seconds; ``warm_up`` says so before it starts and how long it took after, instead of a silence.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path

from bridge_ffrf.files import write_text_atomic

#: The compile time [s] announced when none has been measured on this machine yet: 38 s of CPU
#: measured here for both loops (2 cores, load 3.1 to 4.4; ``NUMBA_CACHE_DIR=EMPTY
#: python -c "from scenarios.engines.warm import warm_up; warm_up()"``), 30 s in the same minutes
#: before the loops' steps were compiled apart without reference counting.
DEFAULT_COMPILE_S = 38.0


def _cache_dir() -> Path | None:
    from . import newmark_loop as kernel

    try:
        return Path(kernel.integrate._cache._cache_path)
    except AttributeError:  # another numba's internals: no record of the last compile time
        return None


def kernel_cached() -> bool:
    """Whether numba has the machine code of both loops (``newmark_loop``, ``block_loop``) on disk
    for their sources (numba's own index, which it checks against each source file's time stamp)."""
    from . import block_loop, newmark_loop

    def cached(kernel) -> bool:
        if kernel.signatures:
            return True
        try:
            return bool(kernel._cache._cache_file._load_index())
        except (AttributeError, OSError, ValueError):
            return False

    return cached(newmark_loop.integrate) and cached(block_loop.integrate_blocks)


def warm_up(report: Callable[[str], None] | None = print) -> float:
    """Compile (or load) the compiled engine's kernel with a tiny run; return its wall time [s].
    When it must compile, ``report`` is told first ("compiling the engine once, about N s", N the
    last compile time measured on this machine, else ``DEFAULT_COMPILE_S``) and after."""
    cached = kernel_cached()
    record = None if _cache_dir() is None else _cache_dir() / "compile_time.json"
    if not cached and report is not None:
        try:
            expected = float(json.loads(record.read_text())["seconds"])
        except (AttributeError, OSError, ValueError, KeyError, TypeError):
            expected = DEFAULT_COMPILE_S
        report(f"compiling the engine once (numba; cached for later runs), about {expected:.0f} s")
    t0 = time.perf_counter()
    _tiny_run()
    wall = time.perf_counter() - t0
    if not cached:
        if report is not None:
            report(f"engine compiled in {wall:.0f} s")
        if record is not None:
            write_text_atomic(record, json.dumps({"seconds": wall}) + "\n")
    return wall


def _tiny_run() -> None:
    """A car on a 10 m beam for 20 steps on the compiled engine, with each of its loops."""
    from bridge_ffrf import beam_bridge, reduce_bridge
    from vehicles.library import passenger_car

    from ..crossing import Scenario, VehiclePass
    from ..road import Road
    from . import CompiledOptions, run

    bridge = reduce_bridge(beam_bridge([10.0], 1e10, 1e4, 4, planar=False, width=4.0), n_modes=6, cache=False)
    scenario = Scenario(bridge, Road.smooth(start=-40.0, length=80.0), (VehiclePass(passenger_car(), 20.0),),
                        step_size=1e-3, duration=0.02)  # fmt: skip
    run(scenario, engine="compiled")
    run(scenario.with_(channels=("support0.reaction",)), engine="compiled", options=CompiledOptions(exited="drop"))
