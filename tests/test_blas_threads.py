"""The suite pins BLAS to one thread (tests/conftest.py); a user's script does not. The same
reduction and crossing, run in a process whose BLAS is left as a user leaves it (every core),
give what the pinned suite checks everywhere else."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

BLAS_THREADS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")  # those conftest.py sets

ROOT = Path(__file__).resolve().parents[1]

WORK = """
import json, sys
import numpy as np
from threadpoolctl import threadpool_info
from bridge_ffrf import reduce_bridge
from scenarios import Road, Scenario, VehiclePass, run
from scenarios.paper import paper_bridge
from vehicles import SprungMass

def work():
    modal = reduce_bridge(paper_bridge("pin", "WO"), n_modes=30, cache=False)
    scenario = Scenario(
        bridge=modal,
        road=Road.paper(seed=3, bumps=False, start=-10.0, length=130.0),
        passes=[VehiclePass(SprungMass(2e4, 2e6, 2e4), speed=20.0, name="car")],
        step_size=2e-3,
        duration=0.5,
        observe=["Node11"],
    )
    result = run(scenario)  # the default engine, as a user's script runs it
    return {"frequencies": modal.frequencies_hz.tolist(), "response": result["Node11.acceleration"].tolist()}

if __name__ == "__main__":
    threads = max(i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas")
    json.dump({"threads": threads, **work()}, open(sys.argv[1], "w"))
"""


def test_blas_as_a_user_leaves_it_gives_the_pinned_results(tmp_path):
    script = tmp_path / "blas_work.py"
    script.write_text(WORK)
    env = {k: v for k, v in os.environ.items() if k not in BLAS_THREADS}
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")])
    done = subprocess.run(
        [sys.executable, str(script), str(tmp_path / "free.json")], env=env, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr[-3000:]
    free = json.loads((tmp_path / "free.json").read_text())
    assert free["threads"] == (os.cpu_count() or 1)  # BLAS really was left on every core
    sys.path.insert(0, str(tmp_path))
    try:
        from blas_work import work  # the same function, here, pinned by conftest
    finally:
        sys.path.remove(str(tmp_path))
    pinned = work()
    # BLAS changes only the summation order (measured: 3e-14 and 6e-14). eigsh converges to 1e-12
    # in lambda = omega^2, so f to 5e-13: 1e-11 leaves a factor 20
    np.testing.assert_allclose(free["frequencies"], pinned["frequencies"], rtol=1e-11)
    # a mode shape to eigsh's 1e-12 over the smallest relative gap of these modes (1.1e-3): 1e-9
    a, b = np.array(free["response"]), np.array(pinned["response"])
    assert np.max(np.abs(a - b)) < 1e-8 * np.max(np.abs(b))
