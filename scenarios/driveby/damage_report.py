"""The damage study's table and its smallest detectable losses, as lines of the generated
``driveby.md`` (``report``)."""

from __future__ import annotations

import numpy as np

from .damage import DROP_TOLERANCE, MATCHED_DRAWS, smallest_detectable
from .quality import COVERAGE

#: The share of fresh surveys [-] in which a loss must be located (unflagged, within L / 8) to
#: count as locatable (with the study's own survey located too): 19 of 20.
LOCATED_SHARE = 0.95

DAMAGE_HEAD = (
    "| bridge | sensor | road | loss | mode-1 drop, true [%] | identified [%] | its 95 % bound [%] | fresh surveys' "
    "scatter (1 sd) [%] | flag | detected | matched drop [%] | its 95 % bound [%] | matched flag | fresh matched "
    "drops within 25 % [%] | unflagged and off by more than 25 % [%] | x true [m] "
    "| x found [m] | its 95 % interval [m] | x flag | located "
    "| located in fresh surveys [%] | unflagged but off by more than L/8 [%] | loss found [%] |"
)


def read_damage_csv(path) -> list[dict]:
    """Rows of a ``damage.csv`` with their types back (numbers, ``mode`` an int, booleans)."""
    import csv

    out = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            row = {k: (float(x) if "[" in k or k == "loss" else x) for k, x in r.items()}
            row["mode"] = int(row["mode"])
            for k in ("detected", "located", "matched_detected"):
                row[k] = row[k] == "True"
            out.append(row)
    return out


def smallest_located(rows, road: str, bridge: str = "beam", share: float = LOCATED_SHARE) -> float:
    """The smallest loss [-] on ``bridge`` and ``road`` located in the study's survey and in at
    least ``share`` of the fresh ones; NaN if none is."""
    found = [r["loss"] for r in rows if (r["bridge"], r["road"], r["mode"]) == (bridge, road, 1)
             and r["located"] and r["located_share_mc [-]"] >= share]  # fmt: skip
    return float(min(found)) if found else float("nan")


def smallest_drop(rows, road: str, bridge: str = "beam", share: float = LOCATED_SHARE) -> float:
    """The smallest loss [-] on ``bridge`` and ``road`` whose matched mode-1 drop meets the target:
    unflagged and within ``DROP_TOLERANCE`` of the true drop in the study's survey, and so in at
    least ``share`` of the fresh ones; NaN if none does."""
    found = [r["loss"] for r in rows if (r["bridge"], r["road"], r["mode"]) == (bridge, road, 1)
             and r["matched_detected"] and _within(r["matched_drop [-]"], r["drop_true [-]"])
             and r["matched_detected_mc [-]"] >= share]  # fmt: skip
    return float(min(found)) if found else float("nan")


def _within(found: float, true: float) -> bool:
    return abs(found - true) <= DROP_TOLERANCE * true


def _yes(x: bool) -> str:
    return "yes" if x else "no"


def _loss(x: float) -> str:
    return "none of those tried" if np.isnan(x) else f"{100 * x:g} %"


def _drop(found: float, true: float) -> str:
    return f"{100 * found:.2f}{'' if _within(found, true) else ' (off by more than 25 %)'}"


def damage_lines(damage) -> list[str]:
    """The damage table (mode 1's drops, by the averaged spectrum and by the matched survey, and
    the apparent profile's location, a line per bridge, road and loss), the smallest detectable
    and locatable loss per bridge and road, and the matched drops' silent share."""
    if not damage:
        return []
    lines = [DAMAGE_HEAD, "|" + "---|" * DAMAGE_HEAD.count(" | ") + "---|"]
    for r in (r for r in damage if r["mode"] == 1):
        true = r["drop_true [-]"]
        matched = f"{100 * r['matched_coverage [-]'] * r['matched_uncertainty [-]']:.2f}"
        lines.append(
            f"| {r['bridge']} | {r['sensor']} | {r['road']} | {r['loss']:g} | {100 * true:.2f} "
            f"| {_drop(r['drop_identified [-]'], true)} | {100 * COVERAGE * r['drop_uncertainty [-]']:.2f} "
            f"| {100 * r['drop_sd_mc [-]']:.2f} | {r['flag']} | {_yes(r['detected'])} "
            f"| {_drop(r['matched_drop [-]'], true)} | {matched} | {r['matched_flag']} "
            f"| {100 * r['matched_within_mc [-]']:.0f} | {100 * r['matched_silent_mc [-]']:.0f} "
            f"| {r['x_true [m]']:.4g} "
            f"| {r['x_identified [m]']:.4g} | {r['x_low [m]']:.4g}-{r['x_high [m]']:.4g} | {r['x_flag']} "
            f"| {_yes(r['located'])} | {100 * r['located_share_mc [-]']:.0f} | {100 * r['silent_share_mc [-]']:.0f} "
            f"| {100 * r['loss_identified [-]']:.1f} ± {100 * r['loss_uncertainty [-]']:.1f} |"
        )
    out = lines + [""]
    for bridge in dict.fromkeys(r["bridge"] for r in damage):
        roads = list(dict.fromkeys(r["road"] for r in damage if r["bridge"] == bridge))
        drop = ", ".join(f"{rd} {_loss(smallest_detectable(damage, rd, 1, bridge))}" for rd in roads)
        matched = ", ".join(f"{rd} {_loss(smallest_drop(damage, rd, bridge))}" for rd in roads)
        where = ", ".join(f"{rd} {_loss(smallest_located(damage, rd, bridge))}" for rd in roads)
        sensor = next(r["sensor"] for r in damage if r["bridge"] == bridge)
        share = f"{100 * LOCATED_SHARE:g} %"
        ones = [r for r in damage if r["bridge"] == bridge and r["mode"] == 1]
        silent = round(sum(r["matched_silent_mc [-]"] for r in ones) * MATCHED_DRAWS)
        out += [f"- {bridge} ({sensor}): smallest loss detected by the mode-1 drop, per road: {drop}; by the matched "
                f"drop within 25 % of the true drop (unflagged, and in {share} of fresh surveys): {matched}; smallest "
                f"loss located within L/8 (unflagged, and in {share} of fresh surveys): {where}. Fresh matched drops "
                f"unflagged but more than 25 % off: {silent} of {MATCHED_DRAWS * len(ones)}."]  # fmt: skip
    return out
