"""What the records allow on the drive-by target (scenarios.driveby.floor, .reach, the passes'
speeds and the averaged spectrum's Type A weighing): each against an independent oracle."""

from __future__ import annotations

import numpy as np
import pytest

from scenarios.driveby.floor import MEDIAN_FACTOR, passes_needed, scatter
from scenarios.driveby.quality import average_spread
from scenarios.driveby.study import SPEED_FACTORS, speed_factors


def test_speed_factors_keep_the_study_s_three_and_spread_the_rest():
    # the default study's passes are unchanged; more passes get distinct speeds 10 % apart
    assert SPEED_FACTORS == (1.0, 1.1, 0.9) and speed_factors(1) == (1.0,)
    eight = speed_factors(8)
    assert sorted(eight) == pytest.approx([0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4], abs=1e-12)
    with pytest.raises(ValueError, match="passes"):
        speed_factors(20)


def test_average_spread_covers_the_mean_as_student_s_t_says():
    # N passes with normal errors about the truth f: the average is trusted (not flagged) when
    # t s / sqrt(N) < tolerance f; the trusted averages lie within the tolerance of f at least
    # 95 % of the time (Student 1908: the t interval's coverage), here over 2000 seeded draws of
    # N = 4 with sigma at 3 % of f; the limit 95 % less 3 binomial standard deviations (1.5 %)
    rng = np.random.default_rng(5)
    f, trusted, within = 2.5, 0, 0
    for _ in range(2000):
        passes = f * (1 + 0.03 * rng.standard_normal(4))
        mean = float(passes.mean())
        if not average_spread(passes, mean, 0.0, tolerance=0.05):
            trusted += 1
            within += abs(mean / f - 1) <= 0.05
    assert trusted > 1000 and within / trusted >= 0.95 - 3 * np.sqrt(0.95 * 0.05 / trusted)
    assert average_spread([2.5, float("nan"), 2.5], 2.5, 0.0)  # a pass that does not find the mode
    assert average_spread([2.5, 2.5], 2.5, 0.06 * 2.5)  # the split alone beyond the tolerance


def _rows(sigma: float, bias: float, groups: int, rng, speed=5.0):
    """Study-like rows of the target: per class and group, three single-pass residual peaks with
    normal scatter ``sigma`` [-] and one averaged row carrying the split part ``bias`` [-]."""
    rows = []
    for road in ("A", "B"):
        for g in range(groups):
            v = speed + g  # a group per speed
            for p, e in enumerate(sigma * rng.standard_normal(3)):
                rows.append({"bridge": "b", "road": road, "mode": 1, "traffic": False, "signal": "residual",
                             "method": "peak", "speed [m/s]": v, "pass": p, "f_true [Hz]": 2.0,
                             "f_identified [Hz]": 2.0 * (1 + e), "error [-]": e, "flag": "ok",
                             "uncertainty [Hz]": 0.001, "bias [Hz]": 0.0})  # fmt: skip
            rows.append({"bridge": "b", "road": road, "mode": 1, "traffic": False, "signal": "residual",
                         "method": "peak-average", "speed [m/s]": v, "pass": "all", "f_true [Hz]": 2.0,
                         "f_identified [Hz]": 2.0, "error [-]": 0.0, "flag": "ok",
                         "uncertainty [Hz]": 0.001 / np.sqrt(3), "bias [Hz]": 2.0 * bias})  # fmt: skip
    return rows


def test_scatter_is_an_upper_bound_nine_times_in_ten():
    # the pooled scatter's 90 % upper confidence bound is above the true sigma in about 90 % of
    # 400 seeded studies of 2 classes x 3 groups x 3 passes (12 degrees of freedom); limit 90 %
    # less 3 binomial standard deviations (4.5 %)
    rng = np.random.default_rng(7)
    above = sum(scatter(_rows(0.04, 0.0, 3, rng), "b")[0] >= 0.04 for _ in range(400))
    assert above / 400 >= 0.90 - 3 * np.sqrt(0.9 * 0.1 / 400)
    assert scatter(_rows(0.04, 0.0, 3, rng), "b")[1] == 12


def test_passes_needed_is_the_smallest_n_of_the_two_targets():
    # the closed form of the module docstring, solved by counting: b + t_(N-1) s / sqrt(N) <= 5 %
    # and b + 0.674 s / sqrt(N) <= 2 %, with s the scatter's bound; none where b alone is 2 %
    from scipy.stats import t as student

    rows = _rows(0.03, 0.005, 3, np.random.default_rng(11))
    n, s, b = passes_needed(rows, "b", 5.0)
    assert b == pytest.approx(0.005, rel=1e-12) and s == pytest.approx(scatter(rows, "b")[0], rel=1e-12)
    ok = [m for m in range(2, 12) if b + student.ppf(0.975, m - 1) * s / np.sqrt(m) <= 0.05
          and b + MEDIAN_FACTOR * s / np.sqrt(m) <= 0.02]  # fmt: skip
    assert n == ok[0]
    assert passes_needed(_rows(0.03, 0.021, 3, np.random.default_rng(11)), "b", 5.0)[0] is None


def test_road_left_is_nothing_on_the_smooth_road():
    # the road's part of the residual is the noise-free pass on the road less the noise-free pass
    # on the smooth road: on the smooth road itself it vanishes (an invariant), and the sensor
    # noise's part does not
    from scenarios.driveby.bridges import study_bridge
    from scenarios.driveby.floor import road_left
    from scenarios.driveby.study import DriveBySettings

    left = road_left(study_bridge("beam"), "smooth", 10.0, DriveBySettings(speeds=(10.0,)))
    assert left["road"] == 0.0 and left["noise"] > 0.0


def test_an_average_s_noise_maxima_are_lower():
    # docs/driveby.md: 99 % of the noise-only maxima of 13 bins over the median are 3.2 times the
    # median for one periodogram (exponential power) and 1.7 for seven averaged (gamma power of
    # shape 7), 20 000 seeded draws; 0.05: the sampling error of a 99 % quantile from 20 000 draws
    from scipy import stats

    rng = np.random.default_rng(0)
    for k, expected in ((1, 3.2), (7, 1.7)):
        power = rng.gamma(k, 1 / k, size=(20000, 13))
        ratio = np.sqrt(power.max(axis=1) / stats.gamma.median(k, scale=1 / k))
        assert np.quantile(ratio, 0.99) == pytest.approx(expected, abs=0.05)


def test_committed_floor_study_numbers():
    # the numbers docs/driveby.md quotes from docs/driveby-floor (vbi driveby --floor)
    from pathlib import Path

    from scenarios.driveby.reach import FLOOR_FLOATS, REACH_FLOATS, reach_scores, read_rows

    folder = Path(__file__).resolve().parents[1] / "docs" / "driveby-floor"
    table = {(r["bridge"], r["road"]): r for r in read_rows(folder / "floor.csv", FLOOR_FLOATS)}
    beam = [table["beam", c] for c in "AB"]
    assert all(r["passes_needed"] == 7 and r["speed [m/s]"] == 2.0 for r in beam)
    assert [round(100 * r["floor_median [-]"], 1) for r in beam] == [2.4, 2.7]
    assert round(100 * beam[0]["scatter [-]"], 1) == 5.3
    others = [round(100 * table[b, "A"]["scatter [-]"], 1) for b in ("paper", "beam40", "girder_30_30")]
    assert min(others) == 6.8 and max(others) == 9.7
    for bridge, split, speed in (("paper", 2.2, 1.8), ("girder_30_30", 2.9, 1.4)):
        r = table[bridge, "A"]
        assert r["passes_needed"] == 0 and round(100 * r["split_part [-]"], 1) == split
        assert round(r["split_speed [m/s]"], 1) == speed
    assert table["beam40", "A"]["passes_needed"] == 0 and table["beam40", "A"]["split_part [-]"] < 0.02
    ratio = {b: [table[b, c]["road_over_noise [-]"] for c in "AB"] for b in ("beam", "beam40", "paper", "girder_30_30")}
    assert 1.55 < min(ratio["beam"] + ratio["beam40"]) and max(ratio["beam"] + ratio["beam40"]) < 5.0
    assert 0.2 < min(ratio["paper"] + ratio["girder_30_30"]) and max(ratio["paper"] + ratio["girder_30_30"]) < 0.555
    reach = read_rows(folder / "reach.csv", REACH_FLOATS)
    aside = [reach_scores([{**x, "flag": "ok"} for x in reach if x["road"] == c], "beam") for c in "AB"]
    assert [round(100 * a[0], 1) for a in aside] == [1.3, 0.6] and [round(100 * a[1], 1) for a in aside] == [2.2, 1.2]
    beam = [r for r in reach if r["method"] == "peak-average" and r["bridge"] == "beam"]
    assert len(beam) == 6 and all(r["flag"] == "ok" for r in beam)
    # where no configuration is found, 11 passes at 2 m/s: every bridge within 1.9 % flags aside
    for bridge, a, b in (("paper", (1.1, 1.3), (0.8, 1.8)), ("beam40", (0.7, 0.7), (0.4, 0.9)),
                         ("girder_30_30", (0.7, 1.4), (1.2, 1.9))):  # fmt: skip
        scores = [reach_scores([{**x, "flag": "ok"} for x in reach if x["road"] == c], bridge) for c in "AB"]
        assert [(round(100 * m, 1), round(100 * w, 1)) for m, w, *_ in scores] == [a, b]
        assert all(r["passes"] == 11 and r["speed [m/s]"] == 2.0 for r in reach
                   if r["bridge"] == bridge and r["method"] not in ("survey", "matched"))  # fmt: skip
    averaged = [r for r in reach if r["method"] == "peak-average" and r["sensor"] == "two_axle_car"]
    trusted = {
        b: sum(r["flag"] == "ok" for r in averaged if r["bridge"] == b)
        for b in ("beam", "beam40", "girder_30_30", "paper")
    }
    assert len(averaged) == 24 and trusted == {"beam": 6, "beam40": 6, "girder_30_30": 5, "paper": 1}
    flags = [r["flag"] for r in averaged]
    assert [sum(f in x for x in flags) for f in ("snr", "spread", "blind")] == [3, 6, 0]
    assert round(100 * table["paper", "A"]["scatter [-]"], 1) == 8.1
    # the 18 t truck's survey on the paper bridge, the same 11 passes at 1-3 m/s: 5 of 6 trusted
    truck = [r for r in reach if r["method"] == "peak-average" and r["sensor"] == "two_axle_truck"]
    assert len(truck) == 6 and all(r["bridge"] == "paper" and r["passes"] == 11 for r in truck)
    scores = [reach_scores([x for x in truck if x["road"] == c], "paper", sensor="two_axle_truck") for c in "AB"]
    aside = [reach_scores([{**x, "flag": "ok"} for x in truck if x["road"] == c], "paper", sensor="two_axle_truck")
             for c in "AB"]  # fmt: skip
    assert [(round(100 * m, 1), round(100 * w, 1)) for m, w, *_ in aside] == [(0.6, 1.3), (1.2, 2.5)]
    assert scores[0][2] == 0 and [r["flag"] for r in truck if r["flag"] != "ok"] == ["spread"]
