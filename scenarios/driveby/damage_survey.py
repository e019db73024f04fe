"""The damage study's surveys: a state's passes (noise-free crossings), their records with a
sensor noise per pass, their signals, and the matched stacks of the drop's survey
(``damage_drop``)."""

from __future__ import annotations

from .identify import search_bands
from .study import speed_factors

#: The drop's survey by the matched stack (``damage_drop``): (nominal speed [m/s], passes) per
#: group, the passes at ``study.speed_factors`` about it. 11 passes about 5 m/s (2.5-7.5 m/s),
#: chosen on fresh roads (roughness samples 1-3, never the study's; ``damage_plans``,
#: docs/driveby/damage_plans.csv) against 11 about 10 m/s and both groups together: of 288 drops
#: each, it put 61 of the 72 30 % drops within 25 % (10 m/s: 46, both: 66) and trusted 14 (10 m/s:
#: 0, both: 6), 12 of them right (both: 5); 2 were trusted and more than 25 % off (both: 1). It
#: trusts the most right drops for half the driving of both groups; the price is those 2.
DROP_SURVEY = ((5.0, 11),)


def survey_runs(bridge, road, speed: float, passes: int, settings, sensor: str) -> list:
    """(scenario, result) of each pass of a survey of ``passes`` passes about ``speed`` [m/s] by
    ``sensor`` over ``bridge`` (a ``bridges.StudyBridge``) and ``road``, noise-free."""
    from .passes import crossing, run_pass

    out = []
    for factor in speed_factors(passes):
        sc = crossing(bridge, sensor, speed * factor, road, None, settings.step_size)
        out.append((sc, run_pass(sc)))
    return out


def plan_runs(bridge, road, plan, settings, sensor: str) -> list:
    """``survey_runs`` of every (nominal speed [m/s], passes) group of ``plan``, in order."""
    return [r for speed, passes in plan for r in survey_runs(bridge, road, speed, passes, settings, sensor)]


def survey_records(runs, psd: float, seeds) -> list:
    """The sensor's record of each run with the noise of PSD ``psd`` [(m/s^2)^2/Hz] and its seed
    (``None``: none), as ``study.group_passes`` measures it."""
    from ..crossing.scenario import DEFAULT_APPROACH_TIME
    from .sensors import SensorNoise, measure

    return [measure(res, sc, "sensor", noise=None if seed is None else SensorNoise(psd, seed=seed),
                    margin=DEFAULT_APPROACH_TIME) for (sc, res), seed in zip(runs, seeds, strict=True)]  # fmt: skip


def survey_signals(records, runs, road, settings) -> list:
    """The ``runs.PassSignals`` of each record of ``runs`` (as ``study.group_passes``)."""
    from .passes import road_under_tyres
    from .runs import pass_signals

    pairs = zip(records, runs, strict=True)
    return [pass_signals(r, road_under_tyres(road, r, sc), settings.f_max) for r, (sc, _) in pairs]


#: The modes of the drop survey's stacks (the first: the issue's frequency drop; each mode costs
#: three matched stacks per draw).
DROP_MODES = 1


def matched_stacks(reference, runs, road, settings, seeds, modes: int = DROP_MODES) -> list:
    """The first ``modes`` bending modes' ``damage_drop.StateStack`` of the survey ``runs`` with the sensor noise
    of ``seeds`` (one per run; ``settings.noise_psd``): the residual's matched stack on the
    ``reference`` bridge's bands and shapes (the sound bridge's, a ``bridges.StudyBridge``),
    flagged ``blind`` as the survey is (``runs.blind_average``)."""
    import dataclasses

    from .damage_drop import state_stack
    from .runs import blind_average

    signals = survey_signals(survey_records(runs, settings.noise_psd, seeds), runs, road, settings)
    records = [(p.signals["residual"][0][:, 0], p.residual_x, p.speed) for p in signals]
    roads = [p.signals["residual"][1][:, 0] for p in signals]
    first = signals[0]
    bands = search_bands(reference.true_hz, settings.band_width)[:modes]
    stacks = [state_stack(records, first.fs, band, shape, first.vehicle_hz, roads, settings.outlier_level)
              for band, shape in zip(bands, reference.path_shapes[:modes], strict=True)]  # fmt: skip
    blind = blind_average([s.ident for s in stacks], [p.lag for p in signals], reference.true_hz[:modes])
    return [dataclasses.replace(s, ident=ident) for s, ident in zip(stacks, blind, strict=True)]
