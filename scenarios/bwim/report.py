"""Outputs of the B-WIM study: bwim.csv, bwim.json (the grades and targets), bwim.md and the
figures, every file written atomically."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np

from bridge_ffrf.files import write_text_atomic

from .cost323 import ASSUMED_PI0, TOLERANCES, grade
from .study import COLUMNS, MAX_AXLES

CRITERIA = tuple(TOLERANCES)


def _loads(r: dict, which: str) -> np.ndarray:
    out = [r[f"axle{k} {which} [kN]"] for k in range(1, MAX_AXLES + 1)]
    return np.array([x for x in out if isinstance(x, float) and math.isfinite(x)])


def errors(rows) -> dict[str, list[float]]:
    """Relative errors [-] per COST 323 criterion of the weighed (not ``unsolved``) rows."""
    out: dict[str, list[float]] = {c: [] for c in CRITERIA}
    for r in rows:
        if "unsolved" in r["flags"]:
            continue
        out["gross weight"].append(r["error [-]"])
        true, est = _loads(r, "true"), _loads(r, "estimated")
        for g in r["groups"].split("|"):
            idx = [int(i) - 1 for i in g.split("-")]
            if len(idx) == 1:
                out["single axle"].append((est[idx[0]] - true[idx[0]]) / true[idx[0]])
                continue
            out["group of axles"].append((est[idx].sum() - true[idx].sum()) / true[idx].sum())
            out["axle of a group"] += list((est[idx] - true[idx]) / true[idx])
    return out


def grades(rows, settings) -> dict:
    """bridge -> condition (``"crawl"`` or ``"road speed, <road>"``) -> criterion -> grade."""
    out: dict = {}
    for bridge in settings.bridges:
        mine = [r for r in rows if r["bridge"] == bridge]
        conditions = {"crawl": [r for r in mine if r["speed [m/s]"] <= settings.crawl]}
        for road in settings.roads:
            conditions[f"road speed, {road}"] = [
                r for r in mine if r["road"] == road and r["speed [m/s]"] > settings.crawl
            ]
        out[bridge] = {
            cond: {c: {k: g[k] for k in ("class", "n", "mean", "std")}
                   for c, g in ((c, grade(e, c)) for c, e in errors(sel).items())}
            for cond, sel in conditions.items() if sel
        }  # fmt: skip
    return out


#: The issue's crawl target for every axle [-].
CRAWL_AXLE_TARGET = 0.02


def targets(rows, settings) -> dict:
    """The issue's crawl targets: the largest absolute error [-] of a gross weight and of an axle
    in the smooth-road crawl passes, and their number; per bridge, the largest axle error, the
    largest noise floor of an axle (1 sigma, relative), how many axles miss ``CRAWL_AXLE_TARGET``
    and the largest error in noise sigmas (``estimator``: the gauges' floor)."""
    crawl = [r for r in rows if r["road"] == "smooth" and r["speed [m/s]"] <= settings.crawl]
    axle = [abs(e) for r in crawl for e in (_loads(r, "estimated") - _loads(r, "true")) / _loads(r, "true")]
    by_bridge = {}
    for bridge in dict.fromkeys(r["bridge"] for r in crawl):
        err, noise, floor = [], [], []
        for r in (r for r in crawl if r["bridge"] == bridge):
            true = _loads(r, "true")
            err += list(np.abs(_loads(r, "estimated") - true) / true)
            noise += list(_loads(r, "noise") / true)
            floor += list(_loads(r, "floor") / true)
        err, noise, floor = np.array(err), np.array(noise), np.array(floor)
        by_bridge[bridge] = {"max_error_in_noise_sigmas": float(np.max(err / noise)), **axle_counts(err, floor)}
    return {
        "crawl_smooth_max_gvw_error": max((abs(r["error [-]"]) for r in crawl), default=float("nan")),
        "crawl_smooth_max_axle_error": max(axle, default=float("nan")),
        "crawl_smooth_n": len(crawl),
        "crawl_smooth_by_bridge": by_bridge,
    }


#: A load's error is within reach of the gauges when its Cramer-Rao floor times this is inside the
#: target: 3 sigma holds 99.7 % of a normal scatter (an error within 2 % with a 1-sigma floor near
#: 2 % is luck, not accuracy).
FLOOR_SIGMAS = 3.0


def axle_counts(err: np.ndarray, floor: np.ndarray) -> dict:
    """Of axles with relative errors ``err`` and floors ``floor`` (1 sigma) [-]: the largest
    error, how many miss ``CRAWL_AXLE_TARGET``, how many of those have a floor over it, the least
    floor of those, the largest floor, and how many have ``FLOOR_SIGMAS`` floors over it."""
    over = err > CRAWL_AXLE_TARGET
    return {
        "max_axle_error": float(err.max()),
        "axles_over_target": int(np.sum(over)),
        "axles_over_target_with_floor_over_target": int(np.sum(over & (floor > CRAWL_AXLE_TARGET))),
        "min_floor_of_those": float(floor[over].min()) if over.any() else float("nan"),
        "max_floor": float(floor.max()),
        "axles_with_floor_over_target": int(np.sum(floor > CRAWL_AXLE_TARGET)),
        "axles_with_3sigma_floor_over_target": int(np.sum(FLOOR_SIGMAS * floor > CRAWL_AXLE_TARGET)),
        "axles": int(len(err)),
    }


def crawl_sentence(c: dict) -> str:
    """What the crawl axles of one bridge show against the target and the gauges' noise."""
    text = (
        f"largest error {100 * c['max_axle_error']:.2f} % ({c['max_error_in_noise_sigmas']:.1f} standard deviations "
        f"of the estimate's scatter from the gauges' noise); {c['axles_over_target']} of {c['axles']} axles over "
        f"{100 * CRAWL_AXLE_TARGET:g} %"
    )
    if c["axles_over_target"]:
        text += (
            f", {c['axles_over_target_with_floor_over_target']} of them with a Cramer-Rao floor over "
            f"{100 * CRAWL_AXLE_TARGET:g} % (the least, {100 * c['min_floor_of_those']:.2f} %)"
        )
    text += (
        f"; {c['axles_with_3sigma_floor_over_target']} of {c['axles']} axles have a 3-sigma Cramer-Rao floor over "
        f"{100 * CRAWL_AXLE_TARGET:g} % (the largest 1-sigma floor {100 * c['max_floor']:.2f} %)"
    )
    if c["axles_with_3sigma_floor_over_target"]:
        text += (
            f": for those the gauges do not promise {100 * CRAWL_AXLE_TARGET:g} %; an error inside it is partly luck"
        )
    return text


def section_summary(checks) -> dict:
    """bridge -> ``"midspan"`` | ``"several"`` -> ``axle_counts`` of the smooth-road crawl passes
    weighed from span 1's midspan alone and from every weighing section (the same records)."""
    out: dict = {}
    for bridge in dict.fromkeys(c["bridge"] for c in checks.get("sections", [])):
        mine = [c for c in checks["sections"] if c["bridge"] == bridge and c["road"] == "smooth"]
        true = np.concatenate([c["true"] for c in mine])
        out[bridge] = {
            which: axle_counts(np.abs(np.concatenate([c[which] for c in mine]) - true) / true,
                               np.concatenate([c[f"{which} floor"] for c in mine]) / true)
            for which in ("midspan", "several")
        }  # fmt: skip
    return out


def sections_markdown(summary: dict, settings) -> list[str]:
    """The table of ``section_summary``."""
    if not summary:
        return []
    lines = ["## One weighing section against several", "",
             f"Smooth-road crawl passes, each record weighed from span 1's midspan alone and from every section of "
             f"`{settings.sections}` (docs/bwim.md), each with its own calibrated line: the largest axle error, the "
             f"axles over {100 * CRAWL_AXLE_TARGET:g} %, and the axles whose Cramer-Rao floor (1 sigma, and 3 "
             f"sigma) is over {100 * CRAWL_AXLE_TARGET:g} %.", "",
             "| bridge | sections | axles | largest error [%] | over 2 % | largest floor [%] | floor over 2 % | "
             "3-sigma floor over 2 % |", "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for bridge, per in summary.items():
        for which, c in per.items():
            lines.append(
                f"| {bridge} | {which} | {c['axles']} | {100 * c['max_axle_error']:.2f} | {c['axles_over_target']} | "
                f"{100 * c['max_floor']:.2f} | {c['axles_with_floor_over_target']} | "
                f"{c['axles_with_3sigma_floor_over_target']} |"
            )
    return [*lines, ""]


def csv_text(rows) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({k: (f"{x:.6g}" if isinstance(x, float) else x) for k, x in r.items()})
    return buffer.getvalue()


def markdown(rows, settings, graded: dict, aims: dict, command: str, seconds: float) -> str:
    lines = [
        "# Bridge weigh-in-motion: the accuracy study",
        "",
        f"Made by `{command}` in {seconds:.0f} s. Method, sources and caveats: the project's `docs/bwim.md`.",
        "",
        f"{len(rows)} trucks weighed. Smooth-road crawl passes ({aims['crawl_smooth_n']}): largest gross-weight error "
        f"{100 * aims['crawl_smooth_max_gvw_error']:.3f} %, largest axle error "
        f"{100 * aims['crawl_smooth_max_axle_error']:.3f} %.",
        "",
        *(f"- {bridge}, crawl axles: {crawl_sentence(c)}" for bridge, c in aims["crawl_smooth_by_bridge"].items()),
        "",
        f"COST 323 classes (tolerances UNVERIFIED, pi0 = {ASSUMED_PI0:g} assumed; docs/bwim.md): the best class each "
        "criterion meets, with n, mean and standard deviation of the relative error [%].",
        "",
    ]
    for bridge, conditions in graded.items():
        lines += [f"## {bridge}", "", "| condition | " + " | ".join(CRITERIA) + " |",
                  "|---|" + "---|" * len(CRITERIA)]  # fmt: skip
        for cond, per in conditions.items():
            cells = [
                f"{g['class']} (n {g['n']}, {100 * g['mean']:+.2f} ± {100 * g['std']:.2f})" if g["n"] > 1 else "-"
                for g in (per[c] for c in CRITERIA)
            ]
            lines.append(f"| {cond} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += sections_markdown(aims.get("sections", {}), settings)
    multiple = [r for r in rows if r["event"].startswith("multiple")]
    if multiple:
        lines += ["## Multiple presence", "",
                  "| bridge | road | event | truck | error, solved jointly | error if weighed alone |",
                  "|---|---|---|---|---|---|"]  # fmt: skip
        for r in multiple:
            joint, alone = 100 * r["error [-]"], 100 * r["error if weighed alone [-]"]
            where = f"| {r['bridge']} | {r['road']} | {r['event']} | {r['truck']} |"
            lines.append(f"{where} {joint:+.2f} % | {alone:+.1f} % |")
        lines.append("")
    lines += ["![gross weight error](bwim_gvw.png)", ""]
    for b in settings.bridges:
        lines += [f"![axle errors, {b}](bwim_axles_{b}.png)", ""]
        lines += [f"![influence lines, {b}](bwim_influence_{b}.png)", ""]
    return "\n".join(lines)


def figure_names(settings) -> list[str]:
    """The figures the study writes."""
    return ["bwim_gvw.png"] + [f"bwim_{kind}_{b}.png" for b in settings.bridges for kind in ("axles", "influence")]


def checks_markdown(record: dict) -> str:
    """The regularisations compared and the calibrated lines against the model's, as tables."""
    if "rules" not in record:
        return ""
    rules = ("none", "gcv", "lcurve", "gcv-neff")
    lines = ["## Regularisation compared", "",
             "RMS error [%] of the axles of a group at road speed (trucks with a group weighed alone), by the "
             "regularisation: none, Tikhonov with GCV, the L-curve, GCV with effective samples (the default).", "",
             "| bridge | roads | " + " | ".join(rules) + " |", "|---|---|" + "---|" * len(rules)]  # fmt: skip
    for bridge, per in record["rules"].items():
        for where in ("smooth", "all"):
            cells = " | ".join(f"{100 * per[f'{r}, {where}']:.1f}" for r in rules)
            lines.append(f"| {bridge} | {where} | {cells} |")
    lines += ["", "## Calibrated influence lines against the model's", "",
              "Largest and RMS difference over the model line's peak [%], per site and lane.", "",
              "| bridge | road | sample | lane | largest | RMS |", "|---|---|---|---|---|---|"]  # fmt: skip
    for c in record["calibration"]:
        for lane, d in c["line deviation"].items():
            row = f"| {c['bridge']} | {c['road']} | {c['sample']} | {lane} |"
            lines.append(f"{row} {100 * d['max']:.2f} | {100 * d['rms']:.2f} |")
    return "\n".join(lines) + "\n"


def rule_summary(checks, settings) -> dict:
    """bridge -> regularisation -> RMS [-] of the axle-of-group errors at road speed, on the
    smooth road and on all roads."""
    out: dict = {}
    for bridge in settings.bridges:
        mine = [c for c in checks["rules"] if c["bridge"] == bridge]
        out[bridge] = {}
        for rule in ("none", "gcv", "lcurve", "gcv-neff"):
            for where, sel in (("smooth", [c for c in mine if c["road"] == "smooth"]), ("all", mine)):
                e = np.array([x for c in sel for x in c[rule]])
                out[bridge][f"{rule}, {where}"] = float(np.sqrt(np.mean(e**2))) if len(e) else float("nan")
    return out


def write_outputs(rows, lines, settings, out, command: str, seconds: float, checks=None) -> list[Path]:
    """Write bwim.csv, bwim.json, bwim.md and the figures into ``out``; return the paths."""
    from ..studies.plots import write_figure
    from .plots import plot_axle_errors, plot_gvw_errors, plot_influence_lines

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    graded, aims = grades(rows, settings), targets(rows, settings)
    if checks is not None:
        aims["sections"] = section_summary(checks)
    paths = [write_text_atomic(out / "bwim.csv", csv_text(rows))]
    record = {"command": command, "grades": graded, "targets": aims, "settings": {
        k: list(x) if isinstance(x, tuple) else x for k, x in vars(settings).items()}}  # fmt: skip
    if checks is not None:
        record["rules"] = rule_summary(checks, settings)
        record["calibration"] = checks["calibration"]
    paths.append(write_text_atomic(out / "bwim.json", json.dumps(record, indent=1, default=float) + "\n"))
    text = markdown(rows, settings, graded, aims, command, seconds) + checks_markdown(record)
    paths.append(write_text_atomic(out / "bwim.md", text))
    paths.append(write_figure(out / "bwim_gvw.png", lambda ax: plot_gvw_errors(rows, settings, ax)))
    for bridge in settings.bridges:
        paths.append(write_figure(out / f"bwim_axles_{bridge}.png",
                                  lambda ax, b=bridge: plot_axle_errors(rows, settings, b, ax)))  # fmt: skip
        paths.append(write_figure(out / f"bwim_influence_{bridge}.png",
                                  lambda ax, b=bridge: plot_influence_lines(*lines[b], ax=ax, title=b)))  # fmt: skip
    return paths
