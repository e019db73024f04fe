"""Roads, scenario composition, running, studies and the ``vbi`` command line."""

from .integrators import INTEGRATORS, Integrator, generalized_alpha
from .result import Result
from .road import Bump, Road, paper_bumps
from .run import run
from .scenario import Scenario, VehiclePass

__all__ = [
    "INTEGRATORS",
    "Bump",
    "Integrator",
    "Result",
    "Road",
    "Scenario",
    "VehiclePass",
    "generalized_alpha",
    "paper_bumps",
    "run",
]
