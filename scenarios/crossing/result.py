"""``Result``: time, named channels with units, and what reproduces the run."""

from __future__ import annotations

import difflib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np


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
        """One ``.npz`` (channels as arrays, metadata and units as JSON), written atomically."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_suffix(".npz")
        names = sorted(self.channels)
        header = {"channels": names, "units": self.units, "metadata": self.metadata}
        tmp = path.with_name(path.name + ".tmp.npz")
        np.savez(
            tmp,
            header=np.array(json.dumps(header, default=_jsonable)),
            time=self.time,
            **{f"c{i}": self.channels[n] for i, n in enumerate(names)},
        )
        tmp.replace(path)
        return path

    @classmethod
    def load(cls, path: str | Path) -> Result:
        with np.load(Path(path), allow_pickle=False) as d:
            header = json.loads(str(d["header"]))
            channels = {n: d[f"c{i}"] for i, n in enumerate(header["channels"])}
            return cls(d["time"], channels, header["units"], header["metadata"])


def _jsonable(obj):
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (np.floating, np.integer)):
        return obj.item()
    return str(obj)
