"""The response over the whole deck after a run, from its recorded modal coordinates.

A run with ``Scenario.record_modal`` keeps the bridge's modal coordinates q_k(t); the vertical
response of every deck node then follows as w(t) = -Phi_z q(t) (downward positive, as the deck
channels), without observing hundreds of nodes during the run. The result is exact for the
nodes: the same sum the engine's own node channels use.
"""

from __future__ import annotations

import numpy as np

import postproc
from bridge_ffrf import ModalBridge

from ..crossing import Result

QUANTITIES = ("displacement", "acceleration")


def modal_history(result: Result, n_modes: int, quantity: str = "acceleration") -> np.ndarray:
    """The (n_t, n_modes) modal coordinates ``quantity`` of a run recorded with
    ``Scenario.record_modal`` [m kg^0.5 or m kg^0.5/s^2]."""
    if quantity not in QUANTITIES:
        raise ValueError(f"deck_field.quantity must be one of {QUANTITIES}, got {quantity!r}")
    missing = [k for k in (1, n_modes) if f"modal.{k}.{quantity}" not in result.channels]
    if missing:
        raise ValueError(
            f"the result has no channel 'modal.{missing[0]}.{quantity}': run the scenario with record_modal=True "
            "(and the same bridge) to get the response over the deck"
        )
    return np.column_stack([result[f"modal.{k}.{quantity}"] for k in range(1, n_modes + 1)])


def deck_field(result: Result, bridge: ModalBridge, quantity: str = "acceleration", nodes=None) -> np.ndarray:
    """Vertical ``quantity`` [m or m/s^2, downward positive] at deck nodes, (n_t, n_nodes).

    Parameters
    ----------
    result : Result
        Of a run with ``Scenario.record_modal`` on ``bridge``.
    bridge : ModalBridge
        The bridge of that run (its ``name`` and ``n_modes`` are checked).
    quantity : "displacement" or "acceleration"
    nodes : int array, optional
        Node indices; default every node of the bridge.
    """
    recorded = result.metadata.get("bridge", {})
    if recorded.get("name", bridge.name) != bridge.name or recorded.get("n_modes", bridge.n_modes) != bridge.n_modes:
        raise ValueError(
            f"deck_field: the result was computed on bridge {recorded.get('name')!r} with "
            f"{recorded.get('n_modes')} modes, not on {bridge.name!r} with {bridge.n_modes}"
        )
    q = modal_history(result, bridge.n_modes, quantity)
    idx = np.arange(len(bridge.node_xyz)) if nodes is None else np.asarray(nodes, int)
    return -(q @ bridge.mode_shapes[idx, 2, :].T)


def deck_levels(result: Result, bridge: ModalBridge, nodes=None, chunk: int = 32, method: str = "fft") -> np.ndarray:
    """The JIS overall vibration level [dB re 1e-5 m/s^2] (paper Eq. 13, the ``ovl`` metric) of
    every deck node (or of ``nodes``), from the recorded modal accelerations; ``chunk`` nodes at a
    time keep the memory small; ``method`` as in ``postproc.band_levels``."""
    idx = np.arange(len(bridge.node_xyz)) if nodes is None else np.asarray(nodes, int)
    out = []
    for start in range(0, len(idx), chunk):
        acc = deck_field(result, bridge, "acceleration", idx[start : start + chunk])
        out.append(postproc.overall_level_along(acc.T, result.sampling_rate, method=method))
    return np.concatenate(out) if out else np.zeros(0)
