"""What a traffic stream keeps of each window's records, so that its memory stays bounded.

A window's ``Result`` holds every channel at every step; ``run_stream`` keeps of it only

- ``ChannelStatistics``: per channel and per hour of stream time, the count of samples, their
  sum and sum of squares (for mean and RMS), the maximum and minimum and when they occurred:
  O(channels x hours);
- ``FatigueCounts``: per stress channel the rainflow count of the whole stream and of each hour
  (``postproc.rainflow_merge``): the closed cycles' number, damage, largest range and range
  histogram, and the residue of reversals not yet closed; counting window by window, or chunk by
  chunk on several processes and merging, gives the cycles of the whole history (the residue of
  each piece counted with the next, ASTM E1049-85 5.4.4); O(residue + histogram bins);
- ``Envelope``: per channel the minimum and maximum over blocks of 1 / rate seconds on the
  stream's clock, appended to a binary file (float64, little-endian, rows of
  ``[block start time, min and max of each channel]``, described by a JSON header beside it),
  so that a day's records can be plotted without keeping them in memory (without a path the
  rows are kept, for a chunk of a stream run elsewhere, ``scenarios.streams.chunks``).

Each of them takes a window's samples with ``add(time, samples)`` (``samples.channels``: name ->
array; ``samples.whole``: the window's ``Result`` from its first sample, which the window before
may share, ``samples.start`` its start [s]) and, for a chunked stream, ``merge`` adds the
reduction of the stretch that follows.

Channels whose name starts with a vehicle's name change from window to window; these keep the
channels every window has (deck points, bearings, internal forces).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from bridge_ffrf.files import append_bytes, write_text_atomic
from postproc.fatigue import turning_points
from postproc.rainflow_merge import RainflowCount

HOUR = 3600.0
#: Reductions of one's own, run on every window of every stream: name -> ``make(run,
#: channels, units, start, hours)`` (the ``TrafficRun``, the channels every window has, their
#: units, the stream's first time [s] and its hours), giving an object with ``add(time,
#: samples)`` and, for chunked streams, ``merge(later)``; it is ``StreamResult.extra[name]``.
EXTRA_REDUCTIONS: dict = {}


def check_reductions(reductions, registered) -> dict:
    """A run's own reductions (``TrafficRun.reductions``): name -> callable, no name of ``registered``."""
    if not isinstance(reductions, Mapping) or not all(isinstance(k, str) and callable(f) for k, f in reductions.items()):
        raise TypeError(f"TrafficRun.reductions must map a name to a reduction's factory, got {reductions!r:.80}")
    clash = sorted(set(reductions) & set(registered))
    if clash:
        raise ValueError(f"TrafficRun.reductions: {clash} already name reductions of EXTRA_REDUCTIONS; rename them")
    return dict(reductions)


def hour_of(time: np.ndarray, start: float, hours: int) -> np.ndarray:
    """The hour of the stream [-] (0 .. hours - 1) of each stream time [s]: the approach before the
    first arrival counts to the first hour, the tail after the end to the last."""
    return np.clip(np.floor((np.asarray(time) - start) / HOUR), 0, hours - 1).astype(np.int64)


class ChannelStatistics:
    """Running statistics per channel and hour (module docstring)."""

    def __init__(self, channels, units, start: float = 0.0, hours: int = 1) -> None:
        self.channels = tuple(channels)
        self.units = {c: units[c] for c in self.channels}
        self.start, self.n_hours = float(start), int(hours)
        self._cells: dict[int, dict[str, list]] = {}

    def add(self, time: np.ndarray, result) -> None:
        """Take in a window's ``result`` on stream times ``time`` [s]."""
        hours = hour_of(time, self.start, self.n_hours)
        one_hour = hours[0] == hours[-1]  # the stream's times ascend: then every sample is in that hour
        for hour in [int(hours[0])] if one_hour else np.unique(hours).tolist():
            mask = None if one_hour else hours == hour  # None: the window within one hour
            t = time if mask is None else time[mask]
            cell = self._cells.setdefault(hour, {})
            for c in self.channels:
                x = result.channels[c]
                x = np.ascontiguousarray(x) if mask is None else x[mask]  # contiguous either way: the same sums
                s = cell.setdefault(c, [0, 0.0, 0.0, -math.inf, math.nan, math.inf, math.nan])
                s[0] += x.size
                s[1] += float(x.sum())
                s[2] += float(np.dot(x, x))
                i, j = int(np.argmax(x)), int(np.argmin(x))
                if x[i] > s[3]:
                    s[3], s[4] = float(x[i]), float(t[i])
                if x[j] < s[5]:
                    s[5], s[6] = float(x[j]), float(t[j])

    def merge(self, later: ChannelStatistics) -> ChannelStatistics:
        """Add the statistics of a later stretch of the stream (sums added, extremes kept with
        their times; of equal extremes the earlier)."""
        for hour, cells in later._cells.items():
            mine = self._cells.setdefault(hour, {})
            for c, (n, s1, s2, hi, t_hi, lo, t_lo) in cells.items():
                s = mine.setdefault(c, [0, 0.0, 0.0, -math.inf, math.nan, math.inf, math.nan])
                s[0], s[1], s[2] = s[0] + n, s[1] + s1, s[2] + s2
                if hi > s[3]:
                    s[3], s[4] = hi, t_hi
                if lo < s[5]:
                    s[5], s[6] = lo, t_lo
        return self

    def rows(self) -> list[dict]:
        """One row per hour and channel: ``hour``, ``channel``, ``unit``, ``samples``, ``mean``,
        ``rms``, ``max``, ``time_of_max`` [s], ``min``, ``time_of_min`` [s] (over the recorded
        samples, i.e. the windows; the gaps between them are not recorded)."""
        out = []
        for hour in sorted(self._cells):
            for c, (n, s1, s2, hi, t_hi, lo, t_lo) in self._cells[hour].items():
                out.append(
                    {
                        "hour": hour,
                        "channel": c,
                        "unit": self.units[c],
                        "samples": n,
                        "mean": s1 / n,
                        "rms": math.sqrt(s2 / n),
                        "max": hi,
                        "time_of_max": t_hi,
                        "min": lo,
                        "time_of_min": t_lo,
                    }
                )
        return out


class FatigueCounts:
    """The rainflow count of stress channels (``postproc.rainflow_merge.RainflowCount``), of the
    whole stream and of each hour of stream time counted alone (module docstring)."""

    def __init__(self, categories, start: float = 0.0, hours: int = 1) -> None:
        self.categories = dict(categories)
        self.start, self.n_hours = float(start), int(hours)
        self.whole = {c: RainflowCount(k) for c, k in self.categories.items()}
        self.by_hour: dict[str, dict[int, RainflowCount]] = {c: {} for c in self.categories}

    def add(self, time: np.ndarray, result) -> None:
        hours = hour_of(time, self.start, self.n_hours)
        one_hour = hours[0] == hours[-1]
        for c, k in self.categories.items():
            # its reversals, found once: the count of the whole and of its hour read the same ones (the
            # turning points of turning points are themselves, so each count finds the cycles it did)
            x = turning_points(np.asarray(result.channels[c], float).ravel())
            self.whole[c].add(x)
            for hour in np.unique(hours).tolist() if not one_hour else [int(hours[0])]:
                part = self.by_hour[c].get(hour)
                if part is None:  # made only for a new hour (``setdefault`` would make one every window)
                    part = self.by_hour[c][hour] = RainflowCount(k, histogram=False)
                part.add(x if one_hour else result.channels[c][hours == hour])

    def merge(self, later: FatigueCounts) -> FatigueCounts:
        """Add the counts of the stretch of stream after this one's (``RainflowCount.merge``)."""
        for c in self.categories:
            self.whole[c].merge(later.whole[c])
            for hour, part in sorted(later.by_hour[c].items()):
                if hour in self.by_hour[c]:
                    self.by_hour[c][hour].merge(part)
                else:
                    self.by_hour[c][hour] = part
        return self

    def hours(self) -> list[int]:
        return sorted({h for parts in self.by_hour.values() for h in parts})

    @property
    def size(self) -> int:
        """Reversals held in the residues, all channels and hours [-]."""
        held = sum(c.size for c in self.whole.values())
        return held + sum(p.size for parts in self.by_hour.values() for p in parts.values())


class Envelope:
    """Minimum and maximum per block of ``1 / rate`` s, appended to ``path`` (module docstring)."""

    def __init__(self, path: Path | None, channels, units, rate: float) -> None:
        self.path, self.channels, self.rate = None if path is None else Path(path), tuple(channels), float(rate)
        self.units = [units[c] for c in self.channels]
        self.kept: list[np.ndarray] = []  # the rows, without a path
        self._pending: np.ndarray | None = None  # the last block, which the next window may continue
        if self.path is not None:
            self.path.unlink(missing_ok=True)
            write_text_atomic(self.path.with_suffix(".json"), json.dumps(self.header(), indent=1) + "\n")

    def header(self) -> dict:
        """The JSON header of the file (its columns and their units)."""
        return {
            "kind": "vbi-traffic-envelope",
            "version": 1,
            "rate_hz": self.rate,
            "dtype": "<f8",
            "columns": ["time"] + [f"{c}.{e}" for c in self.channels for e in ("min", "max")],
            "units": ["s"] + [u for u in self.units for _ in (0, 1)],
            "block": "the min and max of each channel over [time, time + 1 / rate_hz) of stream time",
        }

    def add(self, time: np.ndarray, result) -> None:
        blocks = np.floor(time * self.rate + 1e-9).astype(np.int64)
        starts = np.flatnonzero(np.concatenate(([True], np.diff(blocks) != 0)))
        data = np.column_stack([result.channels[c] for c in self.channels])
        rows = np.empty((starts.size, 1 + 2 * len(self.channels)))
        rows[:, 0] = blocks[starts] / self.rate
        rows[:, 1::2] = np.minimum.reduceat(data, starts, axis=0)
        rows[:, 2::2] = np.maximum.reduceat(data, starts, axis=0)
        if self._pending is not None:
            if self._pending[0] == rows[0, 0]:
                rows[0, 1::2] = np.minimum(rows[0, 1::2], self._pending[1::2])
                rows[0, 2::2] = np.maximum(rows[0, 2::2], self._pending[2::2])
            else:
                rows = np.vstack([self._pending, rows])
        self._write(rows[:-1])
        self._pending = rows[-1]

    def close(self) -> None:
        if self._pending is not None:
            self._write(self._pending[None, :])
            self._pending = None

    def _write(self, rows: np.ndarray) -> None:
        if rows.size and self.path is None:
            self.kept.append(np.array(rows, dtype="<f8"))
        elif rows.size:
            append_bytes(self.path, np.ascontiguousarray(rows, dtype="<f8").tobytes())


def read_envelope(path: str | Path) -> dict[str, np.ndarray]:
    """The envelope file of a stream (``Envelope``) as columns: ``time`` [s] and
    ``<channel>.min`` / ``<channel>.max``; ``ValueError`` naming the file if it or its JSON header
    is missing or they disagree."""
    path = Path(path)
    try:
        header = json.loads(path.with_suffix(".json").read_text())
        columns = header["columns"]
        data = np.fromfile(path, dtype=header["dtype"])
    except (OSError, KeyError, ValueError, TypeError) as err:
        raise ValueError(f"traffic envelope {path}: unreadable ({type(err).__name__}: {err})") from None
    if data.size % len(columns):
        raise ValueError(
            f"traffic envelope {path}: {data.size} values do not fill rows of {len(columns)} columns (a run "
            "stopped while writing?); run the stream again"
        )
    data = data.reshape(-1, len(columns))
    return {c: data[:, i] for i, c in enumerate(columns)}
