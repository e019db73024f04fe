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


def _cmd_road(args: argparse.Namespace) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .road import Road
    from .road_plots import plot_profile, plot_road_psd

    if args.iso_class:
        road = Road.iso8608(args.iso_class, seed=args.seed)
    else:
        road = Road.paper(seed=args.seed, bumps=not args.no_bumps)
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    ax = plot_road_psd(road)
    ax.set_title(f"road roughness PSD ({road.description['generator']}, seed {args.seed})")
    ax.figure.tight_layout()
    ax.figure.savefig(out / "road_psd.png", dpi=110)
    plt.close(ax.figure)
    fig, axes = plt.subplots(2, 1, figsize=(9, 5))
    plot_profile(road, ax=axes[0])
    plot_profile(road, ax=axes[1], x_range=(-2.0, 2.0))
    axes[1].set_title("around the A1 joint")
    fig.tight_layout()
    fig.savefig(out / "road_profile.png", dpi=110)
    plt.close(fig)
    with open(out / "road.csv", "w") as fh:
        fh.write("x,left,right\n")
        for xi, zl, zr in zip(road.x, road.elevation(road.x, "left"), road.elevation(road.x, "right"), strict=True):
            fh.write(f"{xi:.4f},{zl:.9e},{zr:.9e}\n")
    sigma = road.elevation_grid.std(axis=1)
    target = road.description.get("variance_target", 0.0) ** 0.5
    print(
        f"road {road.description['generator']} seed {args.seed}: x {road.x_range} m, "
        f"sigma left {1e3 * sigma[0]:.3f} mm, right {1e3 * sigma[1]:.3f} mm (target {1e3 * target:.3f} mm)"
    )
    for name in ("road_psd.png", "road_profile.png", "road.csv"):
        print(f"wrote {out / name}")
    return 0


def _load_scenario(path: Path):
    import runpy

    if not path.exists():
        raise ValueError(f"scenario file {path} does not exist")
    namespace = runpy.run_path(str(path), run_name="vbi_scenario")
    if "scenario" not in namespace:
        raise ValueError(f"{path} must define a variable named 'scenario' (a scenarios.Scenario)")
    from .scenario import Scenario

    sc = namespace["scenario"]
    if not isinstance(sc, Scenario):
        raise ValueError(f"{path}: 'scenario' is a {type(sc).__name__}, not a scenarios.Scenario")
    return sc


def _cmd_run(args: argparse.Namespace) -> int:
    from .run import run

    sc = _load_scenario(args.scenario)
    out = args.out or Path("vbi-output") / f"{args.scenario.stem}.npz"
    out.parent.mkdir(parents=True, exist_ok=True)
    print(
        f"running {args.scenario} ({len(sc.passes)} vehicle pass(es), {sc.bridge.n_modes} modes, "
        f"integrator {sc.integrator}, step {sc.step_size:g} s) ...",
        flush=True,
    )
    result = run(sc, engine=args.engine)
    path = result.save(out)
    print(
        f"{result.metadata['n_steps']} steps in {result.metadata['wall_time_s']:.2f} s; {len(result.channels)} channels"
    )
    for name in sorted(result.channels):
        v = result[name]
        print(f"  {name:<32} peak |x| = {abs(v).max():.4g} {result.units[name]}")
    print(f"wrote {path}")
    return 0


def _paper_crossing(n_modes: int = 120, bearings: str = "elastomeric", section: str = "WO"):
    from bridge_ffrf import reduce_bridge
    from bridge_ffrf.paper import paper_bridge
    from vehicles import paper_truck

    from .road import Road
    from .scenario import Scenario, VehiclePass

    return Scenario(
        bridge=reduce_bridge(paper_bridge(bearings, section), n_modes=n_modes),
        road=Road.paper(seed=0),
        passes=[VehiclePass(paper_truck(), speed=100 / 3.6, lateral_position=-1.5, name="truck")],
        observe=["Node11", "Node74", "A1_G1"],
    )


def _cmd_integrators(args: argparse.Namespace) -> int:
    import matplotlib

    matplotlib.use("Agg")
    from .integrators import INTEGRATORS
    from .studies import integrator_report, plot_work_precision, report_csv, report_markdown

    sc = _load_scenario(args.scenario) if args.scenario else _paper_crossing()
    labels = list(INTEGRATORS) + ["reference"]
    rows = integrator_report(sc, labels, args.steps, args.reference_step, metric_names=args.metrics)
    args.out.mkdir(parents=True, exist_ok=True)
    command = (
        "vbi integrators "
        + (str(args.scenario) if args.scenario else "")
        + f" --steps {' '.join(f'{h:g}' for h in args.steps)} --reference-step {args.reference_step:g}"
    )
    (args.out / "integrators.md").write_text(
        "# Integrator report\n\n" + report_markdown(rows, command.replace("  ", " "))
    )
    (args.out / "integrators.csv").write_text(report_csv(rows))
    axes = plot_work_precision(rows)
    axes[1].set_title(
        "work-precision, paper crossing" if not args.scenario else f"work-precision, {args.scenario.name}"
    )
    axes[0].figure.tight_layout()
    axes[0].figure.savefig(args.out / "work_precision.png", dpi=110)
    for name in ("integrators.md", "integrators.csv", "work_precision.png"):
        print(f"wrote {args.out / name}")
    return 0


def _cmd_convergence(args: argparse.Namespace) -> int:
    from bridge_ffrf import reduce_bridge
    from bridge_ffrf.paper import paper_bridge

    from .studies import convergence_markdown, convergence_study

    base = _paper_crossing(n_modes=10)
    full = reduce_bridge(paper_bridge("elastomeric", "WO"), n_modes=max(args.modes))

    def scenario_for(h, n):
        return base.with_(bridge=full.truncated(n), step_size=h)

    study = convergence_study(scenario_for, sorted(args.steps, reverse=True), sorted(args.modes))
    args.out.mkdir(parents=True, exist_ok=True)
    command = (
        f"vbi convergence --steps {' '.join(f'{h:g}' for h in args.steps)} "
        f"--modes {' '.join(str(m) for m in args.modes)}"
    )
    text = convergence_markdown(study, full, command)
    (args.out / "convergence.md").write_text(text)
    print(text)
    print(f"wrote {args.out / 'convergence.md'}")
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    import json
    import runpy

    import matplotlib

    matplotlib.use("Agg")
    from .sweep import SweepSpec, aggregate, plot_metric, sweep

    if not args.spec.exists():
        raise ValueError(f"sweep file {args.spec} does not exist")
    ns = runpy.run_path(str(args.spec), run_name="vbi_sweep")
    spec = ns.get("spec")
    if not isinstance(spec, SweepSpec):
        raise ValueError(f"{args.spec} must define 'spec', a scenarios.sweep.SweepSpec")
    store = args.store or Path("vbi-output") / "sweeps" / spec.name
    records = sweep(
        spec,
        store,
        executor="dask" if args.scheduler else args.executor,
        workers=args.workers,
        scheduler=args.scheduler,
        save_results=not args.no_results,
    )
    by = [k for k in spec.grid] or [None]
    summary = {str(b): aggregate(records, b) for b in by}
    (Path(store) / "aggregate.json").write_text(json.dumps(summary, indent=1, default=str))
    for b in by:
        if b is None:
            continue
        for m in spec.metrics:
            ax = plot_metric(records, b, m)
            ax.figure.tight_layout()
            ax.figure.savefig(Path(store) / f"{m.replace(':', '_')}_vs_{b}.png", dpi=100)
            matplotlib.pyplot.close(ax.figure)
    print(f"{len(records)} cases in {store}; aggregate.json and plots written")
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
    p = sub.add_parser("road", help="a road profile, its PSD against the target (Fig. 6), saved as CSV")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--iso-class", choices=list("ABCDEFGH"), help="ISO 8608 class instead of the paper PSD")
    p.add_argument("--no-bumps", action="store_true", help="leave out the A1-joint bumps")
    p.add_argument("--out", type=Path, default=Path("vbi-output") / "road")
    p.set_defaults(func=_cmd_road)
    p = sub.add_parser("run", help="run a scenario file (a Python file defining `scenario`) and save its Result")
    p.add_argument("scenario", type=Path)
    p.add_argument("--engine", default="exudyn")
    p.add_argument("--out", type=Path, help="default: vbi-output/<file stem>.npz")
    p.set_defaults(func=_cmd_run)
    p = sub.add_parser("integrators", help="every integrator over a step ladder against a converged solution")
    p.add_argument("scenario", type=Path, nargs="?", help="scenario file; default: the paper crossing (ELASTO-WO)")
    p.add_argument("--steps", type=float, nargs="+", default=[2e-3, 1e-3, 5e-4])
    p.add_argument("--reference-step", type=float, default=1.25e-4)
    p.add_argument(
        "--metrics", nargs="+", help="metric names (default: the paper metrics), e.g. peak:span1_mid.acceleration"
    )
    p.add_argument("--out", type=Path, default=Path("vbi-output") / "integrators")
    p.set_defaults(func=_cmd_integrators)
    p = sub.add_parser("convergence", help="the paper crossing's metrics over step sizes and mode counts")
    p.add_argument("--steps", type=float, nargs="+", default=[2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4])
    p.add_argument("--modes", type=int, nargs="+", default=[30, 60, 90, 120, 160, 200, 240])
    p.add_argument("--out", type=Path, default=Path("vbi-output") / "convergence")
    p.set_defaults(func=_cmd_convergence)
    p = sub.add_parser("sweep", help="a parameter sweep (a Python file defining `spec`), resumable")
    p.add_argument("spec", type=Path)
    p.add_argument("--store", type=Path, help="default: vbi-output/sweeps/<spec.name>")
    p.add_argument("--executor", choices=["process", "serial"], default="process")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--scheduler", help="address of an existing Dask scheduler (runs the cases there)")
    p.add_argument("--no-results", action="store_true", help="store metrics only, not every Result")
    p.set_defaults(func=_cmd_sweep)
    sub.add_parser("paper", help="the paper's eight-case study: tables, figures, comparison (vbi paper --help)")
    return parser


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "paper":  # the study has its own parser (also `python -m scenarios.paper`)
        from .paper import main as paper_main

        return paper_main(argv[1:])
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ValueError as err:
        print(f"vbi {args.command}: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
