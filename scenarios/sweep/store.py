"""The sweep store: a folder that survives a killed sweep.

Layout: ``manifest.json`` (spec description, fingerprint, versions, the case list with their
parameters), ``cases/<id>.npz`` (the case's ``Result``) and ``cases/<id>.json`` (its
metrics), each written to a unique temporary name and renamed. A case is complete when its
``.json`` exists; it is written last, so a killed sweep never leaves a partial result that
would be read as one, and a restarted sweep runs only the missing cases.
"""

from __future__ import annotations

import json
import os
import platform
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np
import scipy

from .spec import SweepSpec


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    tmp.replace(path)


def _versions() -> dict[str, str]:
    out = {"numpy": np.__version__, "scipy": scipy.__version__, "python": platform.python_version()}
    try:  # the installed distribution's version, without importing the engine
        out["exudyn"] = version("exudyn")
    except PackageNotFoundError:
        out["exudyn"] = "not installed"
    return out


def prepare_store(spec: SweepSpec, store: Path) -> list[tuple[str, dict]]:
    """Create (or reopen) the store of ``spec``; refuses a store that holds another sweep."""
    (store / "cases").mkdir(parents=True, exist_ok=True)
    manifest = store / "manifest.json"
    cases = spec.cases()
    if manifest.exists():
        old = json.loads(manifest.read_text())
        if old.get("fingerprint") != spec.fingerprint():
            raise ValueError(f"{store} holds a different sweep (fingerprint {old.get('fingerprint')}); use a new store")
    else:
        body = {
            "fingerprint": spec.fingerprint(),
            "spec": spec.describe(),
            "cases": dict(cases),
            "versions": _versions(),
        }
        write_atomic(manifest, json.dumps(body, indent=1))
    return cases


def load_records(store: str | Path) -> dict[str, dict]:
    """Every complete case of a store (temporary files are never read)."""
    folder = Path(store) / "cases"
    return {p.stem: json.loads(p.read_text()) for p in sorted(folder.glob("*.json")) if not p.name.startswith(".")}
