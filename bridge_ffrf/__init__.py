"""The FE bridge: model description, element library, Guyan reduction, modal basis.

Workflow: ``paper_bridge(...)`` or ``beam_bridge(...)`` -> ``BridgeModel`` ->
``reduce_bridge(model, n_modes=...)`` -> ``ModalBridge``.

Modules: ``model`` (the description) with its ``parts`` and JSON ``model_schema``;
``elements`` and ``sections``; ``assembly``; ``reduction`` and ``modal``; ``deck`` (wheel-load
interpolation); ``modes`` (labels) and ``mode_plots``; the paper's bridge in ``paper_model``
with its ``assumptions``; the one Exudyn module, ``exudyn_body``.
"""

from .beam import beam_bridge
from .modal import ModalBridge
from .model import BridgeModel
from .paper_model import paper_bridge
from .parts import BeamSection, Material, ShellSection, Support
from .reduction import reduce_bridge

__all__ = [
    "BeamSection",
    "BridgeModel",
    "Material",
    "ModalBridge",
    "ShellSection",
    "Support",
    "beam_bridge",
    "paper_bridge",
    "reduce_bridge",
]
