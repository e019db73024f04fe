"""The matched survey (scenarios.driveby.matched): its Fourier form against a direct least-squares
projection, and synthetic moving-sensor records of a known mode at known speeds, where the plain
survey's averaged spectrum is biased by the moving sensor's split and the matched stack is not."""

from __future__ import annotations

import numpy as np
import pytest

from scenarios.driveby.matched import (
    MATCHED_METHOD,
    identify_matched,
    matched_kappa,
    matched_power,
    matched_stack,
    shape_terms,
    stack_spread,
)
from scenarios.driveby.methods import METHODS, average_spectrum, identify_flagged
from scenarios.driveby.outliers import snr_threshold
from scenarios.driveby.quality import UntrustedIdentification
from scenarios.driveby.study import speed_factors
from scenarios.driveby.uncertainty import peak_uncertainty_factor

FS = 100.0  # [Hz] the synthetic records' rate


class SineShape(tuple):
    """(x [m], phi [-]), the table ``matched`` reads, and ``k`` = pi / L_k [1/m], the sine's own
    wavenumber: the records below take phi and its derivatives from it, not from the table."""

    k: float

    def exact(self, position):
        """phi, phi' [1/m], phi'' [1/m^2] of sin(k x), in closed form."""
        s, c = np.sin(self.k * position), np.cos(self.k * position)
        return s, self.k * c, -(self.k**2) * s


def sine_shape(half_wave: float, half_waves: int) -> SineShape:
    """(x [m], phi [-]) of sin(pi x / L_k) over ``half_waves`` half-waves of ``half_wave`` [m]."""
    x = np.linspace(0.0, half_wave * half_waves, 801)
    shape = SineShape((x, np.sin(np.pi * x / half_wave)))
    shape.k = np.pi / half_wave
    return shape


def moving_record(f, speed, shape, zeta=0.0, noise=0.0, seed=0, phase=0.3):
    """The acceleration d^2/dt^2 [phi(v t) q(t)], q = exp(-zeta w t) cos(w t + phase), of a mode
    of ``f`` [Hz] seen at ``speed`` [m/s] over the whole path, with white noise of standard
    deviation ``noise`` times the record's RMS: (record, position [m])."""
    x_end = shape[0][-1]
    t = np.arange(int(x_end / speed * FS)) / FS
    position = speed * t
    phi, d1, d2 = shape.exact(position)  # the closed form, independent of matched.shape_terms' spline
    w = 2 * np.pi * f
    # q and its derivatives, q = exp(-a t) cos(w t + phase), a = zeta w
    a = zeta * w
    c, s = np.cos(w * t + phase), np.sin(w * t + phase)
    env = np.exp(-a * t)
    q = env * c
    dq = env * (-a * c - w * s)
    ddq = env * ((a * a - w * w) * c + 2 * a * w * s)
    x = speed**2 * d2 * q + 2 * speed * d1 * dq + phi * ddq
    rng = np.random.default_rng(seed)
    return x + noise * np.sqrt(np.mean(x**2)) * rng.standard_normal(len(x)), position


def survey(f, nominal, shape, **kw):
    """11 passes at 0.5-1.5 times ``nominal`` [m/s] (the study's survey speeds), each with its own noise seed."""
    return [(*moving_record(f, nominal * c, shape, seed=k, **kw), nominal * c) for k, c in enumerate(speed_factors(11))]


def test_the_fourier_form_is_the_least_squares_projection():
    # a second implementation: the record's least-squares fit on the two basis functions
    # d^2/dt^2 [phi cos(w t)] and d^2/dt^2 [phi sin(w t)], frequency by frequency
    rng = np.random.default_rng(4)
    shape = sine_shape(30.0, 2)
    speed = 12.0
    t = np.arange(int(60.0 / speed * FS)) / FS
    x = rng.standard_normal(len(t))
    f, e = matched_power(x, FS, speed * t, speed, shape, 0.01)
    phi, d1, d2 = shape_terms(shape, speed * t)  # the same basis: this checks the Fourier algebra
    for k in (37, 123, 300, len(f) - 1):
        w = 2 * np.pi * f[k]
        g = (speed**2 * d2 + 2j * w * speed * d1 - w**2 * phi) * np.exp(1j * w * t)
        basis = np.column_stack([g.real, g.imag])
        coef, *_ = np.linalg.lstsq(basis, x, rcond=None)
        # round-off of sums over some 500 samples: 1e-9 relative
        assert e[k] == pytest.approx(float(x @ basis @ coef), rel=1e-9)


@pytest.mark.parametrize(("half_wave", "half_waves"), [(30.0, 2), (25.0, 1)])
def test_the_shape_terms_are_the_sines_derivatives(half_wave, half_waves):
    # matched.shape_terms (a cubic spline through the table) against sin(k x)'s closed-form
    # derivatives, within the cubic spline's error bounds at the table's step h (Hall & Meyer 1976,
    # "Optimal error bounds for cubic spline interpolation", J. Approx. Theory 16, 58-67):
    # 5/384 h^4, h^3 / 24 and 3/8 h^2 times the fourth derivative's largest modulus, k^4
    shape = sine_shape(half_wave, half_waves)
    k, h = shape.k, shape[0][1] - shape[0][0]
    position = np.linspace(0.0, half_wave * half_waves, 3001)
    bounds = (5 / 384 * h**4 * k**4, h**3 / 24 * k**4, 3 / 8 * h**2 * k**4)
    for got, exact, bound in zip(shape_terms(shape, position), shape.exact(position), bounds, strict=True):
        assert np.max(np.abs(got - exact)) < bound


@pytest.mark.parametrize(
    ("f", "half_wave", "half_waves", "nominal", "biased"),
    [
        # "biased": below the model records' bias of the plain survey (+4.36 % and +0.94 %, the docs' table
        # "where the bias comes from"), with room for the noise: fails if the plain survey stops being biased
        (2.98, 30.0, 2, 10.0, 0.03),  # the 30 + 30 m girder's mode 1: two half-waves, the plain survey on a line
        (2.52, 25.0, 1, 10.0, 0.006),  # the 25 m beam's: one half-wave, the upper line weighted by f^2
    ],
)
def test_the_matched_stack_finds_the_mode_where_the_survey_is_biased(f, half_wave, half_waves, nominal, biased):
    shape = sine_shape(half_wave, half_waves)
    band = (f / 1.25, f * 1.25)
    records = survey(f, nominal, shape, noise=0.5)
    # the plain survey of the same records: the averaged spectrum's peak sits above f
    fa, aa, _ = average_spectrum([x for x, _, _ in records], FS, [band])
    inside = (fa >= band[0]) & (fa <= band[1])
    assert fa[inside][np.argmax(aa[inside])] / f - 1 > biased
    found = identify_matched(records, FS, band, shape, warn=False)
    assert found.trusted, found.flag
    # four of its own standard uncertainties: a normal error beyond them has a probability of 6e-5
    assert abs(found.frequency - f) < 4 * found.uncertainty
    assert found.uncertainty < 0.005 * f  # and the record fixes f to better than 0.5 %
    # damping (2 %, a decaying envelope, real: symmetric) leaves it within the same bound
    damped = identify_matched(survey(f, nominal, shape, noise=0.5, zeta=0.02), FS, band, shape, warn=False)
    assert abs(damped.frequency - f) < 4 * damped.uncertainty


def test_noise_alone_is_flagged_and_warned():
    shape = sine_shape(25.0, 1)
    rng = np.random.default_rng(7)
    records = []
    for c in speed_factors(11):
        t = np.arange(int(25.0 / (10.0 * c) * FS)) / FS
        records.append((rng.standard_normal(len(t)), 10.0 * c * t, 10.0 * c))
    with pytest.warns(UntrustedIdentification, match="identify_matched"):
        found = identify_matched(records, FS, (2.0, 3.15), shape)
    assert not found.trusted


@pytest.mark.parametrize(("half_waves", "kappa"), [(1, 1.956), (2, 1.330), (3, 1.268)])
def test_matched_kappa_is_the_mode_s_own(half_waves, kappa):
    # the closed form of a sine of n half-waves as window and envelope, kappa_n = 1/2 sqrt(6 pi^2 n^2 /
    # (pi^2 n^2 - 6)) (uncertainty.peak_uncertainty_factor), against the integral over matched_kappa's
    # table; 1e-4: the shape's table (801 points) interpolated linearly, and the trapezoid rule
    n = half_waves
    closed = 0.5 * np.sqrt(6 * np.pi**2 * n**2 / (np.pi**2 * n**2 - 6))
    assert closed == pytest.approx(kappa, abs=5e-4)
    assert matched_kappa(sine_shape(25.0, n)) == pytest.approx(closed, rel=1e-4)
    assert peak_uncertainty_factor(lambda t: np.sin(n * np.pi * t), window="matched") == pytest.approx(closed, rel=1e-6)


@pytest.mark.parametrize(("f", "half_wave", "half_waves"), [(2.98, 30.0, 2), (2.52, 25.0, 1)])
def test_the_matched_uncertainty_matches_a_monte_carlo_per_mode(f, half_wave, half_waves):
    # one slow pass (5 m/s: the 2 v phi' q' and v^2 phi'' q parts that kappa leaves out are about
    # v / (L f) = 6-8 % and (v / (2 L f))^2 = 0.1-0.2 % of the record) in white noise at 3 times
    # its RMS, 150 noise seeds: the standard deviation of
    # identify_matched's own frequency against the median of its stated uncertainty; 15 %: the
    # sampling error of a standard deviation from 150 draws is 6 %, and each record's
    # peak-to-median ratio is a noisy estimate. One half-wave's kappa for the two half-waves would
    # state 1.47 times too much
    shape, band = sine_shape(half_wave, half_waves), (f / 1.25, f * 1.25)
    found, stated = [], []
    for seed in range(150):
        x, position = moving_record(f, 5.0, shape, noise=3.0, seed=seed, phase=0.3 + seed)
        ident = identify_matched([(x, position, 5.0)], FS, band, shape, warn=False)
        found.append(ident.frequency)
        stated.append(ident.uncertainty)
    assert np.std(found) == pytest.approx(np.median(stated), rel=0.15)


def test_the_stack_s_snr_test_is_the_averaged_one():
    # 11 passes of a weak mode (noise at 6 times the RMS): most passes alone fall below one
    # periodogram's threshold, and so does the stack's ratio; but the stack is an average of 11
    # chi-square-2 draws per frequency (outliers.averaged_probability), its noise maxima far lower,
    # and it is trusted, and right within 4 of its standard uncertainties
    f, shape = 2.52, sine_shape(25.0, 1)
    band = (f / 1.25, f * 1.25)
    records = survey(f, 5.0, shape, noise=6.0)
    alone = [identify_matched([r], FS, band, shape, warn=False) for r in records]
    assert sum("snr" in a.flags for a in alone) >= 6
    stack = identify_matched(records, FS, band, shape, warn=False)
    duration = min(len(x) for x, _, _ in records) / FS
    assert stack.snr < snr_threshold((band[1] - band[0]) * duration)  # one periodogram's test would flag it
    # the docs' numbers (The matched survey, "Its flags"): 4 bins, 11 passes against one periodogram
    assert (round(snr_threshold(4, 0.01, 11), 2), round(snr_threshold(4, 0.01), 2)) == (2.16, 5.90)
    assert stack.trusted, stack.flag
    assert abs(stack.frequency - f) < 4 * stack.uncertainty


def test_spread_flags_passes_that_disagree_and_not_those_that_agree():
    # a slow survey (2 m/s: one resolution 1 / T is 3 % of f) of passes that see the same mode in
    # their own noise, against passes whose peak is not the bridge's: one that wanders with the
    # speed over +-10 % of f, and two groups of passes that see lines 10 % apart; the stack of the
    # first is wrong (by 9.5 %) with no flag but spread, the second's is right by chance
    f, shape = 2.52, sine_shape(25.0, 1)
    band = (f / 1.25, f * 1.25)
    agree = survey(f, 2.0, shape, noise=0.5)
    found = identify_matched(agree, FS, band, shape, warn=False)
    assert "spread" not in found.flags and found.trusted, found.flag
    wander = [(*moving_record(f * (1 + 0.2 * (c - 1)), 2.0 * c, shape, noise=0.5, seed=k), 2.0 * c)
              for k, c in enumerate(speed_factors(11))]  # fmt: skip
    two = [(*moving_record(f * (1 + 0.1 * (k % 2)), 2.0 * c, shape, noise=0.5, seed=k), 2.0 * c)
           for k, c in enumerate(speed_factors(11))]  # fmt: skip
    wrong = identify_matched(wander, FS, band, shape, warn=False)
    assert wrong.flags == ("spread",) and abs(wrong.frequency / f - 1) > 0.05
    assert "spread" in identify_matched(two, FS, band, shape, warn=False).flags
    # the bootstrap's standard error [share of f]: the agreeing passes' within 0.1 %, the others'
    # above 2.3 %, where Student's t_0.975 with 10 degrees of freedom (2.23) times it passes 5 %
    for records, low, high in ((agree, 0.0, 0.001), (wander, 0.023, 1.0), (two, 0.023, 1.0)):
        fr, _, each, _ = matched_stack(records, FS, band, shape)
        assert low * f < stack_spread(fr, each, band) < high * f


def test_matched_is_a_registered_method_that_stacks_passes():
    assert MATCHED_METHOD in METHODS
    with pytest.raises(ValueError, match="method"):
        identify_flagged(np.zeros(500), FS, [(2.0, 3.0)], method=MATCHED_METHOD)


#: The two bridges of the docs' table of where the bias comes from: (f [Hz], half-wave [m], half-waves).
CAUSES = {"beam": (2.5164, 25.0, 1), "girder_30_30": (2.98002, 30.0, 2)}


def _bias(records, f, band, shape, matched=True):
    """[%] the plain survey's and (if ``matched``) the matched stack's error on ``records``."""
    fa, aa, _ = average_spectrum([x for x, _, _ in records], FS, [band])
    inside = (fa >= band[0]) & (fa <= band[1])
    survey_ = 100 * (fa[inside][np.argmax(aa[inside])] / f - 1)
    if not matched:
        return f"{survey_:+.2f} / -"
    return f"{survey_:+.2f} / {100 * (identify_matched(records, FS, band, shape, warn=False).frequency / f - 1):+.2f}"


def model_cause_lines() -> list[str]:
    """The model rows of docs/driveby.md's table 'Where the survey's bias comes from'."""
    cells = {"displacement": [], "acceleration": [], "damped": []}
    for f, half_wave, half_waves in CAUSES.values():
        shape, band = sine_shape(half_wave, half_waves), (f / 1.25, f * 1.25)
        displacement = []
        for c in speed_factors(11):
            t = np.arange(int(half_wave * half_waves / (10.0 * c) * FS)) / FS
            displacement.append((np.sin(np.pi * 10.0 * c * t / half_wave) * np.cos(2 * np.pi * f * t + 0.3), None, 0))
        cells["displacement"].append(_bias(displacement, f, band, shape, matched=False))
        cells["acceleration"].append(_bias(survey(f, 10.0, shape), f, band, shape))
        cells["damped"].append(_bias(survey(f, 10.0, shape, zeta=0.02), f, band, shape))
    names = {"displacement": "model: the displacement sin(pi v t / L_k) cos(2 pi f t), no noise",
             "acceleration": "model: its acceleration (`split.moving_mode`), no noise",
             "damped": "model: the acceleration with 2 % damping, no noise"}  # fmt: skip
    return [f"| {names[k]} | {' | '.join(v)} |" for k, v in cells.items()]


def test_docs_quote_where_the_bias_comes_from():
    # the model rows of the table in docs/driveby.md, 'The matched survey', made again
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "driveby.md").read_text()
    for line in model_cause_lines():
        assert line in text, line


def simulated_cause_lines() -> list[str]:
    """The simulated rows of the same table: the survey about 10 m/s of the study's car without
    sensor noise, the plain survey's and the matched stack's mode-1 error [%]."""
    from pathlib import Path

    from scenarios.driveby.bridges import study_bridge, user_bridge
    from scenarios.driveby.study import DriveBySettings, survey_passes, survey_road
    from scenarios.driveby.survey import survey_rows

    root = Path(__file__).resolve().parents[1]
    bridges = [study_bridge("beam"), user_bridge(root / "docs" / "driveby" / "girder_30_30.py")]
    settings = DriveBySettings(noise_psd=0.0)
    names = {"smooth": "simulated: the car, no sensor noise, smooth road",
             "A": "simulated: the car, no sensor noise, class A (roughness sample 0)"}  # fmt: skip
    lines = []
    for road, name in names.items():
        cells = []
        for b in bridges:
            passes = survey_passes(b, survey_road(road, 0, b, 10.0), 0, 10.0, False, "two_axle_car", settings)
            rows = {r["method"]: r for r in survey_rows(passes, b, settings) if r["mode"] == 1}
            cells.append(" / ".join(f"{100 * rows[m]['error [-]']:+.2f}" for m in ("survey", MATCHED_METHOD)))
        lines.append(f"| {name} | {' | '.join(cells)} |")
    return lines


@pytest.mark.slow  # 22 crossings of the engine, some 20 s
def test_docs_quote_the_simulated_bias():
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "driveby.md").read_text()
    for line in simulated_cause_lines():
        assert line in text, line


def test_docs_numbers_of_the_matched_survey():
    # the numbers docs/driveby.md ("The matched survey") quotes from the committed study and the
    # committed fresh-road run
    import collections
    from pathlib import Path

    from scenarios.driveby.reach import REACH_FLOATS, read_rows
    from scenarios.driveby.report import read_csv

    root = Path(__file__).resolve().parents[1]
    rows = [r for r in read_csv(root / "docs" / "driveby" / "driveby.csv") if r["method"] == MATCHED_METHOD]
    trusted = [r for r in rows if r["flag"] == "ok"]
    assert (len(rows), len(trusted)) == (200, 132)
    assert max(abs(r["error [-]"]) for r in trusted) <= 0.05  # none of them more than 5 % off
    assert max(abs(r["error [-]"]) for r in trusted if r["mode"] == 1) < 0.018  # mode 1 within 1.8 %
    smooth = [r for r in trusted if r["mode"] == 1 and r["road"] == "smooth" and r["speed [m/s]"] <= 5]
    assert max(abs(r["error [-]"]) for r in smooth) < 0.006  # within 0.6 % where trusted
    fast = [r for r in trusted if r["mode"] == 1 and r["speed [m/s]"] >= 15]
    assert max(abs(r["error [-]"]) for r in fast) < 0.015  # 15 and 20 m/s: within 1.5 %
    fresh = [r for r in read_rows(root / "docs" / "driveby-floor" / "reach.csv", REACH_FLOATS)
             if r["method"] == MATCHED_METHOD]  # fmt: skip
    ok = [r for r in fresh if r["flag"] == "ok"]
    assert (len(fresh), len(ok)) == (90, 77)
    assert max(abs(r["error [-]"]) for r in fresh) < 0.028 + 5e-4  # 2.8 % worst, the flags set aside
    at_10 = collections.Counter(r["flag"] for r in fresh if r["speed [m/s]"] == 10.0)
    assert at_10 == {"ok": 20, "spread": 5, "snr+spread": 3, "snr": 2}
    assert max(abs(r["error [-]"]) for r in trusted) == pytest.approx(0.028, abs=5e-4)  # the largest 2.8 %, mode 2


def _spread_benchmark():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / "driveby_spread.py"
    spec = importlib.util.spec_from_file_location("driveby_spread", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_docs_quote_the_spread_choice():
    # docs/driveby-spread/spread.md is what benchmarks/driveby_spread.py writes from its spread.csv,
    # and docs/driveby.md quotes its table; the bootstrap's coverage and the wrong answers it lets
    # through, counted again here from the CSV
    from pathlib import Path

    from scipy.stats import t as student

    from scenarios.driveby.reach import read_rows

    root = Path(__file__).resolve().parents[1]
    bench = _spread_benchmark()
    floats = tuple(c for c in bench.COLUMNS if c.endswith("]"))
    rows = read_rows(root / "docs" / "driveby-spread" / "spread.csv", floats)
    lines = bench.summary_lines(rows)
    generated = (root / "docs" / "driveby-spread" / "spread.md").read_text()
    doc = (root / "docs" / "driveby.md").read_text()
    quoted = doc[doc.index("<!-- spread-choice -->") : doc.index("<!-- end spread-choice -->")]
    for line in lines:
        assert line in generated and line in quoted, line
    t = student.ppf(0.975, 10)
    right = [r for r in rows if r["kind"] == "right"]
    assert len(right) == 180 and sum(r["kind"] == "wrong" for r in rows) == 126
    covered = np.mean([abs(r["error [-]"]) <= t * r["se_bootstrap [-]"] for r in right])
    assert round(covered, 2) == 0.96
    wrong = [r for r in rows if r["kind"] == "wrong" and r["other_flags"] == "ok"]
    assert [r for r in wrong if t * r["se_bootstrap [-]"] <= 0.05] == []
    # the two the passes' own peaks' test lets through: the truck's at 2 m/s on the paper bridge
    through = [r for r in wrong if t * r["se_own_peaks [-]"] <= 0.05]
    assert {(r["bridge"], r["sensor"], r["speed [m/s]"]) for r in through} == {("paper", "two_axle_truck", 2.0)}
    assert sorted(round(100 * r["error [-]"]) for r in through) == [-32, -26]
    # the check on other fresh roads afterwards (samples 4-6), and the numbers the docs quote from it
    other = read_rows(root / "docs" / "driveby-spread" / "spread_4-5-6.csv", floats)
    lines = bench.summary_lines(other)
    generated = (root / "docs" / "driveby-spread" / "spread_4-5-6.md").read_text()
    assert all(line in generated for line in lines)
    assert "| bootstrap | 0.97 | 0.96 | 1 of 60 / 2 of 60 / 14 of 60 | 111 of 126 | 1 |" in lines
    assert "| own_peaks | 0.96 | 0.95 | 2 of 60 / 3 of 60 / 9 of 60 | 106 of 126 | 2 |" in lines
    (late,) = [
        r for r in other if r["kind"] == "wrong" and r["other_flags"] == "ok" and t * r["se_bootstrap [-]"] <= 0.05
    ]
    assert (late["bridge"], late["sensor"], late["speed [m/s]"]) == ("paper", "two_axle_truck", 2.0)


def test_matched_refuses_records_off_the_shape_and_bad_bands():
    # the spline is not extrapolated past the shape's table, lengths must agree, and a band must be
    # (low, high) holding frequencies of the stack: each a ValueError naming the field
    shape = sine_shape(25.0, 1)
    x, position = moving_record(2.52, 10.0, shape)
    with pytest.raises(ValueError, match="position: the sensor's positions"):
        matched_power(x, FS, position + 5.0, 10.0, shape)
    with pytest.raises(ValueError, match="position must have shape"):
        matched_power(x, FS, position[:-1], 10.0, shape)
    records = [(x, position, 10.0)]
    with pytest.raises(ValueError, match="band must be"):
        identify_matched(records, FS, (3.0, 2.0), shape, warn=False)
    with pytest.raises(ValueError, match="band"):
        identify_matched(records, FS, (2.5, 2.5001), shape, warn=False)


@pytest.mark.slow  # a survey of 11 crossings of beam40 (3 s) and 300 noise-only stacks (6 s)
def test_docs_numbers_of_beam40_s_snr_at_10_m_s():
    # docs/driveby.md, The matched survey, "What it gives": the study's class A survey of beam40
    # at 10 m/s (roughness sample 0, its road as the study makes it) and pure noise through the
    # same stack and geometry
    import warnings

    from scenarios.driveby.identify import search_bands
    from scenarios.driveby.outliers import effective_passes
    from scenarios.driveby.study import DriveBySettings, survey_passes, survey_road

    settings = DriveBySettings(bridges=("beam40",))
    (bridge,) = settings.study_bridges()
    band, shape = search_bands(bridge.true_hz, settings.band_width)[0], bridge.path_shapes[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        passes = survey_passes(bridge, survey_road("A", 0, bridge, min(settings.speeds)), 0, 10.0, False,
                               "two_axle_car", settings)  # fmt: skip
    records = [(p.signals["residual"][0][:, 0], p.residual_x, p.speed) for p in passes]
    found = identify_matched(records, passes[0].fs, band, shape, warn=False)
    assert found.flags == ("snr",) and round(100 * (found.frequency / bridge.true_hz[0] - 1), 2) == 0.50
    f, _, each, _ = matched_stack(records, passes[0].fs, band, shape)
    inside = (f >= band[0]) & (f <= band[1])
    passes_ = effective_passes([np.median(e[inside]) for e in each])
    bins = (band[1] - band[0]) * min(len(x) for x, _, _ in records) / passes[0].fs
    assert (round(found.snr, 2), round(passes_, 1), round(bins, 1)) == (1.95, 10.4, 2.4)
    assert round(snr_threshold(bins, settings.outlier_level, passes_), 2) == 2.16
    rng = np.random.default_rng(11)
    noise = []
    for _ in range(300):
        stack = []
        for c in speed_factors(11):
            t = np.arange(int(shape[0][-1] / (10.0 * c) * passes[0].fs)) / passes[0].fs
            stack.append((rng.standard_normal(len(t)), 10.0 * c * t, 10.0 * c))
        noise.append(identify_matched(stack, passes[0].fs, band, shape, warn=False).snr)
    assert round(float(np.percentile(noise, 99)), 2) == 1.45
