"""Weighing from several sections at once (scenarios.bwim): the two-section static closed form,
the stacked Cramer-Rao floor against the sum of the sections' Fisher informations, one labelled
section against the unlabelled record, the simulated beam weighed from its quarter points, and
the bad input of section labels."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from test_bwim import L, exact_detection

from scenarios.bwim import InfluenceLine, StrainRecord, weigh
from scenarios.bwim.estimator import stacked_floor
from scenarios.bwim.moses import passage_window

E, W = 2.1e11, 0.05  # the beam of test_bwim (ours)


def section_line(x, a):
    """Bottom-fibre strain per newton at section ``a`` of the simply supported beam of span L:
    M / (E W), the moment influence line x (L - a) / L left of the section, a (L - x) / L right."""
    x = np.asarray(x, float)
    m = np.where(x <= a, x * (L - a) / L, a * (L - x) / L)
    return np.where((x >= 0) & (x <= L), m, 0.0) / (E * W)


def two_section_line(x, sections=(5.0, 12.0), gauges=(1, 1)):
    """A line of the beam's gauges at ``sections`` [m], ``gauges`` columns at each (the beam's
    strain split equally over a section's gauges)."""
    cols, names, labels = [], [], []
    for a, n in zip(sections, gauges, strict=True):
        for g in range(n):
            cols.append(section_line(x, a) / n)
            names.append(f"G{g + 1}")
            labels.append(f"x={a:g}")
    return InfluenceLine(x, np.column_stack(cols), tuple(names), source="beam formula", sections=tuple(labels))


def test_two_point_loads_weighed_back_from_the_beam_formula_at_two_sections():
    """The issue's static check with two weighing sections stacked in one least squares."""
    x = np.array([0.0, 5.0, 12.0, L])  # the kinks of both sections' lines: exact piecewise linear
    line = two_section_line(x)
    loads, offsets, speed = np.array([62e3, 108e3]), np.array([0.0, 4.3]), 15.0
    det = exact_detection(offsets, speed, front_at_zero=-3.0)
    t = np.arange(0.0, (L + 3.0 + 4.3) / speed + 0.3, 1e-3)
    pos = det.positions(t)
    strains = np.column_stack([(section_line(pos, a) * loads).sum(axis=1) for a in (5.0, 12.0)])  # beam formula
    record = StrainRecord(t, strains, ("G1", "G1"), ("x=5", "x=12"))
    w = weigh(record, det, line, regularisation="none")[0]
    assert np.allclose(w.axle_loads, loads, rtol=1e-6, atol=0)  # the bound: exact but for round-off


def test_the_stacked_floor_is_the_sum_of_the_sections_information():
    """Independent gauges: the Fisher informations of the sections add (Kay 1993, ch. 4). One
    axle: 1 / floor^2 adds over the sections; five axles, a section of one gauge and one of two:
    the floor is sqrt(diag (sum M_s^T M_s / sigma_s^2)^-1), sigma_s = sigma sqrt(n_s) for a sum of
    n_s gauges. Both to 1e-9 (round-off of a 5 x 5 inverse)."""
    x = np.linspace(0.0, L, 161)
    sigma, speed = 0.2e-6, 2.0
    t = np.arange(0.0, (L + 14.0) / speed, 1e-2)

    def floors(offsets, gauges):
        det = exact_detection(offsets, speed, front_at_zero=-1.0)
        line = two_section_line(x, gauges=gauges)
        zero = StrainRecord(t, np.zeros((len(t), sum(gauges))), line.girders, line.sections)
        stacked = weigh(zero, det, line, regularisation="none", gauge_noise=sigma)[0].axle_floor
        alone = [weigh(zero.select((s,)), det, line.select((s,)), regularisation="none", gauge_noise=sigma)[0]
                 for s in ("x=5", "x=12")]  # fmt: skip
        window = passage_window(zero, [det], line.x_range)
        blocks = [section_line(det.positions(t[window]), a) for a in (5.0, 12.0)]
        closed = stacked_floor(blocks, [sigma * np.sqrt(n) for n in gauges])
        return stacked, [a.axle_floor for a in alone], closed

    stacked, alone, closed = floors(np.array([0.0]), (1, 1))
    assert 1 / stacked[0] ** 2 == pytest.approx(sum(1 / a[0] ** 2 for a in alone), rel=1e-9)
    assert stacked == pytest.approx(closed, rel=1e-9)
    stacked, alone, closed = floors(np.array([0.0, 3.8, 9.7, 11.0, 12.3]), (1, 2))
    assert stacked == pytest.approx(closed, rel=1e-9)
    assert np.all(stacked < np.minimum(*alone))  # every section adds information


def test_one_labelled_section_weighs_as_the_unlabelled_record():
    """A record at one section, labelled or not, is weighed identically (the default is kept)."""
    x = np.linspace(0.0, L, 81)
    base = section_line(x, 8.0)
    line = InfluenceLine(x, np.column_stack([0.6 * base, 0.4 * base]), ("G1", "G2"))
    labelled = InfluenceLine(x, line.ordinates, ("G1", "G2"), sections=("mid", "mid"))
    det = exact_detection(np.array([0.0, 3.8, 9.7, 11.0, 12.3]), 20.0, front_at_zero=-1.0)
    t = np.arange(0.0, 2.0, 2e-3)
    clean = np.einsum("tag,a->tg", line(det.positions(t)), np.array([70e3, 115e3, 80e3, 72e3, 64e3]))
    e = clean + 0.3e-6 * np.random.default_rng(2).standard_normal(clean.shape)
    plain = weigh(StrainRecord(t, e, ("G1", "G2")), det, line, gauge_noise=0.3e-6)[0]
    mine = weigh(StrainRecord(t, e, ("G1", "G2"), ("mid", "mid")), det, labelled, gauge_noise=0.3e-6)[0]
    assert plain.lam > 0  # the regularised path, with its parameter choice
    for a, b in ((plain.axle_loads, mine.axle_loads), (plain.axle_floor, mine.axle_floor)):
        assert np.allclose(a, b, rtol=1e-12, atol=0)  # the same sums in the same order: round-off at most


@pytest.fixture(scope="module")
def quarter_site():
    from scenarios.bwim.study import BwimSettings, calibrated_site, study_site

    settings = BwimSettings(bridges=("beam",), noise=0.2e-6)
    assert settings.sections == "quarter-points"  # the study's default
    site, lanes = study_site("beam", settings)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        road, lines, _ = calibrated_site(site, lanes, "smooth", 0, settings)  # the study's smooth site
    return settings, site, road, lines


def test_the_beam_weighed_from_its_quarter_points(quarter_site):
    """The simulated beam gauged at x = 5, 10, 15 m: the calibrated lines are the model's, and a
    crawling semitrailer is weighed within the issue's targets with a lower floor on every axle
    than from the midspan alone (the same record)."""
    from scenarios.bwim.study import MIDSPAN, truck, weigh_single

    settings, site, road, lines = quarter_site
    assert site.sections == ("span1_q1", "span1_mid", "span1_q3") and site.points == ("x=5", "span1_mid", "x=15")
    model = site.model_line(lines[None].x)
    # 0.2 µε noise on the calibration runs: within 1 % of the peak (the midspan test's bound)
    assert np.abs(lines[None].ordinates - model.ordinates).max() < 0.01 * np.abs(model.ordinates).max()
    true, w, others = weigh_single(site, road, lines, truck("tractor_semitrailer"), 2.0, None, settings, 0, True)
    assert abs(w.gross - true.sum()) < 0.005 * true.sum()  # the target: 0.5 %
    assert np.all(np.abs(w.axle_loads - true) < 0.02 * true)  # the target: 2 % per axle
    one = others["midspan"]
    assert one.axle_floor is not None and np.all(w.axle_floor < one.axle_floor)
    assert lines[None].select((MIDSPAN,)).girders == ("B",)


# ---------------------------------------------------------------------------------- bad input


def test_bad_section_labels_are_refused():
    t, e = np.arange(5.0), np.zeros((5, 2))
    with pytest.raises(ValueError, match="one section per column"):
        StrainRecord(t, e, ("G1", "G2"), ("mid",))
    with pytest.raises(ValueError, match="given twice"):
        StrainRecord(t, e, ("G1", "G1"), ("mid", "mid"))
    record = StrainRecord(t, e, ("G1", "G1"), ("q1", "mid"))
    with pytest.raises(ValueError, match="sections.*must be one of"):
        record.select(("q3",))
    with pytest.raises(ValueError, match="not labelled by section"):
        StrainRecord(t, e, ("G1", "G2")).select(("mid",))
    x = np.linspace(0.0, L, 5)
    line = InfluenceLine(x, np.zeros((5, 2)), ("G1", "G1"), sections=("q1", "q3"))
    det = exact_detection(np.array([0.0]), 10.0, front_at_zero=-1.0)
    record = StrainRecord(np.arange(0.0, 3.0, 1e-2), np.zeros((300, 2)), ("G1", "G1"), ("q1", "mid"))
    with pytest.raises(ValueError, match="sections .* the record has"):
        weigh(record, det, line)


def test_a_site_with_mismatched_sections_is_refused():
    from scenarios.bwim.simulate import Site

    with pytest.raises(ValueError, match="Site.sections must give one section per column"):
        Site(None, ("G1@span1_mid", "G2@span1_mid"), ("G1", "G2"), sections=("span1_mid",))
    with pytest.raises(ValueError, match="BwimSettings.sections must be one of"):
        from scenarios.bwim.study import BwimSettings

        BwimSettings(sections="everywhere")


def test_effective_samples_of_stacked_records():
    """Sections that move together add no independent samples (Bretherton et al. 1999): copies of
    one AR(1) record, or the record and its negative, count as that record alone (round-off);
    independent white records count about n each (the participation ratio of nearly equal
    eigenvalues: a few per cent of sampling error)."""
    from scenarios.bwim.regularise import effective_samples

    rng = np.random.default_rng(4)
    n = 20_000
    white = rng.standard_normal((3, n))
    ar = np.empty(n)
    ar[0] = 0.0
    for k in range(1, n):
        ar[k] = 0.8 * ar[k - 1] + white[0, k]
    one = effective_samples(ar)
    assert effective_samples(np.concatenate([ar, ar, ar]), blocks=3) == pytest.approx(one, rel=1e-9)
    assert effective_samples(np.concatenate([ar, -ar]), blocks=2) == pytest.approx(one, rel=1e-9)
    assert effective_samples(white.ravel(), blocks=3) == pytest.approx(3 * n, rel=0.05)
