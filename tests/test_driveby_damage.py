"""Locating a stiffness loss from the apparent profile (scenarios.driveby.damage_locate) and the
damage study's bridges and zones (scenarios.driveby.damage): the finite-element flexibility of a
damaged beam against virtual work, the locator on constructed records, the double integration."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bridge_ffrf import beam_bridge
from bridge_ffrf.fe.damage import SUFFIX
from scenarios.driveby.bridges import BEAM, beam_model, damaged_beam, user_model
from scenarios.driveby.contact import road_accelerations, vehicle_response
from scenarios.driveby.damage import damage_zone, spans
from scenarios.driveby.damage_locate import (
    BOOTSTRAP,
    POSITION_TOLERANCE,
    locate_profile,
    make_locator,
    profile_difference,
)
from scenarios.driveby.damage_profile import integrate_twice
from scenarios.driveby.damage_zones import closed_form_flexibility_change, deflection_under_tyres, flexibility
from scenarios.driveby.sensors import Record, SensorNoise, sensor_vehicle

L, EI = BEAM["span"], BEAM["EI"]
F1 = 2.5164  # [Hz] the beam's first bending frequency (docs/driveby/damage.csv)
PSD = SensorNoise().psd
SPEEDS = (10.0, 11.0)  # [m/s] two passes of the study's profile survey (damage.PROFILE_SPEED)


def test_flexibility_of_a_damaged_beam_matches_virtual_work():
    # the sound beam: w(x) under a unit load at x is x^2 (L - x)^2 / (3 EI L) (a simply supported
    # beam's closed form); the damaged one's change: virtual work with the sound moments (the beam
    # is statically determinate). The cubic elements are exact at the nodes for nodal loads, and the
    # zone's ends are nodes; 1e-4: the closed form's trapezoid rule over 2001 points of the zone
    x, f0 = flexibility(beam_model("beam"))
    assert np.diag(f0) == pytest.approx(x**2 * (L - x) ** 2 / (3 * EI * L), rel=1e-9, abs=1e-18)
    for loss, zone in ((0.2, (6.25, 12.5)), (0.5, (15.0, 20.0))):
        _, f1 = flexibility(damaged_beam(beam_model("beam"), loss, zone))
        closed = closed_form_flexibility_change(x, L, EI, loss, zone)
        assert np.max(np.abs((f1 - f0) - closed)) < 1e-4 * np.max(closed)


def _record(speed: float, accelerations=None, margin: float = 1.0, fs: float = 500.0) -> Record:
    """A two-axle car's record at ``speed`` over the 25 m beam, from ``margin`` [s] before it to after."""
    model = sensor_vehicle("two_axle_car").model()
    front = max(t.x for t in model.tyres)
    t = np.arange(0.0, (L + 2.7 + 2 * margin * speed) / speed, 1 / fs)
    tyre_x = -margin * speed + speed * t[:, None] + np.array([ty.x - front for ty in model.tyres])[None, :]
    acc = np.zeros((len(t), len(model.coordinates))) if accelerations is None else accelerations
    return Record(t, acc, model, speed, (0.0, L), tyre_x)


def _pairs(zone, loss, psd=0.0, seed=0):
    """(sound, damaged) records whose body accelerations are the vehicle's response to the change
    of the static deflection of the closed form (not the finite elements the locator uses), plus
    the sensor noise of ``psd``."""
    x = np.linspace(0.0, L, 41)
    dF = closed_form_flexibility_change(x, L, EI, loss, zone, points=401)
    out = []
    for k, v in enumerate(SPEEDS):
        sound = _record(v)
        contact = road_accelerations(deflection_under_tyres(sound, x, dF), sound.fs, 20.0)
        body = vehicle_response(sound.model, contact, sound.fs, 20.0)
        noise = [
            SensorNoise(psd, seed=s).sample(body.shape, sound.fs) if psd > 0 else 0.0 for s in (seed + k, seed + 50 + k)
        ]
        out.append((_record(v, np.zeros_like(body) + noise[0]), _record(v, body + noise[1])))
    return out


@pytest.fixture(scope="module")
def coarse():
    # the beam with 20 elements (1.25 m), to keep the candidates few; BOOTSTRAP + 12 noise draws
    model = beam_bridge([L], EI, BEAM["mass_per_length"], 20, width=BEAM["width"])
    return model, make_locator(model, [_record(v) for v in SPEEDS], 6.25, F1, PSD, BOOTSTRAP + 12)


def test_locator_finds_constructed_zones_on_either_side(coarse):
    # noise-free, the closed form's records (not the finite elements the locator fits): a zone on
    # the candidates' grid is found where it is, its loss within 2 % (the closed form's 401-point
    # rule and its bilinear interpolation on 0.625 m); a zone half a step (0.6 m) off the grid within
    # one step (1.25 m), its loss within 10 % (the nearest template's amplitude takes up the offset);
    # a zone past midspan is not mistaken for its mirror image
    model, locator = coarse
    found = locate_profile(model, _pairs((15.0, 21.25), 0.2), 6.25, F1, PSD)
    assert found.centre == 18.125 and found.loss == pytest.approx(0.2, rel=0.02) and found.flag == "ok"
    found = locator.locate(locator.difference(_pairs((5.0, 11.25), 0.05)))
    assert found.centre == 8.125 and found.loss == pytest.approx(0.05, rel=0.02)
    found = locator.locate(locator.difference(_pairs((15.6, 21.85), 0.2)))
    assert abs(found.centre - 18.725) <= 1.25 and found.loss == pytest.approx(0.2, rel=0.1)


def test_locator_with_noise_flags_what_it_cannot_tell(coarse):
    # the study's accelerometer noise: a 30 % loss is located within L / 8 and trusted, and over
    # 12 fresh noise draws its bootstrap uncertainty is the real scatter within a factor 2 (12
    # draws: the standard deviation's own 90 % range is about 0.65-1.4 of it); no loss at all is
    # "no loss found" but in about 5 % of noise draws (noise alone fits no better than it does in
    # 95 % of the bootstrap's draws)
    model, locator = coarse
    found = locator.locate(locator.difference(_pairs((6.25, 12.5), 0.3, PSD)))
    assert found.flag == "ok" and abs(found.centre - 9.375) <= POSITION_TOLERANCE * L
    assert found.loss == pytest.approx(0.3, abs=3 * found.u_loss)
    mc = locator.monte_carlo(locator.difference(_pairs((6.25, 12.5), 0.3)), 9.375)
    assert mc["located_share"] >= 0.9 and 0.5 <= mc["loss_sd"] / found.u_loss <= 2.0
    flags = [locator.locate(locator.difference(_pairs((6.25, 12.5), 1e-9, PSD, seed=100 * k))).flag for k in range(20)]
    false = np.mean(["no loss found" not in f for f in flags])
    assert false <= 0.05 + 3 * np.sqrt(0.05 * 0.95 / 20)  # the test's 5 % level, three binomial errors over


def test_profile_difference_needs_the_same_speed():
    with pytest.raises(ValueError, match="same speed along the same path"):
        profile_difference(_record(10.0), _record(10.5), 1.5)


def test_displacement_integrates_back_a_deflection_zero_at_the_supports():
    # w = sin(pi x / L) under the front axle at 10 m/s, differentiated twice in time (exactly:
    # -(pi v / L)^2 w) and integrated back; 1e-4: the trapezoid rule's error at 500 Hz
    r = _record(10.0)
    x = r.tyre_x[:, 0]
    w = np.where((x >= 0) & (x <= L), np.sin(np.pi * x / L), 0.0)
    back = integrate_twice(r, -((np.pi * 10.0 / L) ** 2) * w)
    on = (x >= 0) & (x <= L)
    assert np.max(np.abs(back[on] - w[on])) < 1e-4


def test_damage_zone_is_on_the_first_span():
    assert damage_zone(beam_model("beam")) == (6.25, 12.5)
    girder = user_model(Path(__file__).resolve().parents[1] / "docs" / "driveby" / "girder_30_30.py")
    assert spans(girder) == pytest.approx([30.0, 30.0]) and damage_zone(girder) == (7.5, 15.0)


@pytest.mark.slow  # twelve crossings of the beam (about 20 s)
def test_paired_single_passes_are_pulled_by_the_road():
    # docs/driveby.md, "Why a paired-pass bound failed on rough roads": without sensor noise, the
    # residual's single-pass peaks of the sound and the 30 % damaged beam at 5, 5.5 and 4.5 m/s;
    # on class A each is pulled by the road by a different amount, so the paired drops miss the
    # true 7.80 %; on the smooth road they do not (numbers to the docs' two decimals)
    from bridge_ffrf import reduce_bridge
    from scenarios.crossing.scenario import DEFAULT_APPROACH_TIME
    from scenarios.driveby.bridges import from_modal
    from scenarios.driveby.identify import search_bands
    from scenarios.driveby.methods import identify_flagged
    from scenarios.driveby.passes import crossing, make_road, road_under_tyres, run_pass
    from scenarios.driveby.runs import pass_signals
    from scenarios.driveby.sensors import measure
    from scenarios.driveby.study import speed_factors

    def peaks(road_name, loss):
        b = from_modal("beam", reduce_bridge(beam_model("beam", loss, (6.25, 12.5)), n_modes=6))
        road = make_road(road_name, 0, b, 4.5)
        out = []
        for f in speed_factors(3):
            sc = crossing(b, "two_axle_car", 5 * f, road, None, 2e-3)
            rec = measure(run_pass(sc), sc, "sensor", margin=DEFAULT_APPROACH_TIME)
            x = pass_signals(rec, road_under_tyres(road, rec, sc), 25.0).signals["residual"][0]
            out.append(identify_flagged(x, rec.fs, search_bands(b.true_hz, 0.25), warn=False)[0].frequency)
        return np.array(out), b.true_hz[0]

    (s, fs), (d, fd) = peaks("A", 0.0), peaks("A", 0.3)
    assert np.round(100 * (1 - fd / fs), 2) == 7.80
    assert np.round(100 * (s / fs - 1), 2).tolist() == [-7.08, 0.47, -1.59]
    assert np.round(100 * (d / fd - 1), 2).tolist() == [-0.2, 4.73, 4.56]
    assert np.round(100 * (1 - d / s), 2).tolist() == [0.97, 3.89, 2.03]
    (s, _), (d, _) = peaks("smooth", 0.0), peaks("smooth", 0.3)
    assert np.round(100 * (1 - d / s), 2).tolist() == [7.66, 7.62, 7.91]


def test_docs_quote_the_committed_damage_study():
    # the numbers docs/driveby.md ("Damage" and its "Why" paragraph) quotes from the committed
    # docs/driveby/damage.csv, and its smallest-loss lines as the study's report generates them
    import csv

    from scenarios.driveby.damage_report import damage_lines, read_damage_csv

    root = Path(__file__).resolve().parents[1]
    with open(root / "docs" / "driveby" / "damage.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    typed = read_damage_csv(root / "docs" / "driveby" / "damage.csv")
    text = (root / "docs" / "driveby.md").read_text()
    for line in (x for x in damage_lines(typed) if x.startswith("- ")):
        assert line in text, line

    def column(name, **where):
        return np.array([float(r[name]) for r in rows if all(r[k] == v for k, v in where.items())])

    beam = {"bridge": "beam", "mode": "1"}
    smooth = {**beam, "road": "smooth"}
    assert np.round(100 * column("drop_identified [-]", **smooth), 2).tolist() == [1.14, 2.20, 4.63, 7.38]
    assert np.round(100 * column("drop_true [-]", **smooth), 2).tolist() == [1.06, 2.20, 4.77, 7.80]
    bound = 196 * column("drop_uncertainty [-]", **smooth)
    assert (round(bound.min(), 2), round(bound.max(), 2)) == (1.22, 1.51)
    sd = 100 * column("drop_sd_mc [-]", **smooth)
    assert (round(sd.min(), 2), round(sd.max(), 2)) == (0.40, 0.53)
    assert column("drop_within_mc [-]", **smooth)[0] == 0.4  # "4 of 10"
    assert np.round(100 * column("drop_identified [-]", **beam, road="A")[2:], 2).tolist() == [3.01, 4.68]
    error = column("x_error [m]", **beam)
    assert (round(error.min(), 2), round(error.max(), 2)) == (0.62, 2.50) and np.all(error <= 25 / 8)
    quoted = {"0.05": (9.9, 10.3, 5.9, 6.2), "0.1": (13.3, 14.5, 10.7, 11.6), "0.2": (21.7, 24.1, 20.6, 22.3),
              "0.3": (31.3, 34.3, 30.6, 32.9)}  # fmt: skip
    for loss, (lo, hi, mlo, mhi) in quoted.items():
        found, mean = (100 * column(c, **beam, loss=loss) for c in ("loss_identified [-]", "loss_mean_mc [-]"))
        assert (round(found.min(), 1), round(found.max(), 1), round(mean.min(), 1), round(mean.max(), 1)) == (
            lo, hi, mlo, mhi)  # fmt: skip
    shares = {loss: 100 * column("located_share_mc [-]", **beam, loss=loss) for loss in ("0.05", "0.1")}
    assert (shares["0.1"].min(), shares["0.1"].max(), shares["0.05"].min(), shares["0.05"].max()) == (90, 100, 10, 10)
    assert column("located_share_mc [-]", bridge="beam40", mode="1", loss="0.3").min() == 1.0
    assert column("located_share_mc [-]", bridge="beam40", mode="1", loss="0.2").max() == 0.4
    girder = {"bridge": "girder_30_30", "mode": "1"}
    assert column("located_share_mc [-]", **girder, loss="0.2").min() == column("located_share_mc [-]", **girder,
                                                                                 loss="0.3").min() == 1.0  # fmt: skip
    assert np.all(column("x_error [m]", **girder, loss="0.2") == 0.0) and np.all(
        column("x_error [m]", **girder, loss="0.3") == 0.0
    )
    ten = column("located_share_mc [-]", **girder, loss="0.1")
    assert (ten.min(), ten.max()) == (0.1, 0.2) and all(
        r["located"] == "True" for r in rows if r["bridge"] == "girder_30_30" and r["loss"] == "0.1"
    )
    for loss, (lo, hi, mlo, mhi) in {"0.2": (24.5, 25.9, 20.0, 21.7), "0.3": (33.3, 35.2, 29.8, 32.0)}.items():
        found, mean = (100 * column(c, **girder, loss=loss) for c in ("loss_identified [-]", "loss_mean_mc [-]"))
        assert (round(found.min(), 1), round(found.max(), 1), round(mean.min(), 1), round(mean.max(), 1)) == (
            lo, hi, mlo, mhi)  # fmt: skip
    paper = {"bridge": "paper", "mode": "1"}
    assert np.round(column("x_identified [m]", **paper, loss="0.3"), 2).tolist() == [16.56] * 4
    assert np.round(column("x_error [m]", **paper, loss="0.3"), 2).tolist() == [-3.31] * 4
    shares = [sorted(set(column("located_share_mc [-]", **paper, loss=x))) for x in ("0.05", "0.1", "0.2", "0.3")]
    assert shares == [[0.1], [0.1], [0.5], [0.9]]
    assert {r["x_flag"] for r in rows if r["bridge"] == "paper" and r["loss"] != "0.3"} == {"location uncertain"}
    assert np.round(100 * column("drop_true [-]", **paper, road="smooth"), 2).tolist() == [0.40, 0.84, 1.86, 3.14]
    assert all(r["flag"] != "ok" for r in rows if r["bridge"] == "paper" and r["mode"] == "1")
    silent = [(r["bridge"], r["loss"]) for r in rows if float(r["silent_share_mc [-]"]) > 0]
    assert set(silent) == {("beam40", "0.1")} and max(column("silent_share_mc [-]", bridge="beam40", loss="0.1")) == 0.1
    ca = np.abs(column("x_cawley_adams [m]", **beam) - 9.375) <= 25 / 8
    assert (int(ca.sum()), len(ca)) == (12, 16)
    # "The drop by the matched survey"
    assert np.round(100 * column("matched_drop [-]", **smooth), 2).tolist() == [1.10, 2.25, 4.59, 7.43]
    bound = 100 * column("matched_coverage [-]", **smooth) * column("matched_uncertainty [-]", **smooth)
    assert (round(bound.min(), 2), round(bound.max(), 2)) == (1.15, 1.64)
    flags = {(r["bridge"], r["road"], r["loss"]) for r in rows if r["mode"] == "1" and r["matched_flag"] == "ok"}
    assert flags == {("beam", "smooth", "0.3"), ("girder_30_30", "smooth", "0.2"), ("girder_30_30", "smooth", "0.3"),
                     ("girder_30_30", "A", "0.3")}  # fmt: skip
    a = {**beam, "road": "A"}
    assert np.round(100 * column("matched_drop [-]", **a)[2:], 2).tolist() == [4.99, 7.88]
    bound = 100 * column("matched_coverage [-]", **a) * column("matched_uncertainty [-]", **a)
    assert np.round(bound[2:], 2).tolist() == [3.73, 2.54]
    assert np.round(100 * column("matched_drop [-]", **girder, road="smooth")[2:], 2).tolist() == [2.60, 4.26]
    assert column("matched_detected_mc [-]", **girder, road="smooth")[2:].tolist() == [0.8, 1.0]
    assert round(100 * column("matched_drop [-]", **girder, road="A", loss="0.3")[0], 2) == 3.49
    assert column("matched_detected_mc [-]", **girder, road="A", loss="0.3")[0] == 1.0
    silent = [(r["bridge"], r["road"], r["loss"], r["matched_silent_mc [-]"]) for r in rows
              if r["mode"] == "1" and float(r["matched_silent_mc [-]"]) > 0]  # fmt: skip
    assert silent == [("beam40", "A", "0.3", "0.2")]  # one of 5 fresh draws; 1 of the 320


@pytest.mark.slow  # sixteen surveys of eleven passes (about 20 s)
def test_the_survey_s_drops_on_the_smooth_road_and_class_a():
    # docs/driveby.md, "More passes at distinct speeds": the mode-1 drop by the survey (11 passes
    # about 5 m/s, study.run_survey) of the sound and the 10, 20 and 30 % damaged beam, without
    # sensor noise and with the study's; numbers to the docs' two decimals
    from bridge_ffrf import reduce_bridge
    from scenarios.driveby.bridges import from_modal
    from scenarios.driveby.study import DriveBySettings, run_survey

    def drops(road, settings):
        f = []
        for loss in (0.0, 0.1, 0.2, 0.3):
            b = from_modal("beam", reduce_bridge(beam_model("beam", loss, (6.25, 12.5)), n_modes=6))
            (row,) = [r for r in run_survey(b, road, 0, 5.0, False, "two_axle_car", settings, 11) if r["mode"] == 1]
            f.append((row["f_identified [Hz]"], row["flag"]))
        return np.round([100 * (1 - x / f[0][0]) for x, _ in f[1:]], 2).tolist(), [fl for _, fl in f]

    quiet, noisy = DriveBySettings(noise_psd=0.0), DriveBySettings()
    assert drops("smooth", quiet) == ([2.21, 4.74, 7.75], ["ok"] * 4)
    assert drops("smooth", noisy)[0] == [2.38, 4.92, 7.23]
    assert drops("A", quiet) == ([2.07, 5.93, 9.61], ["ok", "ok", "spread", "ok"])


def test_deflection_under_tyres_reads_each_tyre_s_line():
    # four tyres on two lines (y -0.75 and +0.75 m): with the change dF constant per pair of lines,
    # c[a, b], the change under tyre j on the deck is -sum_i P_i c[line j, line i] (the tyres on
    # the deck); the beam's one-line call is the same with one block
    from scenarios.driveby.damage_zones import ZoneChanges

    r = _record(10.0)
    x = np.linspace(0.0, L, 11)
    c = np.array([[1.0, 2.0], [3.0, 5.0]]) * 1e-9
    dF = np.kron(c, np.ones((len(x), len(x))))
    changes = ZoneChanges(x, np.array([-0.75, 0.75]), np.array([L / 2]), 1.0, dF[None])
    lines = changes.tyre_lines(r)
    assert lines.tolist() == [1, 0, 1, 0]
    got = deflection_under_tyres(r, x, dF, lines)
    loads = r.model.static_tyre_loads()
    on = (r.tyre_x >= 0) & (r.tyre_x <= L)
    want = -(on * loads[None, :]) @ c[lines][:, lines].T
    assert np.allclose(got[on.all(axis=1)], want[on.all(axis=1)], rtol=1e-12, atol=0.0)
    one = deflection_under_tyres(r, x, np.full((len(x), len(x)), 1e-9))
    assert np.allclose(one[on.all(axis=1)], -(on @ loads)[on.all(axis=1), None] * 1e-9, rtol=1e-12)
    with pytest.raises(ValueError, match="no line at y"):
        changes.tyre_lines(r, lane_y=1.0)


@pytest.mark.slow  # the paper bridge's 29 candidate zones and two reductions of 400 modes (about 25 s)
def test_locator_finds_a_girder_loss_on_the_paper_bridge():
    # the plate deck's path: the 18 t truck's records built from the modal models' static
    # flexibility change (400 modes, the crossing's deck rows; not the finite-element solve the
    # locator's templates use) of the paper bridge with 20 % of its girders' stiffness lost over
    # 13.25-26.5 m; noise-free, found where it is (the zones' grid is 3.3125 m), its loss within
    # 1 % (the modes left out: 2.6e-5 of the change, tests/test_bridge_damage.py)
    from bridge_ffrf import reduce_bridge
    from bridge_ffrf.deck import DeckInterpolator
    from scenarios.driveby.damage import candidate_changes, weaken_girders
    from scenarios.paper.bridge import paper_bridge

    model, zone, lane = paper_bridge("pin", "WO"), (13.25, 26.5), -1.75
    changes = candidate_changes(model, 13.25, "two_axle_truck", lane)
    truck = sensor_vehicle("two_axle_truck").model()
    x = changes.x
    points = (np.tile(x, len(changes.lines)), np.repeat(changes.lines, len(x)))

    def static(m):
        r = reduce_bridge(m, n_modes=400, cache=False)
        w, _ = DeckInterpolator(r).rows(*points).modal(r.mode_shapes)
        return (w / (2 * np.pi * r.frequencies_hz) ** 2) @ w.T

    dF = static(weaken_girders(model, 0.2, zone)) - static(model)
    pairs = []
    for v in SPEEDS:
        t = np.arange(0.0, (106.0 + 5.0 + 2 * v) / v, 1 / 500.0)
        tyre_x = -v + v * t[:, None] + np.array([ty.x for ty in truck.tyres])[None, :]
        sound = Record(t, np.zeros((len(t), len(truck.coordinates))), truck, v, (0.0, 106.0), tyre_x)
        contact = road_accelerations(deflection_under_tyres(sound, x, dF, changes.tyre_lines(sound, lane)), 500.0, 20.0)
        body = vehicle_response(truck, contact, 500.0, 20.0)
        pairs.append((sound, Record(t, body, truck, v, (0.0, 106.0), tyre_x)))
    locator = make_locator(model, [s for s, _ in pairs], 13.25, 1.939, PSD, changes=changes, lane_y=lane)
    found = locator.locate(locator.difference(pairs))
    assert found.centre == pytest.approx(19.875, abs=1e-9) and found.loss == pytest.approx(0.2, rel=0.01)


def test_damage_study_takes_the_paper_bridge_with_the_truck():
    from scenarios.driveby.damage import damage_bridges, sensor_of, weaken_girders
    from scenarios.driveby.study import DriveBySettings

    bridges = dict(damage_bridges(DriveBySettings()))
    assert list(bridges) == ["beam", "paper", "beam40"]
    paper = bridges["paper"]
    assert spans(paper) == pytest.approx([53.0, 53.0]) and damage_zone(paper) == (13.25, 26.5)
    assert (sensor_of("paper"), sensor_of("girder_30_30"), sensor_of("beam")) == ("two_axle_truck",) * 2 + (
        "two_axle_car",
    )
    weak = weaken_girders(paper, 0.2, damage_zone(paper))
    weakened_sections = [s for s in weak.beam_section if s.endswith(SUFFIX)]
    assert weakened_sections == ["girder" + SUFFIX] * 8 and weak.shell_section == paper.shell_section


def test_one_locator_serves_every_road_along_the_same_paths(coarse):
    # its templates and noise bank depend on the records' paths, sampling and vehicle only: the
    # sound survey of another road along the same paths gets the same locator, another speed a new one
    from scenarios.driveby.damage import _locator
    from scenarios.driveby.damage_zones import zone_changes
    from scenarios.driveby.study import DriveBySettings

    model, _ = coarse
    changes, settings = zone_changes(model, 6.25), DriveBySettings()
    first = _locator(None, model, (6.25, 12.5), {"clean": [_record(10.0)], "true_hz": [F1]}, settings, changes, 0.0)
    again = _locator(first, model, (6.25, 12.5), {"clean": [_record(10.0)], "true_hz": [F1]}, settings, changes, 0.0)
    other = _locator(first, model, (6.25, 12.5), {"clean": [_record(11.0)], "true_hz": [F1]}, settings, changes, 0.0)
    assert again is first and other[1] is not first[1]


def test_a_bridge_file_the_damage_study_cannot_weaken_is_named(tmp_path):
    # a plate deck whose girders are not named as girder_bridge names them: left out, with a warning
    from scenarios.driveby.damage import damage_bridges
    from scenarios.driveby.study import DriveBySettings

    path = tmp_path / "renamed.py"
    path.write_text(
        "import dataclasses\n"
        "from scenarios.paper.bridge import paper_bridge\n"
        "m = paper_bridge('pin', 'WO')\n"
        "sections = {('main' if k == 'girder' else k): s for k, s in m.beam_sections.items()}\n"
        "bridge = dataclasses.replace(m, beam_sections=sections,\n"
        "                             beam_section=tuple('main' if s == 'girder' else s for s in m.beam_section))\n"
    )
    with pytest.warns(UserWarning, match="renamed.py is left out: it is neither a beam model nor a plate deck"):
        assert damage_bridges(DriveBySettings(bridges=(), bridge_files=(str(path),))) == []
