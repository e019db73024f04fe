"""The floor study (``vbi driveby --floor``): per bridge and road class of the rough-road target,
the floor of the study's records, what the study achieves and what it takes (``floor``), and
a run of that configuration on fresh roads to show whether the existing methods then reach it.

The run on fresh roads: the configuration ``floor.best_configuration`` finds (a nominal speed
and N passes, the passes at the study's speed factors in turn), without other traffic, on
roughness samples the study did not use (``REACH_SAMPLES``: other road seeds of each class),
every signal and method of the study; the residual's averaged spectrum is the method it is
chosen for. Beside it, the study's surveys (``survey``: the plain average and the matched
stack) at every nominal speed of the rough-road target on the same fresh roads
(``survey_reach_rows``): what they give on roads the study did not judge them on. A flagged
result is a failure, as in the study.
"""

from __future__ import annotations

import numpy as np

from .floor import FLOOR_COLUMNS, best_configuration, floors, road_left, split_speed
from .study import road_label
from .summary import DEFAULT_SENSOR, ROUGH_TARGET, select

#: Roughness samples of the run on fresh roads (the study uses sample 0 of each class).
REACH_SAMPLES = (1, 2, 3)
REACH_COLUMNS = ("bridge", "road", "sample", "speed [m/s]", "passes", "signal", "method", "pass", "f_true [Hz]",
                 "f_identified [Hz]", "error [-]", "flag", "sensor")  # fmt: skip


def floor_rows(study_rows, bridges, settings, progress=None) -> list[dict]:
    """One row per bridge (a ``bridges.StudyBridge``) and class of the target (``FLOOR_COLUMNS``):
    the residual's single-pass floor and the study's result for it, the configuration that
    reaches the target, and what is left of the road in the residual at that speed (or the slowest)."""
    out = []
    for bridge in bridges:
        speed, n, scatter, split = best_configuration(study_rows, bridge.name, settings.tolerance)
        for road in ROUGH_TARGET["roads"]:
            floor_med, floor_max, err_med, err_max, flagged = floors(study_rows, bridge.name, road)[
                ("residual", "peak")
            ]
            left = road_left(bridge, road, speed if np.isfinite(speed) else min(settings.speeds), settings)
            out.append(dict(zip(FLOOR_COLUMNS, (
                bridge.name, road, "residual", "peak", floor_med, floor_max, err_med, err_max, flagged, speed,
                n if n is not None else 0, scatter, split, left["road"] / left["noise"], left["peak_over_background"],
                split_speed(study_rows, bridge.name, settings.tolerance),
            ), strict=True)))  # fmt: skip
            if progress is not None:
                progress(f"floor: {bridge.name}, {road_label(road)}")
    return out


def reach_rows(bridge, speed: float, passes: int, settings, progress=None, sensor: str = DEFAULT_SENSOR) -> list[dict]:
    """The residual's rows (``REACH_COLUMNS``) of ``passes`` passes at nominal ``speed`` [m/s] over
    ``bridge`` by ``sensor`` (a key of ``SENSOR_VEHICLES``) on the fresh roads of the target's
    classes (module docstring)."""
    from .identify import search_bands
    from .passes import make_road
    from .runs import group_rows
    from .study import group_passes, speed_factors

    one = settings.with_(passes=passes)
    bands = search_bands(bridge.true_hz, settings.band_width)
    out = []
    for road in ROUGH_TARGET["roads"]:
        for sample in REACH_SAMPLES:
            profile = make_road(road, sample, bridge, speed * min(speed_factors(passes)))
            group = group_passes(bridge, profile, sample, speed, False, sensor, one)
            found = group_rows(group, bands, bridge.true_hz, settings.resolution, bridge.half_waves,
                               settings.tolerance, settings.outlier_level)  # fmt: skip
            common = {"bridge": bridge.name, "road": road, "sample": sample, "speed [m/s]": speed, "passes": passes,
                      "sensor": sensor}  # fmt: skip
            out += [{**common, **{c: r[c] for c in REACH_COLUMNS if c in r}}
                    for r in found if r["mode"] == 1 and r["signal"] == "residual"]  # fmt: skip
            if progress is not None:
                where = f"{bridge.name}, {road_label(road)}, sample {sample}"
                progress(f"fresh road: {where}, {passes} passes at {speed:g} m/s, {sensor}")
    return out


def survey_reach_rows(bridge, settings, progress=None) -> list[dict]:
    """The rows (``REACH_COLUMNS``, mode 1) of the surveys (``study.run_survey``: ``settings.survey``
    passes about each nominal speed of ``settings`` up to the rough-road target's top speed, no
    other traffic) over ``bridge`` by each of its survey sensors, on the fresh roads of the
    target's classes (``REACH_SAMPLES``): the plain survey's and the matched stack's."""
    from .study import run_survey

    out = []
    speeds = [v for v in settings.speeds if v <= ROUGH_TARGET["speed"]]
    for sensor in settings.survey_sensors(bridge.name):
        for speed in speeds:
            for road in ROUGH_TARGET["roads"]:
                for sample in REACH_SAMPLES:
                    rows = run_survey(bridge, road, sample, speed, False, sensor, settings, settings.survey)
                    common = {"bridge": bridge.name, "road": road, "sample": sample, "speed [m/s]": speed,
                              "passes": settings.survey, "sensor": sensor}  # fmt: skip
                    out += [{**common, **{c: r[c] for c in REACH_COLUMNS if c in r}} for r in rows if r["mode"] == 1]
                    if progress is not None:
                        where = f"{bridge.name}, {road_label(road)}, sample {sample}"
                        what = f"survey of {settings.survey} passes about {speed:g} m/s"
                        progress(f"fresh road: {where}, {what}, {sensor}")
    return out


def reach_scores(rows, bridge: str, method: str = "peak-average", sensor: str = DEFAULT_SENSOR):
    """(median, worst abs(error) [-] with flagged results failed, share flagged [-], results) of
    ``method`` on the residual in the run on fresh roads of ``bridge`` by ``sensor``."""
    picked = select(rows, bridge=bridge, signal="residual", method=method, sensor=sensor)
    if not picked:
        return float("nan"), float("nan"), float("nan"), 0
    e = np.array([abs(r["error [-]"]) if r["flag"] == "ok" and np.isfinite(r["error [-]"]) else np.inf for r in picked])
    return float(np.median(e)), float(e.max()), float(np.mean(np.isinf(e))), len(picked)


def run_floor(study_rows, settings, progress=None) -> tuple[list[dict], list[dict]]:
    """The floor rows of every bridge of ``settings`` and the runs on fresh roads: of the
    configuration that reaches the target (``floor.best_configuration``), or, where none is
    found, of the most passes the search considers at the slowest speed (what the flags cannot
    vouch for may still be right); and the survey of every other sensor vehicle of
    ``settings.survey_extra`` (``study.SURVEY_PASSES`` passes at the slowest speed) on its bridge."""
    from .floor import MAX_PASSES
    from .study import SURVEY_PASSES

    bridges = settings.study_bridges()
    table = floor_rows(study_rows, bridges, settings, progress)
    reach = []
    for bridge in bridges:
        speed, n, *_ = best_configuration(study_rows, bridge.name, settings.tolerance)
        if n is None:
            speed, n = min(settings.speeds), MAX_PASSES
        reach += reach_rows(bridge, speed, n, settings, progress)
        for sensor in settings.survey_sensors(bridge.name):
            if sensor != DEFAULT_SENSOR:
                reach += reach_rows(bridge, min(settings.speeds), SURVEY_PASSES, settings, progress, sensor)
        reach += survey_reach_rows(bridge, settings, progress)
    return table, reach


def _pct(x: float) -> str:
    return "failed" if np.isinf(x) else ("-" if np.isnan(x) else f"{100 * x:.1f}")


def _blocked(r) -> str:
    """Why no configuration of ``floor.passes_needed`` reaches the target on a floor row."""
    from .floor import MAX_PASSES

    if r["split_part [-]"] >= ROUGH_TARGET["median"]:
        return (f"none at 2-10 m/s: the split alone is {100 * r['split_part [-]']:.1f} % at 2 m/s; "
                f"<= {r['split_speed [m/s]']:.1f} m/s brings it to 2 %")  # fmt: skip
    return f"none at 2-10 m/s in {MAX_PASSES} passes: one pass scatters by {100 * r['scatter [-]']:.1f} %"


def floor_lines(table, reach) -> list[str]:
    """The markdown table of the floor study: per bridge and class the floor, the study's
    result, what it takes, and the run on fresh roads."""
    lines = [
        "| bridge | class | one pass's floor: median / largest [%] | the study, flags aside: median / worst [%] "
        "| flagged [%] | road left over sensor noise [-] | what it takes | on fresh roads: median / worst [%] "
        "(flags aside), flagged |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in table:
        n = int(r["passes_needed"])
        takes = f"{n} passes at {r['speed [m/s]']:g} m/s, averaged" if n else _blocked(r)
        on = [x for x in reach if x["road"] == r["road"] and x["bridge"] == r["bridge"]]
        med, worst, flagged, count = reach_scores(on, r["bridge"])
        aside = reach_scores([{**x, "flag": "ok"} for x in on], r["bridge"])
        fresh = (f"{_pct(med)} / {_pct(worst)} ({_pct(aside[0])} / {_pct(aside[1])}), "
                 f"{round(flagged * count)} of {count}") if count else "not run"  # fmt: skip
        if count and not n:
            fresh += f" ({int(on[0]['passes'])} passes at {on[0]['speed [m/s]']:g} m/s)"
        lines.append(
            f"| {r['bridge']} | {r['road']} | {_pct(r['floor_median [-]'])} / {_pct(r['floor_largest [-]'])} "
            f"| {_pct(r['error_median [-]'])} / {_pct(r['error_worst [-]'])} | {100 * r['flagged [-]']:.0f} "
            f"| {r['road_over_noise [-]']:.2f} | {takes} | {fresh} |"
        )
    return lines + other_sensor_lines(reach) + fresh_survey_lines(reach)


def other_sensor_lines(reach) -> list[str]:
    """The fresh-road runs of sensor vehicles other than ``summary.DEFAULT_SENSOR``, per bridge and
    class: the residual's averaged spectrum, flagged results failed (flags aside in brackets)."""
    others = list(dict.fromkeys((x["bridge"], x["sensor"]) for x in reach if x["sensor"] != DEFAULT_SENSOR))
    if not others:
        return []
    lines = ["", "| bridge | sensor vehicle | class | passes | on fresh roads: median / worst [%] (flags aside), "
             "flagged |", "|---|---|---|---|---|"]  # fmt: skip
    for bridge, sensor in others:
        for road in ROUGH_TARGET["roads"]:
            on = [x for x in reach if (x["bridge"], x["sensor"], x["road"]) == (bridge, sensor, road)]
            med, worst, flagged, count = reach_scores(on, bridge, sensor=sensor)
            aside = reach_scores([{**x, "flag": "ok"} for x in on], bridge, sensor=sensor)
            lines.append(f"| {bridge} | {sensor} | {road} | {int(on[0]['passes'])} at {on[0]['speed [m/s]']:g} m/s "
                         f"| {_pct(med)} / {_pct(worst)} ({_pct(aside[0])} / {_pct(aside[1])}), "
                         f"{round(flagged * count)} of {count} |")  # fmt: skip
    return lines


def fresh_survey_lines(reach) -> list[str]:
    """The surveys on fresh roads (``survey_reach_rows``), per bridge, sensor vehicle, nominal
    speed and survey method: classes A and B together, flagged results failed (flags aside in
    brackets), and how many were flagged."""
    from .summary import SURVEY_METHODS

    on = [x for x in reach if x["method"] in SURVEY_METHODS]
    if not on:
        return []
    lines = ["", "| bridge | sensor vehicle | nominal speed [m/s] | method | classes A and B on fresh roads: median / "
             "worst [%] (flags aside), flagged |", "|---|---|---|---|---|"]  # fmt: skip
    for bridge, sensor in dict.fromkeys((x["bridge"], x["sensor"]) for x in on):
        for speed in sorted({x["speed [m/s]"] for x in on if (x["bridge"], x["sensor"]) == (bridge, sensor)}):
            for method in SURVEY_METHODS:
                at = [x for x in on if (x["bridge"], x["sensor"], x["speed [m/s]"]) == (bridge, sensor, speed)]
                med, worst, flagged, count = reach_scores(at, bridge, method, sensor)
                aside = reach_scores([{**x, "flag": "ok"} for x in at], bridge, method, sensor)
                cells = f"{_pct(med)} / {_pct(worst)} ({_pct(aside[0])} / {_pct(aside[1])})"
                lines.append(f"| {bridge} | {sensor} | {speed:g} | {method} | {cells}, {round(flagged * count)} of "
                             f"{count} |")  # fmt: skip
    return lines


FLOOR_FLOATS = tuple(c for c in FLOOR_COLUMNS if c.endswith("]")) + ("passes_needed",)
REACH_FLOATS = ("speed [m/s]", "f_true [Hz]", "f_identified [Hz]", "error [-]", "passes")


def read_rows(path, floats) -> list[dict]:
    """Rows of a floor.csv or reach.csv with their numbers back."""
    import csv

    with open(path, newline="") as f:
        rows = [dict(r) for r in csv.DictReader(f)]
    for r in rows:
        for c in floats:
            if c in r:
                r[c] = float(r[c])
        if "pass" in r and "sensor" not in r:  # a reach.csv written before its sensor column: the car's
            r["sensor"] = DEFAULT_SENSOR
    return rows


def write_floor(table, reach, out, command: str, wall_time_s: float) -> list:
    """floor.csv, reach.csv and floor.md in ``out``; their paths."""
    from pathlib import Path

    from bridge_ffrf.files import write_text_atomic

    from .report import write_csv

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = [write_csv(table, out / "floor.csv", FLOOR_COLUMNS), write_csv(reach, out / "reach.csv", REACH_COLUMNS)]
    text = [
        "# Drive-by: the floor of the rough-road target, and what it takes (generated)", "",
        f"Generated by `{command}` in {wall_time_s:.0f} s of wall time; do not edit by hand "
        "(docs/driveby.md, 'What the records allow').", "", *floor_lines(table, reach), "",
    ]  # fmt: skip
    paths.append(write_text_atomic(out / "floor.md", "\n".join(text)))
    return paths
