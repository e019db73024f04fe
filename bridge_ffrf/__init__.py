"""The FE bridge: model description, element library, Guyan reduction, modal basis. It knows
no particular bridge (the paper's is a parameter set in ``scenarios.paper``).

Workflow: ``girder_bridge(...)`` (any multi-girder composite bridge) or ``beam_bridge(...)`` ->
``BridgeModel`` -> ``reduce_bridge(model, n_modes=...)`` (or ``reduce_up_to(model, f_max)``, every
mode below a frequency) -> ``ModalBridge``.

Sub-packages: ``fe`` (the description ``model`` with its ``parts`` and JSON ``model_schema``;
``elements``, ``sections``, ``assembly``; a damaged copy, ``damage``); ``builders`` (``beam``; ``girder`` with its
``girder_arrangement``, ``girder_parts``, ``girder_layout``, ``girder_mesh`` and ``girder_mass``); ``reduction``
(``reduction``, the ``modal`` basis, mode labels ``modes``, mesh convergence ``refinement``,
model ``updating``); ``io`` (``exchange``: modes computed elsewhere); ``plots``
(``mode_plots``, ``mesh_plots``, ``calibration_plots``). At the top: the shared ``validation``,
``constants`` and ``files`` (atomic writes) that every package may import, ``deck`` (wheel-load
interpolation) and the one Exudyn module, ``exudyn_body``.
"""

from .builders.beam import beam_bridge
from .builders.girder import girder_bridge
from .builders.girder_arrangement import AddedMass, Bearings, Deck, Girders, Mesh
from .builders.girder_parts import Barrier, CrossBeams, Overlay, PlateGirder, SupportBlocks
from .fe.model import BridgeModel
from .fe.parts import BeamSection, Material, ShellSection, Support
from .io.exchange import modal_from_modes, read_exchange, write_exchange
from .reduction.cutoff import modes_below, reduce_up_to
from .reduction.modal import ModalBridge
from .reduction.reduction import reduce_bridge

__all__ = [
    "AddedMass",
    "Barrier",
    "BeamSection",
    "Bearings",
    "BridgeModel",
    "CrossBeams",
    "Deck",
    "Girders",
    "Material",
    "Mesh",
    "ModalBridge",
    "Overlay",
    "PlateGirder",
    "ShellSection",
    "Support",
    "SupportBlocks",
    "beam_bridge",
    "girder_bridge",
    "modal_from_modes",
    "modes_below",
    "read_exchange",
    "reduce_bridge",
    "reduce_up_to",
    "write_exchange",
]
