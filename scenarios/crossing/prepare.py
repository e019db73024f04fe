"""``prepare(scenario, layout)``: everything an engine needs before its first step, built once.

The deck interpolation, the wheel layout, the run's time grid and the contact tables
(shape-function rows, road elevations and slopes per step and wheel) are made here and
nowhere else, so every engine integrates the same problem.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bridge_ffrf.deck import DeckInterpolator

from .contact import ContactTables
from .scenario import Scenario
from .wheels import Wheels, build_wheels, check_road


@dataclass(frozen=True, eq=False)
class Prepared:
    """A scenario made ready to integrate.

    Attributes
    ----------
    scenario : Scenario
    deck : DeckInterpolator
    wheels : Wheels
        In the layout the engine asked for.
    tables : ContactTables
        The shared contact kernel on the run's time grid.
    step_size : float
        [s]
    n_steps : int
        Steps of the run; the grid is ``step_size * (0 .. n_steps)``.
    """

    scenario: Scenario
    deck: DeckInterpolator
    wheels: Wheels
    tables: ContactTables
    step_size: float
    n_steps: int

    @property
    def times(self) -> np.ndarray:
        """The run's time grid [s], (n_steps + 1,)."""
        return self.tables.times

    @property
    def end_time(self) -> float:
        return self.n_steps * self.step_size


def prepare(scenario: Scenario, layout: str) -> Prepared:
    """Build deck interpolation, wheels (``layout``: see ``scenarios.crossing.wheels``), the
    time grid and the contact tables of ``scenario``; checks every tyre stays on the road."""
    deck = DeckInterpolator(scenario.bridge)
    h = scenario.step_size
    n_steps = int(round(scenario.end_time(deck.x_range[1] - deck.x_range[0]) / h))
    wheels = build_wheels(scenario, deck, layout)
    check_road(scenario.road, wheels, n_steps * h)
    tables = ContactTables(scenario.bridge, scenario.road, wheels, h, n_steps, deck)
    return Prepared(scenario, deck, wheels, tables, h, n_steps)
