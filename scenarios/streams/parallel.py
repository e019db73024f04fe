"""``run_chunks``: a stream cut into chunks (``scenarios.streams.chunks``) run on this process,
on a pool of local processes or on a Dask cluster, each finished chunk kept as one file, and
merged in chunk order into the statistics of the whole (``scenarios.streams.merge``).

The chunk files (``<out>/chunks/chunk_<k>.pkl``, written atomically by the process that
merges, so a worker needs no shared disk) make a run resumable: run again with the same
settings, it runs only the chunks without a file and merges every chunk once. A folder whose
``chunks/manifest.json`` names other settings is refused rather than mixed. The files are
Python pickles of this version of the code: read them with it, and only those you made.

Every worker runs with BLAS on one thread (``run_chunk``), so each chunk's sums are the same on
any worker and the merged statistics do not depend on how many there are.
"""

from __future__ import annotations

import json
import pickle
import time as _time
from collections.abc import Callable
from pathlib import Path

from bridge_ffrf.files import open_atomic, remove_stale_temporaries, write_bytes_atomic, write_text_atomic

from .chunks import CHUNK_MINUTES, ChunkPart, chunk_spans, run_chunk
from .merge import ChunkedResult, Merger
from .runner import TrafficRun

#: How to install what ``--scheduler`` needs.
DASK_INSTALL = 'pip install -e ".[dask]"'


def run_chunks(
    run: TrafficRun,
    out: str | Path,
    minutes: float = CHUNK_MINUTES,
    workers: int = 1,
    scheduler: str | None = None,
    client=None,
    fingerprint: str = "",
    progress: Callable[[str], None] | None = print,
    stop_after: int | None = None,
) -> ChunkedResult:
    """Run the chunks of ``run`` that have no file in ``out/chunks`` and merge them all.

    Parameters
    ----------
    run : TrafficRun
    out : path
        Output folder: ``chunks/``, ``windows.csv`` and ``envelope.bin`` go there.
    minutes : float
        Chunk length [min], > 0; default 60.
    workers : int
        Local processes, >= 1 (1: this process); ignored with a Dask ``scheduler``/``client``.
    scheduler : str, optional
        A Dask scheduler's address (``tcp://host:8786``): the chunks run on its workers.
    client : distributed.Client, optional
        An existing Dask client instead of ``scheduler``.
    fingerprint : str
        Names the settings (e.g. the spec file's digest): a folder made with other settings is
        refused.
    progress : callable or None
        Called with a line of text per finished chunk.
    stop_after : int, optional
        Stop (``KeyboardInterrupt``) after this many chunks have been kept: a killed run, for tests.
    """
    out = Path(out)
    spans = chunk_spans(run, minutes)
    folder = out / "chunks"
    channels = None if run.channels is None else list(run.channels)  # chunks of other channels never merge
    _manifest(folder, {"fingerprint": fingerprint, "chunk_minutes": float(minutes), "chunks": len(spans),
                       "start_s": run.start, "duration_s": run.duration, "channels": channels})  # fmt: skip
    todo = [k for k in range(len(spans)) if not chunk_path(folder, k).is_file()]
    say = progress or (lambda text: None)
    sizes = f"{len(spans)} chunks of {minutes:g} min" if len(spans) > 1 else f"1 chunk of {spans[0][1] / 60:.3g} min"
    say(f"traffic: {sizes}, {len(spans) - len(todo)} already in {folder}, "
        f"{len(todo)} to run")  # fmt: skip
    wall0, kept = _time.perf_counter(), 0

    def keep(part: ChunkPart) -> None:
        nonlocal kept
        write_bytes_atomic(chunk_path(folder, part.index), pickle.dumps(part, protocol=pickle.HIGHEST_PROTOCOL))
        kept += 1
        wall = _time.perf_counter() - wall0
        say(f"traffic: chunk {part.index + 1}/{len(spans)} done ({kept}/{len(todo)} of this run, {part.vehicles} "
            f"vehicles, {part.wall_time_s:.0f} s), wall {wall:.0f} s, about {wall / kept * (len(todo) - kept):.0f} s to go")  # fmt: skip
        if stop_after is not None and kept >= stop_after:
            raise KeyboardInterrupt(f"stopped after {kept} chunks (stop_after)")

    how = _execute(run, todo, minutes, workers, scheduler, client, keep, progress)
    with open_atomic(out / "windows.csv") as windows, open_atomic(out / "envelope.bin", "wb") as envelope:
        merger = Merger(run, windows, envelope, out / "envelope.bin")
        for k in range(len(spans)):
            merger.add(read_chunk(chunk_path(folder, k)))  # one chunk in memory at a time
        return merger.finish(_time.perf_counter() - wall0, out, how)


def chunk_path(folder: Path, index: int) -> Path:
    return folder / f"chunk_{index:06d}.pkl"


def read_chunk(path: Path) -> ChunkPart:
    try:
        part = pickle.loads(path.read_bytes())
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError) as err:
        raise ValueError(f"traffic chunk file {path}: unreadable ({type(err).__name__}: {err}); delete it and "
                         "run again (the chunk is run again)") from None  # fmt: skip
    if not isinstance(part, ChunkPart):
        raise ValueError(f"traffic chunk file {path}: not a chunk of a stream ({type(part).__name__})")
    return part


def _manifest(folder: Path, settings: dict) -> None:
    """Write ``manifest.json``, or check that the one there names the same settings (if chunks
    are kept beside it)."""
    folder.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(folder)
    path = folder / "manifest.json"
    if path.is_file() and any(folder.glob("chunk_*.pkl")):  # without a chunk, nothing to mix up
        have = json.loads(path.read_text())
        if have != settings:
            changed = sorted(k for k in settings if have.get(k) != settings[k])
            raise ValueError(
                f"traffic: {folder} holds the chunks of another run ({', '.join(changed)} differ: {have} here, "
                f"{settings} asked); give another --out or delete {folder}"
            )
        return
    write_text_atomic(path, json.dumps(settings, indent=1) + "\n")


def _execute(run, todo, minutes, workers, scheduler, client, keep, progress) -> str:
    """Run the chunks ``todo``, calling ``keep(part)`` in this process as each finishes (in this
    process, each chunk's windows told to ``progress`` too); say how."""
    if scheduler is not None or client is not None:
        return _on_dask(run, todo, minutes, scheduler, client, keep)
    if workers <= 1 or len(todo) <= 1:
        for k in todo:
            keep(run_chunk(run, k, minutes, progress=progress))
        return "1 process"
    from concurrent.futures import ProcessPoolExecutor, as_completed

    with ProcessPoolExecutor(max_workers=workers, initializer=_hold, initargs=(run,)) as pool:
        futures = [pool.submit(_held_chunk, k, minutes) for k in todo]
        try:
            for f in as_completed(futures):
                keep(f.result())
        except BaseException:
            for f in futures:
                f.cancel()
            raise
    return f"{workers} processes"


_RUN: TrafficRun | None = None


def _hold(run: TrafficRun) -> None:
    """A pool worker's initializer: the run, shipped once per worker."""
    global _RUN
    _RUN = run


def _held_chunk(index: int, minutes: float) -> ChunkPart:
    return run_chunk(_RUN, index, minutes)


def _on_dask(run, todo, minutes, scheduler, client, keep) -> str:
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise ImportError(f"--scheduler runs the chunks on a Dask cluster, which needs Dask: {DASK_INSTALL}") from None
    own = client is None
    if own:
        client = Client(scheduler)
    try:
        shipped = client.scatter(run, broadcast=True)
        futures = [client.submit(run_chunk, shipped, k, minutes, pure=False) for k in todo]
        for f in as_completed(futures):
            keep(f.result())
        n = len(client.scheduler_info().get("workers", {}))
    finally:
        if own:
            client.close()
    return f"Dask, {n} workers"
