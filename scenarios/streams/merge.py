"""The chunks of a stream (``ChunkPart``, ``scenarios.streams.chunks``) merged, in chunk order,
into the statistics of the whole stream (``ChunkedResult``, a ``StreamResult``), in memory that
does not grow with the stream's length beyond O(hours):

- the rainflow counts: each chunk's closed cycles added and its residue counted on the merged
  residue (``postproc.rainflow_merge``): the count of the whole history, whole stream and hour
  by hour;
- the channel statistics (sums added, extremes kept with their times), the extra reductions
  (their ``merge``), the vehicles per lane and hour, the time with k vehicles on the bridge;
- the window rows, written to ``windows.csv`` as they come; the per-hour metric statistics made
  from an hour's windows once no later chunk can add one (a chunk's windows start at most
  ``lead`` and one step before the chunk);
- the envelope blocks, appended to ``envelope.bin`` in time order, blocks that two chunks share
  (where the last windows of one overlap the first of the next) combined.

Merging in chunk order makes every sum the same whatever the worker that ran a chunk.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from bridge_ffrf import validation as v
from bridge_ffrf.files import write_text_atomic

from .outcome import StreamResult, metric_row
from .tables import cell as csv_cell
from .reductions import HOUR, hour_of


class Merger:
    """Takes the chunks of ``run`` in order (``add``); ``finish`` gives the ``ChunkedResult``.
    ``windows``, ``envelope``: open binary/text files (``bridge_ffrf.files.open_atomic``) for
    ``windows.csv`` and ``envelope.bin``, or ``None``."""

    def __init__(self, run, windows=None, envelope=None, envelope_path: Path | None = None) -> None:
        self.run, self.hours = run, math.ceil(run.duration / HOUR - 1e-9)
        self.reductions: dict | None = None
        self.units: dict = {}
        self.lanes: dict = {}
        self.time_with = np.zeros(1)
        self.events: dict[int, int] = {}
        self.totals = {"vehicles": 0, "windows": 0, "recorded_s": 0.0, "steps": 0, "chunks": 0,
                       "chunk_wall_s": 0.0, "peak_memory_bytes": 0}  # fmt: skip
        self.notes: dict = {}
        self.values: dict[int, dict[str, list]] = {}
        self.metric_rows: dict[int, list[dict]] = {}
        self._csv, self._fields = windows, None
        self._envelope, self.envelope_path, self.envelope_header = envelope, envelope_path, None
        self._pending: np.ndarray | None = None
        self.next_index = 0
        self.spans: list[tuple[int, float, float]] = []  # (index, start, duration) of each chunk

    def add(self, part) -> None:
        if part.index != self.next_index:
            raise RuntimeError(f"Merger: chunk {part.index} given where chunk {self.next_index} is due")
        self.next_index += 1
        self.spans.append((part.index, part.start, part.duration))
        if part.reductions:
            if self.reductions is None:
                self.reductions = part.reductions
            else:
                for key in ("statistics", "fatigue"):
                    self.reductions[key].merge(part.reductions[key])
                for name, reduction in part.reductions["extra"].items():
                    self.reductions["extra"][name].merge(reduction)
        self.units.update(part.units)
        for key, (n, by_class, total, top) in part.lanes.items():
            cell = self.lanes.setdefault(key, [0, {}, 0.0, -math.inf])
            cell[0] += n
            for c, k in by_class.items():
                cell[1][c] = cell[1].get(c, 0) + k
            cell[2], cell[3] = cell[2] + total, max(cell[3], top)
        size = max(self.time_with.size, part.time_with.size)
        self.time_with = np.pad(self.time_with, (0, size - self.time_with.size))
        self.time_with[: part.time_with.size] += part.time_with
        for k, n in part.events.items():
            self.events[k] = self.events.get(k, 0) + n
        t = self.totals
        t["vehicles"] += part.vehicles
        t["windows"] += len(part.rows)
        t["recorded_s"] += sum(r["end"] - r["start"] for r in part.rows)
        t["steps"] += part.steps
        t["chunks"] += 1
        t["chunk_wall_s"] += part.wall_time_s
        t["peak_memory_bytes"] = max(t["peak_memory_bytes"], part.peak_memory_bytes)
        for category, message in part.warnings:
            self.notes.setdefault((category, message[:120]), [message, part.index, 0])[2] += 1
        self._rows(part.rows)
        safe = part.start + part.duration - self.run.lead - 2 * self.run.step_size  # the next chunk starts later
        self._envelope_rows(part, safe)
        self._final_hours(safe)

    def _rows(self, rows: list[dict]) -> None:
        for r in rows:
            hour = int(hour_of(r["start"], self.run.start, self.hours))
            cell = self.values.setdefault(hour, {m: [] for m in self.run.metrics})
            for m in self.run.metrics:
                cell[m].append(r[m])
        if self._csv is None or not rows:
            return
        if self._fields is None:
            self._fields = list(rows[0])
            self._writer = csv.DictWriter(self._csv, fieldnames=self._fields, lineterminator="\n")
            self._writer.writeheader()
        for r in rows:
            self._writer.writerow({k: csv_cell(x) for k, x in r.items()})

    def _final_hours(self, before: float) -> None:
        """The metric rows of the hours that end before stream time ``before`` [s]."""
        for hour in [h for h in self.values if self.run.start + (h + 1) * HOUR <= before]:
            cell = self.values.pop(hour)
            self.metric_rows[hour] = [metric_row(hour, m, np.array(cell[m], float)) for m in self.run.metrics]

    def _envelope_rows(self, part, before: float) -> None:
        if part.envelope is None or self._envelope is None:
            return
        if self.envelope_header is None:
            self.envelope_header = part.envelope_header
            write_text_atomic(self.envelope_path.with_suffix(".json"), json.dumps(part.envelope_header, indent=1) + "\n")
        rows = part.envelope if self._pending is None else join_blocks(self._pending, part.envelope)
        done = rows[:, 0] < before
        self._envelope.write(np.ascontiguousarray(rows[done], dtype="<f8").tobytes())
        self._pending = rows[~done]

    def finish(self, wall_time_s: float, out=None, workers: str = "") -> ChunkedResult:
        if self.reductions is None:
            raise ValueError(f"TrafficRun: no vehicle arrives in the {self.run.duration:g} s from {self.run.start:g} s")
        if self._pending is not None and self._envelope is not None:
            self._envelope.write(np.ascontiguousarray(self._pending, dtype="<f8").tobytes())
        self._final_hours(math.inf)
        for (category, _), (message, index, count) in self.notes.items():
            chunks = f"{count} chunk{'s' if count != 1 else ''}"
            v.warn(f"traffic chunk {index + 1} ({chunks} in all): {category}: {message}")
        return ChunkedResult(self, wall_time_s, out, workers)


def join_blocks(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Envelope rows (time, min, max, ...) of two stretches that may overlap, in time order, the
    rows of the same block combined (the least min, the greatest max)."""
    rows = np.concatenate((a, b))
    rows = rows[np.argsort(rows[:, 0], kind="stable")]
    starts = np.flatnonzero(np.concatenate(([True], np.diff(rows[:, 0]) != 0)))
    out = np.empty((starts.size, rows.shape[1]))
    out[:, 0] = rows[starts, 0]
    out[:, 1::2] = np.minimum.reduceat(rows[:, 1::2], starts, axis=0)
    out[:, 2::2] = np.maximum.reduceat(rows[:, 2::2], starts, axis=0)
    return out


class _Presence:
    """The time with k vehicles on the bridge and the events by size, summed over the chunks
    (what ``StreamResult.write`` reads of a ``Presence``)."""

    def __init__(self, time_with: np.ndarray, events: dict[int, int]) -> None:
        self.time_with, self._events = time_with, dict(sorted(events.items()))

    @property
    def share(self) -> np.ndarray:
        return self.time_with / self.time_with.sum()

    def event_counts(self) -> dict[int, int]:
        return dict(self._events)


class ChunkedResult(StreamResult):
    """The statistics of a stream run in chunks (module docstring): a ``StreamResult`` whose
    ``windows`` rows are in ``windows.csv`` (written as the chunks merged) rather than in memory."""

    def __init__(self, merged: Merger, wall_time_s: float, out, workers: str) -> None:
        super().__init__(merged.run, (), [], {**merged.reductions, "units": merged.units}, wall_time_s, out)
        self.merged = merged
        self.envelope_path = merged.envelope_path if merged.envelope_header is not None else None
        self.workers = workers
        self.peak_memory_bytes = max(self.peak_memory_bytes, merged.totals["peak_memory_bytes"])

    def arrivals(self):
        """The vehicles the chunks ran (each chunk its own random stream, ``ChunkStream``), in order."""
        from .chunks import ChunkStream

        return tuple(a for k, start, duration in self.merged.spans
                     for a in ChunkStream(self.run.traffic, k, start, duration).arrivals(duration, start))  # fmt: skip

    def metric_statistics(self) -> list[dict]:
        rows = self.merged.metric_rows
        empty = np.zeros(0)
        return [rows[h][i] if h in rows else metric_row(h, m, empty)
                for i, m in enumerate(self.run.metrics) for h in range(self.hours)]  # fmt: skip

    def lanes(self) -> list[dict]:
        order = list(dict.fromkeys(lane for lane, _ in sorted(self.merged.lanes, key=lambda k: (k[1], k[0]))))
        out = []
        for lane in order:
            for hour in range(self.hours):
                n, by_class, total, top = self.merged.lanes.get((lane, hour), [0, {}, 0.0, math.nan])
                out.append({"lane": lane, "hour": hour, "vehicles": n, "by_class": dict(by_class),
                            "weight_total": total, "weight_mean": total / n if n else math.nan,
                            "weight_max": top if n else math.nan})  # fmt: skip
        return out

    def presence(self):
        return _Presence(self.merged.time_with, self.merged.events)

    def summary(self) -> dict:
        t = self.merged.totals
        return {
            "duration_s": self.run.duration,
            "start_s": self.run.start,
            "vehicles": t["vehicles"],
            "windows": t["windows"],
            "recorded_share": t["recorded_s"] / self.run.duration,
            "steps": t["steps"],
            "engine": self.run.engine,
            "step_size_s": self.run.step_size,
            "window_s": self.run.window,
            "wall_time_s": self.wall_time_s,
            "peak_memory_bytes": self.peak_memory_bytes,
            "reversals_held": self._counts.size,
            "chunks": t["chunks"],
            "chunk_wall_time_s": t["chunk_wall_s"],
            "workers": self.workers,
        }

    def write_windows(self, path: Path) -> Path:
        """``windows.csv`` was written as the chunks merged (``run_chunks``)."""
        return path
