"""Tables, figures and the comparison with the paper for ``scenarios.paper``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .paper import BEARINGS, CASES, PAPER_OVL, SCALARS, SECTIONS, UNITS


def _unit(metric: str) -> str:
    return next((u for p, u in UNITS.items() if metric.startswith(p)), "")


def write_summary(out: Path, summary: dict, settings) -> None:
    cols = list(SCALARS)
    with open(out / "summary.csv", "w") as fh:
        fh.write(
            "case,"
            + ",".join(f"{c} [{_unit(c)}]" for c in cols)
            + ","
            + ",".join(f"{c}_std" for c in cols)
            + ",samples\n"
        )
        for case in CASES:
            s = summary[case]
            fh.write(
                case
                + ","
                + ",".join(f"{s[c]:.6g}" for c in cols)
                + ","
                + ",".join(f"{s[c + '_std']:.3g}" for c in cols)
                + f",{s['samples']}\n"
            )
    shown = (
        "ovl_Node11",
        "ovl_Node74",
        "ovl_min",
        "ovl_max",
        "x_ovl_max",
        "peak_acc_Node11",
        "peak_acc_Node74",
        "rms_dyn_A1_G1",
        "peak_dyn_A1_G1",
        "peak_wheel_load",
    )
    n = summary[CASES[0]]["samples"]
    lines = [
        f"Paper study: truck at {3.6 * settings.speed:.0f} km/h, step {settings.step_size:g} s, modes up to "
        f"{settings.cutoff_hz} Hz, {n} roughness sample(s) from seed {settings.seed}"
        + (" (mean, with the standard deviation in brackets)" if n > 1 else "")
        + ".",
        "",
        "| case | " + " | ".join(f"{c} [{_unit(c)}]" for c in shown) + " |",
        "|" + "---|" * (len(shown) + 1),
    ]
    for case in CASES:
        s = summary[case]

        def fmt(c, s=s):
            v = s[c] / 1e3 if _unit(c) == "N" else s[c]
            txt = f"{v:.2f}" if _unit(c) != "N" else f"{v:.2f} k"
            return txt + (f" ({(s[c + '_std'] / 1e3 if _unit(c) == 'N' else s[c + '_std']):.2f})" if n > 1 else "")

        lines.append(f"| {case} | " + " | ".join(fmt(c) for c in shown) + " |")
    (out / "summary.md").write_text("\n".join(lines).replace("[N]", "[kN]").replace(" k |", " |") + "\n")


def conclusions(summary: dict) -> list[dict]:
    """The paper's conclusions, each checked against our numbers."""
    s = summary
    mean_ovl = {c: float(np.mean(s[c]["ovl_along"])) for c in CASES}
    out = []
    pairs = [(f"ELASTO-{sec}-{k}", f"PIN-{sec}-{k}") for sec in SECTIONS for k in ("B", "NB")]
    ok = all(mean_ovl[e] > mean_ovl[p] for e, p in pairs)
    out.append(
        {
            "claim": "Elastomeric bearings vibrate more than pins (OVL along the span)",
            "reproduced": ok,
            "numbers": "; ".join(f"{e} {mean_ovl[e]:.1f} vs {p} {mean_ovl[p]:.1f} dB (mean OVL)" for e, p in pairs),
        }
    )

    def near_joint(x):
        return x < 15.0 or x > 91.0

    def near_midspan(x):
        return abs(x - 26.5) < 13.25 or abs(x - 79.5) < 13.25

    e_ok = all(near_joint(s[c]["x_ovl_max"]) for c in CASES if c.startswith("ELASTO"))
    p_ok = all(near_midspan(s[c]["x_ovl_max"]) for c in CASES if c.startswith("PIN"))
    out.append(
        {
            "claim": "The dominant level sits near the expansion joint for elastomeric bearings (x < 15 m or "
            "> 91 m) and near midspan for pins (middle half of a span)",
            "reproduced": e_ok and p_ok,
            "numbers": "; ".join(f"{c}: max OVL at x = {s[c]['x_ovl_max']:.1f} m" for c in CASES),
        }
    )
    ok = all(s[f"{b}-WR-B"]["peak_acc_Node11"] < s[f"{b}-WO-B"]["peak_acc_Node11"] for b in BEARINGS)
    out.append(
        {
            "claim": "WR curtails the impulsive response (peak acceleration at Node11, with bumps) for both "
            "bearing types",
            "reproduced": ok,
            "numbers": "; ".join(
                f"{b}: WO-B {s[f'{b}-WO-B']['peak_acc_Node11']:.3f}, WR-B {s[f'{b}-WR-B']['peak_acc_Node11']:.3f} m/s^2"
                for b in BEARINGS
            ),
        }
    )
    ok = all(s[f"{b}-WO-NB"]["rms_dyn_A1_G1"] < s[f"{b}-WR-B"]["rms_dyn_A1_G1"] for b in BEARINGS)
    out.append(
        {
            "claim": "Removing the bumps reduces the dynamic reaction (RMS at A1, G1) more than reinforcing does",
            "reproduced": ok,
            "numbers": "; ".join(
                f"{b}: WO-B {s[f'{b}-WO-B']['rms_dyn_A1_G1'] / 1e3:.2f}, WR-B "
                f"{s[f'{b}-WR-B']['rms_dyn_A1_G1'] / 1e3:.2f}, WO-NB "
                f"{s[f'{b}-WO-NB']['rms_dyn_A1_G1'] / 1e3:.2f} kN"
                for b in BEARINGS
            ),
        }
    )
    ok = all(
        min((f"{b}-{sec}-{k}" for sec in SECTIONS for k in ("B", "NB")), key=lambda c: s[c][metric]) == f"{b}-WR-NB"
        for b in BEARINGS
        for metric in ("ovl_max", "rms_dyn_A1_G1")
    )
    out.append(
        {
            "claim": "WR plus no bump is best (lowest maximum OVL and lowest RMS dynamic reaction)",
            "reproduced": ok,
            "numbers": "; ".join(
                f"{c}: OVL max {s[c]['ovl_max']:.1f} dB, RMS {s[c]['rms_dyn_A1_G1'] / 1e3:.2f} kN" for c in CASES
            ),
        }
    )
    return out


def write_comparison(out: Path, summary: dict, settings) -> list[dict]:
    lines = [
        "# The paper says / we get",
        "",
        "## Overall vibration level along the span (Fig. 11)",
        "",
        "| case | paper OVL range [dB] | ours [dB] | ours at Node11 / Node74 [dB] |",
        "|---|---|---|---|",
    ]
    for case in CASES:
        lo, hi = PAPER_OVL[case]
        s = summary[case]
        lines.append(
            f"| {case} | {lo}-{hi} | {s['ovl_min']:.1f}-{s['ovl_max']:.1f} | "
            f"{s['ovl_Node11']:.1f} / {s['ovl_Node74']:.1f} |"
        )
    checks = conclusions(summary)
    lines += ["", "## The paper's conclusions, checked", ""]
    for c in checks:
        lines += [f"- **{'reproduced' if c['reproduced'] else 'NOT reproduced'}**: {c['claim']}. {c['numbers']}."]
    lines += [
        "",
        f"Settings: step {settings.step_size:g} s, modes up to {settings.cutoff_hz} Hz, "
        f"{settings.samples} roughness sample(s) from seed {settings.seed}, truck at y = "
        f"{settings.lateral_position} m.",
    ]
    (out / "comparison.md").write_text("\n".join(lines) + "\n")
    return checks


def write_figures(out: Path, summary: dict, series: dict, settings) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from bridge_ffrf.modes import figure5_modes, plot_mode
    from postproc import plots

    from .paper import modal_bridge
    from .road import Road
    from .road_plots import plot_road_psd

    paths = []

    def save(fig, name):
        fig.tight_layout()
        p = out / name
        fig.savefig(p, dpi=100)
        plt.close(fig)
        paths.append(p)

    modal = modal_bridge("ELASTO-WO-B", settings)
    modes = figure5_modes(modal)
    fig, axes = plt.subplots(len(modes), 1, figsize=(9, 2.2 * len(modes)), squeeze=False)
    for ax, k in zip(axes[:, 0], modes, strict=True):
        plot_mode(modal, k, ax=ax)
    fig.suptitle("Fig. 5: mode shapes, ELASTO-WO")
    save(fig, "fig05_modes.png")

    ax = plot_road_psd(Road.paper(seed=settings.seed))
    ax.set_title(f"Fig. 6: roughness PSD, seed {settings.seed}")
    save(ax.figure, "fig06_roughness_psd.png")

    s = series["ELASTO-WO-B"]
    fig, axes = plt.subplots(2, 2, figsize=(11, 5.5))
    for row, node in enumerate(("V1", "V2")):
        plots.plot_history_and_spectrum(s["time"], s[f"{node}.acceleration"], ax=axes[row], label=f"{node} acc.")
    fig.suptitle("Fig. 7: accelerations at V1 / V2 and their spectra, ELASTO-WO-B")
    save(fig, "fig07_V1_V2.png")

    for fig_no, bearing in ((8, "PIN"), (9, "ELASTO")):
        chosen = [f"{bearing}-WO-B", f"{bearing}-WR-B", f"{bearing}-WO-NB"]
        fig, axes = plt.subplots(3, 3, figsize=(13, 7.5), sharex=True)
        for col, case in enumerate(chosen):
            s = series[case]
            axes[0, col].plot(s["time"], np.array(s["truck.axle2_left.load"]) / 1e3, lw=0.7)
            axes[0, col].set_title(case)
            axes[1, col].plot(s["time"], s["Node11.acceleration"], lw=0.6)
            axes[2, col].plot(s["time"], s["Node74.acceleration"], lw=0.6)
        for row, label in enumerate(
            ("tandem front-left wheel load [kN]", "Node11 acc. [m/s$^2$]", "Node74 acc. [m/s$^2$]")
        ):
            axes[row, 0].set_ylabel(label)
        for ax in axes[2]:
            ax.set_xlabel("time [s]")
        fig.suptitle(f"Fig. {fig_no}: wheel load and deck accelerations, {bearing}")
        save(fig, f"fig{fig_no:02d}_{bearing.lower()}_histories.png")

    fig, axes = plt.subplots(2, 2, figsize=(13, 7))
    for row, bearing in enumerate(BEARINGS):
        for col, node in enumerate(("Node11", "Node74")):
            cases = [c for c in CASES if c.startswith(bearing)]
            plots.plot_band_levels(
                summary[cases[0]]["band_centres"],
                {c: summary[c]["band_levels"][node] for c in cases},
                ax=axes[row, col],
            )
            axes[row, col].set_title(f"{bearing}, {node}")
    fig.suptitle("Fig. 10: 1/3-octave vibration levels (JIS C 1510 vertical)")
    save(fig, "fig10_band_levels.png")

    def per_bearing(draw, title, name, figsize=(13, 4)):
        """One panel per bearing type; ``draw(cases, ax)`` fills it."""
        fig, axes = plt.subplots(1, 2, figsize=figsize, sharey=True)
        for ax, bearing in zip(axes, BEARINGS, strict=True):
            draw([c for c in CASES if c.startswith(bearing)], ax)
            ax.set_title(bearing)
        fig.suptitle(title)
        save(fig, name)

    per_bearing(
        lambda cs, ax: plots.plot_ovl_along(summary[cs[0]]["x_along"], {c: summary[c]["ovl_along"] for c in cs}, ax=ax),
        "Fig. 11: overall vibration level along the centreline",
        "fig11_ovl_along_span.png",
    )
    per_bearing(
        lambda cs, ax: plots.plot_reaction(series[cs[0]]["time"], {c: series[c]["A1_G1.dynamic"] for c in cs}, ax=ax),
        "Fig. 12: dynamic component of the reaction at A1, girder G1",
        "fig12_reaction_A1_G1.png",
    )
    per_bearing(
        lambda cs, ax: plots.plot_rms_bars({c: summary[c]["rms_dyn_A1_G1"] for c in cs}, ax=ax),
        "Fig. 13: RMS of the dynamic reaction at A1, girder G1",
        "fig13_rms_reactions.png",
        figsize=(11, 3.8),
    )
    return paths
