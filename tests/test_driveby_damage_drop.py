"""The matched drop (scenarios.driveby.damage_drop) on synthetic surveys: closed-form
moving-sensor records of a known mode in a sound and a damaged state, at the same speeds, where
the drop is known exactly."""

from __future__ import annotations

import numpy as np
import pytest

from scenarios.driveby.damage_drop import DROP_TOLERANCE, matched_drop, state_stack
from scenarios.driveby.study import speed_factors

FS = 100.0  # [Hz] the synthetic records' rate
SPAN = 25.0  # [m] one half-wave: the study's beam
F_SOUND = 2.52  # [Hz] the beam's mode 1


def shape_table():
    x = np.linspace(0.0, SPAN, 801)
    return x, np.sin(np.pi * x / SPAN)


def record(f, speed, phase, noise, rng):
    """d^2/dt^2 [sin(pi v t / L) cos(w t + phase)] over the span (closed form), plus white noise of
    ``noise`` times its RMS: (record [m/s^2], position [m], speed [m/s])."""
    t = np.arange(int(SPAN / speed * FS)) / FS
    k, w = np.pi / SPAN, 2 * np.pi * f
    x = speed * t
    phi, d1, d2 = np.sin(k * x), k * np.cos(k * x), -(k**2) * np.sin(k * x)
    c, s = np.cos(w * t + phase), np.sin(w * t + phase)
    a = speed**2 * d2 * c - 2 * speed * d1 * w * s - phi * w**2 * c
    return a + noise * np.sqrt(np.mean(a**2)) * rng.standard_normal(len(a)), x, speed


def two_states(drop, noise, seed, nominal=5.0, passes=11):
    """The sound and the damaged survey (``passes`` passes about ``nominal`` [m/s]): each pass's
    phase the same in both states (one road, one speed), each state's noise its own."""
    rng = np.random.default_rng(seed)
    phases = rng.uniform(0, 2 * np.pi, passes)
    speeds = [nominal * c for c in speed_factors(passes)]
    band = (F_SOUND / 1.25, F_SOUND * 1.25)
    states = []
    for f in (F_SOUND, F_SOUND * (1 - drop)):
        records = [record(f, v, p, noise, rng) for v, p in zip(speeds, phases, strict=True)]
        states.append(state_stack(records, FS, band, shape_table()))
    return (*states, band)


def test_a_synthetic_drop_is_recovered_within_its_stated_bound():
    # the oracle: a 5 % drop of a known mode (the beam's 2.52 Hz) on closed-form records with
    # noise at half their RMS, six seeds. Each drop within its own 95 % bound (coverage factor
    # times u; 20 of 20 seeds measured, so at most one miss allowed) and, unflagged, within 25 % of
    # the true drop; the jackknife's u against the drops' own scatter over the seeds within a
    # factor 2 (the Type A part's oracle: six seeds give the scatter to about +-30 %; measured
    # 0.00053 over 20 seeds against a median u_jackknife of 0.00050)
    found = [matched_drop(*two_states(0.05, 0.5, seed)) for seed in range(6)]
    misses = sum(abs(x.drop - 0.05) > x.coverage * x.uncertainty for x in found)
    assert misses <= 1
    assert all(abs(x.drop - 0.05) <= DROP_TOLERANCE * 0.05 for x in found if x.flag == "ok")
    assert sum(x.flag == "ok" for x in found) >= 5  # the bound passes what it should (measured 20 of 20)
    scatter = np.std([x.drop for x in found], ddof=1)
    assert 0.5 <= scatter / np.median([x.u_jackknife for x in found]) <= 2.0


def test_the_noise_free_drop_is_exact_to_the_grid():
    # without noise each state's stack peaks at its mode (matched: the split is modelled), so the
    # drop is the true one to the parabola's refinement on the stack's grid (1e-3 of the drop)
    sound, damaged, band = two_states(0.05, 0.0, 1)
    found = matched_drop(sound, damaged, band)
    assert found.drop == pytest.approx(0.05, rel=1e-3)
    assert found.flag == "ok"


def test_equal_states_give_no_drop_and_are_flagged():
    # an invariant: the same records in both states give a drop of 0 and a jackknife of 0, and a
    # drop that is not positive is flagged
    sound, _, band = two_states(0.05, 0.5, 2)
    found = matched_drop(sound, sound, band)
    assert found.drop == 0.0 and found.u_jackknife == 0.0 and found.flag == "drop uncertain"
    # a state holds arrays: compared by identity (a generated == would raise numpy's ambiguous truth)
    assert sound == sound and sound != two_states(0.05, 0.5, 2)[0]


def test_noise_alone_in_the_damaged_state_carries_its_flag():
    rng = np.random.default_rng(3)
    sound, _, band = two_states(0.05, 0.5, 3, passes=5)
    noise = [(rng.standard_normal(len(x)), p, v) for (x, p, v) in
             [record(F_SOUND, s, 0.0, 0.0, rng) for s in sound.speeds]]  # fmt: skip
    damaged = state_stack(noise, FS, band, shape_table())
    found = matched_drop(sound, damaged, band)
    assert "damaged" in found.flag and found.flag != "ok"


def test_different_speeds_are_refused():
    sound, damaged, band = two_states(0.05, 0.5, 4, passes=3)
    other, _, _ = two_states(0.05, 0.5, 4, nominal=6.0, passes=3)
    with pytest.raises(ValueError, match="same three or more passes' speeds"):
        matched_drop(sound, other, band)
    few, few_d, _ = two_states(0.05, 0.5, 4, passes=2)
    with pytest.raises(ValueError, match="same three or more"):
        matched_drop(few, few_d, band)
    with pytest.raises(ValueError, match="tolerance"):
        matched_drop(sound, damaged, band, tolerance=0.0)


@pytest.mark.slow  # 44 crossings of the beam and their signals (about 15 s)
def test_the_changed_shape_projected_on_the_sound_one_leaves_a_small_error():
    # the simulated beam on the smooth road without sensor noise: the sound and the 10, 20 and 30 %
    # damaged states' stacks, each on the sound bridge's shape (damage_survey.matched_stacks), find
    # their own mode 1 within 0.1 % (measured: +0.046, +0.010, +0.015, -0.072 %), so the changed
    # shape's part of a drop is at most about 0.2 points
    from bridge_ffrf import reduce_bridge
    from scenarios.driveby.bridges import beam_model, from_modal
    from scenarios.driveby.damage_survey import DROP_SURVEY, matched_stacks, plan_runs
    from scenarios.driveby.passes import make_road
    from scenarios.driveby.study import DriveBySettings

    settings = DriveBySettings(bridges=("beam",), noise_psd=0.0)
    states = [from_modal("beam", reduce_bridge(beam_model("beam", loss, (6.25, 12.5)), n_modes=6))
              for loss in (0.0, 0.1, 0.2, 0.3)]  # fmt: skip
    road = make_road("smooth", 0, states[0], 2.5)
    errors = []
    for b in states:
        runs = plan_runs(b, road, DROP_SURVEY, settings, "two_axle_car")
        (stack,) = matched_stacks(states[0], runs, road, settings, [None] * len(runs))
        errors.append(stack.ident.frequency / b.true_hz[0] - 1)
    assert np.max(np.abs(errors)) < 1e-3, errors


def test_docs_quote_the_committed_plans_trial():
    # docs/driveby.md, "The drop by the matched survey", and damage_survey.DROP_SURVEY's reason:
    # the counts of docs/driveby/damage_plans.csv (python -m scenarios.driveby.damage_plans)
    import csv
    from pathlib import Path

    from scenarios.driveby.damage_plans import PLANS, plan_lines

    root = Path(__file__).resolve().parents[1]
    with open(root / "docs" / "driveby" / "damage_plans.csv", newline="") as f:
        rows = [{**r, "loss": float(r["loss"]), "drop [-]": float(r["drop [-]"]),
                 "drop_true [-]": float(r["drop_true [-]"])} for r in csv.DictReader(f)]  # fmt: skip
    for r in rows:
        r["off"] = abs(r["drop [-]"] - r["drop_true [-]"]) > DROP_TOLERANCE * r["drop_true [-]"]
        r["ok"] = r["flag"] == "ok"
    counts = {}
    for plan in PLANS:
        rs = [r for r in rows if r["plan"] == plan]
        within = [sum(not r["off"] for r in rs if r["loss"] == loss) for loss in (0.3, 0.2)]
        counts[plan] = (len(rs), *within, sum(r["ok"] for r in rs), sum(r["ok"] and r["off"] for r in rs))
    assert counts == {"5x11": (288, 61, 28, 14, 2), "10x11": (288, 46, 17, 0, 0), "5x11+10x11": (288, 66, 34, 6, 1)}
    silent = {(r["bridge"], r["road"], r["loss"]) for r in rows if r["plan"] == "5x11" and r["ok"] and r["off"]}
    assert silent == {("paper", "B", 0.3)}
    line = "- paper, 5x11, 30 % loss: within 25 % in 15 of 18, unflagged in 5, unflagged but more than 25 % off in 2"
    assert line in plan_lines(rows)


def test_docs_quote_the_plans_trials_coverage_of_the_drop_bound():
    # docs/driveby.md, "The drop by the matched survey": on fresh roads the chosen plan's 95 % bound
    # holds the true drop less often than 95 %, from docs/driveby/damage_plans.csv
    import csv
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    with open(root / "docs" / "driveby" / "damage_plans.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["plan"] == "5x11"]

    def inside(r) -> bool:
        error = abs(float(r["drop [-]"]) - float(r["drop_true [-]"]))
        return error <= float(r["coverage [-]"]) * float(r["uncertainty [-]"])

    def share(rs) -> int:
        return round(100 * sum(inside(r) for r in rs) / len(rs))

    by_road = {road: share([r for r in rows if r["road"] == road]) for road in "ABC"}
    trusted = [r for r in rows if r["flag"] == "ok"]
    text = " ".join((root / "docs" / "driveby.md").read_text().split())
    classes = ", ".join(f"{'class ' if road == 'A' else ''}{road} {by_road[road]} %" for road in "ABC")
    expected = (
        f"of the {len(rows)} drops of the chosen plan below (`5x11` in `damage_plans.csv`), "
        f"{share(rows)} % lie within their 95 % bound ({classes}), "
        f"and of the {len(trusted)} it trusts {share(trusted)} %"
    )
    assert expected in text
    assert share(rows) < 95  # the bound does not cover the road's shared part: what the docs say
