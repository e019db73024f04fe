"""A crossing described as data: bridge, vehicle passes, road, step, duration, output.

Nothing here is read by one engine only: how an engine integrates (integrator, bridge form,
Newton tolerance) is that engine's options dataclass (``scenarios.engines``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from bridge_ffrf.modal import ModalBridge

from ..road import Road

DEFAULT_APPROACH_TIME = 0.5  # [s] of travel before the front axle reaches x = 0 (paper Fig. 12: entry at 0.5 s)
DEFAULT_TAIL = 0.5  # [s] of free vibration after the last axle leaves the bridge


@dataclass(frozen=True)
class VehiclePass:
    """One vehicle crossing at constant speed.

    Parameters
    ----------
    vehicle : Truck8DOF, QuarterCar, SprungMass or MovingForce
    speed : float
        [m/s], > 0.
    lateral_position : float
        y of the vehicle's centreline on the deck [m] (0 = bridge centreline, + left).
    start_position : float, optional
        x of the front axle at t = 0 [m]; default ``-DEFAULT_APPROACH_TIME * speed``
        (x = 0 is the A1 joint for direction +1, the far end for direction -1).
    direction : int
        +1 drives towards increasing x (A1 -> A2), -1 the other way.
    name : str
        Prefix of its channels ("truck" -> "truck.axle1_left.load").
    """

    vehicle: Any
    speed: float
    lateral_position: float = 0.0
    start_position: float | None = None
    direction: int = 1
    name: str = "vehicle"

    def __post_init__(self) -> None:
        if not (isinstance(self.speed, (int, float)) and math.isfinite(self.speed) and self.speed > 0):
            raise ValueError(f"VehiclePass.speed must be positive [m/s], got {self.speed!r}")
        if self.direction not in (1, -1):
            raise ValueError(f"VehiclePass.direction must be +1 or -1, got {self.direction!r}")
        if not math.isfinite(self.lateral_position):
            raise ValueError(f"VehiclePass.lateral_position must be finite, got {self.lateral_position!r}")
        if not hasattr(self.vehicle, "model"):
            raise ValueError(
                f"VehiclePass.vehicle must be a vehicle from `vehicles`, got {type(self.vehicle).__name__}"
            )
        if "." in self.name or not self.name:
            raise ValueError(f"VehiclePass.name must be non-empty without '.', got {self.name!r}")


@dataclass(frozen=True, eq=False)
class Scenario:
    """Everything a run needs.

    Parameters
    ----------
    bridge : ModalBridge
    road : Road
    passes : sequence of VehiclePass
    step_size : float
        [s], > 0.
    duration : float, optional
        [s]; default: until the last axle of the last vehicle has left the bridge, plus ``tail``.
    tail : float
        Free-vibration time after the last vehicle has left [s].
    observe : sequence
        Deck node names ("Node11", "V1"), bearing names ("A1_G1"), or (name, x, y) probes.
        Every wheel's load is always recorded.
    tyre_lift_off : bool
        No tensile contact force: a tyre that would pull on the road carries zero load.
    metadata : dict
        Free-form labels copied into the result's metadata (e.g. ``{"case": "PIN-WO-B"}``).
    """

    bridge: ModalBridge
    road: Road
    passes: tuple[VehiclePass, ...]
    step_size: float = 1e-3
    duration: float | None = None
    tail: float = DEFAULT_TAIL
    observe: tuple = ()
    tyre_lift_off: bool = True
    metadata: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "passes", tuple(self.passes))
        object.__setattr__(self, "observe", tuple(tuple(o) if isinstance(o, list) else o for o in self.observe))
        if not self.passes:
            raise ValueError("Scenario.passes must hold at least one VehiclePass")
        names = [p.name for p in self.passes]
        if len(set(names)) != len(names):
            raise ValueError(f"VehiclePass names must be unique, got {names}")
        if not (math.isfinite(self.step_size) and self.step_size > 0):
            raise ValueError(f"Scenario.step_size must be positive [s], got {self.step_size!r}")
        if self.duration is not None and not (math.isfinite(self.duration) and self.duration > self.step_size):
            raise ValueError(f"Scenario.duration must exceed the step size [s], got {self.duration!r}")
        if not (math.isfinite(self.tail) and self.tail >= 0):
            raise ValueError(f"Scenario.tail must be >= 0 [s], got {self.tail!r}")
        object.__setattr__(self, "metadata", dict(self.metadata))  # our own copy: the caller's dict stays theirs
        for o in self.observe:
            if isinstance(o, str):
                if o not in self.bridge.bearing_names:
                    self.bridge.node_index(o)  # raises with suggestions
            elif not (isinstance(o, tuple) and len(o) == 3 and isinstance(o[0], str)):
                raise ValueError(f"observe entries are node or bearing names or (name, x, y) probes, got {o!r}")

    def with_(self, **changes) -> Scenario:
        """A copy with some fields replaced (``scenario.with_(step_size=5e-4)``)."""
        return dataclasses.replace(self, **changes)

    def start_position(self, p: VehiclePass) -> float:
        return -DEFAULT_APPROACH_TIME * p.speed if p.start_position is None else float(p.start_position)

    def end_time(self, bridge_length: float) -> float:
        """Duration [s] of the run."""
        if self.duration is not None:
            return float(self.duration)
        t_last = 0.0
        for p in self.passes:
            xs = [t.x for t in p.vehicle.model().tyres]
            rear = min(xs) if xs else 0.0
            travel = (
                (bridge_length - self.start_position(p) - rear) if p.direction == 1 else (self.start_position(p) - rear)
            )
            t_last = max(t_last, travel / p.speed)
        return t_last + self.tail
