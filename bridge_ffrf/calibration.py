"""Scan of the undetermined stiffness parameters against the paper's quoted frequencies.

``python -m bridge_ffrf.calibration [--out docs/calibration.md]`` rebuilds the paper
bridge (ELASTO and PIN, section WO) over plausible ranges of the curb/guard-rail
height and of a thicker girder zone over P1, and tabulates the first symmetric
vertical bending mode (the paper's "3rd mode, bending combined with torsion, 3.37 Hz"),
mode 19 and mode 120 next to the paper's values.
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from .assumptions import PAPER_ASSUMPTIONS
from .modes import label_modes
from .paper_model import paper_bridge
from .reduction import reduce_bridge

PAPER_MODE3_HZ = 3.37
PAPER_MODE120_HZ = {"WO": 102.65, "WR": 106.15}


def first_symmetric_bending(frequencies, labels) -> float:
    """Frequency [Hz] of the second mode labelled bending (the first is antisymmetric)."""
    bending = [f for f, lab in zip(frequencies, labels, strict=False) if lab.startswith("bending")]
    return float(bending[1]) if len(bending) > 1 else float("nan")


def scan(curb_heights=(0.3, 0.6, 0.9, 1.2), pier_factors=(1.0, 1.5, 2.0, 2.5)) -> list[dict]:
    rows = []
    variants = [("curb_height", h) for h in curb_heights] + [("pier_flange_factor", k) for k in pier_factors]
    for name, value in variants:
        a = dataclasses.replace(PAPER_ASSUMPTIONS, **{name: value})
        for bearings in ("elastomeric", "pin"):
            modal = reduce_bridge(paper_bridge(bearings, "WO", a), n_modes=120, cache=False)
            labels = label_modes(modal)
            f = modal.frequencies_hz
            rows.append(
                {
                    "parameter": name,
                    "value": value,
                    "bearings": bearings,
                    "sym_bending_hz": first_symmetric_bending(f, labels),
                    "mode19_hz": float(f[18]),
                    "mode19_label": labels[18],
                    "mode120_hz": float(f[119]),
                }
            )
    return rows


def to_markdown(rows: list[dict]) -> str:
    lines = [
        "# Calibration scan of the undetermined stiffness parameters",
        "",
        "Command: `python -m bridge_ffrf.calibration --out docs/calibration.md` (section WO, 120 modes, Guyan).",
        f"Paper: first symmetric bending (its mode 3, bending+torsion) {PAPER_MODE3_HZ} Hz; "
        f"deck bending near 18 Hz around mode 19; mode 120 at {PAPER_MODE120_HZ['WO']} Hz.",
        "",
        "| parameter | value | bearings | sym. bending [Hz] | dev. vs 3.37 | mode 19 [Hz] | mode 19 | mode 120 [Hz] |",  # noqa: E501
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        dev = 100 * (r["sym_bending_hz"] / PAPER_MODE3_HZ - 1)
        lines.append(
            f"| {r['parameter']} | {r['value']} | {r['bearings']} | {r['sym_bending_hz']:.2f} | {dev:+.1f} % | "  # noqa: E501
            f"{r['mode19_hz']:.2f} | {r['mode19_label']} | {r['mode120_hz']:.1f} |"
        )
    lines += [
        "",
        "No plausible value of either parameter brings the symmetric bending mode to 3.37 Hz at the",
        "paper's 175 kN/m (a 1.2 m solid concrete curb or pier-zone flanges 2.5 times thicker stay",
        "below), so neither is calibrated: both keep their nominal values (curb 0.6 m, factor 1.0).",
    ]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="write the Markdown table here")
    args = parser.parse_args(argv)
    text = to_markdown(scan())
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
