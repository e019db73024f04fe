"""Damage from drive-by: a stiffness loss over a stretch of a bridge, detected as a drop of its
identified frequencies and located from the apparent profile (``damage_locate``).

The damage: the stiffness times (1 - loss) over the zone from a quarter to a half of the first
span (``damage_zone``; on the study's 25 m beam 6.25-12.5 m, centre 9.375 m; on the paper bridge
13.25-26.5 m, centre 19.875 m) of every bridge of the study (``damage_bridges``: the beams, the
paper bridge and users' files of a beam or of a plate deck on girders): a beam's EI
(``bridges.damaged_beam``), a plate deck's girders (``weaken_girders``: the beam elements of
``GIRDER_SECTIONS``, every stiffness of theirs, ``bridge_ffrf.fe.damage.weakened``: a section loss;
the deck is not weakened). Each state (sound, damaged) is surveyed over the same road by the
bridge's sensor vehicle (``SENSORS``: the 1.3 t car on the study's beams, where it locates 10 %
losses; the 18 t two-axle truck elsewhere, whose deflection of the heavier decks the car's noise
swamped) without other traffic (the damaged state's survey with the sensor noise of another
day: ``DAMAGED_SURVEY``) three times: ``settings.passes`` passes about ``SPEED`` for the
frequencies by the averaged spectrum, ``damage_survey.DROP_SURVEY`` (11 passes about 5 m/s) for
the matched drop, and ``PROFILE_PASSES`` passes about ``PROFILE_SPEED`` for the apparent profile,
the passes' speeds ``study.speed_factors`` times the nominal one, the same in both states.

Frequencies: mode 1 and 2 by the residual's averaged spectrum (``runs``). The identified drop of
mode n is (f_sound - f_damaged) / f_sound of the identified frequencies, against the true drop
of the two modal models. Its standard uncertainty combines the two identified frequencies'
(``uncertainty``: the noise about each peak, independent between the states), u_drop =
sqrt(u_sound^2 + u_damaged^2) / f_sound (ISO/IEC Guide 98-3, GUM, 5.1.2); the moving sensor's split
bias (``split``) is the same in both states (same vehicle, speeds and mode shape) and cancels. A
drop is flagged ``"drop uncertain"`` where its 95 % bound ``COVERAGE`` u_drop is more than
``DROP_TOLERANCE`` of the drop it claims (or the drop is not positive). A drop counts as detected
when both states' identifications are unflagged, the drop is not flagged and it exceeds twice
the spread (max - min) of the sound state's passes relative to its frequency.

The matched drop (columns ``matched_*``, mode 1): ``damage_drop.matched_drop`` of the two states'
matched stacks (``matched``) on the sound bridge's shape, with a paired jackknife over the passes
for the road-driven part that does not cancel; detected where unflagged. Its fresh draws
(``MATCHED_DRAWS``): the share within ``DROP_TOLERANCE`` of the true drop, the share unflagged and
within (``matched_detected_mc``), and the share unflagged but further off (``matched_silent_mc``).

Fresh surveys: every state's two surveys again under ``DRAWS`` fresh draws of the sensor noise
(the same simulated crossings; a Monte Carlo, JCGM 101:2008): the drop's standard deviation and
the share of draws within ``DROP_TOLERANCE`` of the true drop (``_frequency_draws``), and the
share located, the share located wrongly without a flag and the loss's mean and deviation
(``damage_locate.Locator.monte_carlo``): what a survey on another day would give.

Location: ``damage_locate`` (OBrien & Keenahan 2015), x from the bridge's start,
with its bootstrap interval, the loss it implies and its flag; ``located`` where that flag is
``"ok"`` and the centre is within L / 8 of the true one (the issue's target). For comparison the
older estimate from the ratio of the two modes' drops (Cawley, P. & Adams, R.D., 1979, "The
location of defects in structures from measurements of natural frequencies", J. Strain Anal.
14(2), 49-57: a small stiffness loss lowers f_n^2 by mode n's share of strain energy in the
stretch, for a simply supported beam proportional to the integral of sin^2(n pi x / L) over it, so
the ratio depends on where the stretch is, not how deep), which needs mode 2 and cannot tell x
from L - x (given from the nearer support; NaN on a continuous beam).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from bridge_ffrf import reduce_bridge
from bridge_ffrf.fe.damage import weakened

from .bridges import BEAMS, beam_model, damaged_beam, from_modal, user_model
from .damage_drop import DROP_TOLERANCE, matched_drop
from .damage_locate import BOOTSTRAP, POSITION_TOLERANCE, make_locator
from .damage_profile import profile_curves
from .damage_survey import DROP_SURVEY, matched_stacks, plan_runs, survey_records, survey_runs, survey_signals
from .damage_zones import ZoneChanges, zone_changes
from .identify import search_bands
from .quality import COVERAGE
from .runs import group_rows
from .study import noise_seed, road_label, speed_factors

SPAN = BEAMS["beam"]["span"]
ZONE = (SPAN / 4, SPAN / 2)
LOSSES = (0.05, 0.1, 0.2, 0.3)
ROADS = ("smooth", "A", "B", "C")
#: The noise seeds' sample of the damaged state's survey [-] (the sound state's is 0): a survey on
#: another day has its own sensor noise, which must not cancel in the drop (``study.noise_seed``).
DAMAGED_SURVEY = 1
SPEED = 5.0  # [m/s] nominal (2 m/s, with and without traffic, came out worse: docs/driveby.md)
#: [m/s] nominal speed and passes of the apparent profile's survey (its signal grows as the speed
#: squared, the noise in its band as the root of the speed: 10 m/s located what 5 m/s could not,
#: docs/driveby.md).
PROFILE_SPEED, PROFILE_PASSES = 10.0, 5
SIGNAL, METHOD = "residual", "peak-average"
#: The sensor noise's seeds of the drop survey's fresh draws: ``FREQUENCY_SEED`` and its draw's,
#: this far on (the three-pass survey's draws use the first passes' seeds).
MATCHED_SEED = 500
#: Fresh sensor-noise draws of the drop survey [-]: fewer than ``DRAWS``, for the cost (each draw is
#: eleven passes' signals and stacks; the plans' trial on fresh roads, ``damage_plans``, adds more).
MATCHED_DRAWS = 5
#: Fresh sensor-noise draws of each survey [-]: the real scatter of the drop and of the location
#: over repeated surveys (a Monte Carlo, JCGM 101:2008), beside the study's own survey.
DRAWS = 10
#: The first seed of those draws (far from the study's, ``study.noise_seed``, and the locator's).
FREQUENCY_SEED = 4_000_000_000
#: The paper bridge of the damage study (``scenarios.paper.paper_bridge``'s bearings and case):
#: the drive-by study's (``bridges.study_bridge``).
PAPER_BRIDGE = ("pin", "WO")
#: The beam sections a plate deck's damage weakens: the girders (``bridge_ffrf.girder_bridge``'s names).
GIRDER_SECTIONS = ("girder", "girder_pier")
#: The sensor vehicle of the damage study per bridge; ``DEFAULT_SENSOR`` on the others.
SENSORS = {"beam": "two_axle_car", "beam40": "two_axle_car"}
DEFAULT_SENSOR = "two_axle_truck"
DAMAGE_COLUMNS = (
    "bridge", "road", "loss", "sensor", "mode", "f_sound [Hz]", "f_damaged [Hz]", "drop_true [-]",
    "drop_identified [-]", "drop_uncertainty [-]", "spread [-]", "flag", "detected", "drop_sd_mc [-]",
    "drop_within_mc [-]", "matched_drop [-]", "matched_uncertainty [-]", "matched_coverage [-]", "matched_flag",
    "matched_detected", "matched_sd_mc [-]", "matched_within_mc [-]", "matched_detected_mc [-]",
    "matched_silent_mc [-]", "x_true [m]", "x_identified [m]", "x_low [m]", "x_high [m]", "x_error [m]", "x_flag",
    "located", "loss_identified [-]", "loss_uncertainty [-]", "located_share_mc [-]", "silent_share_mc [-]",
    "x_error_p95_mc [m]", "loss_mean_mc [-]", "loss_sd_mc [-]", "x_cawley_adams [m]",
)  # fmt: skip


def drop_flag(f_sound: float, u_sound: float, f_damaged: float, u_damaged: float, tolerance=DROP_TOLERANCE,
              coverage: float = COVERAGE):  # fmt: skip
    """(drop [-], its standard uncertainty [-], flagged) of two identified frequencies [Hz] and
    their standard uncertainties [Hz] (module docstring: flagged where ``coverage`` times the
    uncertainty exceeds ``tolerance`` of the drop, or the drop is not positive; a NaN
    uncertainty is not known, so flagged)."""
    drop = (f_sound - f_damaged) / f_sound
    u = float(np.hypot(u_sound, u_damaged) / f_sound)
    return drop, u, not (drop > 0 and np.isfinite(u) and coverage * u <= tolerance * drop)


def energy_share(n: int, centre: float, length: float, span: float = SPAN) -> float:
    """Integral of sin^2(n pi x / L) over [centre -+ length / 2] over L / 2 [-] (module docstring)."""
    a, b = centre - length / 2, centre + length / 2
    k = n * np.pi / span
    return float(((b - a) / 2 - (np.sin(2 * k * b) - np.sin(2 * k * a)) / (4 * k)) / (span / 2))


def locate(drop1: float, drop2: float, length: float, span: float = SPAN) -> float:
    """Centre [m] from the nearer support of the damaged stretch whose predicted drop ratio is
    nearest ``drop2 / drop1`` (Cawley & Adams, module docstring); NaN for a drop that is not positive."""
    if not (drop1 > 0 and drop2 > 0):
        return float("nan")
    centres = np.linspace(length / 2, span / 2, 401)
    predicted = np.array([energy_share(2, c, length, span) / energy_share(1, c, length, span) for c in centres])
    return float(centres[np.argmin(np.abs(np.log(predicted / (drop2 / drop1))))])


def spans(model) -> np.ndarray:
    """[m] the span lengths of a bridge model, between its support lines along x."""
    x = np.unique(np.round([model.node_xyz[s.node, 0] for s in model.supports], 9))
    return np.diff(x)


def damage_zone(model) -> tuple[float, float]:
    """[m] from the bridge's start: a quarter to a half of the first span (module docstring)."""
    x0 = float(model.node_xyz[:, 0].min())
    first = float(spans(model)[0])
    return (x0 + first / 4, x0 + first / 2)


def damage_bridges(settings) -> list[tuple[str, object]]:
    """(name, sound ``BridgeModel``) of every bridge of ``settings`` (module docstring): its named
    beams, the paper bridge and the bridge files that define a beam model or a plate deck on
    girders (``GIRDER_SECTIONS``); a warning names a file that is neither, which the damage study
    leaves out."""
    from pathlib import Path

    from bridge_ffrf.validation import warn

    out = []
    for name in settings.bridges:
        if name in BEAMS:
            out.append((name, beam_model(name)))
        elif name == "paper":
            from ..paper.bridge import paper_bridge

            out.append((name, paper_bridge(*PAPER_BRIDGE)))
    for path in settings.bridge_files:
        model = user_model(path)
        beam = len(model.shell_nodes) == 0 and len(model.beam_nodes) > 0
        if beam or set(GIRDER_SECTIONS) & set(model.beam_section):
            out.append((Path(path).stem, model))
        else:
            warn(f"damage study: {path} is left out: it is neither a beam model nor a plate deck on beam "
                 f"sections named {' or '.join(GIRDER_SECTIONS)} (the girders it would weaken)")  # fmt: skip
    return out


def sensor_of(name: str) -> str:
    """The sensor vehicle of the damage study on bridge ``name`` (``SENSORS``)."""
    return SENSORS.get(name, DEFAULT_SENSOR)


def weaken_girders(model, loss: float, zone):
    """``model`` with the stiffness of its girders (``GIRDER_SECTIONS``) over ``zone`` [m] times
    (1 - ``loss``) (``bridge_ffrf.fe.damage.weakened``): a loss of the girders' section."""
    return weakened(model, loss, zone, [s for s in GIRDER_SECTIONS if s in set(model.beam_section)])


def candidate_changes(model, length: float, sensor: str, lane_y: float) -> ZoneChanges:
    """The flexibility change of every candidate zone of ``length`` [m] (``damage_locate.zone_changes``):
    on a beam its nodes, on a plate deck the lines of the ``sensor`` vehicle's tyres about ``lane_y`` [m]
    with the girders weakened (``weaken_girders``)."""
    if len(model.shell_nodes) == 0:
        return zone_changes(model, length)
    from .sensors import sensor_vehicle

    tyres = sorted({t.y for t in sensor_vehicle(sensor).model().tyres})
    return zone_changes(model, length, weaken_girders, lane_y + np.array(tyres))


def damaged(model, loss: float, zone):
    """The damaged model of the study: a beam's EI (``bridges.damaged_beam``), a plate deck's
    girders (``weaken_girders``), times (1 - ``loss``) over ``zone`` [m]."""
    return damaged_beam(model, loss, zone) if len(model.shell_nodes) == 0 else weaken_girders(model, loss, zone)


def _frequency_draws(bridge, road, runs, settings, seed: int, draws: int) -> np.ndarray:
    """(``draws``, 2) [Hz]: modes 1 and 2 by the residual's averaged spectrum of the survey
    ``runs`` under fresh sensor noise (seeds from ``seed``) added to its noise-free records."""
    from .methods import identify_average

    bands = search_bands(bridge.true_hz, settings.band_width)
    out = []
    for m in range(draws):
        seeds = [seed + 1000 * m + p for p in range(len(runs))]
        records = survey_records(runs, settings.noise_psd, seeds)
        signals = survey_signals(records, runs, road, settings)
        xs = [p.signals[SIGNAL][0][:, 0] for p in signals]
        out.append([i.frequency for i in identify_average(xs, signals[0].fs, bands, warn=False)])
    return np.array(out)


def _state(model, road, settings, survey: int, n_modes: int, sensor: str, drop_road, reference=None) -> dict:
    """One state's survey: its frequency rows (``runs.group_rows``, the study's noise seeds), its
    true frequencies [Hz], its frequencies under fresh noise (``DRAWS``: ``_frequency_draws``),
    its profile survey's records, noise-free and with the study's noise, and its drop survey's
    matched stacks (``DROP_SURVEY`` over ``drop_road``, on the ``reference`` bridge's shapes, the
    sound one's; ``None``: its own) with the study's noise and under ``DRAWS`` fresh draws."""
    bridge = from_modal(model.name, reduce_bridge(model, n_modes=n_modes))
    runs = survey_runs(bridge, road, SPEED, settings.passes, settings, sensor)
    records = survey_records(runs, settings.noise_psd, [noise_seed(survey, SPEED, p) for p in range(len(runs))])
    # the residual's rows alone (the others are not used here; its rows do not depend on them)
    passes = [
        dataclasses.replace(p, signals={SIGNAL: p.signals[SIGNAL]})
        for p in survey_signals(records, runs, road, settings)
    ]
    bands = search_bands(bridge.true_hz, settings.band_width)
    rows = group_rows(passes, bands, bridge.true_hz, settings.resolution, bridge.half_waves, settings.tolerance,
                      settings.outlier_level)  # fmt: skip
    profile = survey_runs(bridge, road, PROFILE_SPEED, PROFILE_PASSES, settings, sensor)
    seeds = [noise_seed(survey, PROFILE_SPEED, p) for p in range(PROFILE_PASSES)]
    seed = FREQUENCY_SEED + 100_000_000 * survey
    reference = bridge if reference is None else reference
    drop_runs = plan_runs(bridge, drop_road, DROP_SURVEY, settings, sensor)
    study_seeds = [noise_seed(survey, speed, p) for speed, n in DROP_SURVEY for p in range(n)]
    return {"rows": rows, "true_hz": bridge.true_hz, "bridge": bridge, "bands": bands,
            "draws": _frequency_draws(bridge, road, runs, settings, seed, DRAWS),
            "clean": survey_records(profile, 0.0, [None] * len(profile)),
            "measured": survey_records(profile, settings.noise_psd, seeds),
            "matched": matched_stacks(reference, drop_runs, drop_road, settings, study_seeds),
            "matched_draws": [matched_stacks(reference, drop_runs, drop_road, settings,
                                             [seed + 1000 * m + MATCHED_SEED + p for p in range(len(drop_runs))])
                              for m in range(MATCHED_DRAWS)]}  # fmt: skip


def _pick(rows, mode):
    avg = [r for r in rows if (r["signal"], r["method"], r["mode"]) == (SIGNAL, METHOD, mode)][0]
    singles = [r["f_identified [Hz]"] for r in rows if (r["signal"], r["method"], r["mode"]) == (SIGNAL, "peak", mode)]
    return avg, (max(singles) - min(singles)) / avg["f_identified [Hz]"]


def _matched_columns(sound: dict, damaged: dict, mode: int, true: float) -> dict:
    """The ``matched_*`` columns of ``mode``'s drop (``damage_drop.matched_drop``) of the study's
    drop surveys and of their fresh draws, against the ``true`` drop [-]; NaN and ``"not
    surveyed"`` but for mode 1 (``damage_survey.matched_stacks`` stacks mode 1 only)."""
    if mode > len(sound["matched"]):
        return {c: float("nan") for c in DAMAGE_COLUMNS if c.startswith("matched_")} | {
            "matched_flag": "not surveyed", "matched_detected": False}  # fmt: skip
    band = sound["bands"][mode - 1]
    found = matched_drop(sound["matched"][mode - 1], damaged["matched"][mode - 1], band)
    draws = [matched_drop(s[mode - 1], d[mode - 1], band)
             for s, d in zip(sound["matched_draws"], damaged["matched_draws"], strict=True)]  # fmt: skip
    drops = np.array([x.drop for x in draws])
    within = np.abs(drops - true) <= DROP_TOLERANCE * true
    trusted = np.array([x.flag == "ok" for x in draws])
    return {"matched_drop [-]": found.drop, "matched_uncertainty [-]": found.uncertainty,
            "matched_coverage [-]": found.coverage, "matched_flag": found.flag, "matched_detected": found.flag == "ok",
            "matched_sd_mc [-]": float(np.std(drops, ddof=1)), "matched_within_mc [-]": float(np.mean(within)),
            "matched_detected_mc [-]": float(np.mean(trusted & within)),
            "matched_silent_mc [-]": float(np.mean(trusted & ~within))}  # fmt: skip


def _drop_rows(sound: dict, damaged: dict) -> list[dict]:
    """The two modes' frequency rows of one damaged state against the sound one (``_state``): the
    residual's averaged spectrum (``SIGNAL``, ``METHOD``) and the matched drop (``matched_*``)."""
    out = []
    sound_hz, damaged_hz = sound["true_hz"], damaged["true_hz"]
    for mode in (1, 2):
        s, spread = _pick(sound["rows"], mode)
        d, _ = _pick(damaged["rows"], mode)
        drop, u, uncertain = drop_flag(s["f_identified [Hz]"], s["uncertainty [Hz]"], d["f_identified [Hz]"],
                                       d["uncertainty [Hz]"])  # fmt: skip
        parts = [] if s["flag"] == d["flag"] == "ok" else [f"sound {s['flag']}, damaged {d['flag']}"]
        flag = "; ".join(parts + (["drop uncertain"] if uncertain else [])) or "ok"
        true = float(1 - damaged_hz[mode - 1] / sound_hz[mode - 1])
        draws = 1 - damaged["draws"][:, mode - 1] / sound["draws"][:, mode - 1]
        out.append({"mode": mode, "f_sound [Hz]": float(sound_hz[mode - 1]),
                    "f_damaged [Hz]": float(damaged_hz[mode - 1]), "drop_true [-]": true,
                    "drop_identified [-]": drop, "drop_uncertainty [-]": u, "spread [-]": spread, "flag": flag,
                    "detected": flag == "ok" and drop > 2 * spread, "drop_sd_mc [-]": float(np.std(draws, ddof=1)),
                    "drop_within_mc [-]": float(np.mean(np.abs(draws - true) <= DROP_TOLERANCE * true)),
                    **_matched_columns(sound, damaged, mode, true)})  # fmt: skip
    return out


def _same_paths(records, others) -> bool:
    """Whether two surveys' records are along the same tyre paths at the same sampling by the same vehicle."""
    return len(records) == len(others) and all(
        r.fs == o.fs and r.accelerations.shape == o.accelerations.shape and np.array_equal(r.tyre_x, o.tyre_x)
        and np.array_equal(r.model.static_tyre_loads(), o.model.static_tyre_loads())
        for r, o in zip(records, others, strict=True)
    )  # fmt: skip


def _locator(known, model, zone, sound: dict, settings, changes, lane_y):
    """(records, ``Locator``) of the sound state's noise-free profile records (``_state``): ``known``
    again where it was made for records along the same paths at the same sampling and the same
    first frequency (its templates and noise bank depend on nothing else, not on the road: one
    locator serves every road of a bridge), else a new one from the candidate zones' ``changes``."""
    records, f1 = sound["clean"], float(sound["true_hz"][0])
    if known is not None and known[2] == f1 and _same_paths(known[0], records):
        return known
    locator = make_locator(model, records, zone[1] - zone[0], f1, settings.noise_psd, BOOTSTRAP + DRAWS,
                           changes=changes, lane_y=lane_y)  # fmt: skip
    return records, locator, f1


def _location(model, zone, sound: dict, damaged: dict, drops, changes, lane_y, locator) -> tuple[dict, dict]:
    """The location columns of one damaged state (``_state``), and its profile curves
    (``profile_curves``), by the sound survey's ``locator`` (``_locator``) and the candidate zones'
    ``changes`` (``candidate_changes``)."""
    length = zone[1] - zone[0]
    pairs = list(zip(sound["measured"], damaged["measured"], strict=True))
    found = locator.locate(locator.difference(pairs))
    x_true = float(np.mean(zone))
    mc = locator.monte_carlo(locator.difference(list(zip(sound["clean"], damaged["clean"], strict=True))), x_true)
    span = float(np.sum(spans(model)))
    single = len(spans(model)) == 1
    out = {"x_true [m]": x_true, "x_identified [m]": found.centre, "x_low [m]": found.interval[0],
           "x_high [m]": found.interval[1], "x_error [m]": found.centre - x_true, "x_flag": found.flag,
           "located": found.flag == "ok" and abs(found.centre - x_true) <= POSITION_TOLERANCE * span,
           "loss_identified [-]": found.loss, "loss_uncertainty [-]": found.u_loss,
           "located_share_mc [-]": mc["located_share"], "silent_share_mc [-]": mc["silent_share"],
           "x_error_p95_mc [m]": mc["x_error_p95"],
           "loss_mean_mc [-]": mc["loss_mean"], "loss_sd_mc [-]": mc["loss_sd"],
           "x_cawley_adams [m]": locate(*drops, length, span) if single else float("nan")}  # fmt: skip
    return out, profile_curves(changes, pairs, found, sound["true_hz"][0], lane_y=lane_y)


def run_damage(settings, roads=ROADS, losses=LOSSES, progress=None, bridges=None) -> list[dict]:
    """Rows (``DAMAGE_COLUMNS``) of every bridge (``damage_bridges``; or ``bridges``, a list of
    (name, model)), road and loss (module docstring); each (bridge, road, loss)'s mode-1 row also
    carries ``"profile"``, its apparent-profile curves (``damage_profile.profile_curves``)."""
    from .passes import make_road

    out = []
    for name, model in damage_bridges(settings) if bridges is None else bridges:
        n_modes = 6 if name in BEAMS else settings.paper_modes
        zone, sensor = damage_zone(model), sensor_of(name)
        probe = from_modal(model.name, reduce_bridge(model, n_modes=n_modes))
        lane_y = probe.modal.lanes[probe.sensor_lane][0] if probe.sensor_lane else 0.0
        changes = candidate_changes(model, zone[1] - zone[0], sensor, lane_y)
        known = None
        for road_name in roads:
            road = make_road(road_name, 0, probe, SPEED * min(speed_factors(settings.passes)))
            # the same road (seed, class) long enough for the drop survey's slowest pass
            drop_road = make_road(road_name, 0, probe, min(v * min(speed_factors(n)) for v, n in DROP_SURVEY))
            sound = _state(model, road, settings, 0, n_modes, sensor, drop_road)
            known = _locator(known, model, zone, sound, settings, changes, lane_y)
            for loss in losses:
                weak = damaged(model, loss, zone)
                found = _state(weak, road, settings, DAMAGED_SURVEY, n_modes, sensor, drop_road, sound["bridge"])
                rows = _drop_rows(sound, found)
                drops = [r["drop_identified [-]"] for r in rows]
                where, curves = _location(model, zone, sound, found, drops, changes, lane_y, known[1])
                common = {"bridge": name, "road": road_name, "loss": loss, "sensor": sensor, **where}
                out += [{**common, **r} for r in rows]
                out[-2]["profile"] = curves
                if progress is not None:
                    progress(f"damage: {name}, {road_label(road_name)}, {100 * loss:g} % loss of stiffness, {sensor}")
    return out


def smallest_detectable(rows, road: str, mode: int = 1, bridge: str = "beam", column: str = "detected") -> float:
    """The smallest loss [-] on ``bridge`` and ``road`` whose ``column`` (``"detected"`` by
    ``mode``'s drop, or ``"located"``) is true; NaN if none is."""
    found = [r["loss"] for r in rows if (r["bridge"], r["road"], r["mode"]) == (bridge, road, mode) and r[column]]
    return float(min(found)) if found else float("nan")
