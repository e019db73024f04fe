"""``vbi traffic SPEC.py --hours H [--workers N | --scheduler ADDRESS] [--chunk-minutes M]``: a
traffic stream over a bridge (``scenarios.streams``) cut into chunks of M minutes
(``scenarios.streams.chunks``) run on N local processes or a Dask cluster, each finished chunk
kept (a run stopped and started again resumes), its statistics written as CSV, JSON and figures.
BLAS runs on one thread here and in every worker. With ``--soil`` (or a spec defining ``ground``,
a ``scenarios.ground.stream.StreamReceivers``) the receivers' L10 over the stream, Lmax and peak
velocity go into receivers.csv (``docs/ground.md``)."""

from __future__ import annotations

import argparse
import hashlib
import json
import math
from pathlib import Path

from .common import OUTPUT, run_file

NAME = "traffic"
HELP = "a traffic stream over a bridge for hours (a Python file defining `run`), its statistics"
#: What the command writes (``--help`` lists it).
WRITES = {
    "summary.md": "the report: vehicles, metrics, fatigue, design values",
    "traffic.json": "the same numbers with the settings",
    "windows.csv": "one row per window: vehicles and metrics",
    "metrics.csv": "statistics of every metric",
    "channels.csv": "statistics of every channel",
    "lanes.csv": "vehicles per lane",
    "presence.csv": "how many vehicles were on the bridge, how long",
    "fatigue.csv": "per fatigue channel: rainflow damage and life",
    "envelope.bin": "the channels' envelopes (binary)",
    "envelope.json": "how to read envelope.bin",
    "metric_*.png": "each metric over the hours",
    "presence.png": "presence on the bridge",
    "fatigue_*.png": "the stress-range spectrum against the detail category",
    "envelope_*.png": "each channel's envelope along the stream",
    "design.md": "with a spec's `design`: extremes, fatigue per year, EN 1991-2 comparisons",
    "design.json": "the same numbers",
    "design_*.png": "histogram, extreme-value plot, damage per hour of day",
    "receivers.csv": "with --soil or a spec's `ground`: L10, Lmax and peak velocity at the receivers",
    "chunks/*": "the finished chunks and their manifest (a rerun resumes from them)",
}


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "spec",
        type=Path,
        help="a Python file defining `run` (a scenarios.streams.TrafficRun) and, for the design report "
        "(design.md), `design` (a scenarios.design.DesignSettings)",
    )
    p.add_argument(
        "--hours",
        type=float,
        metavar="H",
        help="stream duration [h], > 0 (default: the spec's TrafficRun.duration)",
    )
    p.add_argument("--out", type=Path, help="output folder (default: vbi-output/traffic/<spec file name>)")
    p.add_argument("--workers", type=int, default=1, metavar="N", help="local processes running chunks (default: 1)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler (tcp://host:8786) to run the chunks on "
                   '(needs pip install -e ".[dask]"; default: none, local processes)')  # fmt: skip
    p.add_argument("--chunk-minutes", type=float, default=60.0, metavar="M",
                   help="stream time per chunk [min], each chunk its own random stream and file (default: 60)")  # fmt: skip
    p.add_argument("--grade", metavar="NAME", help="run a fatigue grade of the spec's stream, its stress ranges only "
                   "(scenarios.streams.grade.GRADES: fatigue, fatigue-fast; default: the full run)")  # fmt: skip
    p.add_argument("--soil", metavar="NAME|FILE",
                   help="receivers beside the bridge on this soil: soft, stiff (those of vbi ground) or a CSV/JSON "
                   "soil file; their L10 over the stream in receivers.csv (default: the spec's `ground`, else none)")
    p.add_argument("--receivers", metavar="D,D,...",
                   help="receiver distances [m] from the bridge axis, beside the bearing line nearest the middle "
                   "(default: the spec's, else 8,10,20,30,50,80 as vbi ground)")
    p.add_argument("--quiet", action="store_true",
                   help="no progress lines (default: a line every 5 %% of a chunk's windows and one per finished chunk)")  # fmt: skip


def run(args: argparse.Namespace) -> int:
    from threadpoolctl import threadpool_limits

    from bridge_ffrf import validation as v

    from ..design import DesignSettings
    from ..streams import TrafficRun
    from ..streams.parallel import run_chunks

    namespace = run_file(args.spec, "vbi_traffic")
    spec = namespace.get("run")
    if not isinstance(spec, TrafficRun):
        raise ValueError(f"{args.spec} must define 'run', a scenarios.streams.TrafficRun (got {type(spec).__name__})")
    if args.hours is not None:
        spec = spec.with_(duration=3600.0 * v.positive("vbi traffic", "--hours", args.hours, "h"))
    from ..streams.grade import GRADES, graded

    if args.grade is not None:
        v.choice("vbi traffic", "--grade", args.grade, tuple(GRADES))
        spec = graded(spec, args.grade)
    workers = v.integer("vbi traffic", "--workers", args.workers, low=1, high=1024)
    minutes = v.positive("vbi traffic", "--chunk-minutes", args.chunk_minutes, "min")
    out = args.out or OUTPUT / "traffic" / args.spec.stem
    command = f"vbi traffic {args.spec}" + ("" if args.hours is None else f" --hours {args.hours:g}")
    command += f" --chunk-minutes {minutes:g}" if minutes != 60.0 else ""
    command += f" --grade {args.grade}" if args.grade is not None else ""
    command += "".join(f" --{k} {x}" for k, x in (("soil", args.soil), ("receivers", args.receivers)) if x)
    design = namespace.get("design")
    if design is not None and not isinstance(design, DesignSettings):
        raise ValueError(
            f"{args.spec}: 'design' must be a scenarios.design.DesignSettings (got {type(design).__name__})"
        )
    if design is not None and args.grade is not None:
        raise ValueError(
            f"vbi traffic --grade: {args.spec}'s design report needs the full run's channels; drop --grade"
        )
    ground = _ground(namespace.get("ground"), args.soil, args.receivers, args.spec)
    if ground is not None:  # the receivers read the reactions or footing forces: every channel computed
        spec = spec.with_(reductions={**spec.reductions, "ground": ground}, channels=None)
    say = None if args.quiet else print
    options = f"{args.soil}|{args.receivers}".encode() if ground is not None else b""
    grade = "" if args.grade is None else args.grade + json.dumps(GRADES[args.grade], sort_keys=True)
    # the grade's settings, not only its name: chunks of a grade since redefined are not merged in
    fingerprint = hashlib.sha256(args.spec.read_bytes() + options + grade.encode()).hexdigest()
    with threadpool_limits(limits=1, user_api="blas"):  # as in every worker: the same sums everywhere
        if spec.engine == "compiled":
            from ..engines.warm import warm_up

            warm_up(say)  # compiled here once; local workers load the machine code from the cache
        try:
            result = run_chunks(spec, out, minutes, workers, args.scheduler, fingerprint=fingerprint, progress=say)
        except ImportError as err:  # Dask missing: the install line, not a traceback
            raise RuntimeError(str(err)) from None
        written = result.write(out, command, design=design)
    _print_summary(result, spec)
    print(_year_line(result.summary(), 1 if args.scheduler else workers))  # a cluster's size is its own
    if "ground" in result.extra:
        print("\n".join(f"  {line}" for line in result.extra["ground"].summary_lines(spec.duration)))
    print(f"wrote {len(written)} files to {out}")
    return 0


def _print_summary(result, spec) -> None:
    from ..studies.metrics import unit_label

    s = result.summary()
    chunks = f"{s['chunks']} chunk{'s' if s['chunks'] != 1 else ''}"
    print(
        f"{s['vehicles']} vehicles in {s['duration_s'] / 3600:.3g} h, {chunks} on {s['workers']}, "
        f"{s['windows']} windows ({100 * s['recorded_share']:.0f} % of the time integrated, {s['steps']} steps) in "
        f"{s['wall_time_s']:.0f} s; peak memory of a worker {s['peak_memory_bytes'] / 2**20:.0f} MiB"
    )
    for name in spec.metrics:
        rows = [r for r in result.metric_statistics() if r["metric"] == name and r["windows"]]
        if rows:
            top = max(rows, key=lambda r: r["max"])
            unit = unit_label(name, result.units)
            print(f"  {name}: max {top['max']:.4g} {unit} (hour {top['hour']}), 95th percentile of windows "
                  f"{max(r['p95'] for r in rows):.4g} {unit}")  # fmt: skip
    for channel, f in result.fatigue().items():
        print(f"  fatigue {channel} (category {f['category']}): damage {f['damage']:.3g} in the stream, "
              f"{f['damage_per_hour']:.3g} per hour, {f['years_to_failure']:.3g} years to failure, "
              f"largest range {f['max_range'] / 1e6:.3g} MPa")  # fmt: skip


def _year_line(s: dict, workers: int) -> str:
    """How long a year of this traffic takes at this run's rate: stream seconds per second of a
    chunk's own wall time (each chunk's, summed: a resumed run's earlier chunks count at theirs),
    on ``workers`` workers that do not slow each other."""
    from postproc.fatigue import SECONDS_PER_YEAR

    rate = s["duration_s"] / s["chunk_wall_time_s"] if s["chunk_wall_time_s"] > 0 else math.inf
    hours = SECONDS_PER_YEAR / (rate * workers) / 3600.0
    return (f"  speed: {rate:.0f} stream s per second of a chunk's wall time; a year of this traffic on {workers} "
            f"worker{'s' if workers != 1 else ''} at that rate: about {hours:.3g} h (the rate moves with the machine "
            "and its load)")  # fmt: skip


def _ground(given, soil: str | None, receivers: str | None, path):
    """The stream's receivers: the spec's ``ground`` with ``--soil`` and ``--receivers`` put in, or
    made from them; ``None`` without any."""
    import dataclasses

    from ..ground.stream import StreamReceivers
    from ..paper.ground_study import DISTANCES
    from .ground import soils

    if given is not None and not isinstance(given, StreamReceivers):
        kind = type(given).__name__
        raise ValueError(f"{path}: 'ground' must be a scenarios.ground.stream.StreamReceivers (got {kind})")
    if given is None and soil is None:
        if receivers is not None:
            raise ValueError("vbi traffic --receivers needs a soil: give --soil NAME|FILE (or `ground` in the spec)")
        return None
    try:
        distances = None if receivers is None else tuple(float(d) for d in receivers.split(","))
    except ValueError:
        raise ValueError(f"vbi traffic --receivers must be distances [m] joined by commas, got {receivers!r}") from None
    if given is None:
        return StreamReceivers(soil=soils([soil])[0], distances=distances or DISTANCES)
    changes = {} if soil is None else {"soil": soils([soil])[0]}
    if distances is not None:
        changes.update(receivers=(), distances=distances)
    return dataclasses.replace(given, **changes)
