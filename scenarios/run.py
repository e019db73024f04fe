"""``run(scenario, engine=...)``: engines by name."""

from __future__ import annotations

from .result import Result
from .scenario import Scenario


def _exudyn(scenario: Scenario) -> Result:
    from .exudyn_engine import run_exudyn

    return run_exudyn(scenario)


ENGINES = {"exudyn": _exudyn}


def run(scenario: Scenario, engine: str = "exudyn") -> Result:
    """Simulate a scenario; returns its ``Result``."""
    if engine not in ENGINES:
        raise ValueError(f"unknown engine {engine!r}; valid: {sorted(ENGINES)}")
    return ENGINES[engine](scenario)
