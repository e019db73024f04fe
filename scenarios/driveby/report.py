"""The drive-by study's outputs: ``driveby.csv``, ``damage.csv``, the figures and the generated
summary ``driveby.md`` (every number in it computed here from the rows, ``summary``)."""

from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from bridge_ffrf.files import write_text_atomic

from . import summary as s
from .damage import DAMAGE_COLUMNS
from .damage_report import damage_lines
from .study import COLUMNS, ROADS

FLOATS = ("speed [m/s]", "f_true [Hz]", "f_identified [Hz]", "error [-]", "uncertainty [Hz]", "bias [Hz]")


def write_csv(rows, path: Path, columns=COLUMNS) -> Path:
    """The rows as CSV with ``columns`` (floats to 6 significant digits)."""
    buffer = io.StringIO()
    w = csv.writer(buffer, lineterminator="\n")
    w.writerow(columns)
    for r in rows:
        w.writerow([f"{r[c]:.6g}" if isinstance(r[c], float) else r[c] for c in columns])
    write_text_atomic(path, buffer.getvalue())
    return path


def read_csv(path: Path) -> list[dict]:
    """Rows of a ``driveby.csv`` with their types back (numbers, booleans; ``pass`` an int or "all")."""
    out = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            row = dict(r)
            for c in FLOATS:
                row[c] = float(row.get(c, "nan"))  # a study written before its "uncertainty [Hz]" or "bias [Hz]": NaN
            row["sample"], row["mode"] = int(row["sample"]), int(row["mode"])
            row["pass"] = row["pass"] if row["pass"] == "all" else int(row["pass"])
            row["traffic"] = row["traffic"] == "True"
            out.append(row)
    return out


def _pct(x: float) -> str:
    return "failed" if np.isinf(x) else ("-" if np.isnan(x) else f"{100 * x:.2f}")


def _yes(x: bool) -> str:
    return "yes" if x else "no"


TARGET_HEAD = (
    "| bridge | best signal, method (A, B, <= 10 m/s, no traffic) | median [%] | worst [%] | flagged [%] | met "
    "| smooth <= 5 m/s: the worst method's worst [%] | every method within 1 % | a survey meets the rough-road "
    "target at [m/s] |"
)


def target_lines(rows, bridges) -> list[str]:
    """The targets' table: per bridge the best method on A and B up to 10 m/s, and the smooth road."""
    lines = [TARGET_HEAD, "|---|---|---|---|---|---|---|---|---|"]
    for b in bridges:
        t = s.rough_target(rows, b)
        sm = s.smooth_target(rows, b)
        worst = max(x[0] for x in sm.values()) if sm else float("nan")
        smooth = f"{_pct(worst)} | {_yes(all(m for _, m in sm.values())) if sm else '-'}"
        if not t:  # the grid holds no class A or B road at <= 10 m/s without other traffic
            lines.append(f"| {b} | not in this study's grid | - | - | - | - | {smooth} | {_survey_met(rows, b)} |")
            continue
        best = s.method_label((t["signal"], t["method"], t["sensor"]))
        if np.isinf(t["median"]):  # every method's median failed: none is the best
            best = "none: every method's median failed"
        lines.append(
            f"| {b} | {best} | {_pct(t['median'])} | {_pct(t['worst'])} "
            f"| {100 * t['flagged']:.0f} | {_yes(t['met'])} | {smooth} | {_survey_met(rows, b)} |"
        )
    return lines


def _survey_met(rows, bridge: str) -> str:
    """Per survey method (``summary.SURVEY_METHODS``), the nominal speeds [m/s] at which it meets
    the rough-road target on ``bridge`` alone (``summary.survey_target``), the sensor vehicle named
    where it is not the study's; 'none'."""
    found = []
    for method in s.SURVEY_METHODS:
        on = s.select(rows, bridge=bridge, method=method, mode=1)
        for sensor in dict.fromkeys(r["sensor"] for r in on):
            speeds = sorted({r["speed [m/s]"] for r in on if r["sensor"] == sensor})
            met = [f"{v:g}" for v in speeds if s.survey_target(rows, bridge, sensor, v, method).get("met")]
            if met:
                by = "" if sensor == s.DEFAULT_SENSOR else f" ({sensor})"
                found.append(f"{method}{by}: " + ", ".join(met))
    return "; ".join(found) or "none"


def method_table(rows, bridge: str, traffic: bool, mode: int = 1) -> list[str]:
    """Median abs(error) [%] (flagged failed) by (signal, method, sensor) and road class."""
    roads = [r for r in ROADS if s.select(rows, bridge=bridge, road=r)]
    lines = ["| signal, method | " + " | ".join(roads) + " |", "|---|" + "---|" * len(roads)]
    for key in s.methods_of(s.select(rows, bridge=bridge, traffic=traffic)):
        on = {"bridge": bridge, "traffic": traffic, "mode": mode, **s.of_method(key)}
        cells = [_pct(s.median_error(rows, road=r, **on)) for r in roads]
        lines.append(f"| {s.method_label(key)} | " + " | ".join(cells) + " |")
    return lines


def flag_lines(rows, bridges) -> list[str]:
    """Per bridge and road class: the share flagged and the share of unflagged results off by more
    than ``summary.TOLERANCE`` [%]."""
    head = "| bridge | " + " | ".join(f"{r}: flagged / silent [%]" for r in ROADS) + " |"
    lines = [head, "|---|" + "---|" * len(ROADS)]
    for b in bridges:
        cells = [f"{_pct(s.flagged_share(rows, b, r))} / {_pct(s.silent_share(rows, b, r))}" for r in ROADS]
        lines.append(f"| {b} | " + " | ".join(cells) + " |")
    return lines


def confusion_lines(rows) -> list[str]:
    """Per road class and flag: the rows it flags that are wrong (more than ``summary.TOLERANCE``
    off, or none) and right; and the unflagged ones, silent wrong and right."""
    lines = ["| road | flag | flagged and wrong | flagged and right |", "|---|---|---|---|"]
    for road in ROADS:
        table = s.flag_confusion(rows, road)
        for flag in sorted(table, key=lambda f: (f in ("any", "unflagged"), -sum(table[f]))):
            wrong, right = table[flag]
            name = {"any": "any flag", "unflagged": "unflagged (silent wrong / right)"}.get(flag, f"`{flag}`")
            lines.append(f"| {road} | {name} | {wrong} | {right} |")
    return lines


def smooth_lines(rows, bridges) -> list[str]:
    """Per bridge and method on the smooth road up to 5 m/s (mode 1, alone): the worst error with
    the flags aside, the shares flagged and below the noise, and the noise's 95 % bound on the
    frequency of the others (median)."""
    lines = ["| bridge | signal, method | worst abs(error), flags aside [%] | flagged [%] | below the noise [%] "
             "| noise's 95 % bound 1.96 u / f, median [%] |", "|---|---|---|---|---|---|"]  # fmt: skip
    for b in bridges:
        for key, (worst, flagged, below, bound) in s.smooth_bounds(rows, b).items():
            lines.append(f"| {b} | {s.method_label(key)} | {_pct(worst)} | {100 * flagged:.0f} | {100 * below:.0f} "
                         f"| {_pct(bound)} |")  # fmt: skip
    return [line.replace("| failed |", "| none found |") for line in lines]


SURVEY_HEAD = (
    "| bridge | sensor | method | nominal speed [m/s] | passes' speeds [m/s] | smooth [%] | A [%] | B [%] | C [%] "
    "| A and B: median / worst [%] | target met |"
)


def _signed(row) -> str:
    """A survey's error [%], signed, with its flags where it has any (then it counts as failed)."""
    if row is None:
        return "-"
    e = 100 * row["error [-]"]
    text = f"{e:+.2f}" if np.isfinite(e) else "none"
    return text if row["flag"] == "ok" else f"{text} ({row['flag']})"


def survey_lines(rows, bridges, passes: int) -> list[str]:
    """Per bridge, sensor vehicle, survey method (``summary.SURVEY_METHODS``) and nominal speed:
    mode 1 of the survey (``passes`` passes) on each road class, and the rough-road target on it
    alone."""
    from .study import speed_factors

    lines = [SURVEY_HEAD, "|---|---|---|---|---|---|---|---|---|---|---|"]
    low, high = min(speed_factors(passes)), max(speed_factors(passes))
    for b in bridges:
        on = s.select(rows, bridge=b, method=s.SURVEY_METHODS, mode=1)
        for sensor in dict.fromkeys(r["sensor"] for r in on):
            for method in s.SURVEY_METHODS:
                for v in sorted({r["speed [m/s]"] for r in on if r["method"] == method}):
                    at = {(r["road"]): r for r in s.select(on, sensor=sensor, method=method, **{"speed [m/s]": v})}
                    t = s.survey_target(rows, b, sensor, v, method)  # {} without a class A or B survey
                    met = _yes(t["met"]) if t and v <= s.ROUGH_TARGET["speed"] else "-"
                    score = f"{_pct(t['median'])} / {_pct(t['worst'])}" if t else "- / -"
                    cells = " | ".join(_signed(at.get(road)) for road in ROADS)
                    lines.append(f"| {b} | {sensor} | {method} | {v:g} | {low * v:.3g}-{high * v:.3g} | {cells} "
                                 f"| {score} | {met} |")  # fmt: skip
    return lines


def _settings_line(settings, n: int) -> str:
    return (
        f"Settings: speeds {', '.join(f'{x:g}' for x in settings.speeds)} m/s (nominal; the passes at x1, x1.1, "
        f"x0.9 of it); roads {', '.join(settings.roads)}; {settings.samples} roughness sample(s) per rough class; "
        f"{settings.passes} passes per group; sensor vehicles {', '.join(settings.sensors)}; step "
        f"{settings.step_size:g} s; accelerometer noise PSD {settings.noise_psd:.3g} (m/s^2)^2/Hz; search bands "
        f"+-{100 * settings.band_width:g} % about the true frequencies; {_survey_words(settings)}; {n} "
        "identifications."
    )


def _survey_words(settings) -> str:
    if not settings.survey:
        return "no survey"
    extra = "".join(f", and {sensor} on {bridge}" for bridge, sensor in settings.survey_extra)
    by = ", ".join(settings.sensors)
    return f"the survey {settings.survey} passes about each nominal speed, no traffic, by {by}{extra}"


def summary_markdown(rows, damage, settings, command: str, wall_time_s: float) -> str:
    """The generated ``driveby.md``."""
    bridges = list(dict.fromkeys(r["bridge"] for r in rows))
    lines = [
        "# Drive-by identification study (generated)", "",
        f"Generated by `{command}` in {wall_time_s:.0f} s of wall time; do not edit by hand.", "",
        _settings_line(settings, len(rows)), "",
        'A flagged result counts as failed ("failed": an infinite error) in every median and worst case below.', "",
        "## Targets", "", *target_lines(rows, bridges), "",
        "## Flagged and silent wrong results", "",
        f"Share of the results flagged, and of the unflagged ones more than {100 * s.TOLERANCE:g} % off (silent), "
        "per road class, all speeds, modes, methods and traffic:", "",
        *flag_lines(rows, bridges), "",
        "## What the flags catch", "",
        f"Per road class (all bridges, speeds, modes, methods and traffic), the rows each flag marks that are "
        f"wrong (more than {100 * s.TOLERANCE:g} % off, or none found) and right; a row with several flags counts "
        "under each:", "",
        *confusion_lines(rows), "",
        "## The survey", "",
        f"Mode 1 of the averaged distinct-speed survey ({settings.survey} passes at distinct speeds about each "
        "nominal one, no other traffic), by the residual's spectra averaged (`survey`) and by the matched stack "
        "of the same passes (`matched`, the moving sensor's split modelled): its signed error on each road, with "
        "its flags where it has any (a flagged survey counts as failed), and the rough-road target (classes A "
        f"and B, <= {s.ROUGH_TARGET['speed']:g} m/s) on it alone:", "",
        *(survey_lines(rows, bridges, settings.survey) if settings.survey else ["No survey was run."]), "",
        "## The smooth road up to 5 m/s", "",
        "Mode 1 without other traffic: the worst error of each method with the flags set aside, the share "
        "flagged, the share whose peak does not stand above the noise (flag `snr` or `none`: the car does not "
        "excite the bridge above the accelerometers' noise, and no method finds it), and for the others the "
        "median of the noise's 95 % bound on the frequency (1.96 standard uncertainties, "
        "`scenarios.driveby.uncertainty`): where it is near or above 1 %, the record is too short for 1 %, "
        "whatever the method.", "",
        *smooth_lines(rows, bridges),
    ]  # fmt: skip
    for b in bridges:
        # each frequency once as printed: rows read back from the csv (6 digits) beside rows made in
        # memory hold the same frequency as two floats
        f_true = dict.fromkeys(f"{f:.4g}" for f in sorted({r["f_true [Hz]"] for r in rows if r["bridge"] == b}))
        lines += ["", f"## {b} (true bending frequencies {', '.join(f_true)} Hz)", ""]
        for traffic in settings.traffic:
            lines += [f"Median |error| of mode 1 [%], all speeds, {'with' if traffic else 'without'} other traffic:",
                      "", *method_table(rows, b, traffic), ""]  # fmt: skip
    if damage:
        lines += ["## Damage", "", *damage_lines(damage)]
    return "\n".join(lines) + "\n"


def write_outputs(rows, damage, spectra, settings, out: Path, command: str, wall_time_s: float) -> list[Path]:
    """driveby.csv, damage.csv, driveby.md and the figures in ``out``; returns the paths written."""
    from .damage_plots import write_damage_figures
    from .plots import write_error_figure, write_spectra_figure

    out.mkdir(parents=True, exist_ok=True)
    written = [write_csv(rows, out / "driveby.csv")]
    if damage:
        written.append(write_csv(damage, out / "damage.csv", DAMAGE_COLUMNS))
        written += write_damage_figures(damage, out)
    for bridge, (curves, true_hz) in spectra.items():
        written.append(write_spectra_figure(curves, true_hz, bridge, out / f"spectra_{bridge}.png"))
        for traffic in settings.traffic:
            name = f"error_{bridge}_{'traffic' if traffic else 'alone'}.png"
            written.append(write_error_figure(rows, bridge, traffic, out / name))
    text = summary_markdown(rows, damage, settings, command, wall_time_s)
    written.append(write_text_atomic(out / "driveby.md", text))
    return written
