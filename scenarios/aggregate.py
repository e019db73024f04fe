"""Aggregation of sweep records: statistics per parameter value, exceedance, plots."""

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


def plot_metric(records: Mapping[str, dict], by: str, metric: str, ax=None):
    """Mean and 5-95 % band of ``metric`` against parameter ``by``, with every case as a dot."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4))
    agg = aggregate(records, by)
    xs = np.array(list(agg))
    ax.fill_between(
        xs, [agg[x][metric]["p5"] for x in xs], [agg[x][metric]["p95"] for x in xs], alpha=0.25, label="5-95 %"
    )
    ax.plot(xs, [agg[x][metric]["mean"] for x in xs], "-o", label="mean")
    ax.plot(
        [r["params"][by] for r in records.values()],
        [r["metrics"][metric] for r in records.values()],
        "k.",
        ms=3,
        label="cases",
    )
    ax.set_xlabel(by)
    ax.set_ylabel(metric)
    ax.legend()
    ax.grid(True, alpha=0.3)
    return ax
