"""The paper's study: 4 bridges x bump / no bump, the paper truck at 100 km/h, one shared
roughness sample (or ``samples`` of them), summary tables, figures and the comparison with the
paper's numbers and conclusions.

``vbi paper [--out DIR] [--samples N]`` or ``python -m scenarios.paper``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

BEARINGS = {"PIN": "pin", "ELASTO": "elastomeric"}
SECTIONS = ("WO", "WR")
CASES = tuple(f"{b}-{s}-{k}" for b in BEARINGS for s in SECTIONS for k in ("B", "NB"))
CENTRELINE = tuple(f"Node{1 + 7 * i + 3}" for i in range(33))  # deck nodes on y = 0, A1 to A2
BEARING_NAMES = ("A1_G1", "A1_G2", "P1_G1", "P1_G2", "A2_G1", "A2_G2")
#: Paper Fig. 11 OVL ranges along the span [dB] (REFERENCES.md)
PAPER_OVL = {
    "ELASTO-WO-B": (86, 93),
    "ELASTO-WR-B": (83, 88),
    "ELASTO-WO-NB": (82, 90),
    "ELASTO-WR-NB": (79, 86),
    "PIN-WO-B": (78, 86),
    "PIN-WR-B": (57, 86),
    "PIN-WO-NB": (72, 86),
    "PIN-WR-NB": (54, 86),
}


@dataclass(frozen=True)
class StudySettings:
    """The study's parameters (defaults: the converged values of docs/convergence/)."""

    step_size: float = 1e-3  # [s]
    cutoff_hz: float = 102.65  # keep every mode up to the paper's 120th-mode frequency (WO)
    seed: int = 0  # roughness sample shared by all cases
    samples: int = 1
    speed: float = 100 / 3.6  # [m/s]
    lateral_position: float = -1.5  # [m], truck centreline 1.5 m towards girder G1 (our assumption)
    max_modes: int = 300
    workers: int = 2
    duration: float | None = None  # [s]; None: until the truck has left, plus the default tail

    def __post_init__(self) -> None:
        if self.samples < 1:
            raise ValueError(f"samples must be >= 1, got {self.samples!r}")
        if not self.step_size > 0:
            raise ValueError(f"step_size must be positive, got {self.step_size!r}")


def modal_bridge(case: str, settings: StudySettings):
    from bridge_ffrf import reduce_bridge
    from bridge_ffrf.paper import paper_bridge

    bearing, section, _ = case.split("-")
    full = reduce_bridge(paper_bridge(BEARINGS[bearing], section), n_modes=settings.max_modes)
    n = int(np.sum(full.frequencies_hz <= settings.cutoff_hz))
    if n == full.n_modes:
        raise ValueError(f"max_modes={settings.max_modes} does not reach {settings.cutoff_hz} Hz")
    return full.truncated(n)


def scenario(case: str, settings: StudySettings, seed: int):
    from vehicles import paper_truck

    from .road import Road
    from .scenario import Scenario, VehiclePass

    bump = case.endswith("-B")
    return Scenario(
        bridge=modal_bridge(case, settings),
        road=Road.paper(seed=seed, bumps=bump),
        passes=[
            VehiclePass(paper_truck(), speed=settings.speed, lateral_position=settings.lateral_position, name="truck")
        ],
        step_size=settings.step_size,
        duration=settings.duration,
        observe=CENTRELINE + ("V1", "V2") + BEARING_NAMES,
        metadata={"case": case},
    )


def case_metrics(result) -> dict:
    """Everything the summary, the figures and the comparison need from one run."""
    import postproc

    fs = result.sampling_rate
    out: dict = {}
    x = [106.0 / 32 * i for i in range(33)]
    ovl = []
    bands = {}
    for node in CENTRELINE:
        c, lv = postproc.band_levels(result[f"{node}.acceleration"], fs, weighting="jis-vertical")
        ovl.append(postproc.overall_level(lv))
        if node in ("Node11", "Node74"):
            bands[node] = lv.tolist()
    out["ovl_along"] = ovl
    out["x_along"] = x
    out["band_centres"] = c.tolist()
    out["band_levels"] = bands
    for node in ("Node11", "Node74", "V1", "V2"):
        out[f"peak_acc_{node}"] = float(np.abs(result[f"{node}.acceleration"]).max())
    out["ovl_Node11"] = ovl[1]
    out["ovl_Node74"] = ovl[10]
    out["ovl_max"] = float(max(ovl))
    out["ovl_min"] = float(min(ovl))
    out["x_ovl_max"] = float(x[int(np.argmax(ovl))])
    for b in BEARING_NAMES:
        s = postproc.reaction_summary(result[f"{b}.reaction"], result[f"{b}.reaction_quasistatic"])
        out[f"rms_dyn_{b}"] = s.rms
        out[f"peak_dyn_{b}"] = s.peak
    loads = [c for c in result.channels if c.endswith(".load")]
    out["peak_wheel_load"] = float(max(result[c].max() for c in loads))
    w = result["truck.axle2_left.load"]
    out["wheel_load_daf"] = float(w.max() / w[0])
    return out


def _run_one(case: str, settings: StudySettings, seed: int, results_dir: str | None) -> tuple[str, int, dict, dict]:
    from .run import run

    sc = scenario(case, settings, seed)
    r = run(sc)
    if results_dir:
        r.save(Path(results_dir) / f"{case}_seed{seed}.npz")
    m = case_metrics(r)
    keep = {
        k: r[k][::2].tolist()
        for k in (
            "truck.axle2_left.load",
            "Node11.acceleration",
            "Node74.acceleration",
            "V1.acceleration",
            "V2.acceleration",
        )
    }
    keep["A1_G1.dynamic"] = (r["A1_G1.reaction"] - r["A1_G1.reaction_quasistatic"])[::2].tolist()
    keep["time"] = r.time[::2].tolist()
    keep["fs"] = r.sampling_rate
    return case, seed, m, keep


SCALARS = (
    "peak_acc_Node11",
    "peak_acc_Node74",
    "peak_acc_V1",
    "peak_acc_V2",
    "ovl_Node11",
    "ovl_Node74",
    "ovl_min",
    "ovl_max",
    "x_ovl_max",
    "rms_dyn_A1_G1",
    "rms_dyn_A1_G2",
    "rms_dyn_P1_G1",
    "rms_dyn_A2_G1",
    "peak_dyn_A1_G1",
    "peak_wheel_load",
    "wheel_load_daf",
)
UNITS = {
    "peak_acc": "m/s^2",
    "ovl": "dB",
    "x_ovl": "m",
    "rms_dyn": "N",
    "peak_dyn": "N",
    "peak_wheel": "N",
    "wheel_load": "-",
}


def run_study(out: Path, settings: StudySettings = StudySettings(), save_results: bool = True, progress=print) -> dict:
    """Run every case (x samples) on ``settings.workers`` processes; write tables, figures,
    comparison; return the aggregated metrics by case."""
    out.mkdir(parents=True, exist_ok=True)
    results_dir = out / "results"
    if save_results:
        results_dir.mkdir(exist_ok=True)
    t0 = time.perf_counter()
    for bearing in BEARINGS:  # reduce the four bridges once (cached on disk for the workers)
        for section in SECTIONS:
            modal_bridge(f"{bearing}-{section}-B", settings)
    progress(
        f"bridges ready ({time.perf_counter() - t0:.1f} s); running {len(CASES) * settings.samples} crossings "
        f"on {settings.workers} workers"
    )
    jobs = [(c, settings.seed + k) for k in range(settings.samples) for c in CASES]
    per_case: dict[str, list[dict]] = {c: [] for c in CASES}
    series: dict[str, dict] = {}
    with ProcessPoolExecutor(max_workers=settings.workers) as pool:
        futures = [pool.submit(_run_one, c, settings, s, str(results_dir) if save_results else None) for c, s in jobs]
        for i, fut in enumerate(as_completed(futures), 1):
            case, seed, m, keep = fut.result()
            per_case[case].append(m)
            if seed == settings.seed:
                series[case] = keep
            progress(
                f"[{i}/{len(jobs)}] {case} seed {seed}: OVL Node11 {m['ovl_Node11']:.1f} dB, "
                f"RMS dyn A1_G1 {m['rms_dyn_A1_G1'] / 1e3:.2f} kN ({time.perf_counter() - t0:.1f} s)"
            )
    summary = {c: _aggregate(per_case[c]) for c in CASES}
    from .paper_report import write_comparison, write_figures, write_summary

    write_summary(out, summary, settings)
    conclusions = write_comparison(out, summary, settings)
    write_figures(out, summary, series, settings)
    (out / "study.json").write_text(
        json.dumps({"settings": asdict(settings), "summary": summary, "conclusions": conclusions}, indent=1)
    )
    progress(f"study done in {time.perf_counter() - t0:.1f} s; wrote {out}")
    return summary


def _aggregate(samples: list[dict]) -> dict:
    out = {}
    for k in SCALARS:
        v = np.array([s[k] for s in samples])
        out[k] = float(v.mean())
        out[f"{k}_std"] = float(v.std(ddof=1)) if len(v) > 1 else 0.0
    first = samples[0]
    for k in ("ovl_along", "x_along", "band_centres", "band_levels"):
        out[k] = first[k]
    if len(samples) > 1:
        out["ovl_along"] = np.mean([s["ovl_along"] for s in samples], axis=0).tolist()
    out["samples"] = len(samples)
    return out


#: The shortened study of the regression test: modes up to 30 Hz, 2 ms steps, the first 2.5 s.
SHORT = StudySettings(step_size=2e-3, cutoff_hz=30.0, max_modes=80, duration=2.5)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="vbi paper", description="the paper's eight-case study end to end")
    parser.add_argument(
        "--out", type=Path, default=Path("vbi-output") / "paper", help="output folder (default: vbi-output/paper)"
    )
    parser.add_argument("--samples", type=int, default=1, help="roughness samples per case (seeds seed .. seed+N-1)")
    parser.add_argument("--seed", type=int, default=0, help="first roughness seed (default 0)")
    parser.add_argument(
        "--step",
        type=float,
        default=StudySettings.step_size,
        help="time step [s] (default 0.001, converged: docs/convergence)",
    )
    parser.add_argument(
        "--workers", type=int, default=min(2, os.cpu_count() or 1), help="parallel processes (default: up to 2 cores)"
    )
    parser.add_argument("--no-results", action="store_true", help="do not save every Result (.npz)")
    args = parser.parse_args(argv)
    try:
        settings = StudySettings(step_size=args.step, seed=args.seed, samples=args.samples, workers=args.workers)
        run_study(args.out, settings, save_results=not args.no_results)
    except ValueError as err:
        print(f"vbi paper: error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
