"""Drive-by monitoring (scenarios.driveby): the Yang-Lin-Yau closed form, the contact-point
back-calculation, identification, the study's command and its committed outputs, bad input."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from bridge_ffrf import beam_bridge, reduce_bridge
from scenarios import Road, Scenario, VehiclePass, run
from scenarios.driveby import (
    SensorNoise,
    amplitude_spectrum,
    check_duration,
    contact_accelerations,
    identify,
    measure,
    pick_peak,
    search_bands,
    sensor_vehicle,
    yly_frequencies,
    yly_vehicle_acceleration,
)
from scenarios.driveby.bridges import BEAM
from scenarios.driveby.contact import _spectral_filter, lowpass
from scenarios.driveby.report import read_csv
from scenarios.driveby.study import COLUMNS, DriveBySettings

ROOT = Path(__file__).resolve().parents[1]
L, EI, MU = BEAM["span"], BEAM["EI"], BEAM["mass_per_length"]


@pytest.fixture(scope="module")
def undamped_beam():
    """The study's beam without damping (the closed form's beam)."""
    return reduce_bridge(beam_bridge([L], EI, MU, 20, width=8.0), n_modes=6, damping_ratios=(0.0, 0.0), cache=False)


@pytest.fixture(scope="module")
def beam():
    return reduce_bridge(beam_bridge([L], EI, MU, 20, width=8.0), n_modes=6, cache=False)


def crossing(modal, vehicle, speed, road=None):
    sc = Scenario(bridge=modal, road=road or Road.smooth(), passes=[VehiclePass(vehicle, speed=speed, name="s")])
    return sc, run(sc, engine="compiled")


def test_vehicle_spectrum_peaks_at_the_closed_form_frequencies(undamped_beam):
    # Yang, Lin & Yau (2004): a light undamped sprung mass at 2 m/s on the smooth, undamped beam
    vehicle = dataclasses.replace(sensor_vehicle("trailer"), damping=0.0)
    v = 2.0
    sc, r = crossing(undamped_beam, vehicle, v)
    rec = measure(r, sc, "s")
    a, fs, T = rec.accelerations[:, 0], rec.fs, rec.duration
    f_b, f_v = undamped_beam.frequencies_hz[0], vehicle.natural_frequencies_hz()[0]
    nominal = yly_frequencies(f_b, f_v, v, L)
    closed = yly_vehicle_acceleration(rec.time - rec.time[0], vehicle.mass, vehicle.stiffness, v, L, EI, MU, n_modes=3)
    bands = {"driving": (0.0, f_b / 2), "bridge": (f_b / 2, (f_b + f_v) / 2), "vehicle": ((f_b + f_v) / 2, 2 * f_v)}
    for name, band in bands.items():
        window = "boxcar" if name == "driving" else "hann"  # one cycle per record: no taper for the driving term
        f_sim, a_sim = amplitude_spectrum(a, fs, window=window)
        f_cf, a_cf = amplitude_spectrum(closed, fs, window=window)
        peak, peak_cf = pick_peak(f_sim, a_sim, band), pick_peak(f_cf, a_cf, band)
        if name == "bridge":
            # the pair f_b -+ v/(2L) is 1/T apart and shows as one peak between them (identify's docstring)
            assert nominal["bridge_minus"] - 1 / (2 * T) <= peak <= nominal["bridge_plus"] + 1 / (2 * T)
        else:
            assert abs(peak - nominal[name]) <= 1 / T  # within the spectral (Rayleigh) resolution 1/T
        assert abs(peak - peak_cf) <= 1 / T  # the simulated and closed-form spectra peak together
        inside = (f_sim >= band[0]) & (f_sim <= band[1])
        # peak amplitudes agree to 10 %: the closed form neglects the vehicle's inertia on the bridge
        # (mass ratio 2 m_v / (m L) = 0.5 %) and so the coupling that shifts both frequencies by
        # 0.3-0.5 % here, which over the record's 30-40 cycles dephases the components (5 % measured)
        assert a_sim[inside].max() == pytest.approx(a_cf[inside].max(), rel=0.10)


def test_identified_bridge_frequency_within_one_percent(beam):
    # the damped trailer and bridge, sensor noise, contact-point response, peak picking
    vehicle = sensor_vehicle("trailer")
    sc, r = crossing(beam, vehicle, 2.0)
    rec = measure(r, sc, "s", noise=SensorNoise(seed=3), margin=0.5)
    contact = contact_accelerations(rec.model, rec.accelerations, rec.fs)
    (found,) = identify(contact[rec.on_bridge, :1], rec.fs, search_bands(beam.frequencies_hz[:1]), resolution=0.1)
    # 1 %: the requirement; the vehicle's added mass alone lowers the coupled frequency by
    # about 0.25 % (m_v / (m L) at midspan) and the record's resolution is 0.08 Hz (3 %)
    assert found == pytest.approx(beam.frequencies_hz[0], rel=0.01)


@pytest.mark.parametrize("name", ["trailer", "quarter_car", "two_axle_car", "two_axle_truck"])
def test_contact_point_matches_the_simulated_tyre_forces(beam, name):
    # the back-calculation from the vehicle's equations against the engine's contact kernel: the
    # tyre force F = k_t (u_c - u_axle) + c_t (u_c' - u_axle') gives u_c = u_axle + F / (k_t + i w c_t)
    vehicle = sensor_vehicle(name)
    sc, r = crossing(beam, vehicle, 10.0, Road.iso8608("A", seed=1, start=-100.0, length=200.0))
    model, fs = vehicle.model(), 1 / sc.step_size
    Y = np.column_stack([r[f"s.{b}.{d}.displacement"] for b, d in model.coordinates])
    u_c = contact_accelerations(model, Y, fs)  # linear: displacements in, contact displacements out
    inner = slice(int(0.5 * fs), -int(0.5 * fs))
    for j, tyre in enumerate(model.tyres):
        force = r[f"s.{tyre.name}.load"] - r.metadata["static_wheel_loads"][f"s.{tyre.name}"]
        from_force = _spectral_filter(
            force, fs, 25.0, 0.25, lambda f, s, t=tyre: s / (t.stiffness + 2j * np.pi * f * t.damping)
        )
        expected = lowpass(Y @ model.tyre_rows()[j], fs) + from_force
        scale = np.abs(expected[inner]).max()
        # 2e-3 of the largest: Newmark's relative frequency error (w h)^2 / 12 at the 25 Hz low-pass
        # with h = 1 ms (measured 2-4e-4)
        assert np.abs(u_c[inner, j] - expected[inner]).max() < 2e-3 * scale


def test_sprung_mass_contact_point_is_u_plus_m_a_over_k():
    # the closed form of the back-calculation for an undamped sprung mass: A_c = (1 - m w^2 / k) A
    from scenarios.driveby import contact_transfer

    vehicle = dataclasses.replace(sensor_vehicle("trailer"), damping=0.0)
    f = np.array([0.5, 2.0, 7.0])
    H = contact_transfer(vehicle.model(), f)[:, 0, 0]
    assert np.allclose(H, 1 - vehicle.mass * (2 * np.pi * f) ** 2 / vehicle.stiffness, rtol=1e-12)


def test_fdd_finds_two_modes_of_a_two_channel_signal():
    # two decaying sinusoids mixed into two channels plus white noise: FDD's first singular value
    # peaks at both frequencies (Brincker et al. 2001); resolution of the 5 s segments 0.2 Hz
    rng = np.random.default_rng(0)
    fs, t = 200.0, np.arange(0, 10, 1 / 200.0)
    s1, s2 = np.sin(2 * np.pi * 2.3 * t), np.sin(2 * np.pi * 5.1 * t + 1.0)
    x = np.column_stack([s1 + 0.5 * s2, 0.7 * s1 - s2]) + 0.1 * rng.standard_normal((len(t), 2))
    found = identify(x, fs, [(1.5, 3.5), (4.0, 6.5)], method="fdd", resolution=0.2)
    assert found == pytest.approx([2.3, 5.1], abs=0.2 / 2)  # half the segments' resolution


def test_noise_has_the_stated_psd():
    fs, noise = 500.0, SensorNoise(psd=4e-6, seed=1)
    x = noise.sample((200_000,), fs)
    # variance S fs / 2; sampling error of a variance from n samples sqrt(2 / n) = 0.3 %: 2 % bound
    assert x.var() == pytest.approx(4e-6 * fs / 2, rel=0.02)
    assert np.array_equal(x, SensorNoise(psd=4e-6, seed=1).sample((200_000,), fs))


def test_search_bands_do_not_overlap():
    bands = search_bands([2.0, 2.2, 10.0], width=0.25)
    assert all(b[1] <= c[0] for b, c in zip(bands, bands[1:], strict=False))
    assert bands[0][0] == pytest.approx(1.6) and bands[2][1] == pytest.approx(12.5)


# ---------------------------------------------------------------------------------- bad input


def test_unknown_sensor_vehicle_lists_the_valid_ones():
    with pytest.raises(ValueError, match=r"unknown sensor vehicle 'bus'; valid: quarter_car, trailer, two_axle_car"):
        sensor_vehicle("bus")


def test_too_short_record_says_the_needed_duration():
    with pytest.raises(ValueError, match=r"lasts 1.25 s, too short .* 0.1 Hz .* needs at least 10 s"):
        check_duration(1.25, 0.1)
    with pytest.raises(ValueError, match=r"needs at least 20 s"):
        identify(np.zeros((500, 2)), 100.0, [(1.0, 2.0)], method="fdd", resolution=0.1)


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: SensorNoise(psd=-1.0), r"SensorNoise\.psd"),
        (lambda: DriveBySettings(speeds=(0.0,)), r"DriveBySettings\.speeds"),
        (lambda: DriveBySettings(roads=("D",)), r"DriveBySettings\.roads"),
        (lambda: DriveBySettings(passes=0), r"DriveBySettings\.passes"),
        (lambda: DriveBySettings(sensors=("bus",)), r"DriveBySettings\.sensors"),
        (lambda: DriveBySettings(tolerance=0.0), r"DriveBySettings\.tolerance must be > 0"),
        (lambda: DriveBySettings(outlier_level=0.5), r"DriveBySettings\.outlier_level must be < 0\.5"),
        (lambda: DriveBySettings(survey=1), r"DriveBySettings\.survey must be >= 2"),
        (lambda: DriveBySettings(survey_extra=(("papr", "two_axle_truck"),)), r"DriveBySettings\.survey_extra"),
        (lambda: DriveBySettings(survey_extra=(("paper", "truck"),)), r"DriveBySettings\.survey_extra"),
        (lambda: identify(np.zeros(100), 100.0, [(1.0, 2.0)], method="ssi"), r"identify\.method"),
    ],
)
def test_bad_settings_name_the_field(make, match):
    with pytest.raises((ValueError, TypeError), match=match):
        make()


# ---------------------------------------------------------------------------------- the study


def test_vbi_driveby_short_keeps_the_options_typed_with_it():
    """A newcomer's ``--short --speeds 10kmh`` ran at 2 and 10 m/s: the quick grid replaced it."""
    from scenarios.cli import build_parser, parse
    from scenarios.cli.driveby import SHORT, settings_of

    def settings(*options):
        args = parse(build_parser(), ["driveby", "--short", *options])
        args.argv = ["driveby", "--short", *options]
        return settings_of(args)

    typed = settings("--speeds", "5m/s", "--passes", "7")
    assert typed.speeds == (5.0,) and typed.passes == 7
    assert (typed.roads, typed.bridges, typed.survey) == (SHORT["roads"], SHORT["bridges"], SHORT["survey"])
    assert settings("--bridges", "--bridge-file", "mine.py").bridges == ()  # only the user's bridge, as before


def test_vbi_driveby_short_writes_its_outputs(tmp_path, written_files, capsys):
    from scenarios.cli import main

    assert main(["driveby", "--short", "--out", str(tmp_path)]) == 0
    # one progress line per group, read as a person would: the sample labelled, no Python repr
    progress = [line for line in capsys.readouterr().out.splitlines() if not line.startswith("wrote ")]
    assert progress == [
        f"{survey}{bridge}, {road} road, sample 0, {speed} m/s, no traffic, two_axle_car"
        for bridge in ("beam", "paper") for road in ("smooth", "class A")
        for survey in ("", "survey of 5 passes: ") for speed in (2, 10)
    ]  # fmt: skip
    written_files("driveby", tmp_path)
    rows = read_csv(tmp_path / "driveby.csv")
    assert tuple(rows[0]) == COLUMNS
    assert {r["road"] for r in rows} == {"smooth", "A"} and {r["bridge"] for r in rows} == {"beam", "paper"}
    assert {r["method"] for r in rows} == {"peak", "fdd", "ssi-cov", "peak-average", "survey", "matched"}
    names = ("driveby.md", "spectra_beam.png", "error_beam_alone.png", "spectra_paper.png", "error_paper_alone.png")
    for name in names:
        assert (tmp_path / name).stat().st_size > 0


def committed_rows():
    return read_csv(ROOT / "docs" / "driveby" / "driveby.csv")


def test_committed_study_residual_beats_the_single_contact_point_on_rough_roads():
    # the road cancels in the residual (scenarios.driveby.residual): on classes A-C its share of
    # successes (unflagged and within 5 %, mode 1) is above the single contact point's, per bridge
    from scenarios.driveby.summary import scored, select

    rows = committed_rows()
    for bridge in {r["bridge"] for r in rows}:
        on = {"bridge": bridge, "road": ("A", "B", "C"), "mode": 1}
        residual = np.mean(scored(select(rows, signal="residual", method="peak", **on)) <= 0.05)
        contact = np.mean(scored(select(rows, signal="contact", method="peak", **on)) <= 0.05)
        assert residual > contact, (bridge, residual, contact)
    # docs/driveby.md: the beam alone at 5 and 10 m/s, classes A-C, the residual's averaged
    # spectrum is within 5 % on all six groups (within 3 % on five) and flagged "spread" on all six
    at = {"bridge": "beam", "traffic": False, "mode": 1, "signal": "residual", "method": "peak-average"}
    picked = select(rows, road=("A", "B", "C"), **at, **{"speed [m/s]": (5.0, 10.0)})
    assert len(picked) == 6 and all(abs(r["error [-]"]) < 0.05 and "spread" in r["flag"] for r in picked)
    assert sum(abs(r["error [-]"]) < 0.03 for r in picked) == 5


def test_docs_quote_the_committed_study():
    from scenarios.driveby.report import flag_lines, survey_lines, target_lines

    rows = committed_rows()
    text = (ROOT / "docs" / "driveby.md").read_text()
    bridges = list(dict.fromkeys(r["bridge"] for r in rows))
    quoted = {"survey": ("2", "10"), "matched": ("2", "5", "10")}  # the docs' survey and matched tables
    cells = [(line, line.split(" | ")) for line in survey_lines(rows, bridges, 11)[2:]]
    surveys = [line for line, c in cells if c[3] in quoted[c[2]]]
    assert len(surveys) == 25  # 4 bridges and the truck: the survey at 2 and 10 m/s, the matched stack at 2, 5, 10
    for line in target_lines(rows, bridges)[2:] + flag_lines(rows, bridges)[2:] + surveys:
        assert line in text, line
    generated = (ROOT / "docs" / "driveby" / "driveby.md").read_text()
    assert "Generated by `vbi driveby --out docs/driveby --bridge-file docs/driveby/girder_30_30.py`" in generated


def test_mode_shape_along_the_path_is_the_sine(undamped_beam):
    # the closed form's bridge term is sin(w_b t) sin(pi v t / L): its envelope is |sin(pi x / L)|
    # (Yang, Li & Chang 2014); undamped beam and trailer, as the closed form assumes, at 1 m/s
    from scenarios.driveby.shapes import mode_shape_along_path

    vehicle = dataclasses.replace(sensor_vehicle("trailer"), damping=0.0)
    sc = Scenario(bridge=undamped_beam, road=Road.smooth(), passes=[VehiclePass(vehicle, speed=1.0, name="s")])
    r = run(sc, engine="compiled")
    rec = measure(r, sc, "s", margin=0.5)
    contact = contact_accelerations(rec.model, rec.accelerations, rec.fs)[:, 0]
    f_b = undamped_beam.frequencies_hz[0]
    envelope = mode_shape_along_path(contact, rec.tyre_x[:, 0], rec.fs, f_b, half_width=0.2)
    x = rec.tyre_x[:, 0]
    inner = (x > 0.1 * L) & (x < 0.9 * L)  # the filter's transients at either end of the deck
    estimate = envelope[inner] / envelope[inner].max()
    exact = np.sin(np.pi * x[inner] / L)
    # 6 % of the largest value: twice the 3 % measured, from what the closed form leaves out (the
    # vehicle's inertia on the bridge, the higher modes) and the band-pass filter's own transients
    assert np.abs(estimate - exact / exact.max()).max() < 0.06


def test_committed_study_reproduces():
    # a corner of the grid run again gives the committed rows (the CSV keeps 6 significant digits)
    from scenarios.driveby.study import run_study

    settings = DriveBySettings(bridges=("beam",), speeds=(2.0,), roads=("smooth",), traffic=(False,), survey=0)
    key = ("bridge", "speed [m/s]", "road", "sample", "pass", "traffic", "sensor", "signal", "method", "mode")
    committed = {tuple(r[k] for k in key): r for r in committed_rows()}
    rows = run_study(settings)
    assert len(rows) == 40  # (3 passes x 6 signal-methods + 2 averages) x 2 modes: every row present
    for r in rows:
        c = committed[tuple(r[k] for k in key)]
        assert r["flag"] == c["flag"]
        assert r["f_identified [Hz]"] == pytest.approx(c["f_identified [Hz]"], rel=1e-5, nan_ok=True)


def test_the_tables_say_when_the_grid_holds_no_target_row_or_every_method_failed():
    # a grid of the smooth road alone (vbi driveby --roads smooth) has no rough-road target's rows:
    # the row says so (it raised KeyError 'signal'); a grid where every answer is flagged names no best
    from scenarios.driveby.report import survey_lines, target_lines

    rows = [r for r in committed_rows() if r["bridge"] == "paper"]
    smooth = [r for r in rows if r["road"] == "smooth"]
    (line,) = target_lines(smooth, ["paper"])[2:]
    assert "| paper | not in this study's grid |" in line
    surveys = survey_lines(smooth, ["paper"], 11)[2:]  # the survey's table, on the smooth road alone
    assert surveys and all(line.endswith("| - / - | - |") for line in surveys)
    failed = [{**r, "flag": "snr"} for r in rows]
    (line,) = target_lines(failed, ["paper"])[2:]
    assert "| paper | none: every method's median failed | failed | failed | 100 | no |" in line
