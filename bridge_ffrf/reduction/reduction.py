"""``reduce_bridge``: Guyan condensation, eigen-analysis, Rayleigh damping, reactions.

Pipeline (paper, Sec. 2, steps 1-4): assemble K and M; condense the rotational DOFs
onto the translational masters (Guyan 1965) or keep the full model; solve the
eigenproblem by sparse shift-invert Lanczos (ARPACK) from a fixed start vector; make
mode signs deterministic; build Rayleigh damping from two target ratios; precompute
the maps from modal coordinates to bearing reactions. Results are cached on disk,
keyed by the model's content and the reduction settings.
"""

from __future__ import annotations

import hashlib
import json
import os
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .. import validation
from ..fe.assembly import CONSTRAINT, SPRING, SystemMatrices, assemble, bearing_reactions, solve_static
from ..fe.footings import ROCKING, VERTICAL, ModalFooting
from ..fe.model import BridgeModel
from ..files import remove_stale_temporaries
from . import magnitudes
from .forces import element_forces
from .modal import ModalBridge
from .pencil import free_matrices, guyan_condense

#: Bump when the reduction's numerics change, so that stale cache entries are not used.
#: 2: element forces per mode and per unit load (bridge_ffrf.reduction.forces); 3: lanes, deck width
#: and carriageway as ModalBridge fields (the file format's version 2), not in its metadata.
#: 4: footings (their nodes, soil springs and masses in the model; ModalBridge.footings).
#: 5: the deck shells' membrane stiffness E t in the metadata (the composite girder section).
REDUCTION_VERSION = 5
_SHIFT = -1.0  # [rad^2/s^2]: below every eigenvalue, so K - shift*M is positive definite


def default_cache_dir() -> Path:
    """``$VBI_CACHE_DIR`` if set, else ``~/.cache/vbi``."""
    return Path(os.environ.get("VBI_CACHE_DIR", Path.home() / ".cache" / "vbi"))


def _eigen(K, M, n_modes: int, model=None, scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    try:
        return _lanczos(K, M, n_modes)
    except (spla.ArpackError, spla.ArpackNoConvergence, np.linalg.LinAlgError, RuntimeError) as err:
        if model is not None and magnitudes.degenerate(scale):  # ARPACK's message would not say what is off
            raise ValueError(magnitudes.eigen_failure(model, scale, str(err))) from None
        raise


def _lanczos(K, M, n_modes: int) -> tuple[np.ndarray, np.ndarray]:
    n = K.shape[0]
    v0 = np.random.default_rng(20240611).standard_normal(n)  # fixed start: reproducible
    if sp.issparse(K):
        lu = spla.splu((K - _SHIFT * M).tocsc())
        op = spla.LinearOperator((n, n), matvec=lu.solve, dtype=float)
    else:
        factor = sla.cho_factor(K - _SHIFT * M)
        op = spla.LinearOperator((n, n), matvec=lambda b: sla.cho_solve(factor, b), dtype=float)
    lam, vec = spla.eigsh(K, k=n_modes, M=M, sigma=_SHIFT, which="LM", v0=v0, OPinv=op, tol=1e-12)
    order = np.argsort(lam)
    return lam[order], vec[:, order]


def _sign_normalise(phi: np.ndarray) -> np.ndarray:
    """Make the first entry with |phi| >= 0.1 max|phi| positive, mode by mode."""
    out = phi.copy()
    for j in range(phi.shape[1]):
        col = phi[:, j]
        first = np.argmax(np.abs(col) >= 0.1 * np.abs(col).max())
        if col[first] < 0:
            out[:, j] = -col
    return out


def rayleigh_coefficients(f1: float, f2: float, zeta1: float, zeta2: float) -> tuple[float, float]:
    """alpha [1/s], beta [s] of C = alpha M + beta K giving zeta1 at f1 and zeta2 at f2 [Hz]."""
    w1, w2 = 2 * np.pi * f1, 2 * np.pi * f2
    A = np.array([[1 / (2 * w1), w1 / 2], [1 / (2 * w2), w2 / 2]])
    alpha, beta = np.linalg.solve(A, [zeta1, zeta2])
    return float(alpha), float(beta)


def vertical_share(mode_shapes: np.ndarray, mass_per_node: np.ndarray) -> np.ndarray:
    """Share of each mode's kinetic energy in vertical translation [-], shape (n_modes,)."""
    energy = np.einsum("nd,ndm->dm", mass_per_node, mode_shapes[:, :3, :] ** 2)
    total = energy.sum(axis=0)
    if np.all(total > 0):
        return energy[2] / total
    return np.divide(energy[2], total, out=np.zeros_like(total), where=total > 0)  # a footing rocking alone


def _damping_anchor_modes(
    damping_modes: str | Sequence[int], shapes: np.ndarray, masses: np.ndarray
) -> tuple[int, int]:
    if isinstance(damping_modes, str):
        if damping_modes != "vertical":
            raise ValueError(f"damping_modes must be 'vertical' or two 1-based mode numbers, got {damping_modes!r}")
        idx = np.nonzero(vertical_share(shapes, masses) > 0.5)[0]
        if len(idx) < 2:
            raise ValueError(
                f"damping_modes='vertical': only {len(idx)} of the {shapes.shape[2]} modes computed are "
                "vertically dominated; Rayleigh damping needs two (raise n_modes or name two modes)"
            )
        return int(idx[0]), int(idx[1])
    modes = tuple(int(m) for m in damping_modes)
    if len(modes) != 2 or not all(1 <= m <= shapes.shape[2] for m in modes) or modes[0] == modes[1]:
        raise ValueError(
            f"damping_modes must be two distinct mode numbers in 1..{shapes.shape[2]}, got {damping_modes!r}"
        )
    return modes[0] - 1, modes[1] - 1


def _reaction_maps(model: BridgeModel, system: SystemMatrices, phi_full: np.ndarray):
    names = tuple(s.name for s in model.supports)
    n_modes = phi_full.shape[1]
    modal = np.zeros((len(names), 3, n_modes))
    direct = -np.ones((len(names), 3), dtype=int)
    K_phi = None
    for row in system.bearing_rows:
        if row.axis > 2:
            continue  # rotational springs and fixities: no force reaction reported
        b = names.index(row.support)
        if row.kind == SPRING:
            modal[b, row.axis] = row.vector @ phi_full
        elif row.kind == CONSTRAINT:
            if K_phi is None:
                K_phi = system.K @ phi_full
            modal[b, row.axis] = K_phi[row.dof]
            direct[b, row.axis] = row.dof // 6
    return names, modal, direct


def _cache_key(model: BridgeModel, settings: dict) -> str:
    text = json.dumps({"model": model.fingerprint(), "settings": settings, "v": REDUCTION_VERSION}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _settings(model, n_modes, guyan, damping_ratios, damping_modes, cache) -> dict:
    """``reduce_bridge``'s arguments checked, as the settings its cache key and metadata record
    (``guyan="auto"`` resolved)."""
    if not isinstance(model, BridgeModel):
        raise TypeError(f"reduce_bridge.model must be a BridgeModel, got {type(model).__name__}")
    validation.integer("reduce_bridge", "n_modes", n_modes, low=1)
    if guyan == "auto":
        guyan = len(model.shell_nodes) > 0
    if not isinstance(guyan, bool):
        raise TypeError(f"reduce_bridge.guyan must be True, False or 'auto', got {guyan!r}")
    validation.flag("reduce_bridge", "cache", cache)
    ratios = validation.numbers_("reduce_bridge", "damping_ratios", damping_ratios, low=0.0)
    if len(ratios) != 2 or not all(z < 1 for z in ratios):
        raise ValueError(f"reduce_bridge.damping_ratios must be two ratios in [0, 1), got {damping_ratios!r}")
    if isinstance(damping_modes, str):
        validation.choice("reduce_bridge", "damping_modes", damping_modes, ("vertical",))
    else:
        modes = validation.sequence("reduce_bridge", "damping_modes", damping_modes)
        if len(modes) != 2:
            raise ValueError(f"reduce_bridge.damping_modes must be 'vertical' or two mode numbers, got {modes!r}")
        for i, m in enumerate(modes):
            validation.integer("reduce_bridge", f"damping_modes[{i}]", m, low=1, high=int(n_modes))
    return {
        "n_modes": int(n_modes),
        "guyan": bool(guyan),
        "damping_ratios": [float(z) for z in damping_ratios],
        "damping_modes": damping_modes if isinstance(damping_modes, str) else [int(m) for m in damping_modes],
    }


def _solve_modes(model: BridgeModel, system: SystemMatrices, n_modes: int, guyan: bool):
    """Eigenvalues [rad^2/s^2] and mass-normalised, sign-normalised mode shapes over every DOF of
    the full model (Guyan-condensed onto the translations when ``guyan``)."""
    T = system.T
    Kf, Mf, translational = free_matrices(model, system)
    n_dof = int(translational.sum()) if guyan else Kf.shape[0]
    if n_modes >= n_dof:
        raise magnitudes.TooManyModes(n_modes, n_dof, guyan)
    scale = magnitudes.frequency_scale_hz(Kf, Mf, translational)  # names a magnitude mistake if ARPACK fails
    if guyan:
        masters = np.nonzero(translational)[0]
        slaves = np.nonzero(~translational)[0]
        Kr, Mr, X = guyan_condense(Kf, Mf, masters, slaves)
        lam, vec = _eigen(Kr, Mr, n_modes, model, scale)
        phi_free = np.zeros((Kf.shape[0], n_modes))
        phi_free[masters] = vec
        phi_free[slaves] = X @ vec
    else:
        lam, phi_free = _eigen(Kf, Mf, n_modes, model, scale)
    if lam[0] <= 0:
        if magnitudes.degenerate(scale):
            raise ValueError(magnitudes.eigen_failure(model, scale, f"lowest eigenvalue {lam[0]:.3g}")) from None
        raise ValueError(f"the bridge has a mechanism (eigenvalue {lam[0]:.3g}); check its supports")
    phi_full = T @ phi_free
    # exact mass normalisation in the full model (Guyan's condensed M equals T^T M T)
    phi_full /= np.sqrt(np.einsum("im,im->m", phi_full, system.M @ phi_full))
    phi_full = _sign_normalise(phi_full)
    return lam, phi_full


def deck_topology(model: BridgeModel) -> tuple[np.ndarray, np.ndarray]:
    """The deck shells (a plate deck) or the deck's node line (a beam bridge): the
    ``ModalBridge.deck_shells`` and ``deck_line`` of ``model``, which ``bridge_ffrf.deck.DeckInterpolator``
    reads."""
    if len(model.shell_nodes):
        return np.array(model.shell_nodes), np.zeros(0, int)
    return np.zeros((0, 4), int), np.array(model.node_sets.get("deck", ()), int)


def _membrane_stiffness(model: BridgeModel) -> list[float]:
    """E t [N/m] of each deck shell, in the order of ``ModalBridge.deck_shells`` (the axial
    stiffness per unit width the composite girder section weighs the deck with)."""
    out = []
    for name in model.shell_section:
        sec = model.shell_sections[name]
        out.append(float(model.materials[sec.material].E * sec.thickness))
    return out


def reduce_bridge(
    model: BridgeModel,
    n_modes: int = 120,
    guyan: bool | str = "auto",
    damping_ratios: tuple[float, float] = (0.007, 0.007),
    damping_modes: str | Sequence[int] = "vertical",
    cache: bool = True,
    cache_dir: str | Path | None = None,
) -> ModalBridge:
    """Modal model of a bridge.

    Parameters
    ----------
    model : BridgeModel
        The FE bridge.
    n_modes : int
        Number of modes kept (lowest first).
    guyan : bool or "auto"
        Condense the rotational DOFs onto the translations (the paper's approach);
        ``False`` solves the full 6-DOF/node model. ``"auto"`` (default): condense a bridge
        with a plate deck (its wheels load translations only), keep a beam bridge whole (its
        wheels load the rotations through the Hermite rows and the torsion, which Guyan would
        condense without their load term: reactions off by 12 % at 5 m elements).
    damping_ratios : (float, float)
        Rayleigh damping ratios [-] at the two anchor modes (paper: 0.7 % for both).
    damping_modes : "vertical" or (int, int)
        Anchor modes of the Rayleigh damping. ``"vertical"`` (default) takes the first
        two modes whose kinetic energy is mostly vertical: the paper's modes 1 and 2 are
        the first bending and torsion modes (Fig. 5), while elastomeric bearings add
        horizontal sway modes near 0.2 Hz below them. Two 1-based numbers pick modes
        explicitly.
    cache : bool
        Read and write the on-disk cache.
    cache_dir : path, optional
        Cache folder; default ``default_cache_dir()``.

    Returns
    -------
    ModalBridge
    """
    settings = _settings(model, n_modes, guyan, damping_ratios, damping_modes, cache)
    path = None
    if cache:
        folder = Path(cache_dir) if cache_dir is not None else default_cache_dir()
        path = folder / f"modal-{_cache_key(model, settings)}.npz"
        remove_stale_temporaries(folder)  # left by a reduction killed while writing
        cached = _read_cache(path)
        if cached is not None:
            return cached

    system = assemble(model)
    lam, phi_full = _solve_modes(model, system, settings["n_modes"], settings["guyan"])
    n_nodes = model.n_nodes
    shapes = phi_full.reshape(n_nodes, 6, n_modes)
    masses = system.M.diagonal().reshape(n_nodes, 6)[:, :3].copy()
    freqs = np.sqrt(lam) / (2 * np.pi)

    i1, i2 = _damping_anchor_modes(damping_modes, shapes, masses)
    alpha, beta = rayleigh_coefficients(freqs[i1], freqs[i2], *damping_ratios)
    omega = 2 * np.pi * freqs
    zeta = alpha / (2 * omega) + beta * omega / 2

    f_gravity = system.gravity_load(model.gravity)
    u_static = solve_static(system, f_gravity)
    static = bearing_reactions(system, u_static, f_gravity)
    names, r_modal, r_direct = _reaction_maps(model, system, phi_full)
    r_static = np.array([[static.get((nm, a), 0.0) for a in range(3)] for nm in names]).reshape(len(names), 3)

    deck_shells, deck_line = deck_topology(model)
    footings = _modal_footings(model, u_static)

    metadata = {
        **settings,
        "damping_anchor_modes": [i1 + 1, i2 + 1],
        "model_fingerprint": model.fingerprint(),
        "reduction_version": REDUCTION_VERSION,
        "numpy": np.__version__,
        "scipy": _scipy_version(),
    }
    metadata["bearing_nodes"] = {s.name: int(s.node) for s in model.supports}
    metadata["deck_membrane_stiffness"] = _membrane_stiffness(model)
    modal = ModalBridge(
        name=model.name,
        node_names=model.node_names,
        node_sets=dict(model.node_sets),
        node_xyz=model.node_xyz,
        frequencies_hz=freqs,
        mode_shapes=shapes,
        damping_ratios=zeta,
        rayleigh=(alpha, beta),
        bearing_names=names,
        reaction_modal=r_modal,
        reaction_static=r_static,
        reaction_direct_node=r_direct,
        gravity_modal_force=phi_full.T @ f_gravity,
        deck_shells=deck_shells,
        deck_line=deck_line,
        mass_per_node=masses,
        metadata=metadata,
        element_forces=element_forces(model, system, phi_full)
        if len(model.beam_nodes) + len(model.shell_nodes)
        else None,
        lanes=dict(model.lanes),
        deck_width=float(model.deck_width),
        carriageway=model.carriageway,
        footings=footings,
    )
    if path is not None:
        _write_cache(modal, path)
    return modal


def _modal_footings(model: BridgeModel, u_static: np.ndarray) -> dict[str, ModalFooting]:
    """Every footing with the force [N] (downward) and moment [N m] (about +y) its soil springs
    carry under the self-weight, from the full static solution."""
    out = {}
    for name, placed in model.footings.items():
        imp = placed.footing.impedance
        w, theta = u_static[6 * placed.node + VERTICAL], u_static[6 * placed.node + ROCKING]
        out[name] = ModalFooting(
            placed.footing, placed.node, -imp.vertical_stiffness * float(w), imp.rocking_stiffness * float(theta)
        )
    return out


def _read_cache(path: Path) -> ModalBridge | None:
    """The cached bridge, or None if there is none; an unreadable entry is warned about and
    recomputed (a cache never decides a result)."""
    if not path.exists():
        return None
    try:
        return ModalBridge.load(path)
    except (ValueError, OSError) as err:
        warnings.warn(f"modal cache entry unreadable, recomputing it: {err}", stacklevel=3)
        return None


def _write_cache(modal: ModalBridge, path: Path) -> None:
    """Store ``modal``; when the folder cannot be written (read-only, full disk) warn and go on
    without caching: the computed bridge is returned all the same."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        modal.save(path)
    except OSError as err:
        warnings.warn(
            f"modal cache not written ({path.parent}: {err.strerror or err}); continuing without it", stacklevel=3
        )


def _scipy_version() -> str:
    import scipy

    return scipy.__version__
