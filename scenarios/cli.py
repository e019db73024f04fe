"""The ``vbi`` command line. Subcommands import their machinery lazily."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

VARIANTS = {
    "PIN-WO": ("pin", "WO"),
    "PIN-WR": ("pin", "WR"),
    "ELASTO-WO": ("elastomeric", "WO"),
    "ELASTO-WR": ("elastomeric", "WR"),
}


def _cmd_modes(args: argparse.Namespace) -> int:
    from bridge_ffrf import reduce_bridge
    from bridge_ffrf.modes import write_modes_report
    from bridge_ffrf.paper import paper_bridge

    chosen = args.variant or list(VARIANTS)
    modals = {}
    for i, name in enumerate(chosen, 1):
        t0 = time.perf_counter()
        bearings, section = VARIANTS[name]
        modals[name] = reduce_bridge(
            paper_bridge(bearings, section),
            n_modes=args.n_modes,
            guyan=not args.full,
            cache=not args.no_cache,
        )
        print(
            f"[{i}/{len(chosen)}] {name}: {args.n_modes} modes, "
            f"{modals[name].frequencies_hz[-1]:.2f} Hz highest ({time.perf_counter() - t0:.2f} s)",
            flush=True,
        )
    written = write_modes_report(modals, args.out)
    print((args.out / "frequencies.md").read_text())
    for path in written:
        print(f"wrote {path}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="vbi", description="Vehicle-bridge interaction on Exudyn.")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("modes", help="frequency table and mode-shape plots of the paper's bridges (Fig. 5)")
    p.add_argument("--variant", action="append", choices=list(VARIANTS), help="default: all four")
    p.add_argument("--n-modes", type=int, default=120)
    p.add_argument("--full", action="store_true", help="solve the full model instead of Guyan-reduced")
    p.add_argument("--no-cache", action="store_true", help="neither read nor write the modal cache")
    p.add_argument("--out", type=Path, default=Path("vbi-output") / "modes")
    p.set_defaults(func=_cmd_modes)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ValueError as err:
        print(f"vbi {args.command}: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
