"""``run(scenario, engine=...)``: engines by name."""

from __future__ import annotations

from .result import Result
from .scenario import Scenario


def _exudyn(scenario: Scenario) -> Result:
    from .exudyn_engine import run_exudyn

    return run_exudyn(scenario)


def _reference(scenario: Scenario, **options) -> Result:
    from .reference_engine import run_reference

    return run_reference(scenario, **options)


ENGINES = {"exudyn": _exudyn, "reference": _reference}


def run(scenario: Scenario, engine: str = "exudyn", **options) -> Result:
    """Simulate a scenario; returns its ``Result``.

    ``engine="exudyn"`` (the product) or ``"reference"`` (the paper's iterated Newmark in
    numpy, independent of Exudyn; option ``tolerance``, default 1e-10, the paper used 1e-3).
    """
    if engine not in ENGINES:
        raise ValueError(f"unknown engine {engine!r}; valid: {sorted(ENGINES)}")
    if options and engine != "reference":
        raise ValueError(f"engine {engine!r} takes no options, got {sorted(options)}")
    return ENGINES[engine](scenario, **options) if options else ENGINES[engine](scenario)
