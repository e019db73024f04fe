"""Benchmark: the default paper study (8 crossings, modes up to 102.65 Hz, 1 ms steps), results
not saved, measured side by side in one run:

- cold: an empty modal cache (the four bridges are reduced in the study's worker pool);
- serial reductions: the four bridges reduced one after the other in the parent first (the
  study's order before the reductions moved into the pool), then the study on the warm cache;
- warm: the modal cache filled;
- warm, one core busy: the same while another process keeps one core busy (oversubscription
  shows as a ratio far above 2).

Run: ``python benchmarks/bench_paper.py [--repeat 3]``; prints medians and ratios.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import statistics
import tempfile
import time
from pathlib import Path

from scenarios.paper import VARIANTS, StudySettings, modal_bridge, run_study


def _busy(stop) -> None:
    while not stop.is_set():
        sum(i * i for i in range(10_000))


def study(out: Path) -> float:
    t0 = time.perf_counter()
    run_study(out, StudySettings(), save_results=False, progress=lambda *_: None)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    rows = {"cold": [], "serial reductions + warm": [], "warm": [], "warm, one core busy": []}
    for _ in range(args.repeat):
        with tempfile.TemporaryDirectory() as d:
            os.environ["VBI_CACHE_DIR"] = str(Path(d) / "cold")
            rows["cold"].append(study(Path(d) / "a"))
            rows["warm"].append(study(Path(d) / "b"))
            stop = multiprocessing.Event()
            hog = multiprocessing.Process(target=_busy, args=(stop,))
            hog.start()
            try:
                rows["warm, one core busy"].append(study(Path(d) / "c"))
            finally:
                stop.set()
                hog.join()
            os.environ["VBI_CACHE_DIR"] = str(Path(d) / "serial")
            t0 = time.perf_counter()
            for variant in VARIANTS:
                modal_bridge(variant, StudySettings())
            rows["serial reductions + warm"].append(time.perf_counter() - t0 + study(Path(d) / "d"))
    med = {k: statistics.median(v) for k, v in rows.items()}
    for k, v in med.items():
        print(f"{k:<26}{v:7.1f} s   (runs: {', '.join(f'{x:.1f}' for x in rows[k])})")
    print(f"cold / serial reductions + warm: {med['cold'] / med['serial reductions + warm']:.2f}")
    print(f"one core busy / idle (warm):     {med['warm, one core busy'] / med['warm']:.2f}")


if __name__ == "__main__":
    main()
