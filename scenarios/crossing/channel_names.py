"""The names and units of a crossing's channels, known before it runs (``all_channels``;
``expected_channels``: those ``Scenario.channels`` chooses). ``scenarios.crossing.channels``
builds them; ``Scenario`` checks its ``channels`` against them.
"""

from __future__ import annotations

from .footing_channels import footing_units
from .forces import force_units

MODAL_UNIT = "m*kg^0.5"  # a modal coordinate of mass-normalised shapes


def body_channel_stems(scenario, vehicles=None) -> list[str]:
    """``"<vehicle>.<body>.<dof>"`` of every vehicle body DOF, the keys ``States.bodies`` must have
    (``vehicles``: the passes' models if built, as ``Prepared.vehicles``)."""
    vehicles = [p.vehicle.model() for p in scenario.passes] if vehicles is None else vehicles
    return [f"{p.name}.{b}.{d}" for p, m in zip(scenario.passes, vehicles, strict=True) for b, d in m.coordinates]


def varying_speed(scenario) -> bool:
    """Whether a pass changes speed: its tyres then load the deck along x, and every bearing
    has a longitudinal reaction channel ``<bearing>.reaction_x``."""
    return any(p.speed.varies for p in scenario.passes)


def expected_channels(scenario, vehicles=None) -> dict[str, str]:
    """Every channel a run of ``scenario`` gives, with its unit, known before running
    (``vehicles``: the passes' models if built, as ``Prepared.vehicles``): those of
    ``Scenario.channels`` when it names them, else ``all_channels``."""
    out = all_channels(scenario, vehicles)
    if scenario.channels is None:
        return out
    chosen = set(scenario.channels)
    return {c: unit for c, unit in out.items() if c in chosen}


def all_channels(scenario, vehicles=None) -> dict[str, str]:
    """Every channel a scenario can give (``Scenario.channels = None``), with its unit. Made once
    per scenario and vehicle models (kept in the frozen scenario's ``__dict__``: ``Scenario``
    checks its channels against them, and every run's channels again; a traffic stream makes a
    scenario per window)."""
    vehicles = [p.vehicle.model() for p in scenario.passes] if vehicles is None else vehicles
    kept = getattr(scenario, "__dict__", {}).get("_all_channels")
    same = kept is not None and len(kept[0]) == len(vehicles)
    if same and all(a is b for a, b in zip(kept[0], vehicles, strict=True)):
        return dict(kept[1])
    out = _all_channels(scenario, vehicles)
    if hasattr(scenario, "__dict__"):
        scenario.__dict__["_all_channels"] = (tuple(vehicles), out)  # the models held: their identity is the key
    return dict(out)


def _all_channels(scenario, vehicles) -> dict[str, str]:
    points, bridge = _bridge_channels(scenario)
    out = dict(points)
    for stem in body_channel_stems(scenario, vehicles):
        unit = "m" if stem.endswith(".z") else "rad"
        out.update({f"{stem}.displacement": unit, f"{stem}.acceleration": f"{unit}/s^2"})
    for p, model in zip(scenario.passes, vehicles, strict=True):
        for t in model.tyres:
            out.update({f"{p.name}.{t.name}.load": "N", f"{p.name}.{t.name}.contact": "-"})
    out.update(bridge)
    return out


def _bridge_channels(scenario) -> tuple[dict[str, str], dict[str, str]]:
    """The observed points' channels, and the reactions', forces' and modal channels: what depends
    on the bridge and the scenario's requests alone, made once per bridge and requests (kept in the
    bridge's ``__dict__``: a traffic stream makes a scenario per window, of the same requests)."""
    modal = scenario.bridge
    key = (scenario.observe, scenario.forces, varying_speed(scenario), scenario.record_modal)
    kept = modal.__dict__.setdefault("_bridge_channels", {})
    if key not in kept:
        points = {}
        for o in scenario.observe:
            if isinstance(o, str) and o in modal.bearing_names:
                continue
            name = o if isinstance(o, str) else o[0]
            points.update({f"{name}.displacement": "m", f"{name}.velocity": "m/s", f"{name}.acceleration": "m/s^2"})
        bridge = {**reaction_units(scenario), **force_units(scenario)}
        if scenario.record_modal:
            for k in range(1, modal.n_modes + 1):
                bridge.update({f"modal.{k}.displacement": MODAL_UNIT, f"modal.{k}.acceleration": f"{MODAL_UNIT}/s^2"})
        kept[key] = (points, bridge)
    return kept[key]


def reaction_units(scenario) -> dict[str, str]:
    """The bearing and footing channels (``_add_reactions``) with their units."""
    out = {}
    longitudinal = varying_speed(scenario)
    for b in scenario.bridge.bearing_names:
        out.update({f"{b}.reaction": "N", f"{b}.reaction_quasistatic": "N"})
        if longitudinal:
            out[f"{b}.reaction_x"] = "N"
    out.update(footing_units(scenario.bridge))
    return out
