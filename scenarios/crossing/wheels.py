"""The tyres of all vehicle passes, laid out for the contact kernel.

An engine chooses how the vehicles' coordinates are laid out in its state vector:

- ``"linear"``: each vehicle's generalized coordinates (``VehicleModel.coordinates``),
  pass after pass (the reference engine's linear vehicle equations);
- ``"tyre-nodes"``: the 6 rigid-body node coordinates (x, y, z, rx, ry, rz) of each body that
  carries tyres (``VehicleModel.tyre_bodies``), pass after pass (the Exudyn engine, whose
  coupling object acts on those nodes).

Either way ``Wheels.B`` maps the vehicle coordinates to each tyre's axle displacement.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..road.paths import path_of
from .scenario import initial_speed

LAYOUTS = ("linear", "tyre-nodes")


@dataclass(frozen=True, eq=False)
class Wheels:
    """All tyres of all passes: names, tyre constants, static loads [N], kinematics, and
    the rows mapping vehicle coordinates to each tyre's axle displacement.

    Attributes
    ----------
    names : tuple of str
        ``"<pass>.<tyre>"``, the stem of each wheel's channels.
    stiffness, damping : (n_wheels,) arrays
        Tyre constants [N/m], [N s/m].
    static_load : (n_wheels,) array
        Static wheel load on rigid ground [N], compression positive.
    x0, velocity, y : (n_wheels,) arrays
        Position along the bridge at t = 0 [m], signed speed dx/dt at t = 0 [m/s], lateral
        position [m].
    track : tuple of str
        Road track (``"left"``/``"right"``) or wheel path each tyre reads
        (``scenarios.road.paths.path_of``).
    B : (n_wheels, n_vehicle_coordinates) array
        Axle displacement (up) per vehicle coordinate, in the chosen layout.
    coupling : tuple of (pass name, tuple of body names)
        Per pass, the bodies whose coordinates enter B (``"tyre-nodes"`` layout).
    """

    names: tuple[str, ...]
    stiffness: np.ndarray
    damping: np.ndarray
    static_load: np.ndarray
    x0: np.ndarray
    velocity: np.ndarray
    y: np.ndarray
    track: tuple[str, ...]
    B: np.ndarray
    coupling: tuple[tuple[str, tuple[str, ...]], ...]
    layout: str
    motions: tuple = ()  # per wheel: (pass index, direction); with ``pass_motion`` for varying speed
    pass_motion: object = None  # (pass index, times) -> (distance, speed, acceleration), or None
    models: tuple = ()  # per pass: (pass name, VehicleModel)

    @property
    def varying_speed(self) -> bool:
        return self.pass_motion is not None

    def kinematics(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position x [m], signed speed dx/dt [m/s] and acceleration [m/s^2] along the bridge of
        every wheel at ``times`` [s], arrays (n_t, n_wheels)."""
        times = np.asarray(times, float)
        if self.pass_motion is None:
            x = self.x0[None, :] + self.velocity[None, :] * times[:, None]
            return x, np.broadcast_to(self.velocity, x.shape), np.zeros_like(x)
        x = np.empty((len(times), len(self.names)))
        v, a = np.empty_like(x), np.empty_like(x)
        cache = {}
        for j, (k, direction) in enumerate(self.motions):
            if k not in cache:
                cache[k] = self.pass_motion(k, times)
            s, sd, sdd = cache[k]
            x[:, j] = self.x0[j] + direction * s
            v[:, j], a[:, j] = direction * sd, direction * sdd
        return x, v, a


def build_wheels(scenario, deck, layout: str, vehicles) -> Wheels:
    """The wheels of every pass of ``scenario`` on the deck ``deck`` (a ``DeckInterpolator``);
    ``vehicles``: each pass's ``VehicleModel`` (``Prepared.vehicles``).

    Raises ``ValueError`` naming the pass and tyre if a tyre is off the deck.
    """
    if layout not in LAYOUTS:
        raise ValueError(f"unknown vehicle coordinate layout {layout!r}; valid: {LAYOUTS}")
    names, k, c, W, x0, vel, ys, track, motions = [], [], [], [], [], [], [], [], []
    row_entries = []
    offset = 0
    coupling = []
    lo, hi = deck.y_range
    carriageway = scenario.bridge.carriageway  # between the barriers (BridgeModel.carriageway)
    for index, (p, model) in enumerate(zip(scenario.passes, vehicles, strict=True)):
        tyre_bodies = model.tyre_bodies
        coupling.append((p.name, tyre_bodies))
        loads = model.static_tyre_loads()
        if layout == "linear":
            rows = (
                [[(i, v) for i, v in enumerate(r) if v != 0.0] for r in model.tyre_rows()]
                if model.bodies
                else [[] for _ in model.tyres]
            )
            width = len(model.coordinates)
        else:
            rows = model.tyre_node_rows(tyre_bodies) if tyre_bodies else [[] for _ in model.tyres]
            width = 6 * len(tyre_bodies)
        x_start = scenario.start_position(p)
        y_centre = scenario.lateral_position(p)
        for t, load, row in zip(model.tyres, loads, rows, strict=True):
            y = y_centre + p.direction * t.y
            if not lo - 1e-9 <= y <= hi + 1e-9:
                raise ValueError(
                    f"VehiclePass {p.name!r}: tyre {t.name} at y = {y:.3f} m is off the deck "
                    f"(deck spans y = {lo:g} .. {hi:g} m); check lateral_position and the vehicle's width"
                )
            if carriageway is not None and not carriageway[0] - 1e-9 <= y <= carriageway[1] + 1e-9:
                raise ValueError(
                    f"VehiclePass {p.name!r}: tyre {t.name} at y = {y:.3f} m runs on the curb or barrier (the "
                    f"carriageway between them spans y = {carriageway[0]:g} .. {carriageway[1]:g} m); check "
                    "lateral_position (or lane) and the vehicle's width"
                )
            names.append(f"{p.name}.{t.name}")
            k.append(t.stiffness)
            c.append(t.damping)
            W.append(load)
            x0.append(x_start + p.direction * t.x)
            vel.append(p.direction * initial_speed(p))
            motions.append((index, p.direction))
            ys.append(y)
            track.append(_path(scenario.road, y, t.y, p.name, t.name))
            row_entries.append([(offset + i, v) for i, v in row])
        offset += width
    B = np.zeros((len(names), offset))
    for w, entries in enumerate(row_entries):
        for i, v in entries:
            B[w, i] += v
    return Wheels(
        tuple(names),
        np.array(k),
        np.array(c),
        np.array(W),
        np.array(x0),
        np.array(vel),
        np.array(ys),
        tuple(track),
        B,
        tuple(coupling),
        layout,
        tuple(motions),
        _pass_motion(scenario) if any(p.speed.varies for p in scenario.passes) else None,
        tuple((p.name, model) for p, model in zip(scenario.passes, vehicles, strict=True)),
    )


def _path(road, y: float, tyre_side: float, pass_name: str, tyre: str) -> str:
    """``path_of(road, y, tyre_side, ...)``, found once per road, lateral position and side (kept in
    the frozen road's ``__dict__``: a traffic stream's tyres run at a few lateral positions, window
    after window); a tyre off every path raises ``path_of``'s error naming it."""
    kept = road.__dict__.setdefault("_paths_of", {})
    key = (float(y), tyre_side < 0)
    if key not in kept:
        kept[key] = path_of(road, y, tyre_side, f"VehiclePass {pass_name!r}: tyre {tyre}")
    return kept[key]


def _pass_motion(scenario):
    """(pass index, times) -> the pass's distance, speed and acceleration (``Scenario.motion``)."""
    passes = scenario.passes
    return lambda k, times: scenario.motion(passes[k], times)


def check_road(road, wheels: Wheels, end_time: float) -> None:
    """Every tyre stays on the road profile for the whole run, or ``ValueError`` naming it."""
    lo, hi = road.x_range
    x_last = wheels.kinematics(np.array([end_time]))[0][0]
    for name, a, b in zip(wheels.names, wheels.x0, x_last, strict=True):
        if min(a, b) < lo or max(a, b) > hi:
            raise ValueError(
                f"tyre {name} travels over x = {min(a, b):.2f} .. {max(a, b):.2f} m but the road profile covers "
                f"{lo:g} .. {hi:g} m; {road.lengthening_hint()}"
            )
