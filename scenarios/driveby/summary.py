"""The drive-by study's numbers from its rows: the issue's targets, the share flagged, the
effect of traffic. A flagged result is never a success: in every median and worst case here it
counts as an infinite error (a failure), and the share of unflagged results that are more than
``TOLERANCE`` off (silent wrong numbers) is reported beside.
"""

from __future__ import annotations

import numpy as np

#: abs(error) [-] above which an unflagged result is a silent wrong number (the issue's worst case).
TOLERANCE = 0.05
#: The targets of the study (issue 33): roads and top speed [m/s] of the rough-road target and
#: its median and worst abs(error) [-]; top speed of the smooth-road target and its bound.
ROUGH_TARGET = {"roads": ("A", "B"), "speed": 10.0, "median": 0.02, "worst": 0.05}
SMOOTH_TARGET = {"speed": 5.0, "bound": 0.01}
#: The study's sensor vehicle; another one is named in a method's label (``method_label``).
DEFAULT_SENSOR = "two_axle_car"


def select(rows, **where) -> list[dict]:
    """The rows whose columns equal ``where``'s values (a tuple value: any of them)."""

    def ok(r, k, x):
        return r[k] in x if isinstance(x, tuple) else r[k] == x

    return [r for r in rows if all(ok(r, k, x) for k, x in where.items())]


def scored(rows) -> np.ndarray:
    """abs(error) [-] of each row, infinite where flagged or not found."""
    ok = [r["flag"] == "ok" and np.isfinite(r["error [-]"]) for r in rows]
    return np.array([abs(r["error [-]"]) if good else np.inf for r, good in zip(rows, ok, strict=True)])


def method_key(row) -> tuple[str, str, str]:
    """(signal, method, sensor) of a row: what the study compares."""
    return row["signal"], row["method"], row["sensor"]


def methods_of(rows) -> list[tuple[str, str, str]]:
    """The (signal, method, sensor) triples present, in first-seen order."""
    return list(dict.fromkeys(method_key(r) for r in rows))


def method_label(key) -> str:
    """``'residual, survey'``, the sensor vehicle named where it is not ``DEFAULT_SENSOR``."""
    signal, method, sensor = key
    return f"{signal}, {method}" + ("" if sensor == DEFAULT_SENSOR else f" ({sensor})")


def of_method(key) -> dict:
    """``select``'s arguments for the rows of the (signal, method, sensor) ``key``."""
    return dict(zip(("signal", "method", "sensor"), key, strict=True))


def method_scores(rows) -> dict:
    """(signal, method, sensor) -> (median, worst abs(error) [-], share flagged [-], n) with flagged rows failed."""
    out = {}
    for sm in methods_of(rows):
        picked = [r for r in rows if method_key(r) == sm]
        e = scored(picked)
        out[sm] = (float(np.median(e)), float(e.max()), float(np.mean(np.isinf(e))), len(picked))
    return out


def rough_target(rows, bridge: str) -> dict:
    """The best (signal, method, sensor) on the rough-road target's rows of ``bridge`` (mode 1, no other
    traffic, classes A and B, speeds up to 10 m/s): one that meets the target if any does, then
    by median, then worst; with its scores and whether it meets the target."""
    t = ROUGH_TARGET
    on = select(rows, bridge=bridge, mode=1, traffic=False, road=t["roads"])
    picked = [r for r in on if r["speed [m/s]"] <= t["speed"]]
    scores = method_scores(picked)
    if not scores:
        return {}

    def met(sm) -> bool:
        return scores[sm][0] <= t["median"] and scores[sm][1] <= t["worst"]

    best = min(scores, key=lambda sm: (not met(sm), scores[sm][0], scores[sm][1]))
    median, worst, flagged, n = scores[best]
    return {"signal": best[0], "method": best[1], "sensor": best[2], "median": median, "worst": worst,
            "flagged": flagged, "n": n, "met": met(best)}  # fmt: skip


def smooth_target(rows, bridge: str) -> dict:
    """(signal, method, sensor) -> (worst abs(error) [-] with flagged failed, met) on the smooth road up to
    5 m/s, mode 1, no other traffic."""
    t = SMOOTH_TARGET
    on = select(rows, bridge=bridge, mode=1, traffic=False, road="smooth")
    picked = [r for r in on if r["speed [m/s]"] <= t["speed"]]
    return {sm: (s[1], s[1] <= t["bound"]) for sm, s in method_scores(picked).items()}


def flagged_share(rows, bridge: str, road: str) -> float:
    """Share [-] of the flagged rows of ``bridge`` on ``road`` (all speeds, modes, methods, traffic)."""
    picked = select(rows, bridge=bridge, road=road)
    return float(np.mean([r["flag"] != "ok" for r in picked])) if picked else float("nan")


def silent_share(rows, bridge: str, road: str) -> float:
    """Share [-] of the unflagged rows of ``bridge`` on ``road`` that are more than ``TOLERANCE`` off."""
    ok = [r for r in select(rows, bridge=bridge, road=road) if r["flag"] == "ok"]
    return float(np.mean([abs(r["error [-]"]) > TOLERANCE for r in ok])) if ok else float("nan")


def median_error(rows, **where) -> float:
    """Median abs(error) [-] of the rows matching ``where``, flagged rows failed (inf); NaN if none."""
    picked = select(rows, **where)
    return float(np.median(scored(picked))) if picked else float("nan")


def flag_confusion(rows, road: str) -> dict:
    """For ``road``: flag -> (flagged and wrong, flagged and right) counts, a row counted under
    each of its flags; with ``"any"`` (every flagged row) and ``"unflagged"`` (silent wrong,
    right). Wrong: more than ``TOLERANCE`` off, or no frequency."""
    picked = select(rows, road=road)
    wrong = [not np.isfinite(r["error [-]"]) or abs(r["error [-]"]) > TOLERANCE for r in picked]
    out: dict = {}
    for r, w in zip(picked, wrong, strict=True):
        for f in r["flag"].split("+") if r["flag"] != "ok" else ():
            counts = out.setdefault(f, [0, 0])
            counts[0 if w else 1] += 1
    for name, keep in (("any", lambda r: r["flag"] != "ok"), ("unflagged", lambda r: r["flag"] == "ok")):
        on = [w for r, w in zip(picked, wrong, strict=True) if keep(r)]
        out[name] = [sum(on), len(on) - sum(on)]
    return {k: tuple(v) for k, v in out.items()}


def smooth_bounds(rows, bridge: str) -> dict:
    """(signal, method, sensor) -> (worst abs(error) [-] flags aside, share flagged [-], share below the
    noise [-] (flag ``"snr"`` or ``"none"``), median of the noise's 95 % bound ``quality.COVERAGE``
    u / f over the others [-]) on the smooth-road target's rows of ``bridge``."""
    from .quality import COVERAGE

    on = select(rows, bridge=bridge, mode=1, traffic=False, road="smooth")
    picked = [r for r in on if r["speed [m/s]"] <= SMOOTH_TARGET["speed"]]
    out = {}
    for sm in methods_of(picked):
        g = [r for r in picked if method_key(r) == sm]
        e = np.array([abs(r["error [-]"]) if np.isfinite(r["error [-]"]) else np.inf for r in g])
        below = [bool({"snr", "none"} & set(r["flag"].split("+"))) for r in g]
        bound = np.array(
            [COVERAGE * r["uncertainty [Hz]"] / r["f_identified [Hz]"] for r, b in zip(g, below, strict=True) if not b]
        )
        finite = bound[np.isfinite(bound)]
        out[sm] = (float(e.max()), float(np.mean([r["flag"] != "ok" for r in g])), float(np.mean(below)),
                   float(np.median(finite)) if finite.size else float("nan"))  # fmt: skip
    return out


#: The methods of a survey's passes (``survey``, ``matched``), in the order the reports list them.
SURVEY_METHODS = ("survey", "matched")


def survey_target(rows, bridge: str, sensor: str, speed: float, method: str = "survey") -> dict:
    """The rough-road target on the surveys (``method``, of ``SURVEY_METHODS``) of ``bridge`` by
    ``sensor`` at nominal ``speed`` [m/s] alone: median and worst abs(error) [-] over classes A
    and B, mode 1, flagged failed, and whether they meet it (False above the target's top speed)."""
    t = ROUGH_TARGET
    picked = select(rows, bridge=bridge, sensor=sensor, method=method, mode=1, road=t["roads"],
                    **{"speed [m/s]": speed})  # fmt: skip
    if not picked:
        return {}
    e = scored(picked)
    median, worst = float(np.median(e)), float(e.max())
    met = speed <= t["speed"] and median <= t["median"] and worst <= t["worst"]
    return {"median": median, "worst": worst, "n": len(picked), "met": met}
