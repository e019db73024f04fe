"""Benchmark: the default paper study (8 crossings, modes up to 102.65 Hz, 1 ms steps) on
the machine's cores, cold modal cache, results not saved.

Run: ``python benchmarks/bench_paper.py``. Prints the wall time, the 60 s budget of the
paper-study issue and their ratio, and the time with one worker for the parallel speed-up.
"""

from __future__ import annotations

import dataclasses
import os
import tempfile
import time
from pathlib import Path

from scenarios.paper import StudySettings, run_study

BUDGET_S = 60.0


def timed(workers: int) -> float:
    with tempfile.TemporaryDirectory() as d:
        os.environ["VBI_CACHE_DIR"] = str(Path(d) / "cache")  # cold: the bridges are reduced too
        t0 = time.perf_counter()
        run_study(
            Path(d) / "out",
            dataclasses.replace(StudySettings(), workers=workers),
            save_results=False,
            progress=lambda *_: None,
        )
        return time.perf_counter() - t0


def main() -> None:
    two = timed(2)
    one = timed(1)
    print(f"default study, 2 workers: {two:.1f} s (budget {BUDGET_S:.0f} s, ratio {two / BUDGET_S:.2f})")
    print(f"default study, 1 worker:  {one:.1f} s (speed-up with 2 workers: {one / two:.2f}x)")


if __name__ == "__main__":
    main()
