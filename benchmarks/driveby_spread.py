"""Choose the matched stack's ``spread`` test on fresh roads: ``docs/driveby-spread/``.

Run: ``python benchmarks/driveby_spread.py`` (197 s of CPU, 7 min 44 s of wall time, the load
4.3-4.5 in its first minutes: the study's surveys of ``scenarios.driveby.reach.REACH_SAMPLES``, roads the study
does not use, as ``vbi driveby --floor`` runs them). Every survey of the rough-road target
(classes A and B, nominal speeds up to 10 m/s, no other traffic, every bridge and survey sensor
of the default study with the user's girder file) is stacked (``matched.matched_stack``) in two
kinds of band:

- ``right``: each mode's own search band; the answer's error against the true frequency says
  whether a standard error of the stack's peak covers it;
- ``wrong``: a band of the same width about 0.6 times mode 1 (every bridge: no bridge mode lies
  below mode 1) and, on the two single-span beams, about 2 times mode 1 (their mode 2 is at 4
  times); whatever the stack finds there is not the bridge, so a trusted answer is a silent wrong
  one.

For each, the candidates' standard errors of the stack's peak [share of f]: the passes' own peaks
(Student's t's s / sqrt(N), the survey's ``quality.average_spread``), the sandwich (infinitesimal
jackknife) of the stack's maximiser, the jackknife (Efron & Stein 1981), the bootstrap
(``matched.stack_spread``), the noise bound (``identify_matched``'s uncertainty); and Cochran's Q
(Cochran 1954) of the passes' own peaks against their own noise bounds. ``spread.md`` summarises:
the share of right answers each standard error covers with its 95 % interval, the right answers
each flags, and the wrong answers each lets through with no other flag.

``--samples 4 5 6`` runs the same on other roads (``spread_4-5-6.csv`` and ``.md``): the check made
once after the choice.
"""

from __future__ import annotations

import sys
import time
import warnings
from pathlib import Path

import numpy as np
from scipy.stats import chi2
from scipy.stats import t as student

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bridge_ffrf.files import write_text_atomic  # noqa: E402
from scenarios.driveby.identify import pick_peak, search_bands  # noqa: E402
from scenarios.driveby.matched import identify_matched, matched_kappa, matched_stack, stack_spread  # noqa: E402
from scenarios.driveby.quality import DEFAULT_TOLERANCE, peak_flags  # noqa: E402
from scenarios.driveby.reach import REACH_SAMPLES  # noqa: E402
from scenarios.driveby.report import write_csv  # noqa: E402
from scenarios.driveby.study import SURVEY_PASSES, DriveBySettings, survey_passes, survey_road  # noqa: E402
from scenarios.driveby.summary import ROUGH_TARGET  # noqa: E402
from scenarios.driveby.uncertainty import frequency_uncertainty  # noqa: E402

OUT = ROOT / "docs" / "driveby-spread"
CANDIDATES = ("own_peaks", "sandwich", "jackknife", "bootstrap", "noise_bound")
COLUMNS = ("bridge", "sensor", "speed [m/s]", "road", "sample", "kind", "mode", "error [-]", "other_flags",
           *(f"se_{c} [-]" for c in CANDIDATES), "cochran_p [-]")  # fmt: skip
#: Cochran's Q flags heterogeneity below this p-value [-] (the study's outlier level, 1 %).
Q_LEVEL = 0.01


def _slopes(f, each, f0):
    """Each pass's first and second derivative of its scaled E_k at ``f0`` [Hz] (central differences)."""
    step = f[1] - f[0]
    d1 = np.gradient(each, step, axis=1)
    d2 = np.gradient(d1, step, axis=1)
    return np.array([np.interp(f0, f, y) for y in d1]), np.array([np.interp(f0, f, y) for y in d2])


def _own_peaks(records, fs, f, each, band, shape):
    """Each pass's own peak [Hz] in ``band`` and its noise bound [Hz] (``uncertainty``, the pass's
    own peak-to-background ratio; a pass flagged ``edge`` or ``snr`` alone counts with the
    variance of a peak anywhere in the band, B^2 / 12)."""
    inside = np.nonzero((f >= band[0]) & (f <= band[1]))[0]
    peaks, sigmas = [], []
    for (x, _, _), e in zip(records, each, strict=True):
        duration = len(x) / fs
        fk = pick_peak(f, np.sqrt(e), band)
        k = inside[np.argmax(e[inside])]
        snr, flags = peak_flags(f, np.sqrt(e), band, fk, bool(k in (inside[0], inside[-1])), 1 / duration)
        sigma = frequency_uncertainty(snr, duration, matched_kappa(shape))
        peaks.append(fk)
        sigmas.append(max(sigma, (band[1] - band[0]) / np.sqrt(12)) if flags else sigma)
    return np.array(peaks), np.array(sigmas)


def candidates(records, fs, band, shape, vehicle_hz, roads) -> dict:
    """The stack's answer [Hz], its flags other than ``spread``, and each candidate's standard
    error [Hz] (module docstring) and Cochran's p-value [-]."""
    ident = identify_matched(records, fs, band, shape, vehicle_hz, roads, warn=False)
    f, stack, each, _ = matched_stack(records, fs, band, shape)
    f0, n = ident.frequency, len(records)
    peaks, sigmas = _own_peaks(records, fs, f, each, band, shape)
    d1, d2 = _slopes(f, each, f0)
    sandwich = np.sqrt(n / (n - 1) * np.sum(d1**2)) / abs(np.sum(d2)) if np.sum(d2) < 0 else np.inf
    left_out = np.array([pick_peak(f, np.sqrt((stack * n - each[k]) / (n - 1)), band) for k in range(n)])
    jackknife = np.sqrt((n - 1) / n * np.sum((left_out - left_out.mean()) ** 2))
    w = 1 / sigmas**2
    q = float(np.sum(w * (peaks - np.sum(w * peaks) / np.sum(w)) ** 2))
    se = {"own_peaks": np.std(peaks, ddof=1) / np.sqrt(n), "sandwich": sandwich, "jackknife": jackknife,
          "bootstrap": stack_spread(f, each, band), "noise_bound": ident.uncertainty}  # fmt: skip
    return {"f": f0, "other": "+".join(x for x in ident.flags if x != "spread") or "ok", "se": se,
            "p": float(chi2.sf(q, n - 1))}  # fmt: skip


def bands_of(bridge, settings):
    """(kind, mode, band [Hz], shape) of the module docstring."""
    bands = search_bands(bridge.true_hz, settings.band_width)
    out = [("right", k + 1, b, s) for k, (b, s) in enumerate(zip(bands, bridge.path_shapes, strict=True))]
    f1, half = bridge.true_hz[0], 1 + settings.band_width
    for factor in (0.6, 2.0) if bridge.name in ("beam", "beam40") else (0.6,):
        out.append(("wrong", 1, (factor * f1 / half, factor * f1 * half), bridge.path_shapes[0]))
    return out


def survey_cases(settings, samples=REACH_SAMPLES, progress=print) -> list[dict]:
    """The rows (``COLUMNS``) of every survey of the rough-road target on roughness ``samples``."""
    rows = []
    for bridge in settings.study_bridges():
        for sensor in settings.survey_sensors(bridge.name):
            for speed in [v for v in settings.speeds if v <= ROUGH_TARGET["speed"]]:
                for road in ROUGH_TARGET["roads"]:
                    for sample in samples:
                        profile = survey_road(road, sample, bridge, speed, settings.survey)
                        passes = survey_passes(bridge, profile, sample, speed, False, sensor, settings, settings.survey)
                        records = [(p.signals["residual"][0][:, 0], p.residual_x, p.speed) for p in passes]
                        roads = [p.signals["residual"][1][:, 0] for p in passes]
                        for kind, mode, band, shape in bands_of(bridge, settings):
                            c = candidates(records, passes[0].fs, band, shape, passes[0].vehicle_hz, roads)
                            f_true = bridge.true_hz[mode - 1]
                            rows.append(dict(zip(COLUMNS, (
                                bridge.name, sensor, speed, road, sample, kind, mode, c["f"] / f_true - 1, c["other"],
                                *(float(c["se"][k] / c["f"]) for k in CANDIDATES), c["p"],
                            ), strict=True)))  # fmt: skip
                        progress(f"{bridge.name}, {sensor}, {speed:g} m/s, class {road}, sample {sample}")
    return rows


def summary_lines(rows, tolerance: float = DEFAULT_TOLERANCE) -> list[str]:
    """The markdown table of ``spread.md``: per candidate, the right answers' 95 % coverage and
    root-mean-square standardized error, the right answers flagged at 2, 5 and 10 m/s, and the
    wrong answers flagged and let through with no other flag."""
    right = [r for r in rows if r["kind"] == "right"]
    wrong = [r for r in rows if r["kind"] == "wrong"]
    t = student.ppf(0.975, SURVEY_PASSES - 1)  # the survey's passes

    def flags(r, c):
        return r["cochran_p [-]"] < Q_LEVEL if c == "cochran" else t * r[f"se_{c} [-]"] > tolerance

    speeds = sorted({r["speed [m/s]"] for r in right})
    at_speeds = ", ".join(f"{v:g}" for v in speeds)
    lines = ["| candidate | right answers: 95 % coverage | rms standardized error | right answers flagged at "
             f"{at_speeds} m/s | wrong answers flagged | wrong answers with no flag at all |",
             "|---|---|---|---|---|---|"]  # fmt: skip
    for c in (*CANDIDATES, "cochran"):
        if c == "cochran":
            cover, rms = "-", "-"
        else:
            e, se = np.array([abs(r["error [-]"]) for r in right]), np.array([r[f"se_{c} [-]"] for r in right])
            cover, rms = f"{np.mean(e <= t * se):.2f}", f"{np.sqrt(np.mean((e / se) ** 2)):.2f}"
        at = " / ".join(f"{sum(flags(r, c) for r in right if r['speed [m/s]'] == v)} of "
                        f"{sum(r['speed [m/s]'] == v for r in right)}" for v in speeds)  # fmt: skip
        silent = sum(1 for r in wrong if not flags(r, c) and r["other_flags"] == "ok")
        lines.append(f"| {c} | {cover} | {rms} | {at} | {sum(flags(r, c) for r in wrong)} of {len(wrong)} "
                     f"| {silent} |")  # fmt: skip
    return lines


def main(argv=None) -> int:
    import argparse

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--samples", type=int, nargs="+", default=list(REACH_SAMPLES),
                   help="roughness samples (default: the fresh roads the choice was made on, "
                   f"{' '.join(map(str, REACH_SAMPLES))}; others are written as spread_<samples>.csv/.md)")  # fmt: skip
    args = p.parse_args(argv)
    warnings.simplefilter("ignore")
    start = time.perf_counter()
    settings = DriveBySettings(bridge_files=(str(ROOT / "docs" / "driveby" / "girder_30_30.py"),))
    rows = survey_cases(settings, tuple(args.samples))
    chosen = tuple(args.samples) == tuple(REACH_SAMPLES)
    name = "spread" if chosen else "spread_" + "-".join(map(str, args.samples))
    listed = " ".join(map(str, args.samples))
    command = "python benchmarks/driveby_spread.py" + ("" if chosen else f" --samples {listed}")
    title = "chosen on fresh roads" if chosen else "checked on other fresh roads, after the choice"
    OUT.mkdir(parents=True, exist_ok=True)
    write_csv(rows, OUT / f"{name}.csv", COLUMNS)
    text = [f"# The matched stack's spread test, {title} (generated)", "",
            f"Generated by `{command}` in {time.perf_counter() - start:.0f} s of wall time "
            f"(roughness samples {', '.join(map(str, args.samples))}); do not edit by hand (docs/driveby.md, "
            "'The matched survey').", "", *summary_lines(rows), ""]  # fmt: skip
    write_text_atomic(OUT / f"{name}.md", "\n".join(text))
    print(f"wrote {OUT / f'{name}.csv'}, {OUT / f'{name}.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
