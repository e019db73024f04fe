"""Parameter studies at scale: a frozen sweep specification, execution on a local process
pool, serially or on a Dask cluster, a resumable store, and aggregation.

Store layout (``store/``): ``manifest.json`` (spec description, versions, the case list
with their parameters), ``cases/<id>.npz`` (the case's ``Result``) and ``cases/<id>.json``
(its metrics), both written to a temporary name and renamed. A case is complete when its
``.json`` exists; it is written last, so a killed sweep never leaves a partial result
that would be read as one, and a restarted sweep runs only the missing cases.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .scenario import Scenario

# ------------------------------------------------------------------ parameters by name


def _set_passes(sc: Scenario, **changes) -> Scenario:
    return sc.with_(passes=tuple(dataclasses.replace(p, **changes) for p in sc.passes))


def _road_seed(sc: Scenario, value) -> Scenario:
    from .road import Road

    d = sc.road.description
    if d.get("generator") not in ("paper", "iso8608"):
        raise ValueError(f"parameter 'road_seed' needs a random road (paper or iso8608), got {d.get('generator')!r}")
    psd = {k: v for k, v in d["psd"].items() if k not in ("name", "gd0")}
    lo, hi = sc.road.x_range
    road = Road.random(
        d["generator"],
        seed=int(value),
        start=lo,
        length=hi - lo,
        step=sc.road.dx,
        band=tuple(d["band"]),
        tracks=d["tracks"],
        track_width=d["track_width"],
        sided=d["sided"],
        n_components=d["n_components"],
        tyre_patch=d["tyre_patch"],
        bumps=sc.road.bumps,
        **psd,
    )
    return sc.with_(road=road)


PARAMETERS = {
    "speed": lambda sc, v: _set_passes(sc, speed=float(v)),
    "lateral_position": lambda sc, v: _set_passes(sc, lateral_position=float(v)),
    "road_seed": _road_seed,
    "step_size": lambda sc, v: sc.with_(step_size=float(v)),
    "tail": lambda sc, v: sc.with_(tail=float(v)),
}
INTEGER_PARAMETERS = ("road_seed",)


def apply_parameter(sc: Scenario, name: str, value) -> Scenario:
    """The scenario with one named parameter set (``vehicle.<field>`` sets a vehicle field)."""
    if name.startswith("vehicle."):
        fname = name.split(".", 1)[1]
        return sc.with_(
            passes=tuple(
                dataclasses.replace(p, vehicle=dataclasses.replace(p.vehicle, **{fname: value})) for p in sc.passes
            )
        )
    return PARAMETERS[name](sc, value)


def _check_parameter(base: Scenario, name: str) -> None:
    if name.startswith("vehicle."):
        fname = name.split(".", 1)[1]
        for p in base.passes:
            if fname not in {f.name for f in dataclasses.fields(p.vehicle)}:
                raise ValueError(f"unknown parameter {name!r}: {type(p.vehicle).__name__} has no field {fname!r}")
        return
    if name not in PARAMETERS:
        raise ValueError(f"unknown parameter {name!r}; valid: {sorted(PARAMETERS)} or 'vehicle.<field>'")


# ------------------------------------------------------------------ metrics by name

PAPER_METRICS = ("peak_acc_Node11", "ovl_Node11", "ovl_Node74", "rms_dyn_reaction_A1_G1", "peak_wheel_load")
REDUCERS = {
    "peak": lambda v: float(np.abs(v).max()),
    "rms": lambda v: float(np.sqrt(np.mean(v**2))),
    "max": lambda v: float(v.max()),
    "min": lambda v: float(v.min()),
}


def compute_metrics(result, names: Sequence[str]) -> dict[str, float]:
    """Named metrics: the paper metrics of ``scenarios.studies`` or ``"<reducer>:<channel>"``
    with reducer peak | rms | max | min."""
    out = {}
    paper = None
    for name in names:
        if name in PAPER_METRICS:
            if paper is None:
                from .studies import metrics as paper_metrics

                paper = paper_metrics(result)
            out[name] = paper[name]
        else:
            reducer, channel = name.split(":", 1)
            out[name] = REDUCERS[reducer](result[channel])
    return out


def _check_metric(base: Scenario, name: str) -> None:
    if name in PAPER_METRICS:
        missing = [o for o in ("Node11", "Node74", "A1_G1") if o not in base.observe]
        if missing:
            raise ValueError(f"metric {name!r} needs observe to include {missing}")
        return
    if ":" not in name or name.split(":", 1)[0] not in REDUCERS:
        raise ValueError(f"unknown metric {name!r}; use one of {PAPER_METRICS} or '<{'|'.join(REDUCERS)}>:<channel>'")
    channel = name.split(":", 1)[1]
    stem = channel.rsplit(".", 1)[0]
    observed = {o if isinstance(o, str) else o[0] for o in base.observe}
    if not (
        stem in observed
        or channel.endswith((".load", ".displacement", ".acceleration"))
        and stem.split(".")[0] in {p.name for p in base.passes} | observed
    ):
        raise ValueError(f"metric {name!r}: channel {channel!r} is not observed (observe: {sorted(observed)})")


# ------------------------------------------------------------------ the specification


@dataclass(frozen=True, eq=False)
class SweepSpec:
    """A sweep: a base scenario and the parameters to vary.

    Parameters
    ----------
    base : Scenario
    grid : mapping parameter -> sequence of values
        Every combination (Cartesian product) is a case.
    random : mapping parameter -> (low, high)
        Uniform draws, ``n_random`` per grid point, from ``numpy.random.default_rng(seed)``;
        integer parameters (``road_seed``) draw integers in [low, high).
    metrics : sequence of str
        See ``compute_metrics``.
    """

    base: Scenario
    grid: Mapping[str, Sequence] = field(default_factory=dict)
    random: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    n_random: int = 0
    seed: int = 0
    metrics: tuple[str, ...] = ()
    name: str = "sweep"

    def __post_init__(self) -> None:
        if not isinstance(self.base, Scenario):
            raise ValueError(f"SweepSpec.base must be a Scenario, got {type(self.base).__name__}")
        if not (isinstance(self.seed, (int, np.integer)) and not isinstance(self.seed, bool) and self.seed >= 0):
            raise ValueError(f"SweepSpec.seed must be a non-negative integer, got {self.seed!r}")
        if not (isinstance(self.n_random, int) and self.n_random >= 0):
            raise ValueError(f"SweepSpec.n_random must be a non-negative integer, got {self.n_random!r}")
        if bool(self.random) != (self.n_random > 0):
            raise ValueError("SweepSpec.random and n_random go together: give both or neither")
        for name, values in self.grid.items():
            _check_parameter(self.base, name)
            if len(list(values)) == 0:
                raise ValueError(f"SweepSpec.grid[{name!r}] is an empty range")
        for name, bounds in self.random.items():
            _check_parameter(self.base, name)
            if len(bounds) != 2 or not all(math.isfinite(b) for b in bounds) or not bounds[0] < bounds[1]:
                raise ValueError(f"SweepSpec.random[{name!r}] must be (low, high) with low < high, got {bounds!r}")
        if not self.metrics:
            raise ValueError("SweepSpec.metrics must name at least one metric")
        for m in self.metrics:
            _check_metric(self.base, m)
        object.__setattr__(self, "grid", {k: list(v) for k, v in self.grid.items()})
        object.__setattr__(self, "random", {k: tuple(v) for k, v in self.random.items()})
        object.__setattr__(self, "metrics", tuple(self.metrics))

    def cases(self) -> list[tuple[str, dict[str, Any]]]:
        """(case id, parameters) of every case, in a fixed order."""
        names = list(self.grid)
        points = [dict(zip(names, combo, strict=True)) for combo in itertools.product(*self.grid.values())]
        if self.random:
            rng = np.random.default_rng(self.seed)
            draws = []
            for _ in range(self.n_random):
                d = {}
                for k, (lo, hi) in self.random.items():
                    d[k] = (
                        int(rng.integers(int(lo), int(hi))) if k in INTEGER_PARAMETERS else float(rng.uniform(lo, hi))
                    )
                draws.append(d)
            points = [{**p, **d, "draw": i} for p in points for i, d in enumerate(draws)]
        return [(f"{i:05d}", _jsonable(p)) for i, p in enumerate(points)]

    def scenario_for(self, params: Mapping[str, Any]) -> Scenario:
        sc = self.base
        for k, v in params.items():
            if k != "draw":
                sc = apply_parameter(sc, k, v)
        return sc

    def describe(self) -> dict:
        return {
            "name": self.name,
            "grid": _jsonable(self.grid),
            "random": _jsonable(self.random),
            "n_random": self.n_random,
            "seed": int(self.seed),
            "metrics": list(self.metrics),
            "base": {
                "bridge": self.base.bridge.metadata.get("model_fingerprint"),
                "n_modes": self.base.bridge.n_modes,
                "road": _jsonable(self.base.road.description),
                "step_size": self.base.step_size,
                "integrator": str(self.base.integrator),
                "passes": [
                    {
                        "name": p.name,
                        "vehicle": type(p.vehicle).__name__,
                        "parameters": _jsonable(dataclasses.asdict(p.vehicle)),
                        "speed": p.speed,
                        "lateral_position": p.lateral_position,
                    }
                    for p in self.base.passes
                ],
            },
        }

    def fingerprint(self) -> str:
        return hashlib.sha256(json.dumps(self.describe(), sort_keys=True).encode()).hexdigest()[:16]


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


# ------------------------------------------------------------------ running


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    tmp.replace(path)


def run_case(spec: SweepSpec, case_id: str, params: dict, store: str, save_results: bool = True) -> dict:
    """Run one case and store it (module level, so process pools and Dask can ship it).

    BLAS runs single-threaded here: OpenBLAS sums in an order that depends on its thread
    count, which differs between executors (Dask workers start with one thread), and the
    sweep promises bit-identical results whatever the executor.
    """
    from threadpoolctl import threadpool_limits

    from .run import run

    folder = Path(store) / "cases"
    t0 = time.perf_counter()
    with threadpool_limits(limits=1, user_api="blas"):
        result = run(spec.scenario_for(params))
        values = compute_metrics(result, spec.metrics)
    if save_results:
        result.save(folder / f"{case_id}.npz")
    record = {
        "id": case_id,
        "params": params,
        "metrics": values,
        "wall_time_s": time.perf_counter() - t0,
        "pid": os.getpid(),
    }
    _write_atomic(folder / f"{case_id}.json", json.dumps(record))
    return record


def _prepare_store(spec: SweepSpec, store: Path) -> list[tuple[str, dict]]:
    import platform

    import exudyn
    import scipy

    (store / "cases").mkdir(parents=True, exist_ok=True)
    manifest = store / "manifest.json"
    cases = spec.cases()
    if manifest.exists():
        old = json.loads(manifest.read_text())
        if old.get("fingerprint") != spec.fingerprint():
            raise ValueError(f"{store} holds a different sweep (fingerprint {old.get('fingerprint')}); use a new store")
    else:
        _write_atomic(
            manifest,
            json.dumps(
                {
                    "fingerprint": spec.fingerprint(),
                    "spec": spec.describe(),
                    "cases": dict(cases),
                    "versions": {
                        "exudyn": exudyn.__version__,
                        "numpy": np.__version__,
                        "scipy": scipy.__version__,
                        "python": platform.python_version(),
                    },
                },
                indent=1,
            ),
        )
    return cases


def load_records(store: str | Path) -> dict[str, dict]:
    """Every complete case of a store (temporary files are never read)."""
    folder = Path(store) / "cases"
    return {p.stem: json.loads(p.read_text()) for p in sorted(folder.glob("*.json")) if not p.name.startswith(".")}


def sweep(
    spec: SweepSpec,
    store: str | Path,
    executor: str = "process",
    workers: int = 2,
    scheduler: str | None = None,
    client=None,
    save_results: bool = True,
    progress=print,
) -> dict[str, dict]:
    """Run the missing cases of ``spec`` into ``store``; return every case's record by id.

    ``executor``: "process" (local pool of ``workers`` processes, default), "serial", or
    "dask" (an existing ``distributed.Client`` via ``client``, or one connected to
    ``scheduler``).
    """
    store = Path(store) if store is not None else Path("vbi-output") / "sweeps" / spec.name
    cases = _prepare_store(spec, store)
    done = load_records(store)
    todo = [(cid, p) for cid, p in cases if cid not in done]
    progress(f"{spec.name}: {len(cases)} cases, {len(done)} already in {store}, {len(todo)} to run ({executor})")
    t0 = time.perf_counter()

    def report(i, rec):
        progress(
            f"[{len(done) + i}/{len(cases)}] case {rec['id']} {rec['params']}: "
            + ", ".join(f"{k} = {v:.4g}" for k, v in rec["metrics"].items())
            + f" ({time.perf_counter() - t0:.1f} s)"
        )

    if executor == "serial":
        for i, (cid, p) in enumerate(todo, 1):
            report(i, run_case(spec, cid, p, str(store), save_results))
    elif executor == "process":
        from concurrent.futures import ProcessPoolExecutor, as_completed

        with ProcessPoolExecutor(max_workers=workers) as pool:
            futs = [pool.submit(run_case, spec, cid, p, str(store), save_results) for cid, p in todo]
            for i, f in enumerate(as_completed(futs), 1):
                report(i, f.result())
    elif executor == "dask":
        from distributed import Client, as_completed

        own = client is None
        if own:
            if scheduler is None:
                raise ValueError("executor 'dask' needs a scheduler address or a client")
            client = Client(scheduler)
        try:
            futs = [client.submit(run_case, spec, cid, p, str(store), save_results, pure=False) for cid, p in todo]
            for i, f in enumerate(as_completed(futs), 1):
                report(i, f.result())
        finally:
            if own:
                client.close()
    else:
        raise ValueError(f"unknown executor {executor!r}; valid: 'process', 'serial', 'dask'")
    return load_records(store)


from .aggregate import aggregate, plot_metric  # noqa: E402  (re-exported: the sweep's public API)

__all__ = [
    "SweepSpec",
    "aggregate",
    "apply_parameter",
    "compute_metrics",
    "load_records",
    "plot_metric",
    "run_case",
    "sweep",
]
