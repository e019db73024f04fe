"""Numbers the documents quote about traffic streams (a year, the hour) and ground vibration: the ``Quote``s of
tests/test_doc_numbers.py's kind (the module docstring there), checked the same way."""

from __future__ import annotations

import csv
import functools
import json
import re

import numpy as np
import pytest
from doc_quotes import (
    DOCS,
    GROUND,
    GUIDE,
    ROOT,
    Quote,
    check,
)


@functools.cache
def _bench_year() -> dict[str, float]:
    """The numbers of docs/traffic-year/bench_year.txt (benchmarks/bench_year.py's output)."""
    text = (DOCS / "traffic-year" / "bench_year.txt").read_text()
    pick = {"cpu_full": r"full: stream seconds per wall second [\d.]+, per CPU second ([\d.]+)",
            "road_harmonic": r"harmonic ([\d.]+) s, fft", "road_fft": r"fft ([\d.]+) s;",
            "road_share": r"s; ([\d.]+) of the fatigue-fast"}  # fmt: skip
    for g in ("fatigue", "fatigue-fast"):
        pick |= {f"{g} ratio": rf"full over {g}: ([\d.]+)", f"{g} cpu": rf"{g}: .*per CPU second .*? ([\d.]+);",
                 f"{g} year_h": rf"{g}: .*a year on 2 cores at that rate: (\d+) h",
                 f"{g} worst": rf"\n{g}: largest range .*largest ([-\d.]+), mean",
                 f"{g} mean": rf"\n{g}: largest range .*mean ([-+\d.]+);"}  # fmt: skip
    pick |= {"ride over drop": r"CPU time, exited='ride' over 'drop' \(the fast grade's\): ([\d.]+);",
             "drop rounding": r"'drop' / 'ride' - 1: largest ([\d.e+-]+) \(round-off\)"}  # fmt: skip
    parts = ("compiled loop", "prepare", "make_result", "reductions", "hand-over")
    pick |= {f"share {part}": rf"time goes: .*{part}[^%]*? (\d+) %" for part in parts}
    return {k: float(re.search(rx, text).group(1)) for k, rx in pick.items()}


@functools.cache
def _bench_long() -> dict:
    """The numbers of docs/traffic-year/bench_long_stream.txt (benchmarks/bench_long_stream.py's output)."""
    text = (DOCS / "traffic-year" / "bench_long_stream.txt").read_text()
    out = {}
    for n in (1, 2):
        line = re.search(rf"^{n} workers?: .*$", text, re.M).group(0)
        pick = {"wall": r"per wall second (\d+),", "core": r"per core (\d+) \(target", "cpu": r"per CPU second (\d+);",
                "year": r"per core: ([\d.]+) h", "write": r"writing the files ([\d.]+) s",
                "memory": r"peak memory of a worker (\d+) MiB", "load0": r"load average ([\d.]+) before",
                "load1": r"([\d.]+) after", "chunk_wall": r"chunks and merge ([\d.]+) s wall",
                "chunk_cpu": r" s wall, ([\d.]+) s CPU"}  # fmt: skip
        out[n] = {k: re.search(rx, line).group(1) for k, rx in pick.items()}
    out["full"] = re.search(r"full ([\d.]+) stream s per CPU s, fatigue-fast (\d+); ratio ([\d.]+)", text).groups()
    out["fixed"] = re.search(r"the spec file ([\d.]+) s, the kernel's loading ([\d.]+) s", text).groups()
    out["paired"] = re.search(
        r"\((\d+) pairs in turn, CPU time, load average ([\d.]+) to ([\d.]+)\): .*per stream second ([\d.]+) "
        r"\(quartiles ([\d.]+) to ([\d.]+)\), per window ([\d.]+) \(quartiles ([\d.]+) to ([\d.]+)\); "
        r".*bench_year's 6 min ([\d.]+), the \d+ chunks "
        r"([\d.]+) to ([\d.]+) \(mean ([\d.]+)\)",
        text,
    ).groups()
    return out


def _long_rates() -> tuple:
    b = _bench_long()
    one, two = b[1], b[2]
    return (one["load0"], two["load1"], one["wall"], one["cpu"], two["core"], two["cpu"], two["year"])


def _long_cores() -> tuple:
    two = _bench_long()[2]
    assert float(two["chunk_cpu"]) < 2 * float(two["chunk_wall"])  # "not the two cores"
    assert float(two["cpu"]) > 550  # "per CPU second they are above the 550"
    return two["chunk_cpu"], two["chunk_wall"]


def _long_full() -> tuple:
    full, fast, ratio = _bench_long()["full"]
    assert float(ratio) > 1  # the grade is the faster
    return full, fast, ratio


def _long_paired() -> tuple:
    b = _bench_long()
    pairs, lo, hi, per_s, q1, q3, per_window, w1, w3, bench, c_lo, c_hi, mean = b["paired"]
    assert float(per_window) < float(per_s)  # "per window the ratio is smaller" (the chunks' more windows)
    assert float(bench) < float(c_lo)  # "more windows per stream second" in every chunk
    return (pairs, lo, hi, per_s, q1, q3, per_window, bench, c_lo, c_hi, mean)


def _long_pairs() -> tuple:
    """The longer paired run (docs/traffic-year/bench_long_stream_pairs.txt, bench_long_stream.py --pairs 16)."""
    text = (DOCS / "traffic-year" / "bench_long_stream_pairs.txt").read_text()
    found = re.search(
        r"\((\d+) pairs in turn, CPU time, load average ([\d.]+) to ([\d.]+)\): .*per stream second ([\d.]+) "
        r"\(quartiles ([\d.]+) to ([\d.]+)\), per window ([\d.]+) \(quartiles ([\d.]+) to ([\d.]+)\);",
        text,
    ).groups()
    assert float(found[7]) <= 1.0 <= float(found[8])  # per window 1 within the quartiles, as in the 6 pairs
    return found


def _long_fixed() -> tuple:
    b = _bench_long()
    return (*b["fixed"], b[1]["write"], b[2]["memory"])


def _road_synthesis() -> tuple:
    """The stream road's synthesis over the crossing, fft then harmonic (docs/road/bench_road.txt)."""
    text = (DOCS / "road" / "bench_road.txt").read_text()
    ratio = {m: float(re.search(rf"4 coherent paths x 1070 m, {m}: [\d.]+ s, ([\d.]+) x", text).group(1))
             for m in ("fft", "harmonic")}  # fmt: skip
    assert ratio["fft"] < 1  # the issue's: no more than the crossing it serves
    return f"{ratio['fft']:.2f}", f"{ratio['harmonic']:.1f}"


def _year_speed() -> tuple:
    b = _bench_year()
    fast = b["fatigue-fast cpu"]
    assert b["fatigue-fast year_h"] <= 8 and fast > 550  # the docs say it is above 550 per CPU second
    return (f"{fast:.0f}", f"{b['fatigue cpu']:.0f}", f"{b['cpu_full']:.0f}", f"{b['fatigue-fast year_h']:.0f}",
            f"{fast / 550:.2f}", f"{1 / b['fatigue-fast ratio']:.2f}", f"{b['fatigue-fast ratio']:.2f}",
            f"{fast / b['cpu_full']:.1f}")  # fmt: skip


def _year_drop() -> tuple:
    b = _bench_year()
    assert b["drop rounding"] < 1e-12  # round-off alone: the accuracy figures stay those of the grade before
    return f"{b['drop rounding']:.1e}", f"{b['ride over drop']:.2f}"


def _against_main() -> tuple:
    """The numbers of docs/traffic-year/compare_main.txt (benchmarks/compare_trees.py's output)."""
    text = (DOCS / "traffic-year" / "compare_main.txt").read_text()
    pairs = re.search(r"min of examples/traffic_hour.py, (\d+) pairs", text).group(1)
    ratio = re.search(r"median of the pairs: ([\d.]+) \(quartiles ([\d.]+) to ([\d.]+)\)", text).groups()
    load = re.search(r"during the rounds: ([\d.]+) to ([\d.]+)", text).groups()
    rates = re.findall(r"CPU median [\d.]+ s \((\d+) stream s per CPU s\)", text)
    fastest = re.findall(r", min [\d.]+ s \((\d+)\)", text)
    assert float(ratio[0]) > 1  # the branch is faster
    return (pairs, *load, *ratio, rates[1], rates[0], pairs, fastest[1], fastest[0])


def _year_accuracy() -> tuple:
    b = _bench_year()
    assert abs(b["fatigue-fast worst"]) < 0.01 and abs(b["fatigue worst"]) < 0.01  # the 1 %
    return (
        f"{100 * b['fatigue-fast worst']:.1f}",
        f"{100 * b['fatigue-fast mean']:.2f}",
        f"{100 * b['fatigue worst']:.1f}",
    )


def _year_shares() -> tuple:
    b = _bench_year()
    return tuple(f"{b[f'share {part}']:.0f}" for part in ("compiled loop", "prepare", "make_result", "reductions",
                                                           "hand-over"))  # fmt: skip


def _year_road() -> tuple:
    b = _bench_year()
    return f"{b['road_fft']:.2f}", f"{b['road_harmonic']:.2f}", f"{b['road_share']:.3f}"


def _hour_summary() -> tuple:
    s = json.loads((DOCS / "traffic-hour" / "traffic.json").read_text())["summary"]
    return s["vehicles"], s["windows"], f"{s['steps'] / 1e6:.2f}", f"{s['wall_time_s']:.0f}"


@functools.cache
def _ground() -> dict:
    return json.loads((DOCS / "ground" / "ground.json").read_text())


def _boundary(soil: str) -> dict:
    return {r["case"]: r["L10_dB"] for r in _ground()["rows"] if r["soil"] == soil and r["distance_m"] == 8.0}


def _ground_ranges():
    soft, stiff = _boundary("soft"), _boundary("stiff")
    assert min(soft.values()) > 65.0  # "above it in every case"
    return tuple(f"{f(v.values()):.1f}" for v in (soft, stiff) for f in (min, max))


def _ground_rho():
    g = _ground()
    for levels in (g["deck_lmax_dB"], _boundary("soft"), _boundary("stiff")):  # elastomeric louder than pins
        elasto = [v for c, v in levels.items() if c.startswith("ELASTO")]
        pin = [v for c, v in levels.items() if c.startswith("PIN")]
        assert np.mean(elasto) > np.mean(pin)
    return tuple(f"{g['rankings'][s]['spearman']:.2f}" for s in ("soft", "stiff"))


def _ground_spread():
    deck = _ground()["deck_lmax_dB"]
    spreads = [max(v.values()) - min(v.values()) for v in (_boundary("soft"), _boundary("stiff"), deck)]
    return tuple(f"{x:.1f}" for x in spreads)


def _ground_stream():
    """The hour at the receivers quoted in docs/ground.md, from docs/ground-stream."""
    rows = {r["receiver"]: r for r in csv.DictReader((DOCS / "ground-stream" / "receivers.csv").open())}
    s = json.loads((DOCS / "ground-stream" / "traffic.json").read_text())["summary"]
    assert float(rows["8m"]["margin_dB"]) > 0 and rows["8m"]["limit"] == "jp-zone1-day"  # "under the limit"
    near = rows["8m"]
    return (s["vehicles"], f"{100 * s['recorded_share']:.1f}", near["L10_dB"], f"{float(near['margin_dB']):.2f}",
            rows["20m"]["L10_dB"], rows["50m"]["L10_dB"], f"{float(near['Lmax_dB']):.2f}",
            f"{float(near['peak_velocity_mm_s']):.2f}")  # fmt: skip


def _ground_bench():
    """The cost of the transfers quoted in docs/ground.md, from docs/ground/bench_ground.txt."""
    text = (DOCS / "ground" / "bench_ground.txt").read_text()
    seconds = dict(re.findall(r"^(.+?)\s+([0-9.]+) s$", text, re.M))
    ratios = dict(re.findall(r"^(.+?): ([0-9.]+)$", text, re.M))
    faster = dict(re.findall(r"^(.+?): Filon panels ([0-9.]+) times faster$", text, re.M))
    hs, lay = "half-space (soft)", "layered (3 m over 300 m/s)"
    return (seconds[hs], seconds["crossing, exudyn"], ratios[f"{hs} / crossing, exudyn"], seconds["crossing, compiled"],
            ratios[f"{hs} / crossing, compiled"], seconds[f"{hs}, no Filon"], faster[hs], seconds[lay],
            ratios[f"{lay} / crossing, exudyn"], ratios[f"{lay} / crossing, compiled"], faster[lay])  # fmt: skip


def _footing_modes():
    """The footing modes quoted in docs/foundations.md, from docs/foundations/footing_modes.csv."""
    rows = list(csv.DictReader((DOCS / "foundations" / "footing_modes.csv").open()))
    soft = [r for r in rows if (r["soil"], r["bearings"]) == ("soft", "elastomeric")]
    stiff = [r for r in rows if (r["soil"], r["bearings"]) == ("stiff", "elastomeric")]
    assert float(soft[0]["footing_energy_share"]) < 1.0 and float(soft[1]["footing_energy_share"]) == 1.0
    assert all(float(r["frequency_hz"]) < float(r["highest_kept_hz"]) for r in rows)  # "inside the range kept"
    return (
        soft[0]["mode"],
        soft[0]["frequency_hz"],
        soft[1]["frequency_hz"],
        soft[2]["frequency_hz"],
        stiff[0]["frequency_hz"],
        stiff[1]["frequency_hz"],
        soft[0]["highest_kept_hz"],
    )


def _year_per_grade() -> tuple:
    """The rows of the guide's year-per-grade table, from bench_year.txt: a Julian year over each
    rate, in CPU hours and on two workers (hand arithmetic on the printed rates)."""
    text = (DOCS / "traffic-year" / "bench_year.txt").read_text()
    b = _bench_year()
    full = re.search(r"full: (\d+) modes, step ([\d.]+) ms", text).groups()
    out = []
    for name, rate in (("full", b["cpu_full"]), ("fatigue", b["fatigue cpu"]), ("fatigue-fast", b["fatigue-fast cpu"])):
        if name == "full":
            modes, top = re.search(r"\nfatigue: (\d+) modes \(up to ([\d.]+) Hz\)", text).groups()
            assert modes == full[0]  # the grade "fatigue" keeps every mode: the full run's band
            head, worst = (modes, top, full[1]), ()
        else:
            head = re.search(rf"\n{name}: (\d+) modes \(up to ([\d.]+) Hz\), step ([\d.]+) ms", text).groups()
            worst = (f"{100 * abs(b[f'{name} worst']):.1f}",)
        cpu_h = 365.25 * 86400.0 / rate / 3600.0
        out += [*head, *worst, f"{rate:.0f}", f"{cpu_h:.1f}", f"{cpu_h / 2:.1f}"]
    return tuple(out)


QUOTES = [
    Quote(
        "docs/guide/08-performance.md",
        "| full (`vbi traffic FILE`) | {} modes up to {} Hz, {} ms | 0 (the reference) | {} | {} | {} |\n"
        "| `--grade fatigue` | {} modes up to {} Hz, {} ms | {} | {} | {} | {} |\n"
        "| `--grade fatigue-fast` | {} modes up to {} Hz, {} ms, vehicles join at their approach | {} | {} | {} | {} |",
        _year_per_grade,
    ),
    Quote(
        "docs/traffic-streams.md",
        "A longer paired run (`--workers --full-minutes 0 --pairs 16`, "
        "[traffic-year/bench_long_stream_pairs.txt](traffic-year/bench_long_stream_pairs.txt)): {} pairs at load "
        "{} to {}, per stream second {} (quartiles {} to {}), per window {} (quartiles {} to {}): per window 1 within "
        "its quartiles.",
        _long_pairs,
    ),
    Quote(
        "docs/traffic-streams.md",
        "the machine shared with other sessions: load average {} before the one-worker run, {} after the "
        "two-worker run) is in [traffic-year/bench_long_stream.txt](traffic-year/bench_long_stream.txt): one "
        "worker ran {} stream seconds per wall second ({} per CPU second of its process), two workers {} per wall"
        " second per core ({} per CPU second of the processes); a year of two-lane traffic on the 2 cores at that"
        " rate would take {} h.",
        _long_rates,
    ),
    Quote(
        "docs/traffic-streams.md",
        "The two workers had {} s of CPU time in {} s of wall time, not the two cores: per wall second per core "
        "they show the others' load, per CPU second they are above the 550 stream seconds of a year in 8 hours",
        _long_cores,
    ),
    Quote(
        "docs/traffic-streams.md",
        "On the same vehicles (the first six minutes of the first chunk, CPU time) the full model (120 modes, 1 "
        "ms) ran {} stream seconds per CPU second and the fast grade {}: {} times faster.",
        _long_full,
    ),
    Quote(
        "docs/traffic-streams.md",
        "Measured in turn in one process ({} pairs, load average {} to {}), a 60-minute chunk through `run_chunk`"
        " took {} times the CPU time per stream second of `bench_year`'s six minutes through `run_stream` "
        "(quartiles {} to {}), {} times per window. The eight hours hold more windows per stream second than "
        "`bench_year`'s six minutes (`bench_year`'s {} against {} to {} in the chunks, mean {}): each window costs its "
        "own Python set-up, so the six minutes are a light sample by about the ratio of the two, and per window the "
        "ratio is smaller.",
        _long_paired,
    ),
    Quote(
        "docs/traffic-streams.md",
        "the spec file (the bridge's modal model and the road) {} s, the compiled kernel's loading {} s, and at "
        "the end the files and figures, {} s after eight hours; a worker peaked at {} MiB.",
        _long_fixed,
    ),
    Quote(
        "docs/foundations.md",
        "dominates mode {} at {} Hz; their rocking, which nothing drives while `base_depth` is 0 (bearing points at "
        "the base's height have no lever arm), stands alone at {} Hz (P1) and {} Hz (A1, A2), three kept modes that "
        "take no part; on the stiff soil the rocking moves to {} and {} Hz. The 120th mode lies at {} Hz",
        _footing_modes,
    ),
    Quote(
        "docs/traffic-streams.md",
        '`"fatigue-fast"` runs {} stream seconds, `"fatigue"` {} and the full stream {}; a year of two-lane '
        "traffic on the 2 cores, two workers at the fast rate, projects to about {} hours: above the 550 stream "
        "seconds per second per core of a year in 8 hours (a factor {} over), on a core of its own; through `vbi "
        "traffic`, on the shared machine, see the next section. Its wall time is {} of the full stream's in that "
        "run (ratio {}; per CPU second the ratio is {})",
        _year_speed,
    ),
    Quote(
        "docs/traffic-streams.md",
        "Dropping the vehicles past the deck moves these ranges by round-off alone (largest {} against "
        '`exited="ride"`), so the accuracy figures are those of the grade before it.',
        lambda: _year_drop()[:1],
    ),
    Quote(
        "docs/traffic-streams.md",
        "Riding the vehicles on past the deck costs {} times the CPU time of dropping them in the same run.",
        lambda: _year_drop()[1:],
    ),
    Quote(
        "docs/traffic-streams.md",
        "driven run by run in turn; {} pairs at load {} to {}, [traffic-year/compare_main.txt](traffic-year/"
        "compare_main.txt)) the fast grade took {} times less CPU time (median of the pairs' ratios; quartiles {} "
        "to {}): {} stream seconds per CPU second against {} (the fastest of the {} runs: {} against {})",
        _against_main,
    ),
    Quote(
        "docs/traffic-streams.md",
        "than the compiled loop): the compiled loop {} %, the contact tables (`prepare`) {} %, the channels "
        "(`make_result`) {} %, the reductions {} %, the rest (each window's scenario and passes, the vehicles' "
        "arrays, the hand-over) {} %",
        _year_shares,
    ),
    Quote(
        "docs/traffic-streams.md",
        'in that run {} s against {} s for `"harmonic"`, {} of the six-minute `"fatigue-fast"` stream\'s wall time',
        _year_road,
    ),
    Quote(
        GUIDE + "03-roads.md",
        'it took {} of one compiled paper crossing\'s time where `"harmonic"` took {} times it',
        _road_synthesis,
    ),
    Quote(
        "docs/traffic-streams.md",
        "every block within {} % of the full run's (mean difference {} %); the largest rainflow range and the "
        'damage-equivalent ranges of slopes 3 and 5 within 0.06 %. `"fatigue"`: every block within {} %',
        _year_accuracy,
    ),
    Quote(
        GUIDE + "08-performance.md",  # folded there from docs/engines.md
        "one chunk of 60 min: {} vehicles, {} windows, {} million steps) took {} s of wall time",
        _hour_summary,
    ),
    Quote(GROUND, "on the soft soil the L10 at the road boundary (8 m) is {}–{} dB", lambda: _ground_ranges()[:2]),
    Quote(GROUND, "on the stiff soil it is {}–{} dB.", lambda: _ground_ranges()[2:]),
    Quote(GROUND, "the road boundary's is {} on the soft soil and {} on the stiff one", _ground_rho),
    Quote(GROUND, "The eight cases spread over {} dB at the road boundary on the soft soil and {} dB on the stiff "
          "one, against {} dB on the deck", _ground_spread),  # fmt: skip
    Quote(GROUND, "committed in [docs/ground-stream](ground-stream/receivers.csv) (indicative, as every result here): "
          "{} vehicles on two lanes, a vehicle on the bridge for {} % of the hour; L10 {} dB at the road boundary "
          "(8 m), {} dB under the 65 dB zone-1 day limit", lambda: _ground_stream()[:4]),  # fmt: skip
    Quote(GROUND, "{} dB at 20 m and {} dB at 50 m; at 8 m Lmax {} dB and a peak velocity of {} mm/s.",
          lambda: _ground_stream()[4:]),  # fmt: skip
    Quote(GROUND, "half-space) took {} s against {} s for one paper crossing on the Exudyn engine (ratio {}) and {} s "
          "on the compiled one ({}); without the Filon panels (the panel rule alone, as before them) it took {} s, {} "
          "times longer. A layered profile (3 m over a 300 m/s half-space) took {} s ({} and {} crossings; {} times "
          "less than without its Filon tail", _ground_bench),  # fmt: skip
]


@pytest.mark.parametrize("quote", QUOTES, ids=[q.id for q in QUOTES])
def test_quoted_number(quote: Quote):
    check(quote)


def test_every_quoted_document_exists():
    assert all((ROOT / q.doc).exists() for q in QUOTES)
