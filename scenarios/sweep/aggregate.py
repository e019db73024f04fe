"""Aggregation of sweep records: statistics per parameter value and exceedance probabilities."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np


def aggregate(
    records: Mapping[str, dict],
    by: str | None = None,
    percentiles=(5, 50, 95),
    thresholds: Mapping[str, float] | None = None,
) -> dict:
    """Per value of parameter ``by`` (or over all cases): n, mean, std, percentiles and, for
    metrics in ``thresholds``, the exceedance probability P(metric > threshold)."""
    groups: dict[Any, list[dict]] = {}
    for rec in records.values():
        key = rec["params"].get(by) if by else "all"
        groups.setdefault(key, []).append(rec)
    out = {}
    for key in sorted(groups, key=lambda k: (isinstance(k, str), k)):
        recs = groups[key]
        stats = {}
        for m in recs[0]["metrics"]:
            v = np.array([r["metrics"][m] for r in recs])
            s = {"n": len(v), "mean": float(v.mean()), "std": float(v.std(ddof=1)) if len(v) > 1 else 0.0}
            s.update({f"p{q}": float(np.percentile(v, q)) for q in percentiles})
            if thresholds and m in thresholds:
                s["exceedance"] = float(np.mean(v > thresholds[m]))
            stats[m] = s
        out[key] = stats
    return out
