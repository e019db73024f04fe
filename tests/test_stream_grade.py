"""The fatigue-grade stream (``scenarios.streams.grade``): what it keeps and drops, and its
stress ranges against the full run's on the 20 m beam of tests/test_streams.py."""

import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest

from scenarios import Road
from scenarios.streams import run_stream
from scenarios.streams.grade import GRADE_STEP, GRADES, fatigue_grade, graded

from test_stream_chunks import CHANNEL, stream  # noqa: F401 (the fixture)


def largest_ranges(run):
    out = []
    run_stream(run, progress=None, each_window=lambda k, w, r: out.append(np.ptp(r[CHANNEL])))
    return np.array(out)


def history(run, channel: str = CHANNEL):
    """A channel over stream time [s], each window's first sample dropped where it repeats the
    last one of the window before."""
    times, values = [], []

    def keep(k, w, r):
        first = 1 if times and abs(w.start + r.time[0] - times[-1][-1]) < 1e-9 else 0
        times.append(w.start + r.time[first:])
        values.append(r[channel][first:])

    run_stream(run, progress=None, each_window=keep)
    return np.concatenate(times), np.concatenate(values)


def test_it_keeps_the_fatigue_channels_and_the_modes_asked(stream):  # noqa: F811
    grade = fatigue_grade(stream, max_frequency_hz=float(stream.bridge.frequencies_hz[3]))
    assert grade.bridge.n_modes == 4 and grade.step_size == GRADE_STEP
    assert grade.metrics == () and grade.observe == () and grade.envelope == (CHANNEL,)
    assert grade.fatigue == stream.fatigue and grade.forces == stream.forces
    with pytest.raises(ValueError, match="no mode at or below"):
        fatigue_grade(stream, max_frequency_hz=1e-3)
    with pytest.raises(ValueError, match="no fatigue channel"):
        fatigue_grade(stream.with_(fatigue={}))


def test_its_ranges_stay_within_one_percent_of_the_full_run(stream):  # noqa: F811
    """Every window's largest stress range, every mode and a 2 ms step against the full run's
    1 ms: the issue's 1 % (the same windows: the step grid of 2 ms holds the 1 ms grid's even
    steps, and the windows start on both)."""
    short = stream.with_(duration=60.0)
    full, grade = largest_ranges(short), largest_ranges(fatigue_grade(short))
    assert full.size == grade.size and full.min() > 1e6  # ranges of MPa: a relative test means something
    assert np.abs(grade / full - 1).max() < 0.01


def test_joining_at_the_approach_changes_nothing_on_a_smooth_road(stream):  # noqa: F811
    """On a smooth road a vehicle at rest in static equilibrium stays so until it reaches the
    deck: joining the integration ``lead`` before the deck or at its first window's start gives
    the same stress history (to round-off), with fewer vehicle-steps."""
    smooth = stream.with_(duration=60.0, road=Road.smooth(start=-400.0, length=820.0))
    late = smooth.with_(join="approach")
    (t0, x0), (t1, x1) = history(smooth), history(late)
    np.testing.assert_allclose(t1, t0, rtol=0, atol=1e-9)  # the same grid (window starts added to local times)
    np.testing.assert_allclose(x1, x0, rtol=0, atol=1e-9 * np.abs(x0).max())  # round-off of the split runs
    assert len(late.windows()) > len(smooth.windows())


def test_a_vehicle_joins_at_most_lead_and_a_step_before_the_deck(stream):  # noqa: F811
    run = stream.with_(join="approach")
    for w in run.windows():
        for a in w.arrivals:
            if a.name not in w.carried:
                assert a.time - w.start <= run.lead + run.step_size * (1 + 1e-9), (a.name, a.time, w.start)
    with pytest.raises(ValueError, match="join"):
        stream.with_(join="deck")
    assert set(GRADES) == {"fatigue", "fatigue-fast"}


def test_the_fast_grade_stays_within_one_percent_on_the_stated_stream():
    """``"fatigue-fast"`` (modes up to 30 Hz, 4 ms, vehicles joining at their approach) against the
    full run on two minutes of examples/traffic_hour.py (the paper bridge, the stream the grade's
    accuracy is stated on, docs/traffic-streams.md): the largest range of every 10 s of stream
    time with a range above 1 MPa within the issue's 1 %."""
    path = Path(__file__).parents[1] / "examples" / "traffic_hour.py"
    spec = importlib.util.spec_from_file_location("traffic_hour", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    full = module.run.with_(duration=120.0, metrics=(), observe=(), envelope=())

    def blocks(run):
        t, x = history(run, "G1@span1_mid.bottom.stress")
        block = np.floor(t / 10.0 + 1e-9).astype(int)
        return {int(b): float(np.ptp(x[block == b])) for b in np.unique(block)}

    reference, fast = blocks(full), blocks(graded(full, "fatigue-fast"))
    loaded = [b for b in reference if reference[b] > 1e6]
    assert len(loaded) >= 5 and set(loaded) <= set(fast)
    assert max(abs(fast[b] / reference[b] - 1) for b in loaded) < 0.01


def test_vbi_traffic_runs_a_grade(tmp_path, capsys, monkeypatch):
    from scenarios.cli import main

    spec = tmp_path / "stream.py"
    spec.write_text(
        "import dataclasses\n"
        "from bridge_ffrf import beam_bridge, reduce_bridge\n"
        "from scenarios import Road, Traffic\n"
        "from scenarios.streams import TrafficRun\n"
        "m = beam_bridge([20.0], 1e10, 1e4, 10, planar=False, width=8.0)\n"
        "s = dataclasses.replace(m.beam_sections['beam'], Iy=1e-3, Iz=1e-3, J=2e-3,\n"
        "                        fibres={'top': (0.0, 0.5), 'bottom': (0.0, -0.5)})\n"
        "m = dataclasses.replace(m, lanes={'lane1': (-1.75, 3.5), 'lane2': (1.75, 3.5)}, beam_sections={'beam': s})\n"
        "b = reduce_bridge(m, n_modes=6, cache=False)\n"
        "run = TrafficRun(b, Road.smooth(start=-480.0, length=980.0), Traffic(lanes={'lane1': 1, 'lane2': -1}),\n"
        "                 duration=3600.0, observe=('span1_mid',), forces=('span1_mid',),\n"
        "                 metrics=('peak:span1_mid.acceleration',), fatigue={'span1_mid.bottom.stress': 36})\n"
    )
    out = tmp_path / "out"
    assert main(["traffic", str(spec), "--hours", "0.01", "--grade", "fatigue-fast", "--out", str(out), "--quiet"]) == 0
    assert (out / "fatigue.csv").stat().st_size > 0
    summary = (out / "summary.md").read_text()
    assert "--grade fatigue-fast" in summary  # the command that made it
    assert "computes span1_mid.bottom.stress alone" in summary  # what the grade keeps, said
    top = float(re.search(r"modes, [\d.]+ to ([\d.]+) Hz", summary).group(1))
    assert top <= 30.0  # the grade's modes, up to its 30 Hz
    assert "a year of this traffic on 1 worker" in capsys.readouterr().out  # the projection, printed
    assert main(["traffic", str(spec), "--hours", "0.01", "--grade", "fast", "--out", str(out)]) == 2
    assert "--grade" in capsys.readouterr().err
    from scenarios.streams.grade import GRADES

    monkeypatch.setitem(GRADES, "fatigue-fast", {**GRADES["fatigue-fast"], "step_size": 2e-3})  # a grade redefined
    assert main(["traffic", str(spec), "--hours", "0.01", "--grade", "fatigue-fast", "--out", str(out), "--quiet"]) == 2
    assert "holds the chunks of another run (fingerprint differ" in capsys.readouterr().err  # not merged with the old
