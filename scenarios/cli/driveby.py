"""``vbi driveby``: identify a bridge's bending frequencies from a sensor vehicle crossing it
(``scenarios.driveby``): the study's beams, the paper bridge and users' bridge files, over
speeds, road classes, roughness samples, passes and with or without other traffic, by every
signal and method, each result flagged; and the damage study. Writes driveby.csv, damage.csv,
driveby.md and figures, and warns where results are flagged."""

from __future__ import annotations

import argparse
import time
import warnings
from pathlib import Path

from .common import OUTPUT, add_out, as_options, parse_speed, typed, typed_options

NAME = "driveby"
HELP = "drive-by monitoring: bridge frequencies identified from a passing sensor vehicle"
#: What the command writes (``--help`` lists it).
WRITES = {
    "driveby.csv": "one row per identified frequency: bridge, speed, road, method, error, flag",
    "damage.csv": "with the damage study: frequency drops and positions",
    "damage_*.png": "with the damage study: damage_<bridge>.png, the apparent profile's change along each "
    "bridge; damage_drop.png, the matched survey's frequency drops against the true ones",
    "driveby.md": "the report: errors, flags and their shares per road class",
    "spectra_*.png": "the contact-point spectra per bridge",
    "error_*.png": "error against speed per method and road class",
    "floor.csv": "with --floor: per bridge and class, the one-pass floor, the study's errors, the passes needed",
    "reach.csv": "with --floor: every pass of the fresh-road run at distinct speeds, its average, and the surveys "
    "(plain and matched) on those roads",
    "floor.md": "with --floor: the report",
}

#: The ``--short`` grid: the beam and the paper bridge, smooth and class A roads, 2 and 10 m/s,
#: one sample, two passes, no traffic, the two-axle car, a survey of 5 passes; no damage study.
SHORT = {"bridges": ("beam", "paper"), "speeds": (2.0, 10.0), "roads": ("smooth", "A"), "samples": 1, "passes": 2,
         "traffic": (False,), "sensors": ("two_axle_car",), "survey": 5, "survey_extra": ()}  # fmt: skip


def add_arguments(p: argparse.ArgumentParser) -> None:
    from ..driveby.sensors import SENSOR_VEHICLES
    from ..driveby.study import BRIDGES, ROADS, DriveBySettings

    d = DriveBySettings()
    add_out(p, OUTPUT / "driveby")
    p.add_argument("--bridges", nargs="*", choices=BRIDGES, default=list(d.bridges),
                   help=f"study bridges (default: {' '.join(d.bridges)}; none: only --bridge-file)")  # fmt: skip
    p.add_argument("--bridge-file", nargs="+", type=Path, default=[], metavar="BRIDGE.py",
                   help="users' bridge files, each defining 'bridge' as for 'vbi bridge' (default: none)")  # fmt: skip
    p.add_argument("--speeds", nargs="+", default=[f"{x:g}m/s" for x in d.speeds], metavar="SPEED",
                   help="nominal sensor vehicle speeds, each with its unit, 2m/s or 7.2km/h "
                   f"(default: {' '.join(f'{x:g}m/s' for x in d.speeds)})")  # fmt: skip
    p.add_argument("--roads", nargs="+", choices=ROADS, default=list(d.roads),
                   help=f"roads: smooth or ISO 8608 A, B, C (default: {' '.join(d.roads)})")  # fmt: skip
    p.add_argument("--samples", type=int, default=d.samples,
                   help=f"roughness samples per rough class (default: {d.samples})")  # fmt: skip
    p.add_argument("--passes", type=int, default=d.passes, help=f"passes per group (default: {d.passes})")
    p.add_argument("--sensors", nargs="+", choices=sorted(SENSOR_VEHICLES), default=list(d.sensors),
                   help=f"sensor vehicles (default: {' '.join(d.sensors)})")  # fmt: skip
    p.add_argument("--no-traffic", action="store_true", help="only runs without other traffic (default: both)")
    p.add_argument("--no-damage", action="store_true", help="skip the damage study (default: run it)")
    p.add_argument("--step", type=float, default=d.step_size,
                   help=f"time step and sampling interval [s] (default: {d.step_size:g})")  # fmt: skip
    p.add_argument("--noise-psd", type=float, default=d.noise_psd,
                   help="accelerometer noise: one-sided PSD, (m/s^2)^2 per [Hz] "
                   f"(default: {d.noise_psd:.3g}, 25 ug/sqrt(Hz))")  # fmt: skip
    p.add_argument("--resolution", type=float, default=d.resolution,
                   help=f"frequency resolution every record must allow [Hz] (default: {d.resolution:g})")  # fmt: skip
    p.add_argument("--tolerance", type=float, default=d.tolerance,
                   help="the error you accept, a share of the frequency [-]: results whose error budget or passes' "
                   f"disagreement exceed it are flagged (default: {d.tolerance:g})")  # fmt: skip
    p.add_argument("--outlier-level", type=float, default=d.outlier_level,
                   help="the probability you accept that a peak is noise, not the mode [-]: weaker peaks are "
                   f"flagged snr (default: {d.outlier_level:g})")  # fmt: skip
    extra = " ".join(f"{b}:{sensor}" for b, sensor in d.survey_extra)
    p.add_argument("--survey", type=int, default=d.survey,
                   help="passes of the averaged distinct-speed survey about each nominal speed, no other traffic, "
                   f"methods 'survey' and 'matched' (default: {d.survey}; 0: none)")  # fmt: skip
    p.add_argument(
        "--survey-extra",
        nargs="*",
        default=[extra] if extra else [],
        metavar="BRIDGE:SENSOR",
        help=f"bridges whose survey another sensor vehicle runs too (default: {extra or 'none'})",
    )
    p.add_argument("--floor", type=Path, default=None, metavar="DRIVEBY.csv",
                   help="instead of the study: the floor of the rough-road target from a study's driveby.csv, what "
                   "it takes to reach it, a run of that and of the surveys on fresh roads; writes floor.csv, "
                   "reach.csv, floor.md (default: off)")  # fmt: skip
    p.add_argument("--short", action="store_true",
                   help="a quick grid: the beam and the paper bridge (or only --bridge-file, --bridges given none), "
                   "smooth and A roads, 2 and 10 m/s, two passes, a survey of five, two-axle car, no traffic, "
                   "no damage study; an option typed with it replaces its part of the grid "
                   "(default: off, the full grid)")  # fmt: skip


#: The option that gives each field of ``DriveBySettings`` (its errors name the option).
OPTIONS = {"bridges": "--bridges", "bridge_files": "--bridge-file", "speeds": "--speeds", "roads": "--roads",
           "samples": "--samples", "passes": "--passes", "traffic": "--no-traffic", "sensors": "--sensors",
           "step_size": "--step", "noise_psd": "--noise-psd", "resolution": "--resolution",
           "tolerance": "--tolerance", "outlier_level": "--outlier-level", "survey": "--survey",
           "survey_extra": "--survey-extra"}  # fmt: skip


def settings_of(args: argparse.Namespace):
    """The ``DriveBySettings`` of the command's arguments (``--short`` sets its grid where no option
    was typed: ``--short --speeds 5m/s`` runs at 5 m/s)."""
    from ..driveby.study import DriveBySettings

    with as_options("DriveBySettings", OPTIONS):  # its errors name the option typed, not the field
        settings = DriveBySettings(
            bridges=tuple(args.bridges), bridge_files=tuple(str(p) for p in args.bridge_file),
            speeds=tuple(parse_speed(x, "--speeds") for x in args.speeds), roads=tuple(args.roads),
            samples=args.samples, passes=args.passes, traffic=(False,) if args.no_traffic else (False, True),
            sensors=tuple(args.sensors), step_size=args.step, noise_psd=args.noise_psd, resolution=args.resolution,
            tolerance=args.tolerance, outlier_level=args.outlier_level, survey=args.survey,
            survey_extra=tuple(_pair(x) for x in args.survey_extra),
        )  # fmt: skip
    if args.short:  # the quick grid, but the options typed beside it stay
        typed_here = typed_options(args)
        kept = {k: v for k, v in SHORT.items() if OPTIONS[k][2:].replace("-", "_") not in typed_here}
        settings = settings.with_(**kept)
    return settings


def _pair(text: str) -> tuple[str, str]:
    """``'paper:two_axle_truck'`` -> ``('paper', 'two_axle_truck')`` (``--survey-extra``)."""
    bridge, sep, sensor = text.partition(":")
    if not sep or not bridge or not sensor:
        raise ValueError(f"--survey-extra {text!r}: give BRIDGE:SENSOR, e.g. paper:two_axle_truck")
    return bridge, sensor


def run(args: argparse.Namespace) -> int:
    from ..driveby import summary
    from ..driveby.damage import run_damage
    from ..driveby.quality import UntrustedIdentification
    from ..driveby.report import write_outputs
    from ..driveby.study import example_spectra, run_study

    settings = settings_of(args)
    start = time.perf_counter()
    if args.floor is not None:
        return _floor(args, settings, start)
    rows = run_study(settings, progress=lambda m: print(m, flush=True))
    damage = [] if args.short or args.no_damage else run_damage(settings, progress=lambda m: print(m, flush=True))
    spectra = {b.name: example_spectra(settings, b) for b in settings.study_bridges()}
    written = write_outputs(rows, damage, spectra, settings, args.out, typed(args), time.perf_counter() - start)
    for path in written:
        print(f"wrote {path}")
    for bridge in dict.fromkeys(r["bridge"] for r in rows):
        for road in settings.roads:
            share = summary.flagged_share(rows, bridge, road)
            if share > 0:
                warnings.warn(
                    f"{100 * share:.0f} % of the results on {bridge}, road {road} are flagged, not to be trusted "
                    "(column 'flag' of driveby.csv; docs/driveby.md, 'Quality flags')",
                    UntrustedIdentification, stacklevel=1,
                )  # fmt: skip
    return 0


def _floor(args: argparse.Namespace, settings, start: float) -> int:
    """``--floor``: the floor study (``scenarios.driveby.reach``) from the study's rows in ``args.floor``."""
    from ..driveby.reach import run_floor, write_floor
    from ..driveby.report import read_csv

    if not args.floor.is_file():
        raise SystemExit(f"vbi driveby: --floor {args.floor}: no such file (a driveby.csv of 'vbi driveby')")
    table, reach = run_floor(read_csv(args.floor), settings, progress=lambda m: print(m, flush=True))
    for path in write_floor(table, reach, args.out, typed(args), time.perf_counter() - start):
        print(f"wrote {path}")
    return 0
