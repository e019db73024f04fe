"""Drive-by methods that remove the road (scenarios.driveby): the two-point residual, SSI-COV,
the quality flags and their warning, damage and its location, a user's bridge file."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.linalg import expm

from bridge_ffrf import beam_bridge, reduce_bridge
from scenarios.driveby import SensorNoise, amplitude_spectrum, measure, search_bands
from scenarios.driveby.bridges import BEAM, beam_model, damaged_beam, from_modal, user_bridge
from scenarios.driveby.damage import ZONE, energy_share, locate
from scenarios.driveby.methods import identify_average, identify_flagged
from scenarios.driveby.passes import crossing, make_road, road_under_tyres, run_pass
from scenarios.driveby.quality import Identification, UntrustedIdentification, warn_untrusted
from scenarios.driveby.residual import advance, blind_factor, pairs_on_track
from scenarios.driveby.runs import pass_signals
from scenarios.driveby.sensors import sensor_vehicle
from scenarios.driveby.ssi import ssi_cov

L = BEAM["span"]


def two_axle_pass(modal, road_name, speed=2.0, noise=None, step=2e-3):
    bridge = from_modal("b", modal)
    road = make_road(road_name, 0, bridge, speed)
    sc = crossing(bridge, "two_axle_car", speed, road, None, step)
    record = measure(run_pass(sc), sc, "sensor", noise=noise, margin=0.5)
    return pass_signals(record, road_under_tyres(road, record, sc), 25.0), bridge


def test_residual_of_two_axles_on_a_rigid_bridge_is_free_of_the_road():
    # a class A road and a bridge 1000 times stiffer (bending modes 80 and 320 Hz, far above the
    # band; a 1 ms step keeps both below Nyquist): the contact point is the road's, and the
    # front-minus-lagged-rear residual has no road left
    stiff = reduce_bridge(beam_bridge([L], 1000 * BEAM["EI"], BEAM["mass_per_length"], 20, width=8.0), n_modes=2)
    signals, _ = two_axle_pass(stiff, "A", step=1e-3)
    fs = signals.fs
    f, contact = amplitude_spectrum(signals.signals["contact"][0][:, 0], fs)
    _, residual = amplitude_spectrum(signals.signals["residual"][0][:, 0], fs)
    band = (f > 1.5) & (f < 4.0)  # about the study beam's first bending frequency 2.5 Hz
    # 1e-3 of the contact point's: measured 6e-6, the integrator's error on the two axles' paths
    assert residual[band].max() < 1e-3 * contact[band].max()
    # and so does its road-only part (from the profile under the tyres), away from the ends' tapers
    road_res, road_contact = signals.signals["residual"][1][:, 0], signals.signals["contact"][1][:, 0]
    inner = slice(len(road_res) // 10, -len(road_res) // 10)
    assert np.std(road_res[inner]) < 1e-3 * np.std(road_contact)  # measured 4e-6


def test_residual_keeps_the_bridge_on_a_rough_road():
    # the study's beam, class A, 10 m/s: the single contact point's peak is the road's, the
    # residual's is the bridge's (2 %: the median target) and trusted: its error budget
    # (the split's bias, about 2 %, and the noise's) is within the accepted 5 %
    modal = reduce_bridge(beam_model("beam"), n_modes=6)
    signals, bridge = two_axle_pass(modal, "A", speed=10.0, noise=SensorNoise(seed=1))
    bands = search_bands(bridge.true_hz)
    (contact, _) = identify_flagged(*signals.signals["contact"][:1], signals.fs, bands, warn=False)
    splits = [10.0 / (2 * lk) for lk in bridge.half_waves]
    (residual, _) = identify_flagged(signals.signals["residual"][0], signals.fs, bands, warn=False, splits=splits)
    assert residual.trusted and residual.frequency == pytest.approx(bridge.true_hz[0], rel=0.02)
    assert not contact.trusted or abs(contact.frequency / bridge.true_hz[0] - 1) > 0.05


def test_advance_shifts_by_a_fraction_of_a_sample_exactly():
    fs, f, lag = 100.0, 2.3, 0.1234  # 12.34 samples
    t = np.arange(0, 20, 1 / fs)
    n = len(t)

    def signal(k):  # a Hann-windowed sine at (fractional) sample k: smooth, zero at the ends
        return np.sin(2 * np.pi * f * k / fs) * (0.5 - 0.5 * np.cos(2 * np.pi * k / (n - 1)))

    k = np.arange(n)
    y = advance(signal(k), fs, lag)
    inner = slice(100, -200)
    # 1e-6 of the amplitude: the phase shift is exact for a band-limited record (measured 1e-10)
    assert np.abs(y[inner] - signal(k + lag * fs)[inner]).max() < 1e-6
    assert blind_factor(1.0, 2.0, 2.0) == pytest.approx(0.0, abs=1e-12)  # one period per lag: blind
    assert blind_factor(0.5, 2.0, 2.0) == pytest.approx(2.0)  # half a period: doubled


def test_pairs_on_track_of_the_two_axle_car():
    model = sensor_vehicle("two_axle_car").model()
    assert pairs_on_track(model) == [(0, 2, 2.7), (1, 3, 2.7)]  # front-rear on each side, the wheelbase
    assert pairs_on_track(sensor_vehicle("trailer").model()) == []


def two_mode_record(seconds=600.0, fs=50.0, seed=0):
    """Two modes (2.0 Hz 2 %, 5.0 Hz 3 %) under white noise, seen by two channels, 5 % noise."""
    f, z = np.array([2.0, 5.0]), np.array([0.02, 0.03])
    shapes = np.array([[1.0, 0.6], [0.8, -1.0]])
    rng = np.random.default_rng(seed)
    n = int(seconds * fs)
    q = np.zeros((n, 2))
    for k in range(2):
        w = 2 * np.pi * f[k]
        A = expm(np.array([[0.0, 1.0], [-w * w, -2 * z[k] * w]]) / fs)  # exact discrete modal oscillator
        x, e = np.zeros(2), rng.standard_normal(n)
        for j in range(n):
            x = A @ x + np.array([0.0, e[j]])
            q[j, k] = x[0]
    y = q @ shapes.T
    return y + 0.05 * y.std() * rng.standard_normal(y.shape), fs, f, z


def test_ssi_cov_recovers_a_known_two_mode_system():
    # Peeters & De Roeck (1999): frequencies within 1 % and damping within 10 % (the issue's
    # bounds; measured 0.3 % and 4 %: a 600 s record holds 1200 cycles of the first mode)
    y, fs, f, z = two_mode_record()
    found = ssi_cov(y, fs, [(1.5, 3.0), (4.0, 6.0)], max_order=20, block_rows=40)
    for (f_id, z_id, count), f_true, z_true in zip(found, f, z, strict=True):
        assert count >= 3  # a stable column in the diagram, not one pole
        assert f_id == pytest.approx(f_true, rel=0.01)
        assert z_id == pytest.approx(z_true, rel=0.10)


def test_flags_and_the_warning():
    fs, t = 100.0, np.arange(0, 10, 0.01)
    clean = np.sin(2 * np.pi * 2.0 * t)
    (ident,) = identify_flagged(clean, fs, [(1.5, 2.5)])  # a clean peak: no flag, no warning
    assert ident.trusted and ident.frequency == pytest.approx(2.0, abs=0.01)
    (edge,) = identify_flagged(clean, fs, [(2.02, 2.15)], warn=False)  # on the main lobe's slope
    assert "edge" in edge.flags
    (vehicle,) = identify_flagged(clean, fs, [(1.5, 2.5)], vehicle_hz=(2.05,), warn=False)
    assert vehicle.flags == ("vehicle",)  # within 1 / T = 0.1 Hz of the vehicle's frequency
    (road,) = identify_flagged(clean, fs, [(1.5, 2.5)], road=0.8 * clean, warn=False)
    assert road.flags == ("road",)  # the road alone explains 80 % of the peak
    with pytest.warns(UntrustedIdentification, match=r"mode 1 at 2 Hz \(vehicle\)"):
        warn_untrusted([vehicle])
    with pytest.raises(ValueError, match=r"Identification\.flags: unknown flag 'bad'"):
        Identification(1.0, 1.0, ("bad",))


def test_average_flags_passes_that_disagree():
    fs, t = 100.0, np.arange(0, 10, 0.01)
    passes = [np.sin(2 * np.pi * f * t) for f in (2.0, 2.3)]  # 0.3 Hz apart, resolution 0.1 Hz
    with pytest.warns(UntrustedIdentification, match="spread"):
        (found,) = identify_average(passes, fs, [(1.5, 2.8)])
    assert "spread" in found.flags
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        (same,) = identify_average([passes[0], passes[0]], fs, [(1.5, 2.8)])
    assert same.trusted and same.frequency == pytest.approx(2.0, abs=0.01)


def test_damaged_beam_drop_obeys_rayleigh_and_locates():
    # Rayleigh's quotient with the sound mode shape bounds the damaged frequency from above:
    # f_d / f_s <= sqrt(1 - loss * share_n) (share_n: mode n's strain energy in the zone);
    # the bound is first order in the loss, so it is close (1 %) for a 20 % loss
    sound = from_modal("s", reduce_bridge(beam_model("beam"), n_modes=6)).true_hz
    damaged = from_modal("d", reduce_bridge(beam_model("beam", 0.2, ZONE), n_modes=6)).true_hz
    centre, length = np.mean(ZONE), ZONE[1] - ZONE[0]
    drops = []
    for n in (1, 2):
        bound = np.sqrt(1 - 0.2 * energy_share(n, centre, length))
        ratio = damaged[n - 1] / sound[n - 1]
        assert ratio <= bound + 1e-4 and ratio == pytest.approx(bound, rel=0.01)
        drops.append(1 - ratio)
    # Cawley & Adams (1979): the ratio of the drops places the zone; within L / 8 (the bound)
    assert abs(locate(*drops, length) - centre) < L / 8


def test_damaged_beam_refuses_a_zone_without_elements():
    with pytest.raises(ValueError, match=r"damaged_beam\.zone .* holds no element"):
        damaged_beam(beam_model("beam"), 0.2, (30.0, 40.0))


def test_user_bridge_file(tmp_path):
    spec = tmp_path / "my_beam.py"
    spec.write_text(
        "from bridge_ffrf import beam_bridge\nbridge = beam_bridge([25.0], 4.8125e9, 4800.0, 40, width=8.0)\n"
    )
    mine = user_bridge(spec)
    assert mine.name == "my_beam" and mine.sensor_lane is None
    study = from_modal("beam", reduce_bridge(beam_model("beam"), n_modes=6))
    assert mine.true_hz == pytest.approx(study.true_hz, rel=1e-9)  # the same beam, the same modes
    (tmp_path / "empty.py").write_text("x = 1\n")
    with pytest.raises(ValueError, match=r"must define 'bridge'"):
        user_bridge(tmp_path / "empty.py")


def test_half_wave_lengths():
    """A simply supported span's mode k has half-waves L / k; a two-span continuous beam's first
    mode (antisymmetric) one per span (the flag itself: tests/test_driveby_flags.py)."""
    from scenarios.driveby.bridges import half_wave_lengths

    single = reduce_bridge(beam_bridge([L], BEAM["EI"], BEAM["mass_per_length"], 40, width=8.0), n_modes=3)
    assert half_wave_lengths(single, [0, 1, 2]) == pytest.approx([L, L / 2, L / 3], rel=1e-12)
    two = reduce_bridge(beam_bridge([30.0, 30.0], BEAM["EI"], BEAM["mass_per_length"], 40, width=8.0), n_modes=3)
    assert half_wave_lengths(two, [0]) == pytest.approx([30.0], rel=1e-12)
