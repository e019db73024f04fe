"""The drop survey's plan chosen on fresh roads: the matched drop (``damage_drop``) of every
bridge's 5-30 % losses over roughness samples the damage study never uses, by each candidate
plan of speeds and passes (``PLANS``), under fresh sensor noise: how often it is within 25 % of
the true drop, how often unflagged, and how often unflagged but more than 25 % off.

Run as ``python -m scenarios.driveby.damage_plans OUT [--bridge-file FILE]``: writes
``OUT/damage_plans.csv`` (``PLAN_COLUMNS``) and prints the summary lines (``plan_lines``); the
committed ``docs/driveby/damage_plans.csv`` was made with
``--bridge-file docs/driveby/girder_30_30.py``.
"""

from __future__ import annotations

import numpy as np

#: The candidate plans: name and (nominal speed [m/s], passes) per group (``damage_survey``).
PLANS = {"5x11": ((5.0, 11),), "10x11": ((10.0, 11),), "5x11+10x11": ((5.0, 11), (10.0, 11))}
#: The rough roads and their fresh roughness samples (the study's is 0), and the noise draws.
PLAN_ROADS, PLAN_SAMPLES, PLAN_DRAWS = ("A", "B", "C"), (1, 2, 3), 2
#: The first noise seed of the trial (far from the study's and its draws').
PLAN_SEED = 9_000_000
PLAN_COLUMNS = ("bridge", "road", "sample", "plan", "loss", "draw", "drop_true [-]", "drop [-]", "uncertainty [-]",
                "coverage [-]", "flag")  # fmt: skip


def _states(name: str, model, losses, paper_modes: int):
    """The sound and each damaged ``StudyBridge`` of the damage study's bridge ``name``."""
    from bridge_ffrf import reduce_bridge

    from .bridges import BEAMS, from_modal
    from .damage import damage_zone, damaged

    n_modes = 6 if name in BEAMS else paper_modes
    zone = damage_zone(model)
    models = [model] + [damaged(model, loss, zone) for loss in losses]
    return [from_modal(model.name, reduce_bridge(m, n_modes=n_modes)) for m in models]


def _trial(name, states, road_name, sample, settings, losses) -> list[dict]:
    """The rows of one bridge, road and sample: every plan, loss and draw."""
    from .damage import sensor_of
    from .damage_drop import matched_drop
    from .damage_survey import matched_stacks, plan_runs
    from .identify import search_bands
    from .passes import make_road
    from .study import speed_factors

    slowest = min(v * min(speed_factors(n)) for plan in PLANS.values() for v, n in plan)
    road = make_road(road_name, sample, states[0], slowest)
    groups = sorted({g for plan in PLANS.values() for g in plan})
    runs = {g: [plan_runs(b, road, (g,), settings, sensor_of(name)) for b in states] for g in groups}
    true = [1 - b.true_hz[0] / states[0].true_hz[0] for b in states[1:]]
    band = search_bands(states[0].true_hz, settings.band_width)[0]
    out = []
    for draw in range(PLAN_DRAWS):
        for plan_name, plan in PLANS.items():
            stacks = []
            for j in range(len(states)):
                state_runs = [r for g in plan for r in runs[g][j]]
                seeds = [PLAN_SEED + 100_000 * j + 1000 * draw + groups.index(g) * 100 + p
                         for g in plan for p in range(g[1])]  # fmt: skip
                stacks.append(matched_stacks(states[0], state_runs, road, settings, seeds)[0])
            for loss, t, damaged in zip(losses, true, stacks[1:], strict=True):
                d = matched_drop(stacks[0], damaged, band)
                out.append({"bridge": name, "road": road_name, "sample": sample, "plan": plan_name, "loss": loss,
                            "draw": draw, "drop_true [-]": t, "drop [-]": d.drop, "uncertainty [-]": d.uncertainty,
                            "coverage [-]": d.coverage, "flag": d.flag})  # fmt: skip
    return out


def plan_rows(settings, losses=(0.05, 0.1, 0.2, 0.3), progress=None) -> list[dict]:
    """Rows (``PLAN_COLUMNS``) of every bridge of the damage study (``damage.damage_bridges``),
    rough road, fresh sample, plan, loss and noise draw."""
    from .damage import damage_bridges

    out = []
    for name, model in damage_bridges(settings):
        states = _states(name, model, losses, settings.paper_modes)
        for road_name in PLAN_ROADS:
            for sample in PLAN_SAMPLES:
                out += _trial(name, states, road_name, sample, settings, losses)
                if progress is not None:
                    progress(f"damage plans: {name}, class {road_name}, sample {sample}")
    return out


def plan_lines(rows) -> list[str]:
    """Per bridge, plan and loss over the fresh roads: the share within 25 % of the true drop,
    unflagged, and unflagged but more than 25 % off (the silent share)."""
    from .damage_drop import DROP_TOLERANCE

    out = []
    for key in dict.fromkeys((r["bridge"], r["plan"], r["loss"]) for r in rows):
        rs = [r for r in rows if (r["bridge"], r["plan"], r["loss"]) == key]
        within = np.array([abs(r["drop [-]"] - r["drop_true [-]"]) <= DROP_TOLERANCE * r["drop_true [-]"] for r in rs])
        ok = np.array([r["flag"] == "ok" for r in rs])
        out.append(f"- {key[0]}, {key[1]}, {100 * key[2]:g} % loss: within 25 % in {within.sum()} of {len(rs)}, "
                   f"unflagged in {ok.sum()}, unflagged but more than 25 % off in {(ok & ~within).sum()}")  # fmt: skip
    return out


def main(argv=None) -> None:
    import argparse
    from pathlib import Path

    from .report import write_csv
    from .study import DriveBySettings

    p = argparse.ArgumentParser(prog="python -m scenarios.driveby.damage_plans", description=__doc__.split("\n\n")[0])
    p.add_argument("out", type=Path, help="the folder of damage_plans.csv")
    p.add_argument("--bridge-file", action="append", default=[], help="a user's bridge file, as vbi driveby takes")
    args = p.parse_args(argv)
    rows = plan_rows(DriveBySettings(bridge_files=tuple(args.bridge_file)), progress=lambda m: print(m, flush=True))
    args.out.mkdir(parents=True, exist_ok=True)
    write_csv(rows, args.out / "damage_plans.csv", PLAN_COLUMNS)
    print("\n".join(plan_lines(rows)))


if __name__ == "__main__":
    main()
