"""Simulated B-WIM measurements: a crossing run with the bridge's dynamics, read as a site would.

``axles(vehicle)`` gives a vehicle's axle offsets [m] and static axle loads [N] (the truth a
static scale would give); ``measure`` runs the crossing (compiled engine) with force points at
the weighing section and returns the girders' bottom-flange strains with gauge noise and each
vehicle's axle detections (``record.detect_axles``: two detectors on the approach, sampled with
the record).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from bridge_ffrf import validation as v
from bridge_ffrf.deck import deck_x_range

from ..crossing import Scenario, VehiclePass
from .record import AxleDetection, StrainRecord, detect_axles, section_labels

#: [m] The axle detectors, before the A1 joint (x = 0) for traffic towards +x (ours).
DETECTORS = (-6.0, -2.0)


def axles(vehicle) -> tuple[np.ndarray, np.ndarray]:
    """(offsets [m] behind the front axle, static loads [N]) of each axle, front first."""
    model = vehicle.model()
    loads = model.static_tyre_loads()
    by_axle: dict[str, list] = {}
    for tyre, load in zip(model.tyres, loads, strict=True):
        entry = by_axle.setdefault(tyre.body or tyre.name, [tyre.x, 0.0])
        entry[1] += float(load)
    x, w = np.array([e[0] for e in by_axle.values()]), np.array([e[1] for e in by_axle.values()])
    order = np.argsort(-x)
    return x.max() - x[order], w[order]


@dataclass(frozen=True)
class Site:
    """The weighing site: the bridge, its weighing section and the record's settings.

    Parameters
    ----------
    bridge : ModalBridge
    points : tuple of str
        The force points of the instrumented girders at the weighing section
        (``("G1@span1_mid", "G2@span1_mid")``; a beam bridge's ``("span1_mid",)``).
    girders : tuple of str
        Their names in the record (``("G1", "G2")``).
    quantity : str
        The channel read at each point: ``"bottom.strain"`` (a girder's bottom flange) or, on a
        beam without fibres, ``"moment"`` turned into a strain by ``scale``.
    scale : float
        Strain [-] per unit of ``quantity``: 1 for a strain, 1 / (E W) [1/(N m)] for a moment
        (E Young's modulus, W the section modulus of the bottom fibre).
    noise : float
        Gauge noise, standard deviation of white noise [-] (strain) added to each sample.
    sections : tuple of str, optional
        The weighing section of each point (``StrainRecord.sections``): several sections are
        weighed together, one least-squares block each. None (the default): the points are one
        section.
    """

    bridge: object
    points: tuple[str, ...] = ("G1@span1_mid", "G2@span1_mid")
    girders: tuple[str, ...] = ("G1", "G2")
    quantity: str = "bottom.strain"
    scale: float = 1.0
    noise: float = 0.0
    sections: tuple[str, ...] | None = None

    def __post_init__(self) -> None:
        points = tuple(v.text("Site", "points", p) for p in v.sequence("Site", "points", self.points))
        girders = tuple(v.text("Site", "girders", g) for g in v.sequence("Site", "girders", self.girders))
        if len(points) != len(girders) or not points:
            raise ValueError(f"Site: give one girder name per point, got points {points} and girders {girders}")
        object.__setattr__(self, "points", points)
        object.__setattr__(self, "girders", girders)
        v.text("Site", "quantity", self.quantity)
        v.positive("Site", "scale", self.scale)
        v.nonnegative("Site", "noise", self.noise)
        object.__setattr__(self, "sections", section_labels("Site", self.sections, girders))

    @property
    def x_range(self) -> tuple[float, float]:
        return deck_x_range(self.bridge)

    def model_line(self, grid, lane: str | None = None):
        """The FE model's influence line of the site (``influence.model_influence_line``)."""
        from .influence import InfluenceLine, model_influence_line

        line = model_influence_line(self.bridge, self.points, grid, quantity=self.quantity, lane=lane)
        return InfluenceLine(line.x, line.ordinates * self.scale, self.girders, lane, "model", self.sections)


def measure(site: Site, road, passes, step: float, seed: int = 0) -> tuple[StrainRecord, list[AxleDetection]]:
    """Run the crossing of ``passes`` (``VehiclePass``, direction +1) on ``road`` with step
    ``step`` [s] and read it as the site: the strain record (with noise of seed ``seed``) and one
    detection per pass, in order."""
    from ..engines import run

    read = tuple(f"{p}.{site.quantity}" for p in site.points)  # only these computed (the same numbers)
    scenario = Scenario(bridge=site.bridge, road=road, passes=list(passes), step_size=step, forces=list(site.points),
                        tail=0.5, channels=read)  # fmt: skip
    with warnings.catch_warnings():  # vehicles sharing wheel tracks (same lane) and lift-off are meant
        warnings.filterwarnings("ignore", message="the vehicles drive .* apart")
        result = run(scenario, engine="compiled")
    strains = site.scale * np.column_stack([result[name] for name in read])
    if site.noise > 0:
        strains = strains + site.noise * np.random.default_rng(seed).standard_normal(strains.shape)
    record = StrainRecord(result.time, strains, site.girders, site.sections)
    detections = []
    for p in scenario.passes:
        offsets, _ = axles(p.vehicle)
        speed = p.speed.top_speed  # constant speed: the passes of this package
        detections.append(detect_axles(offsets, speed, scenario.start_position(p), DETECTORS, step))
    return record, detections


def vehicle_pass(vehicle, speed: float, lane: str, name: str = "truck", lateral: float = 0.0,
                 delay: float = 0.0) -> VehiclePass:  # fmt: skip
    """A pass towards +x in ``lane`` whose front axle reaches x = 0 at ``0.5 + delay`` [s]."""
    return VehiclePass(vehicle, speed=speed, lane=lane, name=name, lateral_position=lateral,
                       start_position=-(0.5 + delay) * speed)  # fmt: skip
