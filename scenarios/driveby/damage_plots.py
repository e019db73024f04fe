"""Figures of the damage study: the apparent profile's change along the deck
(``damage_profile.profile_curves``), measured and fitted, with the true zone and the zone found
marked, a panel per road (columns) and loss (rows), one figure per bridge."""

from __future__ import annotations

from .damage import PROFILE_PASSES, PROFILE_SPEED


def plot_profile_change(row, ax=None):
    """One (bridge, road, loss)'s curves [mm] along the deck [m]: the measured change, the
    fitted zone's, the true zone (shaded) and the zone found (outlined)."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(5, 3.5))
    c = row["profile"]
    half = (c["zone"][1] - c["zone"][0]) / 2
    ax.axvspan(row["x_true [m]"] - half, row["x_true [m]"] + half, color="tab:red", alpha=0.15, label="true zone")
    ax.axvspan(*c["zone"], fill=False, edgecolor="k", ls="--", lw=1.0, label="zone found")
    ax.plot(c["x"], 1e3 * c["measured"], color="tab:blue", lw=1.0, label="measured (damaged - sound)")
    ax.plot(c["x"], 1e3 * c["fitted"], color="k", lw=1.2, label="fitted zone's static change")
    flag = "" if row["x_flag"] == "ok" else f" ({row['x_flag']})"
    ax.set_title(f"{row['road']}, {100 * row['loss']:g} % loss: x {row['x_identified [m]']:.3g} m{flag}", fontsize=8)
    ax.set_xlabel("front axle at x [m]", fontsize=8)
    ax.set_ylabel("change [mm]", fontsize=8)
    ax.grid(True, alpha=0.3)
    return ax


def write_damage_figures(damage, out) -> list:
    """``damage_<bridge>.png`` in ``out`` for every bridge of the damage rows that carry curves."""
    import matplotlib.pyplot as plt

    from bridge_ffrf.files import write_figure_atomic
    from postproc.plots import check_labelled

    written = []
    with_curves = [r for r in damage if "profile" in r]
    for bridge in dict.fromkeys(r["bridge"] for r in with_curves):
        rows = [r for r in with_curves if r["bridge"] == bridge]
        roads = list(dict.fromkeys(r["road"] for r in rows))
        losses = sorted({r["loss"] for r in rows})
        fig, axes = plt.subplots(len(losses), len(roads), figsize=(3.4 * len(roads), 2.6 * len(losses)), sharex=True,
                                 sharey="row", squeeze=False)  # fmt: skip
        for r in rows:
            plot_profile_change(r, axes[losses.index(r["loss"])][roads.index(r["road"])])
        handles, labels = axes[0][0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8)
        fig.suptitle(f"{bridge}: the apparent profile's change (damaged minus sound survey), {PROFILE_PASSES} passes "
                     f"about {PROFILE_SPEED:g} m/s of the {rows[0]['sensor']}")  # fmt: skip
        fig.tight_layout(rect=(0, 0.04, 1, 0.97))
        check_labelled(fig)
        path = out / f"damage_{bridge}.png"
        write_figure_atomic(fig, path, dpi=100)
        plt.close(fig)
        written.append(path)
    return written
