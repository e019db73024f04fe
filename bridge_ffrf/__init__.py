"""The FE bridge: model description, element library, Guyan reduction, modal basis.

Workflow: ``paper_bridge(...)`` or ``beam_bridge(...)`` -> ``BridgeModel`` ->
``reduce_bridge(model, n_modes=...)`` -> ``ModalBridge``.
"""

from .beam import beam_bridge
from .modal import ModalBridge
from .model import BeamSection, BridgeModel, Material, ShellSection, Support
from .reduction import reduce_bridge

__all__ = [
    "BeamSection",
    "BridgeModel",
    "Material",
    "ModalBridge",
    "ShellSection",
    "Support",
    "beam_bridge",
    "reduce_bridge",
]
