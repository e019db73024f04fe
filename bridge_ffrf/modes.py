"""Mode labels (bending, torsion, deck, lateral, longitudinal) and mode-shape plots.

A label is derived from where a mode's kinetic energy goes (no Exudyn, no FE model
needed; only the ``ModalBridge``):

- horizontal share > 1/2: ``"longitudinal"`` or ``"lateral"``, whichever dominates;
- otherwise the vertical shape is split, station by station along x, into the part a
  rigid cross-section can carry (w = a + b*y) and the rest. If the rest holds more than
  half the vertical energy, the deck itself bends: ``"deck bending"``.
- the rigid part is split into its symmetric (a) and antisymmetric (b*y) energies:
  ``"bending"`` (antisymmetric < 20 %), ``"torsion"`` (> 80 %), else
  ``"bending+torsion"``.
"""

from __future__ import annotations

import numpy as np

from .modal import ModalBridge


def _energy_split(modal: ModalBridge) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    m = modal.mass_per_node
    phi = modal.mode_shapes[:, :3, :]
    shares = np.einsum("nd,ndm->dm", m, phi**2)
    shares = shares / shares.sum(axis=0)
    x, y = modal.node_xyz[:, 0], modal.node_xyz[:, 1]
    wz = phi[:, 2, :]
    mz = m[:, 2]
    sym = np.zeros(modal.n_modes)
    anti = np.zeros(modal.n_modes)
    rest = np.zeros(modal.n_modes)
    stations = np.unique(np.round(x, 6))
    for xs in stations:
        idx = np.nonzero(np.isclose(x, xs, atol=1e-6))[0]
        w = wz[idx]
        if len(idx) < 3 or np.ptp(y[idx]) == 0:
            sym += mz[idx] @ w**2
            continue
        sw = np.sqrt(mz[idx])
        basis = np.column_stack([np.ones(len(idx)), y[idx] - np.average(y[idx], weights=mz[idx])])
        coef, *_ = np.linalg.lstsq(basis * sw[:, None], w * sw[:, None], rcond=None)
        fit_sym = np.outer(basis[:, 0], coef[0])
        fit_anti = np.outer(basis[:, 1], coef[1])
        sym += mz[idx] @ fit_sym**2
        anti += mz[idx] @ fit_anti**2
        rest += mz[idx] @ (w - fit_sym - fit_anti) ** 2
    return shares, sym, anti, rest


def label_modes(modal: ModalBridge) -> list[str]:
    """A short label per mode; see the module docstring for the rule."""
    shares, sym, anti, rest = _energy_split(modal)
    labels = []
    for k in range(modal.n_modes):
        ex, ey, ez = shares[:, k]
        vertical = sym[k] + anti[k] + rest[k]
        if ez < 0.5:
            labels.append("longitudinal" if ex >= ey else "lateral")
        elif rest[k] > 0.5 * vertical:
            labels.append("deck bending")
        else:
            a = anti[k] / (sym[k] + anti[k])
            labels.append("bending" if a < 0.2 else "torsion" if a > 0.8 else "bending+torsion")
    return labels


def plot_mode(modal: ModalBridge, mode: int, ax=None, scale: float | None = None):
    """Plot the vertical shape of mode ``mode`` (1-based) over the deck plan.

    A filled contour of the vertical displacement over (x, y) for a plate deck, a line
    for a beam bridge. Returns the axes; nothing is shown.
    """
    import matplotlib.pyplot as plt
    import matplotlib.tri as mtri

    if not 1 <= mode <= modal.n_modes:
        raise ValueError(f"mode must lie in 1..{modal.n_modes}, got {mode!r}")
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 2.4))
    w = modal.mode_shapes[:, 2, mode - 1]
    w = w / np.abs(w).max()
    label = label_modes(modal)[mode - 1]
    title = f"mode {mode}: {modal.frequencies_hz[mode - 1]:.2f} Hz ({label})"
    if len(modal.deck_shells):
        xy = modal.node_xyz[:, :2]
        tris = np.vstack([modal.deck_shells[:, [0, 1, 2]], modal.deck_shells[:, [0, 2, 3]]])
        tri = mtri.Triangulation(xy[:, 0], xy[:, 1], tris)
        cs = ax.tricontourf(tri, w, levels=np.linspace(-1, 1, 21), cmap="RdBu_r")
        ax.set_ylabel("y [m]")
        ax.set_aspect("equal")
        ax.figure.colorbar(cs, ax=ax, label="w / max|w|", shrink=0.8)
    else:
        idx = modal.deck_line
        ax.plot(modal.node_xyz[idx, 0], w[idx], "-o", ms=2)
        ax.set_ylabel("w / max|w|")
    ax.set_xlabel("x [m]")
    ax.set_title(title)
    return ax


#: What the paper quotes (Sec. 3.1, 4.1, Fig. 5), by 1-based mode number.
PAPER_QUOTES = {
    3: "3.37 Hz (bending + torsion)",
    19: "~18 Hz (deck bending at span centre)",
    120: "102.65 Hz (WO), 106.15 Hz (WR)",
}


def frequency_table(modals: dict[str, ModalBridge], n_rows: int = 20) -> str:
    """Markdown table: frequency and label of the first ``n_rows`` modes per variant,
    plus mode 120 when available, next to what the paper quotes."""
    names = list(modals)
    labels = {k: label_modes(v) for k, v in modals.items()}
    head = "| mode | " + " | ".join(names) + " | paper |"
    lines = [head, "|" + "---|" * (len(names) + 2)]
    rows = list(range(1, n_rows + 1))
    if all(m.n_modes >= 120 for m in modals.values()) and n_rows < 120:
        rows.append(120)
    for r in rows:
        cells = []
        for k in names:
            m = modals[k]
            cells.append(f"{m.frequencies_hz[r - 1]:.2f} {labels[k][r - 1]}" if r <= m.n_modes else "")
        lines.append(f"| {r} | " + " | ".join(cells) + f" | {PAPER_QUOTES.get(r, '')} |")
    return "\n".join(lines) + "\n"


def figure5_modes(modal: ModalBridge) -> list[int]:
    """1-based numbers of the modes the paper shows in Fig. 5: the first bending, the
    first torsion, the first symmetric bending (the paper's "bending + torsion" third
    mode) and mode 19 (deck bending). Horizontal modes (elastomeric sway) are skipped."""
    labels = label_modes(modal)
    bending = [k + 1 for k, lab in enumerate(labels) if lab.startswith("bending")]
    torsion = [k + 1 for k, lab in enumerate(labels) if lab == "torsion"]
    chosen = bending[:1] + torsion[:1] + bending[1:2] + ([19] if modal.n_modes >= 19 else [])
    return sorted(set(chosen))


def write_modes_report(modals: dict[str, ModalBridge], out_dir, modes=None) -> list:
    """Write ``frequencies.csv``, ``frequencies.md`` and one PNG of mode shapes per
    variant into ``out_dir``: ``modes`` (1-based), default ``figure5_modes``, the
    paper's Fig. 5. Returns the written paths."""
    import csv
    from pathlib import Path

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    with open(out / "frequencies.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["variant", "mode", "frequency_hz", "damping_ratio", "label"])
        for name, m in modals.items():
            for k, (f, z, lab) in enumerate(zip(m.frequencies_hz, m.damping_ratios, label_modes(m), strict=False)):
                w.writerow([name, k + 1, f"{f:.6f}", f"{z:.6f}", lab])
    written.append(out / "frequencies.csv")
    (out / "frequencies.md").write_text(frequency_table(modals))
    written.append(out / "frequencies.md")
    for name, m in modals.items():
        shown = [k for k in (modes or figure5_modes(m)) if k <= m.n_modes]
        fig, axes = plt.subplots(len(shown), 1, figsize=(9, 2.3 * len(shown)), squeeze=False)
        for ax, k in zip(axes[:, 0], shown, strict=False):
            plot_mode(m, k, ax=ax)
        fig.suptitle(f"{name}: mode shapes (vertical component)")
        fig.tight_layout()
        path = out / f"modes_{name}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)
    return written
