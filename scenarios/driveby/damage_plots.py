"""Figures of the damage study: the apparent profile's change along the deck
(``damage_profile.profile_curves``), measured and fitted, with the true zone and the zone found
marked, a panel per road (columns) and loss (rows), one figure per bridge; and the mode-1 drops
identified against true, a panel per bridge (``write_drop_figure``)."""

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
    if any(r["mode"] == 1 for r in damage):
        written.append(write_drop_figure(damage, out))
    return written


def write_drop_figure(damage, out):
    """``damage_drop.png`` in ``out``: each bridge's mode-1 drops, identified against true [%],
    by the averaged spectrum and by the matched survey (``damage_drop``), a colour per road (the
    roads drawn side by side about the true drop), filled where unflagged, with the issue's band
    (the true drop +-25 %)."""
    import matplotlib.pyplot as plt
    import numpy as np

    from bridge_ffrf.files import write_figure_atomic
    from postproc.plots import check_labelled

    rows = [r for r in damage if r["mode"] == 1]
    bridges = list(dict.fromkeys(r["bridge"] for r in rows))
    roads = list(dict.fromkeys(r["road"] for r in rows))
    colours = dict(zip(roads, ("tab:green", "tab:blue", "tab:orange", "tab:red", "tab:purple"), strict=False))
    fig, axes = plt.subplots(1, len(bridges), figsize=(3.6 * len(bridges), 3.8), squeeze=False)
    for ax, bridge in zip(axes[0], bridges, strict=True):
        mine = [r for r in rows if r["bridge"] == bridge]
        top = 100 * max(r["drop_true [-]"] for r in mine) * 1.3
        t = np.linspace(0, top, 2)
        ax.fill_between(t, 0.75 * t, 1.25 * t, color="0.85", label="true drop ± 25 %")
        ax.plot(t, t, color="k", lw=0.8)
        for r in mine:
            # the roads side by side about the true drop (a share of the panel's width), the methods too
            x = 100 * r["drop_true [-]"] + top * 0.012 * (roads.index(r["road"]) - (len(roads) - 1) / 2)
            for column, flag, marker, dx in (("matched_drop [-]", "matched_flag", "o", 0.004),
                                             ("drop_identified [-]", "flag", "s", -0.004)):  # fmt: skip
                ok = r[flag] == "ok"
                ax.plot(x + dx * top, 100 * r[column], marker, ms=5, color=colours[r["road"]],
                        mfc=colours[r["road"]] if ok else "none")  # fmt: skip
        found = [100 * r[c] for r in mine for c in ("matched_drop [-]", "drop_identified [-]")]
        ax.set_xlim(0, top)
        ax.set_ylim(1.1 * min(0.0, min(found)), 1.05 * max(top, max(found)))
        ax.set_title(f"{bridge} ({mine[0]['sensor']})", fontsize=9)
        ax.set_xlabel("true mode-1 drop [%]", fontsize=8)
        ax.set_ylabel("identified drop [%]", fontsize=8)
        ax.grid(True, alpha=0.3)
    kinds = (("o", "0.3", "matched survey"), ("s", "0.3", "averaged spectrum"))
    handles = [plt.Line2D([], [], ls="none", marker=m, color=c, label=label) for m, c, label in kinds]
    handles.append(plt.Line2D([], [], ls="none", marker="o", color="0.3", mfc="none", label="flagged (hollow)"))
    handles += [plt.Line2D([], [], ls="none", marker="o", color=c, label=f"road {r}") for r, c in colours.items()]
    handles.append(plt.Rectangle((0, 0), 1, 1, color="0.85", label="true drop ± 25 %"))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=8)
    fig.suptitle("Damage: the mode-1 frequency drop, identified against true (unflagged filled)")
    fig.tight_layout(rect=(0, 0.08, 1, 0.95))
    check_labelled(fig)
    path = out / "damage_drop.png"
    write_figure_atomic(fig, path, dpi=100)
    plt.close(fig)
    return path
