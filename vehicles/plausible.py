"""Magnitudes no road vehicle has: a mass, stiffness, damping or load off by many orders of
magnitude is a unit mistake (grams for kilograms, N/mm for N/m) or a typo in an exponent, and
it would reach the user as a solver's internal failure (a singular Jacobian, a Newton iteration
that never converges) instead of a message that names it.

Each range is six orders of magnitude wider, on either side, than the vehicles of
``vehicles.library`` and the paper truck span (measured from their ``model()``: body masses
43 kg to 30 t, roll and pitch inertias 294 to 433,200 kg m^2, spring and tyre stiffnesses
1.8e4 to 8.6e6 N/m, dampings 0 to 4.8e4 N s/m, rigid-ground frequencies 1.2 to 26 Hz), so no
vehicle that can be built is refused: a 2 t body on a 1e12 N/m tyre (a rigid follower, 3.6 kHz)
is accepted and only warned about against the step.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .model import VehicleModel

#: (low, high, unit) of each kind of parameter; see the module docstring.
RANGES = {
    "mass": (1e-4, 1e10, "kg"),
    "inertia": (1e-4, 1e12, "kg m^2"),
    "stiffness": (1e-2, 1e13, "N/m"),
    "damping": (0.0, 1e11, "N s/m"),
    "load": (0.0, 1e11, "N"),
    "frequency": (1e-6, 1e7, "Hz"),
}


def _quantities(model: VehicleModel):
    """(kind, what, value) of every magnitude of ``model``."""
    for b in model.bodies:
        yield "mass", f"body {b.name!r} mass", b.mass
        for dof, inertia, word in (("rx", b.roll_inertia, "roll"), ("ry", b.pitch_inertia, "pitch")):
            if dof in b.dofs or b.hitch is not None:
                yield "inertia", f"body {b.name!r} {word} inertia", inertia
    for kind, parts in (("spring", model.springs), ("tyre", model.tyres)):
        for s in parts:
            if not model.bodies:
                break
            yield "stiffness", f"{kind} {s.name!r} stiffness", s.stiffness
            yield "damping", f"{kind} {s.name!r} damping", s.damping
    for t, load in zip(model.tyres, model.point_loads, strict=False):
        yield "load", f"force {t.name!r}", load


def _field_of(vehicle, value: float) -> str | None:
    """The vehicle's dataclass field holding ``value``, when exactly one does."""
    if not dataclasses.is_dataclass(vehicle):
        return None
    names = [
        f.name
        for f in dataclasses.fields(vehicle)
        if isinstance(getattr(vehicle, f.name), (int, float)) and getattr(vehicle, f.name) == value
    ]
    return names[0] if len(names) == 1 else None


def check_magnitudes(vehicle, who: str) -> None:
    """``ValueError`` naming the parameter (and the vehicle's field holding it, where one does)
    when a magnitude of ``vehicle`` lies outside ``RANGES``, or its rigid-ground frequencies do.
    A frozen vehicle found plausible once is not checked again (a traffic stream passes each
    vehicle to every window it drives in)."""
    kept = getattr(vehicle, "__dict__", {})
    if kept.get("_plausible"):
        return
    model = vehicle.model()
    owner = type(vehicle).__name__
    for kind, what, value in _quantities(model):
        lo, hi, unit = RANGES[kind]
        if not (math.isfinite(value) and lo <= value <= hi):
            field = _field_of(vehicle, value)
            name = f"{owner}.{field}" if field else f"{owner}: {what}"
            raise ValueError(
                f"{who}: {name} = {value:.3g} {unit} lies outside {lo:g} .. {hi:g} {unit}, more than six orders of "
                f"magnitude from any road vehicle's {kind}; check its value and its unit ({unit})"
            )
    if model.bodies:
        f = model.natural_frequencies_hz()
        lo, hi, _ = RANGES["frequency"]
        bad = f[(f < lo) | (f > hi) | ~np.isfinite(f)]
        if bad.size:
            raise ValueError(
                f"{who}: {owner}'s masses and stiffnesses give a natural frequency of {bad[0]:.3g} Hz on rigid "
                f"ground, outside {lo:g} .. {hi:g} Hz (road vehicles: about 1 to 30 Hz); check the units of its "
                "masses [kg], inertias [kg m^2] and stiffnesses [N/m]"
            )
    if dataclasses.is_dataclass(vehicle) and vehicle.__dataclass_params__.frozen:
        kept["_plausible"] = True
