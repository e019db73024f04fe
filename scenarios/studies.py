"""Studies over scenarios: the metrics users read, the integrator report, convergence.

Metrics (the integrator issue's list): peak |acceleration| at Node11 [m/s^2], JIS vertical
1/3-octave OVL at Node11 and Node74 [dB re 1e-5 m/s^2], RMS of the dynamic reaction of A1_G1
(total minus quasi-static) [N], and the peak wheel load over all wheels [N].
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass

import numpy as np

import postproc

from .exudyn_engine import SolverError
from .result import Result
from .run import run
from .scenario import Scenario

METRICS = ("peak_acc_Node11", "ovl_Node11", "ovl_Node74", "rms_dyn_reaction_A1_G1", "peak_wheel_load")
LEVEL_METRICS = ("ovl_Node11", "ovl_Node74")  # compared in dB, the rest relatively
UNITS = {
    "peak_acc_Node11": "m/s^2",
    "ovl_Node11": "dB",
    "ovl_Node74": "dB",
    "rms_dyn_reaction_A1_G1": "N",
    "peak_wheel_load": "N",
}
REQUIRED_OBSERVATIONS = ("Node11", "Node74", "A1_G1")


def metrics(result: Result) -> dict[str, float]:
    """The named metrics of a paper-bridge result (observe Node11, Node74 and A1_G1)."""
    fs = result.sampling_rate
    out = {"peak_acc_Node11": float(np.abs(result["Node11.acceleration"]).max())}
    for node in ("Node11", "Node74"):
        _, levels = postproc.band_levels(result[f"{node}.acceleration"], fs, weighting="jis-vertical")
        out[f"ovl_{node}"] = postproc.overall_level(levels)
    dyn = result["A1_G1.reaction"] - result["A1_G1.reaction_quasistatic"]
    out["rms_dyn_reaction_A1_G1"] = float(np.sqrt(np.mean(dyn**2)))
    out["peak_wheel_load"] = float(max(result[c].max() for c in result.channels if c.endswith(".load")))
    return out


def metric_errors(value: dict[str, float], reference: dict[str, float]) -> dict[str, float]:
    """Errors against a reference: dB differences for levels (``ovl*``), relative otherwise."""
    return {k: (value[k] - reference[k]) if _is_level(k) else (value[k] / reference[k] - 1) for k in reference}


def _is_level(name: str) -> bool:
    return name in LEVEL_METRICS or name.startswith("ovl")


@dataclass(frozen=True)
class Row:
    label: str
    step_size: float
    status: str
    wall_time_s: float
    errors: dict[str, float]
    values: dict[str, float]


def _evaluate(result: Result, names) -> dict[str, float]:
    if names is None:
        return metrics(result)
    from .sweep import compute_metrics

    return compute_metrics(result, names)


def _run_case(scenario: Scenario, label: str, engine: str, names=None) -> tuple[str, float, dict]:
    t0 = _time.perf_counter()
    try:
        result = run(scenario, engine=engine)
    except SolverError as err:
        return f"failed: {str(err).splitlines()[0][:120]}", _time.perf_counter() - t0, {}
    values = _evaluate(result, names)
    if not all(np.isfinite(v) for v in values.values()):
        return "unstable (non-finite result)", _time.perf_counter() - t0, {}
    return "ok", _time.perf_counter() - t0, values


def integrator_report(
    scenario: Scenario, integrators, steps, reference_step: float, progress=print, metric_names=None
) -> list[Row]:
    """Every integrator over a ladder of steps against the reference engine at ``reference_step``.

    ``metric_names=None``: the paper metrics (``METRICS``; the scenario must be on the paper
    bridge); otherwise names as in ``scenarios.sweep.compute_metrics`` (e.g.
    ``"peak:span1_mid.acceleration"``), checked before anything runs.
    """
    if metric_names is None:
        missing = [
            n
            for n in REQUIRED_OBSERVATIONS
            if n not in scenario.bridge.bearing_names
            and n not in scenario.bridge.node_names
            and n not in scenario.bridge.node_sets
        ]
        if missing:
            raise ValueError(
                f"the paper metrics need {missing} on the bridge; name metrics of your own "
                "(--metrics 'peak:<channel>' ...)"
            )
        for name in REQUIRED_OBSERVATIONS:
            if name not in scenario.observe:
                scenario = scenario.with_(observe=tuple(scenario.observe) + (name,))
    else:
        from .sweep import _check_metric

        for m in metric_names:
            _check_metric(scenario, m)
    progress(f"converged solution: reference engine at {reference_step:g} s ...")
    ref = _evaluate(run(scenario.with_(step_size=reference_step), engine="reference"), metric_names)
    rows = []
    for label in integrators:
        for h in steps:
            engine = "reference" if label == "reference" else "exudyn"
            sc = scenario.with_(step_size=h) if engine == "reference" else scenario.with_(step_size=h, integrator=label)
            status, wall, values = _run_case(sc, label, engine, metric_names)
            errors = metric_errors(values, ref) if values else {}
            rows.append(Row(label, h, status, wall, errors, values))
            progress(f"  {label:<24} h = {h:<8g} {status:<10} {wall:6.2f} s")
    return rows


def _names(rows: list[Row]) -> list[str]:
    """The metric names of a report (the paper metrics if no row has any)."""
    return next((list(r.errors) for r in rows if r.errors), list(METRICS))


def report_markdown(rows: list[Row], command: str) -> str:
    names = _names(rows)
    head = (
        "| integrator | step [s] | status | wall [s] | "
        + " | ".join(f"{m} [{'dB' if _is_level(m) else 'rel.'}]" for m in names)
        + " |"
    )
    lines = [
        f"Command: `{command}`",
        "",
        "Errors against the reference engine at the finest step (levels as dB differences, the rest relative).",
        "",
        head,
        "|" + "---|" * (4 + len(names)),
    ]
    for r in rows:
        cells = [f"{r.errors[m]:+.2e}" if r.errors else "" for m in names]
        lines.append(f"| {r.label} | {r.step_size:g} | {r.status} | {r.wall_time_s:.2f} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def report_csv(rows: list[Row]) -> str:
    names = _names(rows)
    lines = ["integrator,step_size,status,wall_time_s," + ",".join(f"err_{m}" for m in names)]
    for r in rows:
        errs = ",".join(f"{r.errors[m]:.6e}" if r.errors else "" for m in names)
        lines.append(f'{r.label},{r.step_size:g},"{r.status}",{r.wall_time_s:.4f},{errs}')
    return "\n".join(lines) + "\n"


def plot_work_precision(rows: list[Row], axes=None):
    """Wall time against the error of each converging metric (OVL at Node11 [dB], RMS
    dynamic reaction and peak wheel load [relative]), one line per integrator. The peak
    acceleration is left out: a sampled maximum of content above 100 Hz moves by several
    per cent with the sampling grid alone, so it does not converge monotonically."""
    import matplotlib.pyplot as plt

    names = _names(rows)
    shown = [m for m in ("ovl_Node11", "rms_dyn_reaction_A1_G1", "peak_wheel_load") if m in names] or names[:3]
    if axes is None:
        _, axes = plt.subplots(1, len(shown), figsize=(13, 4))
    for ax, metric in zip(axes, shown, strict=True):
        for label in dict.fromkeys(r.label for r in rows):
            pts = [(r.wall_time_s, abs(r.errors[metric])) for r in rows if r.label == label and r.errors]
            if pts:
                x, y = zip(*pts, strict=True)
                ax.loglog(x, np.maximum(y, 1e-12), "-o", label=label)
        ax.set_xlabel("wall time per crossing [s]")
        ax.set_ylabel(f"|error| of {metric}" + (" [dB]" if _is_level(metric) else " [-]"))
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    return axes


def convergence_study(scenario_for, steps, modes, progress=print) -> dict:
    """Metrics over a step ladder (at the largest mode count) and a mode ladder (at the finest
    step), with the reference engine. ``scenario_for(step, n_modes)`` builds the scenario."""
    out = {"steps": [], "modes": []}
    for h in steps:
        progress(f"  step {h:g} s, {max(modes)} modes")
        out["steps"].append((h, metrics(run(scenario_for(h, max(modes)), engine="reference"))))
    for n in modes:
        progress(f"  {n} modes, step {min(steps):g} s")
        out["modes"].append((n, metrics(run(scenario_for(min(steps), n), engine="reference"))))
    return out


def converged_choice(ladder: list[tuple[float, dict]], level_db: float = 0.2, relative: float = 0.01):
    """The first entry of a ladder (coarse to fine) from which every later entry changes every
    metric by less than ``level_db`` (levels) and ``relative`` (the rest) against the finest."""
    finest = ladder[-1][1]
    for i, (param, _) in enumerate(ladder):
        ok = all(
            abs(metric_errors(v, finest)[m]) < (level_db if m in LEVEL_METRICS else relative)
            for _, v in ladder[i:]
            for m in METRICS
        )
        if ok:
            return param
    return ladder[-1][0]


def convergence_markdown(study: dict, modal_full, command: str) -> str:
    """The convergence study as a document: metrics per ladder entry, changes against the
    finest, and the first entry meeting 0.2 dB / 1 %."""
    lines = [
        "# Convergence in step size and number of modes (paper crossing, ELASTO-WO)",
        "",
        f"Command: `{command}`. Reference engine (identical to Exudyn's Newmark to 1.2e-5; see the",
        "verification tests); truck at 100 km/h, paper PSD seed 0 with the A1-joint bumps.",
        "",
    ]
    for key, label in (("steps", "step [s]"), ("modes", "modes")):
        ladder = study[key]
        finest = ladder[-1][1]
        lines += [
            f"## {'Step size' if key == 'steps' else 'Number of modes'}",
            "",
            f"| {label} | " + " | ".join(METRICS) + " |",
            "|" + "---|" * (1 + len(METRICS)),
        ]
        for param, values in ladder:
            err = metric_errors(values, finest)
            cells = [
                f"{values[m]:.4g} ({err[m]:+.2f} dB)"
                if m in LEVEL_METRICS
                else f"{values[m]:.4g} ({100 * err[m]:+.2f} %)"
                for m in METRICS
            ]
            extra = f" ({modal_full.frequencies_hz[param - 1]:.1f} Hz)" if key == "modes" else ""
            lines.append(f"| {param:g}{extra} | " + " | ".join(cells) + " |")
        per_metric = []
        for m in METRICS:
            tol = 0.2 if m in LEVEL_METRICS else 0.01
            ok = [
                p
                for i, (p, _) in enumerate(ladder)
                if all(abs(metric_errors(v, finest)[m]) < tol for _, v in ladder[i:])
            ]
            per_metric.append(f"{m}: {ok[0]:g}" if ok else f"{m}: not within the ladder")
        lines += [
            "",
            "First entry from which the metric stays within 0.2 dB (levels) or 1 % of the finest: "
            + "; ".join(per_metric)
            + ".",
            "",
        ]
    return "\n".join(lines) + "\n"
