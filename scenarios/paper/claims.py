"""The paper's five conclusions, each checked against a study summary.

A claim is reproduced or not; ``conclusions`` says which, with the numbers behind the verdict.
The joint region and the midspan region are defined on the paper's 53 m + 53 m bridge.
"""

from __future__ import annotations

import numpy as np

from .cases import BEARINGS, CASES, SECTIONS

JOINT_REGION = 15.0  # [m] from either abutment joint: "near the expansion joint"
MIDSPANS = (26.5, 79.5)  # [m]
MIDDLE_HALF = 13.25  # [m]: half of the middle half of a 53 m span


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
        return x < JOINT_REGION or x > 106.0 - JOINT_REGION

    def near_midspan(x):
        return any(abs(x - m) < MIDDLE_HALF for m in MIDSPANS)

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
