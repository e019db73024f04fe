"""``prepare(scenario, layout)``: everything an engine needs before its first step, built once.

The deck interpolation, the wheel layout, the run's time grid and the contact tables
(shape-function rows, road elevations and slopes per step and wheel) are made here and
nowhere else, so every engine integrates the same problem.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bridge_ffrf import validation as v
from bridge_ffrf.deck import DeckInterpolator

from ..road import PAPER_TREAD
from .contact import ContactTables
from .reuse import Reuse
from .scenario import Scenario, top_speed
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
    initial_vehicle : dict
        ``"<pass>.<body>.<dof>"`` -> the vehicle's coordinate at t = 0 [m or rad] (deviation
        from the flat-road equilibrium; see ``Scenario.vehicle_start``), every body DOF.
    vehicles : tuple of VehicleModel
        Each pass's vehicle model, in the order of ``scenario.passes``: built once, here, and
        read by the wheels, the engines and the channel builder.
    coordinates : tuple of str
        ``"<pass>.<body>.<dof>"`` of every body DOF, pass after pass: the vehicle coordinates of
        the ``"linear"`` layout in their order (and the body channels' stems).
    initial_rates : dict
        ``"<pass>.<body>.<dof>"`` -> the rate of that coordinate at t = 0 [m/s or rad/s]: zero but
        for the vehicles of ``Scenario.initial_state``.
    """

    scenario: Scenario
    deck: DeckInterpolator
    wheels: Wheels
    tables: ContactTables
    step_size: float
    n_steps: int
    initial_vehicle: dict
    vehicles: tuple
    coordinates: tuple[str, ...]
    initial_rates: dict

    @property
    def times(self) -> np.ndarray:
        """The run's time grid [s], (n_steps + 1,)."""
        return self.tables.times

    @property
    def end_time(self) -> float:
        return self.n_steps * self.step_size


#: A vehicle must take at least this many steps to cross the bridge: each step then moves
#: its wheels by at most 1 % of the bridge length, so the deck's shape functions, the road
#: and the bridge's response are sampled along the whole crossing.
MIN_STEPS_PER_CROSSING = 100


def prepare(
    scenario: Scenario, layout: str, modal_rows: bool = True, reuse: Reuse | None = None, kernels=None
) -> Prepared:
    """Build deck interpolation, wheels (``layout``: see ``scenarios.crossing.wheels``), the
    time grid and the contact tables of ``scenario``. ``modal_rows=False`` leaves the tables'
    mode-shape rows (``ContactTables.phi``: steps x wheels x modes) to be made on first use, for
    an engine that gathers them from the interpolation rows as it steps. ``reuse``: what runs
    before made that this one shares (``scenarios.crossing.reuse``). ``kernels``: the contact
    tables' per-point evaluations compiled (``ContactTables``; the compiled engine's
    ``scenarios.engines.table_kernels``), the same numbers.

    Refuses (``ValueError`` naming the quantity) probes off the deck, tyres off the road, a
    step too coarse for the crossing (``MIN_STEPS_PER_CROSSING``) and tables above the size
    limit; warns when the highest mode kept is above the Nyquist frequency of the step.
    """
    bridge = scenario.bridge
    deck = (
        DeckInterpolator(bridge)
        if reuse is None
        else reuse.get(("deck", id(bridge)), lambda: DeckInterpolator(bridge), (bridge,))
    )
    vehicles = tuple(p.vehicle.model() for p in scenario.passes)
    h = scenario.step_size
    length = deck.x_range[1] - deck.x_range[0]
    _check_probes(scenario, deck)
    for p in scenario.passes:
        speed = top_speed(p)
        steps = length / speed / h
        if steps < MIN_STEPS_PER_CROSSING:
            raise ValueError(
                f"VehiclePass {p.name!r}: at {speed:g} m/s with step_size {h:g} s the {length:g} m bridge is "
                f"crossed in {steps:.3g} steps, fewer than {MIN_STEPS_PER_CROSSING}; use step_size <= "
                f"{length / speed / MIN_STEPS_PER_CROSSING:.3g} s"
            )
    n_steps = int(round(scenario.end_time(vehicles=vehicles) / h))
    n_wheels = sum(len(model.tyres) for model in vehicles)
    v.size(
        "Scenario", "the contact tables (steps x wheels x modes)", (n_steps + 1) * n_wheels * scenario.bridge.n_modes
    )
    f_max = float(scenario.bridge.frequencies_hz[-1])
    if f_max > 0.5 / h:
        v.warn(
            f"the highest mode kept ({f_max:.4g} Hz) is above the Nyquist frequency of step_size {h:g} s "
            f"({0.5 / h:.4g} Hz): its response is aliased in every channel; use step_size <= {0.5 / f_max:.3g} s "
            "or fewer modes",
        )
    for p, model in zip(scenario.passes, vehicles, strict=True):  # their own frequencies on rigid ground
        f_vehicle = model.natural_frequencies_hz()
        if f_vehicle.size and f_vehicle.max() > 0.5 / h:
            v.warn(
                f"VehiclePass {p.name!r}: the vehicle's highest natural frequency ({f_vehicle.max():.4g} Hz) is "
                f"above the Nyquist frequency of step_size {h:g} s ({0.5 / h:.4g} Hz); check its masses and "
                f"stiffnesses, or use step_size <= {0.5 / f_vehicle.max():.3g} s",
            )
    _warn_shared_tracks(scenario)
    wheels = build_wheels(scenario, deck, layout, vehicles)
    check_road(scenario.road, wheels, n_steps * h)
    tables = ContactTables(scenario.bridge, scenario.road, wheels, h, n_steps, deck, modal_rows, reuse, kernels)
    handed = {} if scenario.initial_state is None else _handed_on(scenario, vehicles)
    initial = initial_vehicle(scenario, tables, vehicles, skip={k.split(".", 1)[0] for k in handed})
    coordinates = tuple(
        f"{p.name}.{b}.{d}" for p, model in zip(scenario.passes, vehicles, strict=True) for b, d in model.coordinates
    )
    rates = dict.fromkeys(coordinates, 0.0)
    if handed:
        initial.update({k: x for k, (x, _) in handed.items()})
        rates.update({k: r for k, (_, r) in handed.items()})
    return Prepared(scenario, deck, wheels, tables, h, n_steps, initial, vehicles, coordinates, rates)


def _handed_on(scenario: Scenario, vehicles) -> dict[str, tuple[float, float]]:
    """The vehicle coordinates and rates of ``Scenario.initial_state``, checked to hold every body
    DOF of each pass it names and nothing else (``ValueError`` naming the DOF)."""
    state = scenario.initial_state.vehicles
    for p, model in zip(scenario.passes, vehicles, strict=True):
        mine = {f"{p.name}.{b}.{d}" for b, d in model.coordinates}
        held = {k for k in state if k.split(".", 1)[0] == p.name}
        if held and held != mine:
            missing, extra = sorted(mine - held), sorted(held - mine)
            raise ValueError(
                f"Scenario.initial_state: pass {p.name!r} must be handed on with every body DOF of its vehicle "
                f"({sorted(mine)}); missing {missing}, not of this vehicle {extra}"
            )
    return dict(state)


def initial_vehicle(scenario: Scenario, tables: ContactTables, vehicles, skip=frozenset()) -> dict[str, float]:
    """Every vehicle's coordinates at t = 0: zero on a ``"flat"`` start; on a ``"profile"``
    start the static equilibrium on the road under its tyres, K y0 = R^T diag(k) r (K with the
    tyres, R the tyres' rows, r the road elevations under them at t = 0; the bridge at rest).
    ``skip``: names of passes whose coordinates are handed on (``Scenario.initial_state``): left out."""
    out: dict[str, float] = {}
    offset = 0
    for p, model in zip(scenario.passes, vehicles, strict=True):
        n_tyres = len(model.tyres)
        r = tables.r[0, offset : offset + n_tyres]
        offset += n_tyres
        if not model.bodies or p.name in skip:
            continue
        y0 = np.zeros(len(model.coordinates))
        if scenario.vehicle_start == "profile":
            _, _, K = model.matrices(tyres=True)
            k = np.array([t.stiffness for t in model.tyres])
            y0 = np.linalg.solve(K, model.tyre_rows().T @ (k * r))
        out.update({f"{p.name}.{b}.{d}": float(v) for (b, d), v in zip(model.coordinates, y0, strict=True)})
    return out


def _warn_shared_tracks(scenario: Scenario) -> None:
    """Warn when vehicles a lane apart read one two-track road: they see the same two profiles."""
    if scenario.road.path_y is not None or len(scenario.passes) < 2 or not np.any(scenario.road.elevation_grid):
        return  # wheel paths per lane, one vehicle, or no roughness to share (a smooth road)
    ys = sorted(scenario.lateral_position(p) for p in scenario.passes)
    if ys[-1] - ys[0] >= PAPER_TREAD:
        v.warn(
            f"the vehicles drive {ys[-1] - ys[0]:.2f} m apart but the road has two tracks that every vehicle reads "
            "by the side of its tyres: all see the same two profiles; give the road wheel paths per lane "
            "(Road.random(..., lanes=bridge.lanes))",
        )


def _check_probes(scenario: Scenario, deck: DeckInterpolator) -> None:
    (x0, x1), (y0, y1) = deck.x_range, deck.y_range
    tol = 1e-9 * max(1.0, abs(x1))
    for o in scenario.observe:
        if isinstance(o, tuple):
            name, x, y = o
            if not (x0 - tol <= x <= x1 + tol and y0 - tol <= y <= y1 + tol):
                raise ValueError(
                    f"Scenario.observe: probe {name!r} at (x = {x:g}, y = {y:g}) m is off the deck, which spans "
                    f"x = {x0:g} .. {x1:g} m, y = {y0:g} .. {y1:g} m"
                )
