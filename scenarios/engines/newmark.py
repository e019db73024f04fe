"""Newmark's average-acceleration scheme on the linear vehicle equations, as the reference and
the compiled engine both integrate them (Newmark 1959, beta = 1/4, gamma = 1/2: unconditionally
stable, second order, no numerical damping).

In the ``"linear"`` layout of ``scenarios.crossing.wheels`` every vehicle's coordinates are
stacked, so the vehicles' mass, damping and stiffness matrices are block-diagonal
(``vehicle_matrices``, the suspension only: the tyres enter through the contact kernel), and a
step solves with Newmark's effective matrix ``M + gamma h C + beta h^2 K``
(``effective_matrix``). A vehicle that changes speed pitches under a couple on one of its
bodies' ``ry`` coordinate (``couple_indices``).
"""

from __future__ import annotations

import numpy as np

#: Newmark's factors: the average-acceleration (trapezoidal) rule.
BETA, GAMMA = 0.25, 0.5


def vehicle_matrices(vehicles) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The block-diagonal suspension matrices M [kg], C [N s/m], K [N/m] (rotations in kg m^2,
    N m s, N m) of ``vehicles`` (``Prepared.vehicles``: the passes' vehicle models, of which
    those without bodies, moving forces, have no coordinates); (0, 0) each without coordinates."""
    blocks = [model.matrices(tyres=False) for model in vehicles if model.bodies]
    sizes = [len(b[0]) for b in blocks]
    ends = np.cumsum([0, *sizes])
    out = tuple(np.zeros((ends[-1], ends[-1])) for _ in range(3))
    for b, lo, hi in zip(blocks, ends[:-1], ends[1:], strict=True):  # each vehicle's block on the diagonal
        for whole, block in zip(out, b, strict=True):
            whole[lo:hi, lo:hi] = block
    return out


def effective_matrix(M: np.ndarray, C: np.ndarray, K: np.ndarray, h: float) -> np.ndarray:
    """Newmark's effective mass M + gamma h C + beta h^2 K of a step h [s]: the matrix the
    accelerations at t + h are solved with."""
    return M + GAMMA * h * C + BETA * h**2 * K


def couple_indices(prepared) -> list[int]:
    """Index in the ``"linear"`` vehicle layout of the pitch coordinate each braking couple
    (``ContactTables.couple_targets``) acts on."""
    index = {stem: i for i, stem in enumerate(prepared.coordinates)}
    return [index[f"{name}.{body}.ry"] for name, body in prepared.tables.couple_targets]
