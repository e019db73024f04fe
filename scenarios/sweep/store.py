"""The sweep store: a folder that survives a killed sweep.

Layout: ``manifest.json`` (spec description, fingerprint, versions, the case list with their
parameters), ``cases/<id>.npz`` (the case's ``Result``) and ``cases/<id>.json`` (its
metrics), each written to a unique temporary name and renamed. A case is complete when its
``.json`` exists; it is written last, so a killed sweep never leaves a partial result that
would be read as one, and a restarted sweep runs only the missing cases.
"""

from __future__ import annotations

import json
import platform
import warnings
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import numpy as np
import scipy

from bridge_ffrf.files import remove_stale_temporaries, write_text_atomic

from .spec import SweepSpec


def write_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically (``bridge_ffrf.files``: unique temporary name, rename)."""
    write_text_atomic(path, text)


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
    for folder in (store, store / "cases"):  # what a sweep killed outright left behind
        remove_stale_temporaries(folder)
    manifest = store / "manifest.json"
    cases = spec.cases()
    if manifest.exists():
        try:
            old = json.loads(manifest.read_text())
        except (json.JSONDecodeError, UnicodeDecodeError) as err:
            raise ValueError(
                f"{manifest}: damaged manifest ({err}); it describes the store, so use a new store"
            ) from None
        if not isinstance(old, dict) or old.get("fingerprint") != spec.fingerprint():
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
    """Every complete case of a store. Temporary files are never read; a damaged record (a
    truncated or garbled ``.json``) is warned about and left out, so a resumed sweep runs that
    case again."""
    folder = Path(store) / "cases"
    records = {}
    for p in sorted(folder.glob("*.json")):
        if p.name.startswith("."):
            continue
        try:
            record = json.loads(p.read_text())
            if not (
                isinstance(record, dict) and record.get("id") == p.stem and isinstance(record.get("metrics"), dict)
            ):
                raise ValueError("not a case record")
        except (json.JSONDecodeError, UnicodeDecodeError, ValueError) as err:
            warnings.warn(f"sweep store: damaged record {p} ({err}); the case counts as not run", stacklevel=2)
            continue
        records[p.stem] = record
    return records
