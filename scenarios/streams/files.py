"""The files of a traffic stream (``StreamResult.write``): ``traffic.json`` (the summary, the
run's settings and every statistic), ``windows.csv``, ``metrics.csv``, ``channels.csv``,
``lanes.csv``, ``presence.csv``, ``fatigue.csv`` and the figures ``metric_<k>.png``,
``presence.png``, ``fatigue_<k>.png`` and ``envelope_<k>.png`` (``scenarios.streams.plots``), and
the files of every extra reduction that writes its own (``write(out, duration)``, e.g. the
receivers' ``receivers.csv``), whose ``summary_lines(duration)`` go into ``summary.md``."""

from __future__ import annotations

import json
import platform
from pathlib import Path

import numpy as np

from bridge_ffrf.files import write_text_atomic

from ..studies.metrics import unit_label
from .tables import write_csv


def write_files(result, out: Path, command: str = "") -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    written = [
        result.write_windows(out / "windows.csv"),
        write_csv(out / "metrics.csv", result.metric_statistics()),
        write_csv(out / "channels.csv", result.channel_statistics()),
        write_csv(out / "lanes.csv", result.lanes()),
    ]
    presence = result.presence()
    k = np.arange(presence.time_with.size)
    rows = [{"vehicles_on_bridge": int(i), "time_s": float(t), "share": float(s)}
            for i, t, s in zip(k, presence.time_with, presence.share, strict=True)]  # fmt: skip
    written.append(write_csv(out / "presence.csv", rows))
    fatigue = result.fatigue()
    frows = [{"channel": c, "hour": h["hour"], "category": f["category"], "damage": h["damage"], "cycles": h["cycles"]}
             for c, f in fatigue.items() for h in f["hours"]]  # fmt: skip
    written.append(write_csv(out / "fatigue.csv", frows))
    summary = {
        "command": command,
        "summary": result.summary(),
        "traffic": _describe_traffic(result.run),
        "fatigue": {c: {k: x for k, x in f.items() if k != "detail"} for c, f in fatigue.items()},
        "presence": {"time_with_s": presence.time_with.tolist(), "events": presence.event_counts()},
        "metrics": result.metric_statistics(),
        "versions": {"python": platform.python_version(), "numpy": np.__version__},
    }
    written.append(write_text_atomic(out / "traffic.json", json.dumps(summary, indent=1, default=str) + "\n"))
    written.append(write_text_atomic(out / "summary.md", summary_markdown(result, presence, fatigue, command)))
    for reduction in result.extra.values():
        if hasattr(reduction, "write"):
            written += reduction.write(out, result.run.duration)
    from .plots import write_figures

    return written + write_figures(result, out, presence, fatigue)


def summary_markdown(result, presence, fatigue, command: str) -> str:
    """The stream's statistics as a page (``summary.md``)."""
    s = result.summary()
    lines = [
        "# Traffic stream",
        "",
        f"Command: `{command}`." if command else "",
        "",
        f"{s['vehicles']} vehicles in {s['duration_s'] / 3600:.4g} h on lanes {', '.join(result.run.traffic.lanes)}; "
        f"{s['windows']} windows integrated ({100 * s['recorded_share']:.1f} % of the time, {s['steps']} steps of "
        f"{s['step_size_s'] * 1e3:g} ms, windows of at most {s['window_s']:g} s) on the {s['engine']} engine.",
        _bridge_line(result.run),
        "",
        "## Vehicles per lane and hour",
        "",
        "| lane | hour | vehicles | mean gross weight [kN] | heaviest [kN] |",
        "|---|---|---|---|---|",
    ]
    for r in result.lanes():
        weights = f"{r['weight_mean'] / 1e3:.1f} | {r['weight_max'] / 1e3:.1f}"
        lines.append(f"| {r['lane']} | {r['hour']} | {r['vehicles']} | {weights} |")
    lines += ["", "## Vehicles on the bridge at once", "", "| vehicles | share of the time [%] |", "|---|---|"]
    lines += [f"| {k} | {100 * x:.2f} |" for k, x in enumerate(presence.share)]
    counts = presence.event_counts()
    events = ", ".join(f"{k} vehicles in {n}" for k, n in counts.items()) if counts else "none"
    lines += ["", f"Events with two or more vehicles on the bridge, by the most on it at once: {events}.", ""]
    units = result.units
    if result.run.metrics:
        lines += ["## Metrics per window, by hour", "", "| metric | unit | hour | windows | undefined | max | 50 % | "
                  "95 % | 99 % |", "|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
        for r in result.metric_statistics():
            cells = " | ".join("" if r[k] is None else f"{r[k]:.4g}" for k in ("max", "p50", "p95", "p99"))
            lines.append(f"| {r['metric']} | {unit_label(r['metric'], units)} | {r['hour']} | {r['windows']} | "
                         f"{r['undefined']} | {cells} |")  # fmt: skip
        lines.append("")
    if fatigue:
        lines += ["## Fatigue (EN 1993-1-9, rainflow ASTM E1049-85, Palmgren-Miner)", "",
                  "| channel | category | cycles | largest range [MPa] | damage | per hour | years to failure |",
                  "|---|---|---|---|---|---|---|"]  # fmt: skip
        for c, f in fatigue.items():
            life = f"{f['damage']:.4g} | {f['damage_per_hour']:.4g} | {f['years_to_failure']:.4g}"
            lines.append(f"| {c} | {f['category']} | {f['cycles']:.6g} | {f['max_range'] / 1e6:.4g} | {life} |")
        lines.append("")
    told = [r for r in result.extra.values() if hasattr(r, "summary_lines")]
    said = [line for r in told for line in r.summary_lines(s["duration_s"])]
    if said:
        lines += ["## Extra reductions", "", *[f"  - {x.strip()}" if x[:1] == " " else f"- {x}" for x in said], ""]
    return "\n".join(lines) + "\n"


def _bridge_line(run) -> str:
    """The bridge's modes and, where the run computes some channels alone (a fatigue grade), which."""
    f = run.bridge.frequencies_hz
    line = f"The bridge {run.bridge.name}: {f.size} modes, {f[0]:.4g} to {f[-1]:.4g} Hz."
    if run.channels is not None:
        line += (f" Each window computes {', '.join(run.channels)} alone (no vibration metric, reaction or "
                 "wheel load: a fatigue grade's stress ranges).")  # fmt: skip
    return "\n" + line


def _describe_traffic(run) -> dict:
    return {
        "stream": type(run.traffic).__name__,
        "lanes": dict(run.traffic.lanes),
        "bridge": run.bridge.name,
        "road": run.road.description,
        "observe": [str(o) for o in run.observe],
        "forces": list(run.forces),
        "metrics": list(run.metrics),
        "step_size_s": run.step_size,
        "window_s": run.window,
        "lead_s": run.lead,
        "tail_s": run.tail,
    }
