"""``run_stream``: a traffic stream over a bridge for minutes to days, in bounded memory.

Only the windows in which the bridge is occupied are integrated (``windows`` on the stream's
step grid, busy periods cut at ``TrafficRun.window`` seconds). Each window is one ``Scenario``
run; consecutive windows hand their state on (``Scenario.initial_state``): within a busy
period the last step of one window is the first of the next, with the bridge's modal state and
every vehicle that drives on (exact: the split run equals the unsplit one to round-off); across
a gap the bridge vibrates freely (``State.after_free_vibration``, the exact modal solution) and
no vehicle is on the road. A vehicle arriving in a window starts there in static equilibrium on
the road (``Scenario.vehicle_start = "profile"``), as in a single crossing; a vehicle that has
left the deck is dropped at the next cut. With one vehicle the stream is the single crossing
that ``Scenario`` builds by default (its window opens ``lead`` before the vehicle arrives and
closes ``tail`` after it has left).

Each window's records are reduced at once (``scenarios.traffic.reductions``) and dropped:
per-window metrics (``TrafficRun.metrics``), per-hour channel statistics, the reversals of the
stress channels of ``TrafficRun.fatigue`` and an envelope file. Memory is that of one window
(its contact tables and states) plus the reductions.
"""

from __future__ import annotations

import math
import time as _time
import warnings
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from bridge_ffrf import validation as v

from ..crossing import Reuse, Scenario, expected_channels
from ..engines import run as run_engine
from ..studies.metrics import check_metric, evaluate
from ..traffic.stream import Window
from .outcome import StreamResult
from .progress import Progress
from .reductions import EXTRA_REDUCTIONS, HOUR, ChannelStatistics, Envelope, FatigueCounts
from .run import TrafficRun, check_road, required_road, stable_channels, steps  # noqa: F401  (re-exported)


def run_stream(
    run: TrafficRun,
    out: str | Path | None = None,
    progress: Callable[[str], None] | None = print,
    each_window: Callable[[int, Window, Any], None] | None = None,
    clock: tuple[float, int] | None = None,
    keep_envelope: bool = False,
) -> StreamResult:
    """Run the stream of ``run`` window by window (module docstring).

    Parameters
    ----------
    run : TrafficRun
    out : path, optional
        A folder for the envelope file (``envelope.bin`` and ``envelope.json``); without it no
        envelope is kept.
    progress : callable or None
        Called with a line of text about every 5 % of the windows; ``None``: silent.
    each_window : callable, optional
        ``each_window(k, window, result)`` after the k-th window's run, with its ``Result`` (times
        from the window's start, ``window.start`` [s] on the stream's clock): for reductions of
        one's own. Keeping the results keeps their memory.
    clock : (float, int), optional
        (start [s], hours) of the hours the statistics are counted in; default the run's own
        (``start`` and its duration in whole hours): a chunk of a longer stream counts in the
        longer stream's hours (``scenarios.streams.chunks``).
    keep_envelope : bool
        Without ``out``: keep the envelope's rows in memory (``StreamResult.envelope_rows``).

    Returns
    -------
    scenarios.streams.StreamResult
    """
    windows = run.windows()
    if not windows:
        raise ValueError(f"TrafficRun: no vehicle arrives in the {run.duration:g} s from {run.start:g} s")
    passes = [w.passes(run.bridge) for w in windows]  # made once: the road check and the runs share them
    check_road(run, windows, passes)
    state, state_end = None, None
    reduce_ = None
    rows, notes, vehicles = [], {}, set()
    meter = Progress(len(windows), progress)
    reuse = Reuse(size=8, geometry=False)  # the deck, mode shapes and vehicles stay; no window's rows repeat
    options = run.engine_options()  # every window's
    wall0 = _time.perf_counter()
    for k, w in enumerate(windows):
        # a window starting where the last one ended repeats its last sample: reduced once
        first = 1 if state_end is not None and abs(w.start - state_end) < 1e-6 * run.step_size else 0
        initial = _handed_on(run, w, state, state_end)
        scenario = run.scenario(w, initial, passes[k])
        if k == 0:
            _check_requests(run, scenario)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            result = run_engine(scenario, engine=run.engine, options=options, reuse=reuse)
        _note_warnings(notes, caught, w)
        if reduce_ is None:
            reduce_ = _reductions(run, result, scenario.passes, out, clock, keep_envelope)
        t, samples = w.start + result.time[first:], _Samples(result, first, w.start)
        for r in (reduce_["statistics"], reduce_["fatigue"], reduce_["envelope"], *reduce_["extra"].values()):
            if r is not None:
                r.add(t, samples)
        reduce_["units"].update(result.units)
        rows.append(_window_row(k, w, result, _metrics(run.metrics, result, w, notes)))
        if each_window is not None:
            each_window(k, w, result)
        vehicles.update(a.name for a in w.arrivals)
        state, state_end = result.final_state, w.start + result.time[-1]
        meter.step(k + 1, state_end, len(vehicles))
        del result
    if reduce_["envelope"] is not None:
        reduce_["envelope"].close()
    _rewarn(notes)
    return StreamResult(run, windows, rows, reduce_, _time.perf_counter() - wall0, out)


def _handed_on(run: TrafficRun, w: Window, state, state_end: float | None):
    """The initial state of window ``w`` from the final state of the window before."""
    if state is None:
        return None
    if w.carried:
        if abs(state_end - w.start) > 1e-6 * run.step_size:
            raise RuntimeError(f"window at {w.start} s does not start where the one before ended ({state_end} s)")
        return state.keep(w.carried)
    bridge_only = state.keep(())
    return bridge_only.after_free_vibration(run.bridge, max(0.0, w.start - state_end), run.free_vibration)


def _check_requests(run: TrafficRun, scenario: Scenario) -> None:
    """The metrics and fatigue channels checked against the first window's channels, before it runs."""
    for name in run.metrics:
        check_metric(name, scenario)
    units = expected_channels(scenario)
    for channel in run.fatigue:
        if channel not in units:
            stresses = [c for c, u in units.items() if u == "Pa"]
            raise ValueError(f"TrafficRun.fatigue: no channel {channel!r}; stress channels: {stresses}")
        if units[channel] != "Pa":
            raise ValueError(f"TrafficRun.fatigue: {channel!r} is in {units[channel]}, not a stress in Pa")


class _Samples:
    """A window's ``Result`` from sample ``first`` on (``channels``), whole, and its ``start`` [s]."""

    def __init__(self, result, first: int, start: float) -> None:
        self.channels = {c: x[first:] for c, x in result.channels.items()} if first else result.channels
        self.units, self.whole, self.start = result.units, result, start


def _reductions(run: TrafficRun, result, passes, out, clock, keep_envelope: bool) -> dict[str, Any]:
    stable = stable_channels(result, passes)
    start, hours = clock or (run.start, math.ceil(run.duration / HOUR - 1e-9))
    envelope, extra = None, {**EXTRA_REDUCTIONS, **run.reductions}
    if out is not None or keep_envelope:
        chosen = run.envelope or tuple(run.fatigue) + tuple(c for c in stable if c.endswith(".acceleration"))
        unknown = [c for c in chosen if c not in stable]
        if unknown:
            raise ValueError(f"TrafficRun.envelope: no channel {unknown[0]!r} in every window; channels: {stable}")
        path = None
        if out is not None:
            Path(out).mkdir(parents=True, exist_ok=True)
            path = Path(out) / "envelope.bin"
        envelope = Envelope(path, chosen, result.units, run.record_rate)
    return {
        "statistics": ChannelStatistics(stable, result.units, start, hours),
        "fatigue": FatigueCounts(run.fatigue, start, hours),
        "envelope": envelope,
        "units": dict(result.units),
        "extra": {k: make(run, stable, result.units, start, hours) for k, make in extra.items()},
        "clock": (start, hours),
    }


def _window_row(k: int, w: Window, result, metrics: Mapping[str, float]) -> dict:
    lanes = sorted({a.lane for a in w.arrivals})
    return {
        "window": k,
        "start": w.start,
        "end": w.start + float(result.time[-1]),
        "vehicles": len(w.arrivals),
        "carried": len(w.carried),
        "lanes": " ".join(lanes),
        "gross_weight_max": max(a.gross_weight for a in w.arrivals),
        **{name: float(x) for name, x in metrics.items()},
    }


class MetricUndefined(UserWarning):
    """A metric that a window's record does not define (a DAF with no vehicle on the deck)."""


def _metrics(names, result, w: Window, notes: dict) -> dict[str, float]:
    """Each metric of a window, ``nan`` (and a warning, once per metric) where its record does not
    define it; the statistics count those windows apart (``StreamResult.metric_statistics``)."""
    out = {}
    for name in names:
        try:
            out[name] = evaluate(result, [name])[name]
        except ValueError as err:
            out[name] = math.nan
            message = f"{name} undefined in some windows, counted apart ('undefined' in metrics.csv): {err}"
            _note(notes, MetricUndefined, message, w)
    return out


def _note(notes: dict, category, message: str, w: Window) -> None:
    key = (category, message.split(":")[0][:80])
    notes.setdefault(key, [message, w.start, 0])[2] += 1


def _note_warnings(notes: dict, caught, w: Window) -> None:
    """Each warning once, with the window it first came from and how many windows gave it."""
    for item in caught:
        _note(notes, item.category, str(item.message), w)


def _rewarn(notes: dict) -> None:
    for (category, _), (message, start, count) in notes.items():
        v.warn(f"traffic window at stream time {start:.1f} s ({count} windows in all): {message}", category)
