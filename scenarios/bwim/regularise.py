"""Tikhonov regularisation of the axle-load least squares, its parameter by GCV or the L-curve.

Axles a metre apart (tandems, tridems) give nearly equal columns of Moses' matrix M: the sum of
a group is well determined, its split is not, and dynamics or noise move load between the
group's axles. The Tikhonov variant here penalises the differences between axles of one group::

    minimise  ||M A - b||^2 + lam^2 ||L A||^2,   L: rows e_i - e_{i+1} for axles i, i+1 of a group,

so that the group's total lies in the null space of L and is not biased (a penalty on
``||A||``, the standard form, would shrink every load). ``L`` may also be the identity (standard
form).

The parameter: ``PARAMETER_RULES`` (a registry).

- ``"gcv"``: generalised cross-validation (Golub, Heath & Wahba 1979, Technometrics 21(2)
  215-223): minimise ``G(lam) = n ||(I - H) b||^2 / trace(I - H)^2`` with
  ``H = M (M^T M + lam^2 L^T L)^-1 M^T``;
- ``"gcv-neff"``: the same with n replaced by the effective number of independent samples of
  the least-squares residual, n_eff = n / (1 + 2 sum_k rho_k) over the lags k up to the
  autocorrelation's first zero (Bayley & Hammersley 1946, "The 'effective' number of independent
  observations in an autocorrelated time series", J. R. Stat. Soc. Suppl. 8(2) 184-197). GCV
  assumes white errors; the misfit of a B-WIM record is the bridge's and the vehicle's dynamics,
  correlated over a period of the first mode, and plain GCV then all but drops the penalty
  (docs/bwim.md gives the measured case);
- ``"lcurve"``: the corner of the L-curve (Hansen 1992, SIAM Review 34(4) 561-580; Hansen &
  O'Leary 1993, SIAM J. Sci. Comput. 14(6) 1487-1503): the point of largest curvature of
  ``(log ||M A - b||, log ||L A||)`` over ``log lam``.

All scan ``lam`` on a log grid relative to M's largest singular value.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

#: A least-squares misfit below this fraction of the record's norm is round-off: the record is
#: exact (a static test, a synthetic record) and is not regularised.
EXACT_FIT = 1e-9
#: The L-curve: points moving slower than this fraction of the fastest are not corners; a misfit
#: growing by less than ``FLAT_MISFIT`` over the scan means no corner (``lcurve``).
CURVE_MOVING = 1e-2
FLAT_MISFIT = 1e-3
#: Relative parameters scanned: lam = s_max(M) * LAMBDA_GRID.
LAMBDA_GRID = np.logspace(-7, 1, 161)


def tikhonov(M: np.ndarray, b: np.ndarray, L: np.ndarray, lam: float) -> np.ndarray:
    """``argmin ||M A - b||^2 + lam^2 ||L A||^2`` (normal equations; M has few columns)."""
    return np.linalg.solve(M.T @ M + lam**2 * (L.T @ L), M.T @ b)


def _influence_trace(M: np.ndarray, L: np.ndarray, lam: float) -> float:
    """trace of the influence matrix H(lam) = M (M^T M + lam^2 L^T L)^-1 M^T."""
    G = M.T @ M
    return float(np.trace(np.linalg.solve(G + lam**2 * (L.T @ L), G)))


def gcv(
    M: np.ndarray, b: np.ndarray, L: np.ndarray, lams: np.ndarray, n: float | None = None
) -> tuple[float, np.ndarray]:
    """The GCV parameter and G(lam) over ``lams`` (module docstring); ``n``: the number of
    samples counted (default ``len(b)``)."""
    n = float(len(b) if n is None else n)
    g = np.empty(len(lams))
    for k, lam in enumerate(lams):
        r = M @ tikhonov(M, b, L, lam) - b
        dof = n - _influence_trace(M, L, lam)
        g[k] = n * (r @ r) / dof**2 if dof > 0 else np.inf
    return float(lams[int(np.argmin(g))]), g


def effective_samples(r: np.ndarray, blocks: int = 1) -> float:
    """n_eff = n / (1 + 2 sum_k rho_k), the lags up to the first zero of the autocorrelation rho.

    With ``blocks`` > 1, ``r`` is that many equal records of one time (the weighing sections'
    residuals, stacked): n_eff is the time count of their pooled autocorrelation times the
    effective number of independent records, (sum mu)^2 / sum mu^2 over the eigenvalues mu of
    their covariance (Bretherton, Widmann, Dymnikov, Wallace & Blade 1999, "The effective number
    of spatial degrees of freedom of a time-varying field", J. Climate 12(7) 1990-2009): the
    sections see the same vibration, and records that move together add no independent samples.
    """
    if blocks > 1:
        return _effective_samples_blocks(np.asarray(r, float).reshape(blocks, -1))
    r = np.asarray(r, float) - np.mean(r)
    n = len(r)
    power = float(r @ r)
    if power == 0.0:
        return float(n)
    spectrum = np.fft.rfft(r, 2 * n)  # autocorrelation by FFT (zero-padded: no wrap-around)
    rho = np.fft.irfft(spectrum * np.conj(spectrum))[:n] / power
    below = np.flatnonzero(rho <= 0)
    k = int(below[0]) if len(below) else n
    return float(n / max(1.0 + 2.0 * rho[1:k].sum(), 1.0))


def _effective_samples_blocks(R: np.ndarray) -> float:
    """``effective_samples`` of the rows of ``R`` (records of one time): pooled in time, times
    the participation ratio of their covariance's eigenvalues."""
    R = R - R.mean(axis=1, keepdims=True)
    n = R.shape[1]
    power = float(np.sum(R * R))
    if power == 0.0:
        return float(R.size)
    spectrum = np.fft.rfft(R, 2 * n, axis=1)
    rho = np.fft.irfft(spectrum * np.conj(spectrum), axis=1)[:, :n].sum(axis=0) / power
    below = np.flatnonzero(rho <= 0)
    k = int(below[0]) if len(below) else n
    in_time = n / max(1.0 + 2.0 * rho[1:k].sum(), 1.0)
    mu = np.linalg.eigvalsh(R @ R.T)
    return float(in_time * mu.sum() ** 2 / np.sum(mu**2))


def gcv_neff(
    M: np.ndarray, b: np.ndarray, L: np.ndarray, lams: np.ndarray, blocks: int = 1
) -> tuple[float, np.ndarray]:
    """GCV counting the least-squares residual's effective samples (module docstring); ``blocks``:
    the number of equal row blocks of one time (weighing sections; ``effective_samples``)."""
    r = M @ np.linalg.lstsq(M, b, rcond=None)[0] - b
    return gcv(M, b, L, lams, n=effective_samples(r, blocks))


def lcurve(M: np.ndarray, b: np.ndarray, L: np.ndarray, lams: np.ndarray) -> tuple[float, np.ndarray]:
    """The L-curve corner (largest curvature in log-log) and the curvature over ``lams``.

    The curvature is taken where the curve moves (arc-length rate at least ``CURVE_MOVING`` of its
    largest), so that the flat ends' round-off does not make corners. A curve whose misfit grows
    by less than ``FLAT_MISFIT`` (relative) over the whole scan has no corner: the penalty costs
    no fit, and the largest parameter scanned is taken.
    """
    rho = np.empty(len(lams))
    eta = np.empty(len(lams))
    for k, lam in enumerate(lams):
        A = tikhonov(M, b, L, lam)
        rho[k] = np.log(max(np.linalg.norm(M @ A - b), 1e-300))
        eta[k] = np.log(max(np.linalg.norm(L @ A), 1e-300))
    if np.ptp(rho) < np.log1p(FLAT_MISFIT):
        return float(lams[-1]), np.zeros(len(lams))
    t = np.log(lams)
    d_rho, d_eta = np.gradient(rho, t), np.gradient(eta, t)
    dd_rho, dd_eta = np.gradient(d_rho, t), np.gradient(d_eta, t)
    speed = np.hypot(d_rho, d_eta)
    kappa = (d_rho * dd_eta - dd_rho * d_eta) / np.maximum(speed**3, 1e-300)
    kappa[speed < CURVE_MOVING * speed.max()] = -np.inf
    return float(lams[int(np.argmax(kappa))]), kappa


@dataclass(frozen=True)
class ParameterRule:
    """A registry entry: name, the function (M, b, L, lams) -> (lam, criterion), and its source."""

    name: str
    choose: Callable
    source: str


#: How the regularisation parameter is chosen, by name.
PARAMETER_RULES: dict[str, ParameterRule] = {
    r.name: r
    for r in (
        ParameterRule("gcv", gcv, "Golub, Heath & Wahba (1979), Technometrics 21(2) 215-223"),
        ParameterRule("gcv-neff", gcv_neff, "GCV with the effective sample count of Bayley & Hammersley (1946)"),
        ParameterRule("lcurve", lcurve, "Hansen (1992), SIAM Review 34(4) 561-580"),
    )
}


def group_difference(groups: list[list[int]], n: int) -> np.ndarray:
    """(n_rows, n) the operator L of differences between consecutive axles of each group."""
    rows = []
    for g in groups:
        for i, j in zip(g[:-1], g[1:], strict=True):
            row = np.zeros(n)
            row[i], row[j] = 1.0, -1.0
            rows.append(row)
    return np.array(rows).reshape(-1, n)


def regularised(M: np.ndarray, b: np.ndarray, L: np.ndarray, rule: str, blocks: int = 1) -> tuple[np.ndarray, float]:
    """Loads and the parameter lam chosen by ``rule`` (a key of ``PARAMETER_RULES``); ``blocks``:
    the number of equal row blocks of one time in M (weighing sections), which ``"gcv-neff"``
    counts (the other rules treat every row alike)."""
    if rule not in PARAMETER_RULES:
        raise ValueError(f"unknown parameter rule {rule!r}; valid: {', '.join(PARAMETER_RULES)}")
    s_max = float(np.linalg.norm(M, 2))
    plain = np.linalg.lstsq(M, b, rcond=None)[0]
    if np.linalg.norm(M @ plain - b) <= EXACT_FIT * np.linalg.norm(b):
        return plain, 0.0  # an exact record: nothing to regularise against (and no residual to count)
    extra = {"blocks": blocks} if blocks > 1 and rule == "gcv-neff" else {}
    lam, _ = PARAMETER_RULES[rule].choose(M, b, L, s_max * LAMBDA_GRID, **extra)
    return tikhonov(M, b, L, lam), lam
