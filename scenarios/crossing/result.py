"""``Result``: time, named channels with units, and what reproduces the run."""

from __future__ import annotations

import difflib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from bridge_ffrf.files import read_json_header, read_npz, write_npz_atomic

#: What ``save`` writes into its header, and what ``load`` accepts.
FILE_KIND = "vbi-result"
FILE_VERSION = 1


@dataclass(frozen=True, eq=False)
class Result:
    """One run's output: time [s], named channels, their units, and what reproduces the run.

    Channel names and sign conventions are those of ``scenarios.crossing.channels`` (the same
    for every engine); ``units`` gives each channel's unit; ``metadata`` the engine and its
    options, the integrator, step, road (with its seed), vehicles and versions. The channel
    arrays are read-only copies: the caller's dict and arrays are left as they were.
    """

    time: np.ndarray
    channels: dict[str, np.ndarray]
    units: dict[str, str]
    metadata: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = np.array(self.time, float)
        t.setflags(write=False)
        object.__setattr__(self, "time", t)
        channels = {}
        for k, v in self.channels.items():
            a = np.array(v, float)
            if a.shape != t.shape:
                raise ValueError(f"channel {k!r} has shape {a.shape}, time has {t.shape}")
            a.setflags(write=False)
            channels[k] = a
        object.__setattr__(self, "channels", channels)
        object.__setattr__(self, "units", dict(self.units))
        object.__setattr__(self, "metadata", dict(self.metadata))

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.channels:
            close = difflib.get_close_matches(name, list(self.channels), n=5)
            raise KeyError(
                f"no channel {name!r}"
                + (f"; did you mean {close}?" if close else f"; channels: {sorted(self.channels)[:20]}")
            )
        return self.channels[name]

    @property
    def sampling_rate(self) -> float:
        return 1.0 / float(np.median(np.diff(self.time)))

    def save(self, path: str | Path) -> Path:
        """One ``.npz`` (channels as arrays, metadata and units as JSON), written atomically
        (no partial file, even on a full disk). A path without extension gets ``.npz``; any other
        extension is refused."""
        path = Path(path)
        if not path.suffix:
            path = path.with_suffix(".npz")
        if path.suffix != ".npz":
            raise ValueError(f"Result.save writes .npz files, got {path.name!r}")
        names = sorted(self.channels)
        header = {"kind": FILE_KIND, "version": FILE_VERSION, "channels": names, "units": self.units}
        header["metadata"] = self.metadata
        return write_npz_atomic(
            path,
            header=np.array(json.dumps(header, default=_jsonable)),
            time=self.time,
            **{f"c{i}": self.channels[n] for i, n in enumerate(names)},
        )

    @classmethod
    def load(cls, path: str | Path) -> Result:
        """A result written by ``save``; ``ValueError`` naming the file if it is missing,
        damaged, of another kind, or inconsistent (shapes, non-finite time)."""
        data = read_npz("result", path, ("header", "time"))
        header = read_json_header("result", path, data["header"], FILE_KIND, FILE_VERSION)
        try:
            names = header["channels"]
            channels = {n: data[f"c{i}"] for i, n in enumerate(names)}
            time = data["time"]
            if time.ndim != 1 or not np.all(np.isfinite(time)) or np.any(np.diff(time) <= 0):
                raise ValueError("time must be finite and increasing")
            if set(header["units"]) != set(names):
                raise ValueError("units do not match the channels")
            return cls(time, channels, header["units"], header["metadata"])
        except (KeyError, TypeError, ValueError) as err:
            raise ValueError(f"result {path}: inconsistent content ({type(err).__name__}: {err})") from None


def _jsonable(obj):
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    return str(obj)
