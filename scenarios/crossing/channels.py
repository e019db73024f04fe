"""The one channel builder: named channels with units from the states an engine returns.

Channel names, units and signs (the same for every engine):

- ``<point>.displacement|velocity|acceleration`` [m, m/s, m/s^2]: deck points (node names or
  (name, x, y) probes), vertical, **downward positive**;
- ``<vehicle>.<body>.<z|rx|ry>.displacement|acceleration`` [m or rad, m/s^2 or rad/s^2]:
  every body DOF of every vehicle, deviation from static equilibrium, upward and
  right-handed positive;
- ``<vehicle>.<tyre>.load`` [N]: tyre force on the road, compression positive;
- ``<vehicle>.<tyre>.contact`` [-]: 1 while the tyre touches the road, 0 while it is airborne
  (lift-off; always 1 when ``Scenario.tyre_lift_off`` is False, the tyre then pulls instead);
- ``<bearing>.reaction`` [N]: vertical force on the bridge, upward positive, self-weight
  included; ``<bearing>.reaction_quasistatic`` [N]: the same with the static wheel loads at
  their current positions and the bridge at rest (subtract it for the dynamic component);
- ``<footing>.footing_force[_quasistatic]`` [N], ``<footing>.footing_moment[_quasistatic]`` [N*m]:
  what each footing exerts on the soil (``scenarios.crossing.footing_channels``);
- ``modal.<k>.displacement|acceleration`` [m kg^0.5, m kg^0.5/s^2]: the bridge's modal
  coordinates (k = 1 ... n_modes, mass-normalised shapes), only with ``Scenario.record_modal``.
"""

from __future__ import annotations

import copy
import dataclasses
import platform
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy

from bridge_ffrf import validation

from .channel_names import (  # noqa: F401  (body_channel_stems, all_channels: named here too)
    MODAL_UNIT,
    all_channels,
    body_channel_stems,
    expected_channels,
    reaction_units,
    varying_speed,
)
from .footing_channels import add_footing_channels
from .forces import add_force_channels
from .prepare import Prepared
from .result import Result
from .state import State


@dataclass(frozen=True, eq=False)
class States:
    """What an engine hands to ``make_result``.

    Attributes
    ----------
    time : (n_t,) array
        [s], the prepared grid.
    q, dq, ddq : (n_t, n_modes) arrays
        Modal coordinates and their rates.
    y, dy : (n_t, n_vehicle_coordinates) arrays
        Vehicle coordinates in the layout of ``prepared.wheels`` (for the wheel loads).
    bodies : mapping "<vehicle>.<body>.<dof>" -> (displacement, acceleration)
        Every vehicle body DOF, (n_t,) arrays each [m or rad, m/s^2 or rad/s^2].
    loads : (n_t, n_wheels) array, optional
        The wheel loads [N] an engine's compiled transcription of the contact kernel computed
        while stepping (the compiled engine); default: ``ContactTables.loads_history`` of the states.
    """

    time: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    y: np.ndarray
    dy: np.ndarray
    bodies: Mapping[str, tuple[np.ndarray, np.ndarray]]
    loads: np.ndarray | None = None


@dataclass(frozen=True)
class RunRecord:
    """How an engine ran: its name, integrator label, options, versions and wall time [s]."""

    engine: str
    integrator: str
    options: Mapping[str, Any]
    versions: Mapping[str, str] = field(default_factory=dict)
    wall_time_s: float = 0.0
    extra: Mapping[str, Any] = field(default_factory=dict)


def linear_body_states(prepared: Prepared, y: np.ndarray, ddy: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Body DOF histories from vehicle coordinates in the ``"linear"`` layout (``prepared.coordinates``)."""
    return {stem: (y[:, i], ddy[:, i]) for i, stem in enumerate(prepared.coordinates)}


def make_result(prepared: Prepared, states: States, record: RunRecord) -> Result:
    """Named channels (see the module docstring) and metadata from an engine's states: every
    channel, or those of ``Scenario.channels`` (the groups none of them is in are not computed)."""
    scenario = prepared.scenario
    modal = scenario.bridge
    tables = prepared.tables
    q, dq, ddq = states.q, states.dq, states.ddq
    expected = list(prepared.coordinates)
    if sorted(states.bodies) != sorted(expected):
        raise RuntimeError(
            f"engine {record.engine!r} returned body states {sorted(states.bodies)}, expected {expected}"
        )
    chosen = None if scenario.channels is None else frozenset(scenario.channels)
    wanted = (lambda names: True) if chosen is None else (lambda names: not chosen.isdisjoint(names))
    channels, units = {}, {}
    _add_points(prepared, states, wanted, channels, units)
    keep = (lambda name: True) if chosen is None else chosen.__contains__  # a channel not chosen: not made
    for stem in expected:  # vehicle DOFs: upward / right-handed positive
        unit = "m" if stem.endswith(".z") else "rad"
        disp, acc = states.bodies[stem]
        for name, x, u in ((f"{stem}.displacement", disp, unit), (f"{stem}.acceleration", acc, f"{unit}/s^2")):
            if keep(name):
                channels[name], units[name] = x, u
    loads = states.loads
    if loads is None:
        loads = tables.loads_history(q, dq, states.y, states.dy, scenario.tyre_lift_off)
    contact = (loads > 0.0) if scenario.tyre_lift_off else np.ones_like(loads, dtype=bool)
    for j, wname in enumerate(tables.wheels.names):
        if keep(f"{wname}.load"):
            channels[f"{wname}.load"], units[f"{wname}.load"] = loads[:, j], "N"
        if keep(f"{wname}.contact"):
            channels[f"{wname}.contact"], units[f"{wname}.contact"] = contact[:, j].astype(float), "-"
    _warn_lift_off(tables.wheels.names, states.time, contact)
    if wanted(reaction_units(scenario)):
        _add_reactions(modal, tables, (q, dq, ddq), loads, channels, units)
    add_force_channels(prepared, q, loads, channels, units, chosen)
    if scenario.record_modal:
        for k in range(modal.n_modes):
            channels[f"modal.{k + 1}.displacement"], units[f"modal.{k + 1}.displacement"] = q[:, k], MODAL_UNIT
            channels[f"modal.{k + 1}.acceleration"], units[f"modal.{k + 1}.acceleration"] = (
                ddq[:, k],
                f"{MODAL_UNIT}/s^2",
            )
    if chosen is not None:
        channels = {c: x for c, x in channels.items() if c in chosen}
        units = {c: u for c, u in units.items() if c in chosen}
    promised = expected_channels(scenario, prepared.vehicles)
    if units != promised:  # the promise every engine keeps (and metrics rely on)
        raise RuntimeError(f"channels differ from expected_channels: {sorted(set(units) ^ set(promised))}")
    meta = {
        "engine": record.engine,
        "integrator": record.integrator,
        "engine_options": dict(record.options),
        "step_size": scenario.step_size,
        "n_steps": len(states.time) - 1,
        "bridge": {"name": modal.name, "n_modes": modal.n_modes, "modes_up_to_hz": float(modal.frequencies_hz[-1]),
                   **modal.metadata, **modal.deck_description()},
        "road": scenario.road.description,
        "passes": [describe_pass(p, scenario) for p in scenario.passes],
        "tyre_lift_off": scenario.tyre_lift_off,
        "vehicle_start": scenario.vehicle_start,
        **({"forces": list(scenario.forces), "force_method": scenario.force_method} if scenario.forces else {}),
        "static_wheel_loads": {
            n: float(w) for n, w in zip(tables.wheels.names, tables.wheels.static_load, strict=True)
        },
        "labels": dict(scenario.metadata),
        "wall_time_s": record.wall_time_s,
        "versions": {
            **record.versions,
            "numpy": np.__version__,
            "scipy": scipy.__version__,
            "python": platform.python_version(),
        },
        **record.extra,
    }
    return Result(states.time, channels, units, meta, _final_state(prepared, states))


def _add_points(prepared: Prepared, states: States, wanted, channels: dict, units: dict) -> None:
    """The observed deck points' displacement, velocity and acceleration (downward positive),
    if ``wanted`` (a test on channel names) wants any of them."""
    modal, scenario = prepared.scenario.bridge, prepared.scenario
    points = []  # (name, mode-shape row) of every observed deck point
    for o in scenario.observe:
        if isinstance(o, str) and o in modal.bearing_names:
            continue
        if isinstance(o, str):
            phi = modal.mode_shapes[modal.node_index(o), 2, :][None, :]
            name = o
        else:
            name, x, yy = o
            phi, _ = prepared.deck.rows(np.array([x]), np.array([yy])).modal(modal.mode_shapes)
        points.append((name, phi[0]))
    quantities = (
        ("displacement", states.q, "m"),
        ("velocity", states.dq, "m/s"),
        ("acceleration", states.ddq, "m/s^2"),
    )
    if not points or not wanted({f"{name}.{quantity}" for name, _ in points for quantity, _, _ in quantities}):
        return
    rows = np.column_stack([phi for _, phi in points])
    values = [-(series @ rows) for _, series, _ in quantities]  # downward positive; one pass per history
    for i, (name, _) in enumerate(points):
        for (quantity, _, unit), v in zip(quantities, values, strict=True):
            channels[f"{name}.{quantity}"] = v[:, i]
            units[f"{name}.{quantity}"] = unit


def _final_state(prepared: Prepared, states: States) -> State | None:
    """The state at the last step, when the states hold the linear vehicle coordinates."""
    if prepared.wheels.layout != "linear":
        return None
    vehicles = {stem: (float(states.y[-1, i]), float(states.dy[-1, i])) for i, stem in enumerate(prepared.coordinates)}
    return State.of_run(states.q[-1], states.dq[-1], vehicles, float(states.time[-1]))


class LiftOffWarning(UserWarning):
    """Tyres left the road during the run (the contact channels say when); expected at a bump."""


def _warn_lift_off(names, time: np.ndarray, contact: np.ndarray) -> None:
    """One warning naming every wheel that left the road: when first, and for what share of the run."""
    airborne = [
        f"{name} first at t = {time[np.argmax(~contact[:, j])]:.4g} s, airborne {100 * np.mean(~contact[:, j]):.3g} % "
        "of the run"
        for j, name in enumerate(names)
        if not contact[:, j].all()
    ]
    if airborne:
        validation.warn(
            "tyres lost contact with the road (lift-off; the '<wheel>.contact' channels say when): "
            + "; ".join(airborne),
            LiftOffWarning,
        )


def _add_reactions(modal, tables, states, loads, channels, units) -> None:
    """Total and quasi-static vertical reactions of every bearing [N], and what each footing
    passes to the soil (``footing_channels``); ``states``: (q, dq, ddq)."""
    q = states[0]
    add_footing_channels(modal, tables, *states, channels, units)
    direct_nodes = np.unique(modal.reaction_direct_node[modal.reaction_direct_node >= 0])
    nodal = tables.nodal_vertical_forces(loads, direct_nodes) if len(direct_nodes) else None
    # quasi-static state: the static wheel loads at each instant, the bridge at rest under them,
    # q_static = -sum_w W_w Phi_w / omega^2, projected on each bearing's modal reactions
    static_loads = np.broadcast_to(tables.wheels.static_load, loads.shape)
    static = tables.static_modal_response(-modal.reaction_modal[:, 2, :].T / modal.omega[:, None] ** 2)
    nodal_static = tables.nodal_vertical_forces(static_loads, direct_nodes) if len(direct_nodes) else None
    dynamic = q @ modal.reaction_modal[:, 2, :].T  # every bearing in one pass over the history
    for b, bname in enumerate(modal.bearing_names):
        r = modal.reaction_static[b, 2] + dynamic[:, b]
        rs = modal.reaction_static[b, 2] + static[:, b]
        d = modal.reaction_direct_node[b, 2]
        if d >= 0:
            col = int(np.searchsorted(direct_nodes, d))
            r = r - nodal[:, col]
            rs = rs - nodal_static[:, col]
        channels[f"{bname}.reaction"] = r
        channels[f"{bname}.reaction_quasistatic"] = rs
        units[f"{bname}.reaction"] = units[f"{bname}.reaction_quasistatic"] = "N"
    if tables.wheels.varying_speed:
        _add_longitudinal_reactions(modal, tables, q, loads, channels, units)


def _add_longitudinal_reactions(modal, tables, q, loads, channels, units) -> None:
    """Reactions along x of every bearing [N] (force of the bearing on the bridge), with the
    tyres' longitudinal forces that act straight on a bearing's fixed node taken off."""
    direct = modal.reaction_direct_node[:, 0]
    nodes = np.unique(direct[direct >= 0])
    nodal = tables.nodal_longitudinal_forces(loads, nodes) if len(nodes) else None
    dynamic = q @ modal.reaction_modal[:, 0, :].T
    for b, bname in enumerate(modal.bearing_names):
        r = modal.reaction_static[b, 0] + dynamic[:, b]
        if direct[b] >= 0:
            r = r - nodal[:, int(np.searchsorted(nodes, direct[b]))]
        channels[f"{bname}.reaction_x"], units[f"{bname}.reaction_x"] = r, "N"


def describe_pass(p, scenario) -> dict:
    """A vehicle pass as plain data (for metadata and manifests)."""
    out = {
        "name": p.name,
        "vehicle": type(p.vehicle).__name__,
        "parameters": vehicle_parameters(p.vehicle),
        "speed": p.speed.describe(),
        "lateral_position": p.lateral_position,
        "start_position": scenario.start_position(p),
        "direction": p.direction,
    }
    if p.lane is not None:  # only then: results of passes without a lane keep the description they had
        out["lane"] = p.lane
        out["y"] = scenario.lateral_position(p)
    return out


def vehicle_parameters(vehicle) -> dict:
    """``dataclasses.asdict(vehicle)``: of a frozen vehicle made once (kept in its ``__dict__``, which
    its fields, equality and hash do not see; a traffic stream describes each vehicle in every
    window it drives in) and handed out as a fresh copy, so no caller can change the kept one."""
    kept = getattr(vehicle, "__dict__", None)
    if kept is None or not vehicle.__dataclass_params__.frozen:
        return dataclasses.asdict(vehicle)
    if "_parameters" not in kept:
        kept["_parameters"] = dataclasses.asdict(vehicle)
    return _plain_copy(kept["_parameters"])


def _plain_copy(x):
    """A copy of what ``asdict`` makes: dicts, lists and tuples copied, numbers, strings and None as
    they are (immutable), anything else deep-copied (as ``asdict`` copies it)."""
    if isinstance(x, (bool, int, float, str, type(None))):
        return x
    if isinstance(x, dict):
        return {k: _plain_copy(y) for k, y in x.items()}
    if isinstance(x, list):
        return [_plain_copy(y) for y in x]
    if isinstance(x, tuple):
        items = (_plain_copy(y) for y in x)
        return type(x)(*items) if hasattr(x, "_fields") else type(x)(items)
    return copy.deepcopy(x)
