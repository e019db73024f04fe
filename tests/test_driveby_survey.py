"""The averaged distinct-speed survey (scenarios.driveby.survey) and the 18 t sensor truck: the
survey's passes, its average against the study's own, and the truck's own frequencies."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from scenarios.driveby.bridges import study_bridge
from scenarios.driveby.identify import search_bands
from scenarios.driveby.matched import MATCHED_METHOD
from scenarios.driveby.passes import make_road
from scenarios.driveby.runs import group_rows, vehicle_frequencies
from scenarios.driveby.sensors import sensor_vehicle
from scenarios.driveby.study import (
    SURVEY_PASSES,
    DriveBySettings,
    group_passes,
    speed_factors,
    survey_passes,
    survey_road,
)
from scenarios.driveby.survey import SURVEY_METHOD, survey_rows


@pytest.fixture(scope="module")
def beam():
    return study_bridge("beam")


def test_a_survey_drives_at_distinct_speeds_about_the_nominal_one(beam):
    # five passes at 10 m/s nominal: 10, 11, 9, 12, 8 m/s, each its own record length L / v
    settings = DriveBySettings(bridges=("beam",))
    passes = survey_passes(beam, survey_road("smooth", 0, beam, 10.0, 5), 0, 10.0, False, "two_axle_car", settings, 5)
    assert [p.speed for p in passes] == pytest.approx([10.0, 11.0, 9.0, 12.0, 8.0], rel=1e-12)
    on = [p.signals["residual"][0].shape[0] / p.fs for p in passes]  # [s] the residual's record on the deck
    # the front tyre's time on the 25 m deck, to one sample
    assert on == pytest.approx([25.0 / p.speed for p in passes], abs=2.5 * passes[0].fs ** -1)
    # the default survey: 11 passes from half to one and a half times the nominal speed
    assert SURVEY_PASSES == 11 and sorted(speed_factors(11)) == pytest.approx(np.linspace(0.5, 1.5, 11), abs=1e-12)


def test_a_survey_of_the_group_s_passes_is_the_group_s_average(beam):
    # a second path to the same number: the survey of the study's three passes on the study's road
    # (the same speeds, noise and road; 20 m/s: short records) gives the study's own averaged
    # residual, to the bit
    settings = DriveBySettings(bridges=("beam",))
    road = make_road("A", 0, beam, 20.0 * 0.9)
    group = group_passes(beam, road, 0, 20.0, False, "two_axle_car", settings)
    found = group_rows(group, search_bands(beam.true_hz), beam.true_hz, settings.resolution, beam.half_waves)
    study = [r for r in found if (r["signal"], r["method"]) == ("residual", "peak-average")]
    passes = survey_passes(beam, survey_road("A", 0, beam, 20.0, 3), 0, 20.0, False, "two_axle_car", settings, 3)
    mine = survey_rows(passes, beam, settings, matched=False)
    assert [r["method"] for r in mine] == [SURVEY_METHOD] * 2 and [r["mode"] for r in mine] == [1, 2]
    for a, b in zip(mine, study, strict=True):
        assert a["f_identified [Hz]"] == b["f_identified [Hz]"] and a["flag"] == b["flag"]
    singles = [r for r in survey_rows(passes, beam, settings, singles=True, matched=False) if r["pass"] != "all"]
    assert sorted({r["pass"] for r in singles}) == [0, 1, 2] and {r["method"] for r in singles} == {"peak"}


def test_the_sensor_truck_s_body_and_axle_frequencies():
    # the 18 t truck (vehicles.library.two_axle_truck) on rigid ground: its front axle hops on
    # its tyres and springs, sqrt((k_s + k_t) / m) / (2 pi) for the axle alone (body held,
    # tramp aside) = 9.32 Hz (1 %: the body's coupling, measured 0.3 %); the body's bounce on the
    # four springs in series with the tyres near sqrt(k_eq / M) / (2 pi) = 1.39 Hz (bounce and
    # pitch couple; 0.1 Hz: measured 0.01 Hz)
    truck = sensor_vehicle("two_axle_truck")
    f = vehicle_frequencies(truck.model())
    axle = truck.front
    hop = np.sqrt((2 * axle.suspension_stiffness + 2 * axle.tyre_stiffness) / axle.mass) / (2 * np.pi)
    assert min(f, key=lambda x: abs(x - hop)) == pytest.approx(hop, rel=0.01)
    # each axle's two springs in series with its two tyres [N/m]
    series = [1 / (1 / (2 * a.suspension_stiffness) + 1 / (2 * a.tyre_stiffness)) for a in (truck.front, truck.rear)]
    bounce = np.sqrt(sum(series) / truck.body_mass) / (2 * np.pi)
    assert min(abs(x - bounce) for x in f) < 0.1


def test_committed_survey_reproduces(beam):
    # one survey of the committed study run again (its road made as the study makes it, for the
    # slowest pass of the slowest nominal speed) gives its committed rows, the plain survey's and
    # the matched stack's (6 significant digits)
    from scenarios.driveby.report import read_csv

    settings = DriveBySettings()
    rows = read_csv(Path(__file__).resolve().parents[1] / "docs" / "driveby" / "driveby.csv")
    at = ("beam", "A", 10.0)
    committed = [r for r in rows if (r["bridge"], r["road"], r["speed [m/s]"]) == at
                 and r["method"] in (SURVEY_METHOD, MATCHED_METHOD)]  # fmt: skip
    road = survey_road("A", 0, beam, min(settings.speeds), settings.survey)
    mine = survey_rows(survey_passes(beam, road, 0, 10.0, False, "two_axle_car", settings), beam, settings)
    assert [(r["method"], r["mode"]) for r in committed] == [(m, k) for m in (SURVEY_METHOD, MATCHED_METHOD)
                                                             for k in (1, 2)]  # fmt: skip
    for a, b in zip(mine, committed, strict=True):
        assert a["flag"] == b["flag"] and a["f_identified [Hz]"] == pytest.approx(b["f_identified [Hz]"], rel=1e-5)
