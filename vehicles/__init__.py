"""Vehicles: frozen parameter sets (``simple``, ``truck``), their multibody description and
rigid-ground linear model (``model``), and the one Exudyn module, ``exudyn_build``."""

from .model import Body, Spring, Tyre, VehicleModel
from .simple import MovingForce, QuarterCar, SprungMass
from .truck import Truck8DOF, paper_truck

__all__ = [
    "Body",
    "MovingForce",
    "QuarterCar",
    "Spring",
    "SprungMass",
    "Truck8DOF",
    "Tyre",
    "VehicleModel",
    "paper_truck",
]
