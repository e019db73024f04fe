"""The ``vbi`` command line."""

import numpy as np

from scenarios import Result
from scenarios.cli import main

SCENARIO = """
from bridge_ffrf import beam_bridge, reduce_bridge
from scenarios import Road, Scenario, VehiclePass
from vehicles import SprungMass

scenario = Scenario(
    bridge=reduce_bridge(beam_bridge([20.0], 1e10, 1e4, 10), n_modes=5, cache=False),
    road=Road.smooth(start=-10.0, length=60.0),
    passes=[VehiclePass(SprungMass(2e3, 2e6, 1e4), speed=20.0, name="m")],
    observe=["span1_mid"],
)
"""


def test_vbi_run_writes_a_result(tmp_path, capsys):
    path = tmp_path / "case.py"
    path.write_text(SCENARIO)
    out = tmp_path / "out" / "case.npz"
    assert main(["run", str(path), "--out", str(out)]) == 0
    r = Result.load(out)
    assert "m.wheel.load" in r.channels and np.all(np.isfinite(r["span1_mid.acceleration"]))
    assert "wrote" in capsys.readouterr().out


def test_vbi_run_names_a_bad_file(tmp_path, capsys):
    bad = tmp_path / "bad.py"
    bad.write_text("x = 1\n")
    assert main(["run", str(bad)]) == 2
    assert "must define a variable named 'scenario'" in capsys.readouterr().err


def test_vbi_road_and_modes(tmp_path):
    assert main(["road", "--out", str(tmp_path / "road"), "--seed", "2"]) == 0
    assert (tmp_path / "road" / "road_psd.png").exists()
    assert main(["modes", "--variant", "PIN-WO", "--n-modes", "25", "--out", str(tmp_path / "modes")]) == 0
    assert "| 1 |" in (tmp_path / "modes" / "frequencies.md").read_text()
