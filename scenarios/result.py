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
    """One run's output.

    Channels are named ``"<point>.displacement"``, ``"<point>.velocity"``,
    ``"<point>.acceleration"`` (vertical, downward positive), ``"<vehicle>.<wheel>.load"``
    (tyre force on the road, compression positive) and ``"<bearing>.reaction"`` (vertical
    force on the bridge, upward positive, self-weight included), ``"<bearing>.reaction_quasistatic"``
    (the same with the vehicles' static wheel loads at their current positions and the bridge
    at rest: subtract it for the paper's dynamic component), and per vehicle body DOF
    ``"<vehicle>.<body>.<z|rx|ry>.displacement"`` / ``.acceleration`` (deviation from static
    equilibrium, upward and right-handed positive). ``units`` gives each
    channel's unit; ``metadata`` the scenario description, integrator, step, seed, versions.
    """

    time: np.ndarray
    channels: dict[str, np.ndarray]
    units: dict[str, str]
    metadata: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        t = np.asarray(self.time, float)
        t.setflags(write=False)
        object.__setattr__(self, "time", t)
        for k, v in self.channels.items():
            a = np.asarray(v, float)
            if a.shape != t.shape:
                raise ValueError(f"channel {k!r} has shape {a.shape}, time has {t.shape}")
            a.setflags(write=False)
            self.channels[k] = a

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
