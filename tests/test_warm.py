"""The compiled engine's warm-up compiles what a stream on a plate deck calls: the contact tables'
kernels with the array types the crossing hands them, so no worker compiles them in silence."""

from __future__ import annotations

import numba

from scenarios import run
from scenarios.engines import table_kernels, warm
from scenarios.paper import paper_crossing

KERNELS = ("_plate_rows", "_wheel_columns")


def _recording(monkeypatch) -> dict:
    """Wrap the table kernels so that each call's numba argument types are kept, by kernel."""
    seen: dict = {name: set() for name in KERNELS}
    for name in KERNELS:
        kernel = getattr(table_kernels, name)

        def wrapped(*args, _kernel=kernel, _name=name):
            seen[_name].add(tuple(numba.typeof(a) for a in args))
            return _kernel(*args)

        monkeypatch.setattr(table_kernels, name, wrapped)
    return seen


def test_warm_up_compiles_the_table_kernels_signatures_a_plate_deck_crossing_uses(monkeypatch):
    seen = _recording(monkeypatch)
    warm._tiny_tables()
    warmed = {name: set(types) for name, types in seen.items()}
    for types in seen.values():
        types.clear()
    run(paper_crossing().with_(forces=("G1@span1_mid",), duration=0.1), engine="compiled")
    for name in KERNELS:
        assert seen[name], f"the crossing did not call {name}: the test no longer covers it"
        assert seen[name] <= warmed[name], (name, seen[name] - warmed[name])


def test_kernel_cached_asks_for_every_kernel(monkeypatch):
    # every kernel cached but one table kernel: the warm-up must announce its compilation
    from scenarios.engines import block_loop, newmark_loop

    class Cached:
        signatures = ["compiled"]

    class Missing:
        signatures: list = []
        _cache = None  # no index to read: not cached

    monkeypatch.setattr(newmark_loop, "integrate", Cached())
    monkeypatch.setattr(block_loop, "integrate_blocks", Cached())
    for name in ("_plate_rows", "_surface", "_wheel_columns"):
        monkeypatch.setattr(table_kernels, name, Cached())
    assert warm.kernel_cached() is True
    monkeypatch.setattr(table_kernels, "_wheel_columns", Missing())
    assert warm.kernel_cached() is False
