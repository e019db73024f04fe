"""Drive-by quality flags that fire where the answer is not to be trusted, and only there
(scenarios.driveby.quality, .uncertainty, .split): each changed flag fires on a constructed
wrong case and stays quiet on a constructed right one."""

from __future__ import annotations

import numpy as np
import pytest

from scenarios.driveby.identify import amplitude_spectrum, pick_peak
from scenarios.driveby.methods import identify_average, identify_flagged
from scenarios.driveby.quality import Identification, peak_flags, spread_flags
from scenarios.driveby.runs import _blind
from scenarios.driveby.split import moving_mode
from scenarios.driveby.uncertainty import PEAK_KAPPA, frequency_uncertainty, peak_uncertainty_factor

FS = 100.0  # [Hz]


def test_peak_uncertainty_factor_closed_forms():
    # no window, constant amplitude: the Cramer-Rao bound itself (Rife & Boorstyn 1974),
    # sqrt(3/2) / (pi s T); Hann: int w u^2 = 1/24 - 1/(4 pi^2), int w^2 u^2 = 1/32 - 1/(4 pi^2)
    # + 1/(64 pi^2), int w^2 = 3/8 (w = cos^2(pi u), u in [-1/2, 1/2]); 1e-6: the trapezoid rule
    assert peak_uncertainty_factor(window="boxcar") == pytest.approx(np.sqrt(1.5), rel=1e-6)
    i1, i2 = 1 / 24 - 1 / (4 * np.pi**2), 1 / 32 - 1 / (4 * np.pi**2) + 1 / (64 * np.pi**2)
    hann = 0.5 * np.sqrt(0.25 * i2 / (2 * 0.375 * i1**2))
    assert peak_uncertainty_factor() == pytest.approx(hann, rel=1e-6)
    # the half-sine envelope spends part of the record at low amplitude: 2.01 (docs/driveby.md)
    assert PEAK_KAPPA > hann and PEAK_KAPPA == pytest.approx(2.01, abs=0.005)


def test_peak_uncertainty_factor_of_an_asymmetric_envelope_is_about_its_centroid():
    # a ramp a = t seen by the matched window: the Cramer-Rao bound with unknown phase takes
    # int a^2 (t - t_bar)^2 = 1/80 about t_bar = 3/4 (Kay 1993, ch. 3), so kappa = 1/2 sqrt((1/3) /
    # (2 / 80)) = 1/2 sqrt(40/3); about the record's middle it would be 1/2 sqrt(5) = 1.12, a
    # stated uncertainty 1.6 times too small; 1e-6: the trapezoid rule
    ramp = peak_uncertainty_factor(lambda t: t, window="matched")
    assert ramp == pytest.approx(0.5 * np.sqrt(40 / 3), rel=1e-6)
    # a symmetric envelope's centroid is the middle: the one half-wave's closed form holds
    one = peak_uncertainty_factor(lambda t: np.sin(np.pi * t), window="matched")
    assert one == pytest.approx(0.5 * np.sqrt(6 * np.pi**2 / (np.pi**2 - 6)), rel=1e-6)


def test_frequency_uncertainty_matches_a_monte_carlo_of_the_peak_picking():
    # a mode seen through one half-wave (2.5 Hz, 5 s) in white noise: the standard deviation of
    # identify's own peak picking over 300 noise seeds against the formula from each record's
    # peak-to-median ratio; 15 %: the sampling error of a standard deviation from 300 draws is
    # 4 %, and the ratio's median is itself a noisy estimate of the background
    rng = np.random.default_rng(3)
    t = np.arange(0, 5.0, 1 / FS)
    clean = np.sin(np.pi * t / 5.0) * np.cos(2 * np.pi * 2.5 * t)
    found, predicted = [], []
    for _ in range(300):
        x = clean + 1.0 * rng.standard_normal(len(t))
        f, a = amplitude_spectrum(x, FS)
        f_id = pick_peak(f, a, (2.0, 3.0))
        snr, _ = peak_flags(f, a, (2.0, 3.0), f_id, False, 1 / 5.0)
        found.append(f_id)
        predicted.append(frequency_uncertainty(snr, 5.0))
    assert np.std(found) == pytest.approx(np.median(predicted), rel=0.15)


def test_imprecise_fires_where_the_noise_moves_the_peak_beyond_the_tolerance():
    # wrong case: a weak mode in a 4 s record, over 400 seeds; some answers are more than 5 % off,
    # and among the unflagged ones at most 5 % are (the budget is a 95 % bound; measured 3.3 %,
    # with 77 % flagged, all of them by "snr", the outlier test of scenarios.driveby.outliers).
    # Right case: the same mode four times stronger, every answer within 5 % (measured 2 % at
    # worst), no flag.
    rng = np.random.default_rng(5)
    t = np.arange(0, 4.0, 1 / FS)
    mode = np.sin(np.pi * t / 4.0) * np.cos(2 * np.pi * 2.0 * t)
    for scale, wrong in ((2.0, True), (0.5, False)):
        errors, flagged = [], []
        for _ in range(400):
            (ident,) = identify_flagged(mode + scale * rng.standard_normal(len(t)), FS, [(1.6, 2.5)], warn=False)
            errors.append(abs(ident.frequency / 2.0 - 1))
            flagged.append(not ident.trusted)
        errors, flagged = np.array(errors), np.array(flagged)
        if wrong:
            assert np.any(errors > 0.05) and np.mean(errors[~flagged] > 0.05) <= 0.05
            assert np.mean(flagged) > np.mean(errors > 0.05)
        else:
            assert errors.max() < 0.05 and not flagged.any()


def test_split_fires_on_a_fast_crossing_and_not_on_a_slow_one():
    # the model record of a 2.5 Hz mode seen from a vehicle crossing one 25 m half-wave: at
    # 20 m/s (split 0.4 Hz, 16 % of f) the upper line outweighs the lower and the peak sits more
    # than 5 % above f: flagged "split"; at 2 m/s (split 0.04 Hz) the peak is within 1 %: quiet
    for speed, wrong in ((20.0, True), (2.0, False)):
        split = speed / (2 * 25.0)
        x = moving_mode(2.5, split, 25.0 / speed, FS)
        (ident,) = identify_flagged(x, FS, [(2.0, 3.2)], splits=[split], warn=False)
        assert (abs(ident.frequency / 2.5 - 1) > 0.05) == wrong
        assert ident.flags == (("split",) if wrong else ())


def test_split_fires_where_the_shape_changes_sign():
    # two half-waves along the path (a 10 Hz mode, 12.5 m half-waves at 15 m/s, split 0.6 Hz):
    # the spectrum has a dip at f and the peak is on a line, 6 % off: flagged; a tolerance of
    # 10 % accepts it
    split, duration = 15.0 / (2 * 12.5), 25.0 / 15.0
    x = moving_mode(10.0, split, duration, FS)
    (ident,) = identify_flagged(x, FS, [(8.0, 12.5)], splits=[split], warn=False)
    assert abs(ident.frequency / 10.0 - 1) > 0.05 and ident.flags == ("split",)
    (loose,) = identify_flagged(x, FS, [(8.0, 12.5)], splits=[split], warn=False, tolerance=0.10)
    assert loose.trusted


def _randomly_forced_mode(rng, fs, f=2.98, zeta=0.007, split=5.0 / 60, duration=12.0, noise=0.05):
    """Acceleration seen from a vehicle crossing two half-waves (the girder's mode 1, 2 x 30 m at
    5 m/s) of a mode its own random axle load drives from rest: the mode's equation integrated
    exactly for a force constant over each step (an independent implementation), plus white
    sensor noise of ``noise`` times the record's RMS."""
    from scipy import signal as sps

    t = np.arange(int(duration * fs)) / fs
    shape = np.sin(2 * np.pi * split * t)
    w, dt = 2 * np.pi * f, 1 / fs
    wd, d = w * np.sqrt(1 - zeta**2), np.exp(-zeta * w * dt)
    force = rng.standard_normal(t.size) * shape  # the load acts where the vehicle is
    q = sps.lfilter([0, dt * d * np.sin(wd * dt) / wd], [1, -2 * d * np.cos(wd * dt), d * d], force)
    acc = np.gradient(np.gradient(shape * q, dt), dt)
    return acc + noise * acc.std() * rng.standard_normal(t.size)


def test_split_fires_where_the_mode_s_two_lines_compete(monkeypatch):
    # a mode seen through two half-waves is two resolved lines f -+ s; the free vibration lifts
    # the upper one (the split model: +3.0 %, trusted), but a mode driven along the crossing
    # (the vehicle's axle loads on a rough road) gets the two lines' heights afresh each pass,
    # and the peak sits on either: 5 of 60 forced records are more than 5 % off (fixed seeds).
    # None of them is trusted; without the rival line in the error budget two of them were
    import scenarios.driveby.methods as methods

    band, split, fs = [(2.235, 3.725)], 5.0 / 60, 50.0  # [Hz]: the study's band, the split, a rate

    def silent_and_wrong():
        rng = np.random.default_rng(0)
        records = [_randomly_forced_mode(rng, fs) for _ in range(60)]
        found = [identify_flagged(x, fs, band, splits=[split], warn=False)[0] for x in records]
        wrong = [abs(i.frequency / 2.98 - 1) > 0.05 for i in found]
        return sum(w and i.trusted for w, i in zip(wrong, found, strict=True)), sum(wrong)

    assert silent_and_wrong() == (0, 5)
    monkeypatch.setattr(methods, "rival_line", lambda *args: 0.0)
    assert silent_and_wrong() == (2, 5)
    free = moving_mode(2.98, split, 12.0, fs)
    noisy = free + 0.05 * free.std() * np.random.default_rng(1).standard_normal(free.size)
    (ident,) = identify_flagged(noisy, fs, band, splits=[split], warn=False)
    assert ident.trusted and 0.02 < ident.frequency / 2.98 - 1 < 0.04  # the split model's 3.0 %


def test_spread_fires_on_passes_that_disagree_beyond_the_tolerance():
    def passes(*f):
        return [Identification(x, 10.0) for x in f]

    assert spread_flags(passes(2.0, 2.3, 2.1))  # 14 % apart: one of them is off
    assert not spread_flags(passes(2.0, 2.05, 1.98))  # 3.5 %: within the accepted 5 %
    assert spread_flags(passes(2.0, float("nan"), 2.01))  # a pass that does not find the mode
    assert not spread_flags(passes(2.0, 2.09), tolerance=0.05) and spread_flags(passes(2.0, 2.11), tolerance=0.05)
    t = np.arange(0, 10, 1 / FS)
    envelope = np.sin(np.pi * t / 10)
    (found,) = identify_average(
        [envelope * np.sin(2 * np.pi * f * t) for f in (2.0, 2.3)], FS, [(1.5, 2.8)], warn=False
    )
    assert "spread" in found.flags
    # the averaged spectrum is weighed by the passes' standard error (Student's t): four passes
    # within 1 % vouch for their mean, two passes 1 % apart do not (t = 12.7 with one degree of
    # freedom: 6.3 %), and nine passes spread over 6 % vouch for it within 1.6 %
    for freqs, spread in (((2.0, 2.01, 2.02, 2.005), False), ((2.0, 2.02), True), (np.linspace(1.94, 2.06, 9), False)):
        (avg,) = identify_average([envelope * np.sin(2 * np.pi * f * t) for f in freqs], FS, [(1.5, 2.8)], warn=False)
        assert ("spread" in avg.flags) == spread


def test_blind_at_the_design_frequency():
    # a residual with a 0.6 s lag is blind at 10 Hz (f tau = 6): a peak found at 10.6 Hz (where
    # the residual keeps 1.8 of the mode) is not the mode's, and is flagged; at 2.52 Hz it is not
    lag = (2.7, 4.5)  # spacing [m], speed [m/s]: tau = 0.6 s
    (high,) = _blind([Identification(10.6, 10.0)], lag, [10.0])
    (low,) = _blind([Identification(2.6, 10.0)], lag, [2.52])
    assert high.flags == ("blind",) and low.trusted


def test_committed_study_smooth_road_numbers():
    # the numbers docs/driveby.md quotes from the committed study's smooth road up to 5 m/s
    # (mode 1, alone; scenarios.driveby.summary.smooth_bounds), and the split's upward bias at 10 m/s
    from pathlib import Path

    from scenarios.driveby.report import read_csv
    from scenarios.driveby.summary import select, smooth_bounds

    rows = read_csv(Path(__file__).resolve().parents[1] / "docs" / "driveby" / "driveby.csv")
    single = ("body", "contact", "residual")
    for bridge in ("paper", "girder_30_30"):  # the worst single-pass answer of each method: 12-24 %
        worst = [w for (sig, met, _), (w, *_) in smooth_bounds(rows, bridge).items()
                 if met not in ("peak-average", "survey", "matched")]  # fmt: skip
        found = [w for w in worst if np.isfinite(w)]  # SSI-COV finds none on some
        assert len(found) >= 4 and 0.12 < min(found) and max(found) < 0.245
    peak = [b for br in ("beam", "beam40") for (sig, met, _), (*_, b) in smooth_bounds(rows, br).items()
            if met == "peak" and sig in single]  # fmt: skip
    assert 0.006 < min(peak) and max(peak) < 0.0105  # 0.6-1.0 %
    fdd = [smooth_bounds(rows, br)[("contact", "fdd", "two_axle_car")][3] for br in ("beam", "beam40")]
    assert 0.014 < min(fdd) and max(fdd) < 0.0225  # 1.4-2.2 %
    fast = select(rows, bridge="beam", road="smooth", mode=1, traffic=False, method="peak", signal=single[1:])
    errors = [r["error [-]"] for r in fast if r["speed [m/s]"] == 10.0]
    assert 0.01 <= min(errors) and max(errors) <= 0.025  # 1-2.5 % high at 10 m/s


def test_the_average_s_split_model_over_distinct_speeds():
    # eleven passes of the girder's mode 1 (2.98 Hz, two 30 m half-waves) at 1-3 m/s: their
    # model records averaged as the passes are put the peak 0.90 % high, less than one pass at
    # the nominal 2 m/s (1.22 %) or at the fastest 3 m/s (1.82 %): the lines move with the speed,
    # f stays (measured; 0.005 %: the parabola on the 0.005 Hz grid)
    from scenarios.driveby.methods import METHODS, _model_pick, average_split_bias
    from scenarios.driveby.split import split_bias
    from scenarios.driveby.study import speed_factors

    fs, f, band = 50.0, 2.98, (2.235, 3.725)
    speeds = [2.0 * k for k in speed_factors(11)]
    averaged = average_split_bias(band, f, [v / 60 for v in speeds], [60 / v for v in speeds], fs)
    pick = _model_pick(METHODS["peak"], [band], band)
    one, fastest = split_bias(pick, f, 2.0 / 60, 30.0, fs), split_bias(pick, f, 3.0 / 60, 20.0, fs)
    assert [round(100 * b / f, 2) for b in (averaged, one, fastest)] == pytest.approx([0.90, 1.22, 1.82], abs=0.005)


def test_blind_of_an_average_is_its_passes_root_mean_square_gain():
    # the residual's gain 2 abs(sin(pi f tau)) at a 2.98 Hz mode with the car's 2.7 m axles: at
    # 2 m/s (f tau = 4.02) the pass is blind (0.14), at 1.8 and 2.2 m/s it is not (1.99, 1.76);
    # the average of the three keeps the root mean square of their gains, above 0.5: not blind
    from scenarios.driveby.residual import blind_factor
    from scenarios.driveby.runs import blind_average

    lags = [(2.7, v) for v in (2.0, 1.8, 2.2)]
    gains = [blind_factor(2.98, *lag) for lag in lags]
    assert gains[0] < 0.5 < min(gains[1:])
    (found,) = blind_average([Identification(2.98, 10.0)], lags, [2.98])
    assert np.sqrt(np.mean(np.square(gains))) > 0.5 and found.trusted
    (alone,) = blind_average([Identification(2.98, 10.0)], lags[:1], [2.98])
    assert alone.flags == ("blind",)


def test_stack_spread_refuses_too_few_draws_and_a_band_without_frequencies():
    from scenarios.driveby.matched import stack_spread

    f = np.linspace(0.0, 5.0, 51)
    each = np.ones((3, f.size))
    with pytest.raises(ValueError, match="draws"):
        stack_spread(f, each, (1.0, 2.0), draws=1)  # one draw has no standard deviation
    with pytest.raises(ValueError, match="holds none of the frequencies"):
        stack_spread(f, each, (7.0, 8.0))
    assert np.isnan(stack_spread(f, each[:1], (1.0, 2.0)))  # one pass: nothing to resample
