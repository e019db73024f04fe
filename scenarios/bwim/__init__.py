"""Bridge weigh-in-motion (B-WIM): weigh trucks axle by axle from girder strains (docs/bwim.md).

Workflow with measured data: a ``StrainRecord`` (bottom-flange strains [-] of the girders at the
weighing section, or at several, each column labelled with its section) and, per vehicle, an
``AxleDetection`` (the times its axles passed two detectors) -> an ``InfluenceLine`` per lane,
calibrated from passes of a pre-weighed truck (``CalibrationTruck``,
``calibrate_influence_line``; the model's own by ``model_influence_line``) -> ``weigh_record``
(Moses' least squares, Tikhonov-regularised for axle groups, multiple presence solved jointly
and flagged) -> ``Weighing`` per vehicle -> graded by ``cost323.grade``. The simulated study
(``vbi bwim``) is in ``study`` and ``report``.
"""

from .cost323 import CLASSES, TOLERANCES, confidence_level, grade
from .estimator import stacked_floor
from .influence import CalibrationTruck, InfluenceLine, calibrate_influence_line, model_influence_line
from .moses import GROUP_SPACING, Weighing, axle_groups, events, weigh, weigh_record
from .record import MAX_STRAIN, AxleDetection, StrainRecord, detect_axles
from .regularise import PARAMETER_RULES, gcv, lcurve, tikhonov

__all__ = [
    "CLASSES",
    "GROUP_SPACING",
    "MAX_STRAIN",
    "PARAMETER_RULES",
    "TOLERANCES",
    "AxleDetection",
    "CalibrationTruck",
    "InfluenceLine",
    "StrainRecord",
    "Weighing",
    "axle_groups",
    "calibrate_influence_line",
    "confidence_level",
    "detect_axles",
    "events",
    "gcv",
    "grade",
    "lcurve",
    "model_influence_line",
    "stacked_floor",
    "tikhonov",
    "weigh",
    "weigh_record",
]
