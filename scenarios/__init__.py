"""Roads, scenario composition, running, studies and the ``vbi`` command line.

``scenarios.sweep`` is the sweep *function*; import the module's other names with
``from scenarios.sweep import SweepSpec, load_records, ...``.
"""

from .integrators import INTEGRATORS, Integrator, generalized_alpha
from .result import Result
from .road import Bump, Road, paper_bumps
from .run import run
from .scenario import Scenario, VehiclePass
from .sweep import SweepSpec, aggregate
from .sweep import sweep as sweep  # noqa: E402 (the function; the module stays importable as scenarios.sweep)

__all__ = [
    "INTEGRATORS",
    "Bump",
    "Integrator",
    "Result",
    "Road",
    "Scenario",
    "SweepSpec",
    "VehiclePass",
    "aggregate",
    "generalized_alpha",
    "paper_bumps",
    "run",
    "sweep",
]
