"""The averaged distinct-speed survey: ``study.SURVEY_PASSES`` crossings of one road at distinct
speeds about a nominal one, the residual's spectra averaged (method ``"survey"`` of the study).

Why (docs/driveby.md, 'The survey'): single passes on a rough road scatter by 5-10 % of the
frequency from one pass to the next, because the car's road-driven axle loads drive the bridge
differently on every pass; at one speed on one road that drive repeats (two passes at the same
speed with new sensor noise agreed to 0.1-0.8 points), so only passes at distinct speeds average
out, and distinct speeds also move the two lines f -+ v / (2 L_k) of a mode seen through two
half-waves while f stays. The floor study (``reach``) ran 11 passes at ``study.speed_factors``
about 2 m/s (1-3 m/s) on roughness samples 1-3 of classes A and B, which the study (sample 0)
does not use, and met 2 % median and 5 % worst on every bridge with the flags set aside; so a
survey is those 11 passes at the study's 10 % speed step (``study.SPEED_STEP``: 0.5-1.5 times
the nominal speed), chosen on those fresh roads and judged in the study on its own roads.

A survey's passes are a study group's with more passes (``study.survey_passes``), on a road long
enough for the slowest (``study.survey_road``); each pass has its own sensor noise and, with
traffic, its own traffic. The averaged spectrum is identified and flagged as the study's
``peak-average`` is (``runs.average_rows``: the ``snr`` test with the passes' effective degrees
of freedom, the passes' split models averaged, ``blind`` on their RMS gain, ``spread`` from the
passes' own peaks by Student's t).
"""

from __future__ import annotations

from .identify import search_bands
from .matched import MATCHED_METHOD, identify_matched
from .runs import average_rows, blind_average, result_row, single_rows

#: The survey's method name in the study's ``method`` column.
SURVEY_METHOD = "survey"
#: The signal a survey averages (the residual of the front and rear contact points: the road removed).
SURVEY_SIGNAL = "residual"


def survey_rows(passes: list, bridge, settings, singles: bool = False, matched: bool = True) -> list[dict]:
    """The rows of a survey's passes (``study.survey_passes``, ``runs.PassSignals``) over ``bridge``
    (a ``bridges.StudyBridge``) with ``settings`` (a ``study.DriveBySettings``: bands, tolerance,
    outlier level): one per mode, ``pass`` ``"all"``, signal ``"residual"``, method ``"survey"``
    (the columns of ``runs.group_rows``); with ``matched``, also one per mode by the matched stack
    of the same passes (method ``"matched"``, ``matched_rows``); with ``singles``, also each
    pass's own residual peak (``pass`` its number, method ``"peak"``, ``runs.single_rows``)."""
    bands = search_bands(bridge.true_hz, settings.band_width)
    common = (bands, bridge.true_hz)
    rows = average_rows(passes, SURVEY_SIGNAL, *common, bridge.half_waves, settings.tolerance, settings.outlier_level,
                        SURVEY_METHOD)  # fmt: skip
    if matched:
        rows += matched_rows(passes, bridge, settings)
    if singles:
        for j, p in enumerate(passes):
            rows += single_rows(p, j, SURVEY_SIGNAL, *common, settings.resolution, bridge.half_waves,
                                settings.tolerance, settings.outlier_level)  # fmt: skip
    return rows


def matched_rows(passes: list, bridge, settings) -> list[dict]:
    """The rows (as ``survey_rows``) of the matched stack (``matched.identify_matched``) of a
    survey's residuals: each mode projected on its shape along the path
    (``bridges.StudyBridge.path_shapes``) at each pass's speed, flagged ``blind`` as the survey is;
    none where the bridge has no shapes or the passes no residual."""
    if bridge.path_shapes is None or any(p.residual_x is None for p in passes):
        return []
    bands = search_bands(bridge.true_hz, settings.band_width)
    records = [(p.signals[SURVEY_SIGNAL][0][:, 0], p.residual_x, p.speed) for p in passes]
    roads = [p.signals[SURVEY_SIGNAL][1][:, 0] for p in passes]
    first = passes[0]
    found = [identify_matched(records, first.fs, band, shape, first.vehicle_hz, roads, settings.tolerance,
                              settings.outlier_level, warn=False)
             for band, shape in zip(bands, bridge.path_shapes, strict=True)]  # fmt: skip
    found = blind_average(found, [p.lag for p in passes], bridge.true_hz)
    return [result_row("all", SURVEY_SIGNAL, MATCHED_METHOD, k, ident, f) for k, (ident, f) in
            enumerate(zip(found, bridge.true_hz, strict=True))]  # fmt: skip
