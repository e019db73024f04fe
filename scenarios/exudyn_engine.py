"""Run a ``Scenario`` in Exudyn: modal bridge + vehicles + the contact user functions."""

from __future__ import annotations

import platform
import time as _time

import numpy as np

from bridge_ffrf.deck import DeckInterpolator
from bridge_ffrf.exudyn_body import add_modal_bridge

from .contact import ContactTables, Wheels
from .integrators import get_integrator
from .result import Result
from .scenario import Scenario

_EXUDYN_WORLD_SPACING = 50.0  # [m] between vehicles' frames in Exudyn's world (cosmetic)


class SolverError(RuntimeError):
    """The time integration failed (Newton did not converge, or an explicit method blew up)."""


def build_wheels(scenario: Scenario, layout: str = "exudyn") -> tuple[Wheels, list[tuple[int, list[str]]]]:
    """The tyres of all passes, and per pass the bodies whose nodes enter the coupling.

    ``layout="exudyn"``: vehicle coordinates are the 6 coordinates of each tyre-carrying
    body's Exudyn node; ``"linear"``: the linear model's generalized coordinates
    (``VehicleModel.coordinates``), pass after pass.
    """
    from vehicles.exudyn_build import tyre_coordinate_rows

    deck = DeckInterpolator(scenario.bridge)
    names, k, c, W, x0, vel, ys, track = [], [], [], [], [], [], [], []
    row_entries = []
    offset = 0
    coupling = []
    for p_index, p in enumerate(scenario.passes):
        model = p.vehicle.model()
        tyre_bodies = [b.name for b in model.bodies if any(t.body == b.name for t in model.tyres)]
        coupling.append((p_index, tyre_bodies))
        loads = model.static_tyre_loads()
        if layout == "linear":
            rows = (
                [[(i, v) for i, v in enumerate(r) if v != 0.0] for r in model.tyre_rows()]
                if model.bodies
                else [[] for _ in model.tyres]
            )
            width = len(model.coordinates)
        else:
            rows = tyre_coordinate_rows(model, tyre_bodies) if tyre_bodies else [[] for _ in model.tyres]
            width = 6 * len(tyre_bodies)
        x_start = scenario.start_position(p)
        for t, load, row in zip(model.tyres, loads, rows, strict=True):
            names.append(f"{p.name}.{t.name}")
            k.append(t.stiffness)
            c.append(t.damping)
            W.append(load)
            x0.append(x_start + p.direction * t.x)
            vel.append(p.direction * p.speed)
            y = p.lateral_position + p.direction * t.y
            lo, hi = deck.y_range
            if not lo - 1e-9 <= y <= hi + 1e-9:
                raise ValueError(
                    f"VehiclePass {p.name!r}: tyre {t.name} at y = {y:.3f} m is off the deck "
                    f"(deck spans y = {lo:g} .. {hi:g} m); check lateral_position and the vehicle's width"
                )
            ys.append(y)
            track.append("right" if t.y < 0 else "left")
            row_entries.append([(offset + i, v) for i, v in row])
        offset += width
    B = np.zeros((len(names), offset))
    for w, entries in enumerate(row_entries):
        for i, v in entries:
            B[w, i] += v
    wheels = Wheels(
        tuple(names), np.array(k), np.array(c), np.array(W), np.array(x0), np.array(vel), np.array(ys), tuple(track), B
    )
    return wheels, coupling


def check_road(scenario: Scenario, wheels: Wheels, end_time: float) -> None:
    lo, hi = scenario.road.x_range
    x_first = wheels.x0
    x_last = wheels.x0 + wheels.velocity * end_time
    for name, a, b in zip(wheels.names, x_first, x_last, strict=True):
        if min(a, b) < lo or max(a, b) > hi:
            raise ValueError(
                f"tyre {name} travels over x = {min(a, b):.2f} .. {max(a, b):.2f} m but the road profile covers "
                f"{lo:g} .. {hi:g} m; lengthen the road (Road.paper(start=..., length=...)) or shorten the run"
            )


def run_exudyn(scenario: Scenario) -> Result:
    import exudyn as exu
    from exudyn.itemInterface import ObjectGenericODE2, SensorNode

    from vehicles.exudyn_build import add_vehicle

    modal = scenario.bridge
    integ = get_integrator(scenario.integrator)
    h = scenario.step_size
    deck = DeckInterpolator(modal)
    bridge_length = deck.x_range[1] - deck.x_range[0]
    end_time = scenario.end_time(bridge_length)
    n_steps = int(round(end_time / h))
    wheels, coupling = build_wheels(scenario)
    check_road(scenario, wheels, n_steps * h)
    tables = ContactTables(modal, scenario.road, wheels, h, n_steps)

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    bridge = add_modal_bridge(mbs, modal, scenario.bridge_form)
    coupling_nodes = [bridge.modal_node]
    vehicle_nodes: list[tuple[str, str, int]] = []
    for p_index, tyre_bodies in coupling:
        p = scenario.passes[p_index]
        model = p.vehicle.model()
        if not model.bodies:
            continue
        handle = add_vehicle(mbs, model, p.name, origin=(-_EXUDYN_WORLD_SPACING * (p_index + 1), 0.0))
        for b in tyre_bodies:
            coupling_nodes.append(handle.body_nodes[b])
            vehicle_nodes.append((p.name, b, handle.body_nodes[b]))
    m = modal.n_modes
    lift = scenario.tyre_lift_off

    def force(mbs_, t, item, qc, qc_t):
        qc = np.asarray(qc)
        qc_t = np.asarray(qc_t)
        fq, fy = tables.generalized_forces(t, qc[:m], qc_t[:m], qc[m:], qc_t[m:], lift)
        return np.concatenate([fq, fy])

    def jacobian(mbs_, t, item, qc, qc_t, f_q, f_dq):
        qc = np.asarray(qc)
        qc_t = np.asarray(qc_t)
        return tables.jacobian(t, qc[:m], qc_t[:m], qc[m:], qc_t[m:], lift, f_q, f_dq)

    # an empty sparse mass matrix: the coupling adds forces only (a dense zero matrix costs every step)
    mbs.AddObject(
        ObjectGenericODE2(
            nodeNumbers=coupling_nodes,
            massMatrix=exu.MatrixContainer(),
            forceUserFunction=force,
            jacobianUserFunction=jacobian,
        )
    )
    ovt = exu.OutputVariableType
    sensors = {
        key: mbs.AddSensor(SensorNode(nodeNumber=bridge.modal_node, outputVariableType=v, storeInternal=True))
        for key, v in (("q", ovt.Coordinates), ("dq", ovt.Coordinates_t), ("ddq", ovt.Coordinates_tt))
    }
    vsensors = [
        tuple(
            mbs.AddSensor(SensorNode(nodeNumber=node, outputVariableType=v, storeInternal=True))
            for v in (ovt.Coordinates, ovt.Coordinates_t, ovt.Coordinates_tt)
        )
        for _, _, node in vehicle_nodes
    ]
    mbs.Assemble()

    s = exu.SimulationSettings()
    s.timeIntegration.numberOfSteps = n_steps
    s.timeIntegration.endTime = n_steps * h
    s.solution.file.write = False  # Exudyn writes solution/ into the cwd otherwise
    s.solution.sensors.writePeriod = h * 0.5  # every step
    s.solution.file.writeInitialValues = True
    s.timeIntegration.verboseMode = 0
    s.show.computationTime = False
    s.show.statistics = False
    s.timeIntegration.adaptiveStep = False  # fixed steps: the contact tables live on this grid
    s.timeIntegration.newton.useModifiedNewton = True
    s.timeIntegration.newton.relativeTolerance = scenario.newton_tolerance
    s.timeIntegration.newton.absoluteTolerance = 1e-10
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    integ.configure(s)
    solver = getattr(exu.DynamicSolverType, integ.solver)
    wall = _time.perf_counter()
    cause = ""
    try:
        ok = mbs.SolveDynamic(s, solverType=solver)
    except Exception as err:  # Exudyn raises SolverError on Newton failure and on refused models
        ok, cause = False, f": {err}"
    wall = _time.perf_counter() - wall
    data = {k: mbs.GetSensorStoredData(v) for k, v in sensors.items()}
    t = data["q"][:, 0]
    finite = np.all(np.isfinite(data["q"]), axis=1)
    if not ok or len(t) < n_steps + 1 or not finite.all():
        good = t[finite] if len(t) else np.zeros(1)
        t_fail = float(good[-1]) + h if len(good) else 0.0
        raise SolverError(
            f"{integ.name}: time integration failed at t = {t_fail:.6g} s (step {int(round(t_fail / h))} of "
            f"{n_steps}, step size {h:g} s){cause}; try a smaller step_size or another integrator"
        )
    q, dq, ddq = (data[k][: n_steps + 1, 1:] for k in ("q", "dq", "ddq"))
    t = t[: n_steps + 1]
    series = [[mbs.GetSensorStoredData(k)[: n_steps + 1, 1:] for k in triple] for triple in vsensors]
    y, dy, ddy = (np.hstack([s_[i] for s_ in series]) if series else np.zeros((len(t), 0)) for i in range(3))
    columns = _vehicle_columns(scenario, vehicle_nodes)
    return make_result(
        scenario,
        tables,
        t,
        q,
        dq,
        ddq,
        y,
        dy,
        ddy,
        columns,
        wall,
        integ.name,
        {"engine": "exudyn", "exudyn": exu.__version__},
    )


_COORDINATE = {"z": 2, "rx": 3, "ry": 4}


def _vehicle_columns(scenario, vehicle_nodes) -> list[tuple[str, str, int]]:
    """(channel stem, unit, column in y) of each vehicle DOF, Exudyn node layout."""
    out = []
    for k, (pname, body, _) in enumerate(vehicle_nodes):
        p = next(p for p in scenario.passes if p.name == pname)
        b = next(b for b in p.vehicle.model().bodies if b.name == body)
        out += [(f"{pname}.{body}.{d}", "m" if d == "z" else "rad", 6 * k + _COORDINATE[d]) for d in b.dofs]
    return out


def linear_vehicle_columns(scenario) -> list[tuple[str, str, int]]:
    """The same for the linear-model layout (reference engine)."""
    out, offset = [], 0
    for p in scenario.passes:
        coords = p.vehicle.model().coordinates
        out += [(f"{p.name}.{b}.{d}", "m" if d == "z" else "rad", offset + i) for i, (b, d) in enumerate(coords)]
        offset += len(coords)
    return out


def make_result(
    scenario, tables, t, q, dq, ddq, y, dy, ddy, vehicle_columns, wall, integrator_name, engine: dict
) -> Result:
    """Named channels from state histories: shared by every engine."""
    modal = scenario.bridge
    channels, units = {}, {}
    for o in scenario.observe:
        if isinstance(o, str) and o in modal.bearing_names:
            continue
        if isinstance(o, str):
            phi = modal.mode_shapes[modal.node_index(o), 2, :][None, :]
            name = o
        else:
            name, x, yy = o
            phi, _ = tables.deck.rows(np.array([x]), np.array([yy])).modal(modal.mode_shapes)
        for quantity, series, unit in (
            ("displacement", q, "m"),
            ("velocity", dq, "m/s"),
            ("acceleration", ddq, "m/s^2"),
        ):
            channels[f"{name}.{quantity}"] = -(series @ phi[0])  # downward positive
            units[f"{name}.{quantity}"] = unit
    for stem, unit, col in vehicle_columns:  # vehicle DOFs: upward / right-handed positive
        channels[f"{stem}.displacement"], units[f"{stem}.displacement"] = y[:, col], unit
        channels[f"{stem}.acceleration"], units[f"{stem}.acceleration"] = ddy[:, col], f"{unit}/s^2"
    loads = tables.loads_history(q, dq, y, dy, scenario.tyre_lift_off)
    for j, wname in enumerate(tables.wheels.names):
        channels[f"{wname}.load"] = loads[:, j]
        units[f"{wname}.load"] = "N"
    direct_nodes = np.unique(modal.reaction_direct_node[modal.reaction_direct_node >= 0])
    nodal = tables.nodal_vertical_forces(loads, direct_nodes) if len(direct_nodes) else None
    # quasi-static state: the static wheel loads at each instant, the bridge at rest under them
    static_loads = np.broadcast_to(tables.wheels.static_load, loads.shape)
    q_static = -np.einsum("twm,tw->tm", tables.phi, static_loads) / modal.omega**2
    nodal_static = tables.nodal_vertical_forces(static_loads, direct_nodes) if len(direct_nodes) else None
    for b, bname in enumerate(modal.bearing_names):
        r = modal.reaction_static[b, 2] + q @ modal.reaction_modal[b, 2, :]
        rs = modal.reaction_static[b, 2] + q_static @ modal.reaction_modal[b, 2, :]
        d = modal.reaction_direct_node[b, 2]
        if d >= 0:
            col = int(np.searchsorted(direct_nodes, d))
            r = r - nodal[:, col]
            rs = rs - nodal_static[:, col]
        channels[f"{bname}.reaction"] = r
        channels[f"{bname}.reaction_quasistatic"] = rs
        units[f"{bname}.reaction"] = units[f"{bname}.reaction_quasistatic"] = "N"
    import scipy

    meta = {
        "engine": engine["engine"],
        "integrator": integrator_name,
        "step_size": scenario.step_size,
        "n_steps": len(t) - 1,
        "bridge": {"name": modal.name, "n_modes": modal.n_modes, **modal.metadata},
        "bridge_form": scenario.bridge_form,
        "road": scenario.road.description,
        "passes": [_describe_pass(p, scenario) for p in scenario.passes],
        "tyre_lift_off": scenario.tyre_lift_off,
        "newton_tolerance": scenario.newton_tolerance,
        "wall_time_s": wall,
        "versions": {
            **{k: v for k, v in engine.items() if k != "engine"},
            "numpy": np.__version__,
            "scipy": scipy.__version__,
            "python": platform.python_version(),
        },
    }
    return Result(t, channels, units, meta)


def _describe_pass(p, scenario) -> dict:
    import dataclasses

    return {
        "name": p.name,
        "vehicle": type(p.vehicle).__name__,
        "parameters": dataclasses.asdict(p.vehicle),
        "speed": p.speed,
        "lateral_position": p.lateral_position,
        "start_position": scenario.start_position(p),
        "direction": p.direction,
    }
