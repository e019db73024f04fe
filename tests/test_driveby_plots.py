"""The drive-by error figure: every method's failed medians visible in its own colour."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from scenarios.driveby.plots import FAILED_AT, FAILED_STEP, failed_row, plot_error_against_speed  # noqa: E402


def _row(method: str, speed: float, error: float, flag: str) -> dict:
    where = {"bridge": "beam", "road": "A", "traffic": False, "mode": 1, "speed [m/s]": speed}
    return where | {"signal": "residual", "method": method, "sensor": "two_axle_car", "error [-]": error, "flag": flag}


def test_failed_medians_of_several_methods_at_one_speed_do_not_hide_each_other():
    # three methods fail at 10 m/s (flagged), one of them is fine at 5 m/s
    rows = [_row(m, 10.0, 0.001, "spread") for m in ("peak", "fdd", "matched")] + [_row("matched", 5.0, 0.004, "ok")]
    fig, ax = plt.subplots()
    plot_error_against_speed(rows, "beam", "A", False, ax)
    crosses = [ln for ln in ax.get_lines() if ln.get_marker() == "x" and len(ln.get_ydata())]
    heights = [float(ln.get_ydata()[0]) for ln in crosses]
    assert len(crosses) == 3 and len(set(heights)) == 3  # one row each, not drawn over each other
    assert min(heights) >= FAILED_AT and max(heights) < ax.get_ylim()[1]  # inside the band, on the axes
    assert len({ln.get_color() for ln in crosses}) == 3
    matched = [ln for ln in ax.get_lines() if ln.get_label() == "residual, matched"][0]
    y = np.asarray(matched.get_ydata(), float)  # the line runs through the number, not the failure
    assert np.isclose(y[0], 0.4) and np.isnan(y[1])
    assert failed_row(2) > failed_row(1) > failed_row(0) == FAILED_AT
    labels = dict(zip(ax.get_yticks(), (t.get_text() for t in ax.get_yticklabels()), strict=True))  # none in the band
    assert [x for y, x in labels.items() if y >= FAILED_AT / FAILED_STEP] == ["failed"]
    plt.close(fig)
