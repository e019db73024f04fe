"""The damage study's table and its smallest detectable losses, as lines of the generated
``driveby.md`` (``report``)."""

from __future__ import annotations

import numpy as np

from .damage import DROP_TOLERANCE, smallest_detectable
from .quality import COVERAGE

#: The share of fresh surveys [-] in which a loss must be located (unflagged, within L / 8) to
#: count as locatable (with the study's own survey located too): 19 of 20.
LOCATED_SHARE = 0.95

DAMAGE_HEAD = (
    "| bridge | sensor | road | loss | mode-1 drop, true [%] | identified [%] | its 95 % bound [%] | fresh surveys' "
    "scatter (1 sd) [%] | flag | detected | x true [m] | x found [m] | its 95 % interval [m] | x flag | located "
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
            row["detected"], row["located"] = row["detected"] == "True", row["located"] == "True"
            out.append(row)
    return out


def smallest_located(rows, road: str, bridge: str = "beam", share: float = LOCATED_SHARE) -> float:
    """The smallest loss [-] on ``bridge`` and ``road`` located in the study's survey and in at
    least ``share`` of the fresh ones; NaN if none is."""
    found = [r["loss"] for r in rows if (r["bridge"], r["road"], r["mode"]) == (bridge, road, 1)
             and r["located"] and r["located_share_mc [-]"] >= share]  # fmt: skip
    return float(min(found)) if found else float("nan")


def _yes(x: bool) -> str:
    return "yes" if x else "no"


def _loss(x: float) -> str:
    return "none of those tried" if np.isnan(x) else f"{100 * x:g} %"


def damage_lines(damage) -> list[str]:
    """The damage table (mode 1's drop and the apparent profile's location, a line per bridge,
    road and loss) and the smallest detectable and locatable loss per bridge and road."""
    if not damage:
        return []
    lines = [DAMAGE_HEAD, "|" + "---|" * DAMAGE_HEAD.count(" | ") + "---|"]
    for r in (r for r in damage if r["mode"] == 1):
        true, found = r["drop_true [-]"], r["drop_identified [-]"]
        within = abs(found - true) <= DROP_TOLERANCE * true
        lines.append(
            f"| {r['bridge']} | {r['sensor']} | {r['road']} | {r['loss']:g} | {100 * true:.2f} | {100 * found:.2f}"
            f"{'' if within else ' (off by more than 25 %)'} | {100 * COVERAGE * r['drop_uncertainty [-]']:.2f} "
            f"| {100 * r['drop_sd_mc [-]']:.2f} | {r['flag']} | {_yes(r['detected'])} | {r['x_true [m]']:.4g} "
            f"| {r['x_identified [m]']:.4g} | {r['x_low [m]']:.4g}-{r['x_high [m]']:.4g} | {r['x_flag']} "
            f"| {_yes(r['located'])} | {100 * r['located_share_mc [-]']:.0f} | {100 * r['silent_share_mc [-]']:.0f} "
            f"| {100 * r['loss_identified [-]']:.1f} ± {100 * r['loss_uncertainty [-]']:.1f} |"
        )
    out = lines + [""]
    for bridge in dict.fromkeys(r["bridge"] for r in damage):
        roads = list(dict.fromkeys(r["road"] for r in damage if r["bridge"] == bridge))
        drop = ", ".join(f"{rd} {_loss(smallest_detectable(damage, rd, 1, bridge))}" for rd in roads)
        where = ", ".join(f"{rd} {_loss(smallest_located(damage, rd, bridge))}" for rd in roads)
        sensor = next(r["sensor"] for r in damage if r["bridge"] == bridge)
        share = f"{100 * LOCATED_SHARE:g} %"
        out += [f"- {bridge} ({sensor}): smallest loss detected by the mode-1 drop, per road: {drop}; smallest loss "
                f"located within L/8 (unflagged, and in {share} of fresh surveys): {where}."]  # fmt: skip
    return out
