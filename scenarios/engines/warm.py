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
#: before the loops' steps were compiled apart without reference counting; with the table kernels
#: too, 36.6 s of user CPU (49.7 s of wall time at a load of about 3).
DEFAULT_COMPILE_S = 38.0


def _cache_dir() -> Path | None:
    from . import newmark_loop as kernel

    try:
        return Path(kernel.integrate._cache._cache_path)
    except AttributeError:  # another numba's internals: no record of the last compile time
        return None


def kernel_cached() -> bool:
    """Whether numba has the machine code of both loops (``newmark_loop``, ``block_loop``) and of
    the contact tables' kernels (``table_kernels``) on disk for their sources (numba's own index,
    which it checks against each source file's time stamp)."""
    from . import block_loop, newmark_loop, table_kernels

    def cached(kernel) -> bool:
        if kernel.signatures:
            return True
        try:
            return bool(kernel._cache._cache_file._load_index())
        except (AttributeError, OSError, ValueError):
            return False

    kernels = (newmark_loop.integrate, block_loop.integrate_blocks, table_kernels._plate_rows,
               table_kernels._surface, table_kernels._wheel_columns)  # fmt: skip
    return all(cached(k) for k in kernels)


def warm_up(report: Callable[[str], None] | None = print) -> float:
    """Compile (or load) the compiled engine's kernels with a tiny run (both loops, the road's
    surface) and tiny tables (a plate deck's rows, the force channels' wheel columns, which a
    beam's tiny run does not reach: without them every worker of a stream on a plate deck compiled
    them in silence, about 4 s); return its wall time [s].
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
    _tiny_tables()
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


def _tiny_tables() -> None:
    """``TABLE_KERNELS``' plate-deck rows and wheel columns on a one-cell deck, with the array
    types ``prepare`` and the force channels hand them (so numba compiles the signature they use:
    ``tests/test_warm.py`` records both and compares)."""
    import types

    import numpy as np

    from bridge_ffrf.deck import DeckRows

    from .table_kernels import TABLE_KERNELS

    unit = np.array([0.0, 1.0])
    deck = types.SimpleNamespace(kind="plate", xs=unit, ys=unit.copy(), grid=np.array([[0, 3], [1, 2]], np.int64))
    rows = TABLE_KERNELS.deck_rows(deck, np.array([0.25, 0.5]), np.array([0.5, 0.75]))
    lookup = np.arange(4 * 6, dtype=np.int64).reshape(4, 6)  # node, dof -> load DOF
    lookup.flags.writeable = False  # the force channels' lookup is a read-only view
    plate = DeckRows(rows.nodes, rows.dofs, rows.weights, rows.dweights_dx)
    TABLE_KERNELS.wheel_columns(plate, lookup, np.ones((24, 3)))
