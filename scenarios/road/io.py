"""Road profiles to and from CSV: columns ``x,left,right`` in metres, x uniform and increasing."""

from __future__ import annotations

import csv
import math
import warnings
from pathlib import Path

import numpy as np

#: A profile whose mean elevation is further than this from zero is warned about [m]: the
#: vehicles start in equilibrium at elevation zero, so the offset would load them at once.
DATUM_WARNING = 0.05
#: Largest profile file read [bytes] (about 10 million rows of three numbers).
MAX_FILE_BYTES = 500_000_000


def read_profile_csv(path: str | Path) -> tuple[float, float, np.ndarray, np.ndarray]:
    """(x0 [m], dx [m], elevations (2, n) [m], slopes (2, n) [-]) of a measured profile.

    Raises ``ValueError`` naming the file (and the line) for a missing, binary, empty, ragged,
    non-numeric, non-finite or non-uniform file; warns when the profile's mean is further than
    ``DATUM_WARNING`` from zero.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"road profile {path}: no such file")
    if path.stat().st_size > MAX_FILE_BYTES:
        raise ValueError(f"road profile {path}: {path.stat().st_size:.3g} bytes, more than {MAX_FILE_BYTES:.3g}")
    try:
        return _read(path)
    except UnicodeDecodeError as err:
        raise ValueError(f"road profile {path}: not a text CSV file ({err.reason} at byte {err.start})") from None


def _read(path: Path) -> tuple[float, float, np.ndarray, np.ndarray]:
    rows: list[list[float]] = []
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.reader(fh)
        header = [h.strip().lower() for h in next(reader, [])]
        if header != ["x", "left", "right"]:
            raise ValueError(f"{path}: header must be 'x,left,right', got {','.join(header)!r}")
        for lineno, row in enumerate(reader, start=2):
            if not row or all(not c.strip() for c in row):
                continue
            if len(row) != 3:
                raise ValueError(f"{path}, line {lineno}: expected 3 columns, got {len(row)}")
            try:
                values = [float(c) for c in row]
            except ValueError:
                raise ValueError(f"{path}, line {lineno}: not a number in {row!r}") from None
            if not all(math.isfinite(v) for v in values):
                raise ValueError(f"{path}, line {lineno}: non-finite value in {row!r}")
            rows.append(values)
    if len(rows) < 3:
        raise ValueError(f"{path}: needs at least 3 data rows, got {len(rows)}")
    data = np.array(rows)
    x = data[:, 0]
    steps = np.diff(x)
    if np.any(steps <= 0):
        raise ValueError(f"{path}: x must increase strictly (line {int(np.argmax(steps <= 0)) + 3})")
    if np.ptp(steps) > 1e-6 * steps.mean():
        raise ValueError(f"{path}: x must be uniformly spaced (steps from {steps.min():g} to {steps.max():g} m)")
    dx = float(steps.mean())
    elev = data[:, 1:].T
    slope = np.gradient(elev, dx, axis=1, edge_order=2)
    datum = float(np.abs(elev.mean(axis=1)).max())
    if datum > DATUM_WARNING:
        warnings.warn(
            f"road profile {path}: its mean elevation is {datum:.3g} m from zero; vehicles start in equilibrium "
            "at zero, so the offset loads them at once (subtract the profile's mean or datum)",
            stacklevel=3,
        )
    return float(x[0]), dx, elev, slope


def write_profile_csv(road, path: str | Path) -> Path:
    """Write a road's grid (bumps included) as ``x,left,right`` [m]; ``read_profile_csv`` reads it back."""
    path = Path(path)
    x = road.x
    with open(path, "w") as fh:
        fh.write("x,left,right\n")
        for xi, zl, zr in zip(x, road.elevation(x, "left"), road.elevation(x, "right"), strict=True):
            fh.write(f"{xi:.4f},{zl:.9e},{zr:.9e}\n")
    return path
