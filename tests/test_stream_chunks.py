"""A stream cut into chunks (``scenarios.streams.chunks``, ``parallel``, ``merge``): the chunks do
not depend on the worker count, one process and two give the same files byte for byte, a
killed run resumes without counting a chunk twice, the merged statistics are those of the
chunks' own records, memory does not grow with the stream, and a missing Dask is named."""

import dataclasses
import filecmp
import sys
import tracemalloc

import numpy as np
import pytest

from bridge_ffrf import beam_bridge, reduce_bridge
from postproc.fatigue import miner_damage
from scenarios import Road, Traffic
from scenarios.streams import TrafficRun
from scenarios.streams.chunks import chunk_run, chunk_seed, chunk_spans, run_chunk
from scenarios.streams.parallel import DASK_INSTALL, run_chunks

LANES = {"lane1": 1, "lane2": -1}
CHANNEL = "span1_mid.bottom.stress"
FILES = ("fatigue.csv", "metrics.csv", "channels.csv", "lanes.csv", "presence.csv", "windows.csv", "envelope.bin")


@pytest.fixture(scope="module")
def stream():
    """The 20 m beam of tests/test_streams.py (6 modes, flange-like stresses of some MPa), two
    lanes at 900 veh/h, three minutes of stream."""
    model = beam_bridge([20.0], 1e10, 1e4, 10, planar=False, width=8.0)
    section = dataclasses.replace(model.beam_sections["beam"], Iy=1e-3, Iz=1e-3, J=2e-3,
                                  fibres={"top": (0.0, 0.5), "bottom": (0.0, -0.5)})  # fmt: skip
    material = dataclasses.replace(model.materials["beam"], E=1e13)
    model = dataclasses.replace(model, lanes={"lane1": (-1.75, 3.5), "lane2": (1.75, 3.5)},
                                beam_sections={"beam": section}, materials={"beam": material})  # fmt: skip
    bridge = reduce_bridge(model, n_modes=6, cache=False)
    road = Road.random("iso8608", road_class="A", seed=4, lanes=bridge.lanes, start=-400.0, length=820.0)
    return TrafficRun(bridge, road, Traffic(lanes=LANES, flow=900.0, seed=3), duration=180.0,
                      observe=("span1_mid",), forces=("span1_mid",), fatigue={CHANNEL: 36},
                      metrics=("peak:span1_mid.acceleration", "max:span1_mid.moment"), window=4.0)  # fmt: skip


def test_chunks_are_their_own_streams(stream):
    spans = chunk_spans(stream, 1.0)
    assert spans == [(0.0, 60.0), (60.0, 60.0), (120.0, 60.0)]
    assert chunk_spans(stream.with_(duration=150.0), 1.0)[-1] == (120.0, 30.0)
    assert len({chunk_seed(3, k) for k in range(100)}) == 100
    arrivals = [chunk_run(stream, k, 1.0).traffic.arrivals(60.0, 60.0 * k) for k in range(3)]
    for k, a in enumerate(arrivals):
        assert a and all(60.0 * k <= x.time < 60.0 * (k + 1) and x.name.startswith(f"c{k}_") for x in a)
    first = [x.time - 60.0 * k for k, a in enumerate(arrivals) for x in a[:1]]
    assert len(set(first)) == 3  # not the same draws moved


def test_one_and_two_processes_write_the_same_files(stream, tmp_path):
    results = {}
    for workers in (1, 2):
        out = tmp_path / f"w{workers}"
        results[workers] = run_chunks(stream, out, minutes=1.0, workers=workers, progress=None)
        results[workers].write(out)
    for name in FILES:
        assert filecmp.cmp(tmp_path / "w1" / name, tmp_path / "w2" / name, shallow=False), name
    assert results[1].fatigue()[CHANNEL]["damage"] > 0  # the files compare non-zero damage
    assert results[2].summary()["workers"] == "2 processes"


def test_the_merged_count_is_that_of_the_chunks_records(stream):
    """The merged rainflow count equals ``miner_damage`` of the chunks' stress records laid end
    to end (each sample once; chunk by chunk), and the extremes are the records' own."""
    kept = {}
    for k in range(3):
        records = []
        part = chunk_run(stream, k, 1.0)
        from scenarios.streams import run_stream

        run_stream(part, progress=None, each_window=lambda i, w, r, out=records: out.append((w, r)))
        kept[k] = records
    pieces, peak = [], -np.inf
    for k in range(3):
        end = None
        for w, r in kept[k]:
            first = int(end is not None and abs(w.start - end) < 1e-9)
            pieces.append(r[CHANNEL][first:])
            peak = max(peak, r[CHANNEL].max())
            end = w.start + r.time[-1]
    full = miner_damage(np.concatenate(pieces), 36, duration=180.0)
    from scenarios.streams.merge import Merger

    merger = Merger(stream)
    for k in range(3):
        merger.add(run_chunk(stream, k, 1.0, envelope=False))
    got = merger.finish(0.0).fatigue()[CHANNEL]
    assert got["cycles"] == full.cycles
    assert got["damage"] == pytest.approx(full.damage, rel=1e-12)  # the same cycles, summed in another order
    rows = [r for r in merger.finish(0.0).channel_statistics() if r["channel"] == CHANNEL]
    assert max(r["max"] for r in rows) == peak


def test_a_killed_run_resumes_and_counts_each_chunk_once(stream, tmp_path):
    whole = run_chunks(stream, tmp_path / "whole", minutes=1.0, progress=None)
    whole.write(tmp_path / "whole")
    with pytest.raises(KeyboardInterrupt):
        run_chunks(stream, tmp_path / "killed", minutes=1.0, progress=None, stop_after=2)
    assert len(list((tmp_path / "killed" / "chunks").glob("chunk_*.pkl"))) == 2
    said = []
    resumed = run_chunks(stream, tmp_path / "killed", minutes=1.0, progress=said.append)
    resumed.write(tmp_path / "killed")
    assert said[0].startswith("traffic: 3 chunks of 1 min, 2 already in") and "1 to run" in said[0]
    assert sum("chunk" in s and "done" in s for s in said) == 1
    for name in FILES:
        assert filecmp.cmp(tmp_path / "whole" / name, tmp_path / "killed" / name, shallow=False), name
    with pytest.raises(ValueError, match="chunks of another run"):
        run_chunks(stream, tmp_path / "killed", minutes=0.5, progress=None)
    fewer = stream.with_(channels=(CHANNEL, "span1_mid.acceleration", "span1_mid.moment"))  # as a fatigue grade
    with pytest.raises(ValueError, match=r"chunks of another run \(channels differ"):
        run_chunks(fewer, tmp_path / "killed", minutes=1.0, progress=None)


def test_memory_is_that_of_the_largest_chunk(stream, tmp_path):
    """Traced peak of the whole run (three chunks run and merged in this process) against that of
    each chunk run alone: nothing accumulates from chunk to chunk; the merge holds one chunk at a
    time and O(hours) statistics (a few hundred kB here). Measured after a first run has
    imported and compiled everything."""

    def traced(call):
        tracemalloc.start()
        call()
        top = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        return top

    short = stream.with_(duration=90.0)
    run_chunk(short, 0, 0.5)
    alone = max(traced(lambda k=k: run_chunk(short, k, 0.5)) for k in range(3))
    whole = traced(lambda: run_chunks(short, tmp_path / "whole", minutes=0.5, progress=None))
    assert whole < 1.05 * alone, (whole, alone)
    merge = traced(lambda: run_chunks(short, tmp_path / "whole", minutes=0.5, progress=None))  # merge only
    assert merge < 0.05 * alone, (merge, alone)


def test_a_dask_cluster_gives_the_same_files(stream, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            r = run_chunks(stream.with_(duration=120.0), tmp_path / "dask", minutes=1.0, client=client, progress=None)
    r.write(tmp_path / "dask")
    one = run_chunks(stream.with_(duration=120.0), tmp_path / "one", minutes=1.0, progress=None)
    one.write(tmp_path / "one")
    assert r.summary()["workers"] == "Dask, 1 workers"
    for name in FILES:
        assert filecmp.cmp(tmp_path / "one" / name, tmp_path / "dask" / name, shallow=False), name


def test_without_dask_the_scheduler_names_the_install_line(stream, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed fails as if not installed
    with pytest.raises(ImportError, match=r'pip install -e "\.\[dask\]"'):
        run_chunks(stream, tmp_path, minutes=1.0, scheduler="tcp://127.0.0.1:8786", progress=None)
    assert DASK_INSTALL == 'pip install -e ".[dask]"'


def test_vbi_traffic_without_dask_says_how_to_install_it(tmp_path, capsys, monkeypatch):
    from scenarios.cli import main

    spec = tmp_path / "stream.py"
    spec.write_text(
        "from bridge_ffrf import beam_bridge, reduce_bridge\n"
        "import dataclasses\n"
        "from scenarios import Road, Traffic\n"
        "from scenarios.streams import TrafficRun\n"
        "m = beam_bridge([20.0], 1e10, 1e4, 10, planar=False, width=8.0)\n"
        "m = dataclasses.replace(m, lanes={'lane1': (-1.75, 3.5), 'lane2': (1.75, 3.5)})\n"
        "run = TrafficRun(reduce_bridge(m, n_modes=6), Road.smooth(start=-480.0, length=980.0),\n"
        "                 Traffic(lanes={'lane1': 1, 'lane2': -1}), duration=60.0)\n"
    )
    monkeypatch.setitem(sys.modules, "distributed", None)
    code = main(["traffic", str(spec), "--scheduler", "tcp://127.0.0.1:8786", "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    assert code == 2 and 'pip install -e ".[dask]"' in err and "Traceback" not in err


@pytest.mark.slow
def test_one_and_two_workers_agree_on_the_example(tmp_path):
    """The issue's check: ``examples/traffic_hour.py --hours 0.05 --chunk-minutes 1`` on 1 and on 2
    workers, fatigue.csv and metrics.csv to 1e-9 (they are written byte for byte alike)."""
    import csv
    from pathlib import Path

    from scenarios.cli import main

    example = Path(__file__).resolve().parents[1] / "examples" / "traffic_hour.py"
    for workers in (1, 2):
        argv = ["traffic", str(example), "--hours", "0.05", "--chunk-minutes", "1", "--workers", str(workers)]
        assert main([*argv, "--quiet", "--out", str(tmp_path / f"w{workers}")]) == 0
    for name in ("fatigue.csv", "metrics.csv"):
        rows = [list(csv.reader((tmp_path / f"w{w}" / name).open())) for w in (1, 2)]
        assert len(rows[0]) == len(rows[1]) > 1
        for a, b in zip(*rows, strict=True):
            for x, y in zip(a, b, strict=True):
                try:
                    assert float(x) == pytest.approx(float(y), rel=1e-9, abs=0.0), name
                except ValueError:
                    assert x == y, name


def test_the_year_line_projects_a_year_from_the_chunks_wall_time():
    """``vbi traffic``'s last line: an hour of stream in 10 s of chunk time is 360 stream s per
    second; a Julian year (31 557 600 s) on 2 workers then takes 31 557 600 / 720 s = 12.175 h
    (hand arithmetic)."""
    from scenarios.cli.traffic import _year_line

    line = _year_line({"duration_s": 3600.0, "chunk_wall_time_s": 10.0}, 2)
    assert "360 stream s per second" in line and "on 2 workers" in line and "about 12.2 h" in line
    assert "on 1 worker at" in _year_line({"duration_s": 3600.0, "chunk_wall_time_s": 10.0}, 1)
