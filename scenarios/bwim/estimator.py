"""The axle-load estimate's two safeguards: loads that cannot be negative, and the noise floor.

**Non-negative loads.** A tyre pushes down: an axle load below zero is never physical. Where the
(regularised) least squares of ``moses.solve`` gives one, the same objective is minimised over
``A >= 0`` instead (bounded-variable least squares, Stark & Parker 1995, "Bounded-variable least
squares: an algorithm and applications", Computational Statistics 10(2) 129-141, as
``scipy.optimize.lsq_linear(method="bvls")``), on the stacked system ``[M; lam L] A = [b; 0]``,
and the truck is flagged ``"non-negative"``. A solution without a negative load is left as it is.

**The noise floor.** With white gauge noise of standard deviation sigma on every gauge, the
estimate ``A = K b``, ``K = (M^T M + lam^2 L^T L)^-1 M^T``, scatters about its mean with the
covariance ``sigma_b^2 K K^T`` (sigma_b: the noise of one row of b: sigma sqrt(n_girders) for
the girders' sum, sigma for one girder). For ``lam = 0`` this is the Cramer-Rao bound of the
record's own Moses matrix: no unbiased estimate from the same samples scatters less (the
Gauss-Markov theorem; e.g. Kay 1993, *Fundamentals of Statistical Signal Processing: Estimation
Theory*, Prentice Hall, ch. 4, the linear model). A target tighter than this floor cannot be met
by any weighing of that record; ``noise_std`` gives it per axle, so that a report can say which
axles the gauges resolve. Loads held at zero by the bound have no scatter (reported 0).

**Several weighing sections.** Gauges at several sections with independent noise give
independent blocks of equations ``b_s = M_s A``; their Fisher informations add,
``F = sum_s M_s^T M_s / sigma_s^2``, and the floor of the stacked problem is ``sqrt(diag F^-1)``
(``stacked_floor``; for one load, ``1 / floor^2`` adds over the sections). ``moses.weigh``
stacks the sections' rows, weighted to equal noise, so that its ``noise_std`` is this floor.
"""

from __future__ import annotations

import numpy as np


def stacked(M: np.ndarray, b: np.ndarray, L: np.ndarray | None, lam: float) -> tuple[np.ndarray, np.ndarray]:
    """The Tikhonov problem as one least-squares system ``[M; lam L] A = [b; 0]``."""
    if L is None or lam == 0.0 or len(L) == 0:
        return M, b
    return np.vstack([M, lam * L]), np.concatenate([b, np.zeros(len(L))])


def nonnegative(M: np.ndarray, b: np.ndarray, L: np.ndarray | None = None, lam: float = 0.0) -> np.ndarray:
    """``argmin ||M A - b||^2 + lam^2 ||L A||^2`` over ``A >= 0`` (module docstring)."""
    from scipy.optimize import lsq_linear

    S, rhs = stacked(M, b, L, lam)
    scale = float(np.linalg.norm(S, 2)) or 1.0  # loads are ~1e5 N, strains ~1e-4: solve in scaled units
    out = lsq_linear(S / scale, rhs / scale, bounds=(0.0, np.inf), method="bvls", tol=1e-14, lsmr_tol="auto")
    return np.maximum(out.x, 0.0)


def noise_std(
    M: np.ndarray, row_noise: float, L: np.ndarray | None = None, lam: float = 0.0, free: np.ndarray | None = None
) -> np.ndarray:
    """[N] standard deviation of each load from white noise of ``row_noise`` on every row of b.

    Parameters
    ----------
    M : (n_rows, n_axles) array
        Moses' matrix [1/N] (strain per newton).
    row_noise : float
        [-] standard deviation of the noise of one row of b.
    L, lam : penalty operator and parameter of the solve (``regularise``).
    free : (n_axles,) bool array, optional
        The loads not held at zero by the non-negative bound (default: all).
    """
    n = M.shape[1]
    free = np.ones(n, bool) if free is None else np.asarray(free, bool)
    std = np.zeros(n)
    if not free.any():
        return std
    Mf = M[:, free]
    G = Mf.T @ Mf
    if L is not None and lam > 0.0 and len(L):
        Lf = L[:, free]
        G = G + lam**2 * (Lf.T @ Lf)
    K = np.linalg.solve(G, Mf.T)
    std[free] = row_noise * np.sqrt(np.sum(K**2, axis=1))
    return std


def stacked_floor(blocks, row_noises) -> np.ndarray:
    """[N] the Cramer-Rao floor of loads weighed from independent blocks of equations.

    Parameters
    ----------
    blocks : sequence of (n_rows_s, n_axles) arrays
        Moses' matrix of each weighing section [1/N].
    row_noises : sequence of float
        [-] standard deviation of the white noise of one row of each block.

    Returns
    -------
    (n_axles,) array
        ``sqrt(diag F^-1)``, ``F = sum_s M_s^T M_s / sigma_s^2`` (module docstring).
    """
    F = sum(M.T @ M / sigma**2 for M, sigma in zip(blocks, row_noises, strict=True))
    return np.sqrt(np.diag(np.linalg.inv(F)))
