"""Bad input to the weighing (scenarios.bwim; issue 35's "Bad input"): each refusal names the
field or the case and says what to give instead. (The micro-strain, short-record, zero-axle
and mismatched-spacing cases of test_bwim.py are checked here for their advice as well.)"""

from __future__ import annotations

import numpy as np
import pytest
from test_bwim import A_SEC, L, beam_strain_line, exact_detection, static_record, two_girder_lines

from scenarios.bwim import AxleDetection, CalibrationTruck, InfluenceLine, StrainRecord, calibrate_influence_line, weigh


def test_a_microstrain_record_says_how_to_convert():
    with pytest.raises(ValueError, match=r"largest strain is 55, .*give strain \[-\]: micro-strain times 1e-6 "
                                         r"\(55 µε is 5\.5e-05\)"):  # fmt: skip
        StrainRecord(np.arange(5.0), np.array([0.0, 12.0, 55.0, 20.0, 1.0]), ("G1",))


def test_a_short_record_says_which_times_it_must_cover():
    line = InfluenceLine([0.0, A_SEC, L], beam_strain_line([0.0, A_SEC, L]), ("B",))
    det = exact_detection([0.0, 4.0], 20.0, front_at_zero=-2.0)  # on the line from 0.1 s to 1.3 s
    t = np.arange(0.0, 0.8, 1e-3)
    record = StrainRecord(t, (beam_strain_line(det.positions(t)) * 1e5).sum(axis=1), ("B",))
    with pytest.raises(ValueError, match=r"covers t = 0\.000 \.\.\. 0\.799 s.* from t = 0\.100 to 1\.300 s; give a "
                                         r"record covering the whole passage"):  # fmt: skip
        weigh(record, det, line)


def test_calibration_input_that_is_not_the_trucks_is_refused_with_advice():
    with pytest.raises(ValueError, match=r"at least one axle; give its statically weighed axle loads \[N\]"):
        CalibrationTruck((), ())
    with pytest.raises(ValueError, match=r"2 axle loads need 1 axle spacings \[m\], got 2"):
        CalibrationTruck((60e3, 100e3), (4.0, 1.3))
    truth = two_girder_lines()["lane1"]
    truck = CalibrationTruck((60e3, 100e3), (4.0,))
    t = np.arange(0.0, 3.0, 2e-3)
    three = exact_detection([0.0, 4.0, 5.3], 10.0)  # another truck (three axles) in the detections
    record = static_record([(truth, three, (60e3, 100e3, 90e3))], t, ("G1", "G2"))
    with pytest.raises(ValueError, match=r"pass 0: the detectors saw 3 axles, the calibration truck has 2: give the "
                                         r"detections of that truck alone"):  # fmt: skip
        calibrate_influence_line(truck, [(record, three)], truth.x)
    det = exact_detection([0.0, 5.2], 10.0)
    record = static_record([(truth, det, truck.axle_loads)], t, ("G1", "G2"))
    with pytest.raises(ValueError, match=r"\[5\.2\] m differ from the calibration truck's \[4\.0\] m by 1\.20 m .*"
                                         r"mismatched spacings; give the truck's measured spacings"):  # fmt: skip
        calibrate_influence_line(truck, [(record, det)], truth.x)
    det = exact_detection([0.0, 4.0], 10.0)  # the truck's own pass
    record = static_record([(truth, det, truck.axle_loads)], t, ("G1", "G2"))
    fine = np.linspace(5.0, 5.2, 41)  # 5 mm ordinates, the samples 2 cm apart (2 ms at 10 m/s)
    with pytest.raises(ValueError, match=r"not resolved by the passes .*give a coarser grid"):
        calibrate_influence_line(truck, [(record, det)], fine)


def test_records_detections_and_lines_that_do_not_fit_are_refused():
    with pytest.raises(ValueError, match=r"time must be uniform and increasing \(resample the record first\)"):
        StrainRecord(np.array([0.0, 0.1, 0.3, 0.4]), np.zeros(4), ("G1",))
    with pytest.raises(ValueError, match=r"every axle must pass detector 2 after detector 1"):
        AxleDetection(np.array([-6.0, -2.0]), np.array([[1.0, 1.2], [0.9, 1.5]]))
    with pytest.raises(ValueError, match=r"must be two different positions, got -2 m twice"):
        AxleDetection(np.array([-2.0, -2.0]), np.array([[1.0], [1.2]]))
    line = two_girder_lines()["lane1"]
    det = exact_detection([0.0], 10.0, front_at_zero=-1.0)
    record = StrainRecord(np.arange(0.0, 3.0, 1e-2), np.zeros(300), ("B",))
    with pytest.raises(ValueError, match=r"influence line is for girders \('G1', 'G2'\), the record has \('B',\)"):
        weigh(record, det, line)
