"""The engine-neutral crossing core: what a crossing is (``Scenario``, ``VehiclePass``), the
wheels and the shared contact kernel, ``prepare`` (deck interpolation, wheel layout and
contact tables, built once), the one channel builder and ``Result``.

Nothing here imports Exudyn or an engine; the engines (``scenarios.engines``) build on it.
"""

from .channels import (
    RunRecord,
    States,
    all_channels,
    body_channel_stems,
    expected_channels,
    linear_body_states,
    make_result,
)
from .contact import ContactTables
from .errors import SolverError
from .prepare import Prepared, prepare
from .result import Result, from_xarray, read_csv
from .reuse import Reuse
from .scenario import DEFAULT_APPROACH_TIME, DEFAULT_TAIL, Scenario, VehiclePass
from .speed import ConstantSpeed, Speed, SpeedChange
from .state import State
from .wheels import LAYOUTS, Wheels

__all__ = [
    "DEFAULT_APPROACH_TIME",
    "DEFAULT_TAIL",
    "LAYOUTS",
    "ConstantSpeed",
    "ContactTables",
    "Prepared",
    "Result",
    "Reuse",
    "RunRecord",
    "Scenario",
    "SolverError",
    "Speed",
    "SpeedChange",
    "State",
    "States",
    "VehiclePass",
    "Wheels",
    "body_channel_stems",
    "all_channels",
    "expected_channels",
    "from_xarray",
    "linear_body_states",
    "make_result",
    "prepare",
    "read_csv",
]
