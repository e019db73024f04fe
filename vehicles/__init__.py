"""Vehicles: frozen parameter sets, their multibody description and rigid-ground models."""

from .model import Body, Spring, Tyre, VehicleModel
from .vehicles import MovingForce, QuarterCar, SprungMass, Truck8DOF, paper_truck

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
