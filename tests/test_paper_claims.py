"""The paper's five conclusions: each check gives 'reproduced' when its claim holds and 'not
reproduced' when it does not (synthetic summaries), and the full study's verdicts are the
reviewed ones (slow)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from scenarios.paper import CASES, conclusions

ROOT = Path(__file__).resolve().parents[1]


def summary_where_the_paper_holds() -> dict:
    """Elastomeric louder than pin; elastomeric peaks near the joint, pin at midspan; WR lowers
    the Node11 peak; removing bumps lowers the A1 reaction most; WR-NB is best."""
    out = {}
    for case in CASES:
        bearing, section, bump = case.split("-")
        elasto = bearing == "ELASTO"
        score = (1.0 if section == "WO" else 0.0) + (2.0 if bump == "B" else 0.0)  # WR-NB lowest
        out[case] = {
            "ovl_along": [(75.0 if elasto else 70.0) + score] * 33,
            "x_ovl_max": 6.6 if elasto else 26.5,
            "peak_acc_Node11": 1.0 + 0.5 * (section == "WO") + bump.count("B") * 0.01,
            "rms_dyn_A1_G1": 9e3 + 1e3 * score,
            "ovl_max": 80.0 + score,
        }
    return out


def test_every_claim_is_reproduced_where_it_holds():
    checks = conclusions(summary_where_the_paper_holds())
    assert len(checks) == 5
    assert [c["reproduced"] for c in checks] == [True] * 5, [c["claim"] for c in checks if not c["reproduced"]]


@pytest.mark.parametrize("claim", range(5))
def test_each_claim_fails_where_it_does_not_hold(claim):
    s = summary_where_the_paper_holds()
    if claim == 0:  # pins louder than elastomeric
        for c in CASES:
            s[c]["ovl_along"] = [60.0 if c.startswith("ELASTO") else 70.0] * 33
    elif claim == 1:  # elastomeric peaks at midspan
        for c in CASES:
            s[c]["x_ovl_max"] = 26.5
    elif claim == 2:  # WR raises the Node11 peak
        for c in CASES:
            s[c]["peak_acc_Node11"] = 2.0 if "-WR-" in c else 1.0
    elif claim == 3:  # reinforcing lowers the reaction more than removing the bumps
        for c in CASES:
            s[c]["rms_dyn_A1_G1"] = {"WO-B": 10e3, "WR-B": 8e3, "WO-NB": 9e3, "WR-NB": 7e3}[c.split("-", 1)[1]]
    else:  # WO-NB is best
        for c in CASES:
            s[c]["ovl_max"] = 70.0 if c.endswith("WO-NB") else 80.0
    verdicts = [c["reproduced"] for c in conclusions(s)]
    assert verdicts[claim] is False
    assert verdicts[:claim] + verdicts[claim + 1 :] == [True] * 4  # the others are untouched


@pytest.mark.slow
def test_vbi_paper_reproduces_the_committed_study(tmp_path):
    """``vbi paper`` (the main job) against docs/paper/study.json, made by the same command:
    every summary metric to 1e-9 relative (the runs are deterministic: measured difference 0),
    and the same verdicts on the five conclusions."""
    out = tmp_path / "paper"
    subprocess.run([sys.executable, "-m", "scenarios.cli", "paper", "--out", str(out), "--no-results"], check=True)
    committed = json.loads((ROOT / "docs" / "paper" / "study.json").read_text())
    fresh = json.loads((out / "study.json").read_text())

    def compare(a, b, path):
        if isinstance(a, dict):
            assert set(a) == set(b), path
            for k in a:
                compare(a[k], b[k], f"{path}/{k}")
        elif isinstance(a, list):
            assert len(a) == len(b), path
            for i, (u, v) in enumerate(zip(a, b, strict=True)):
                compare(u, v, f"{path}[{i}]")
        else:
            assert b == pytest.approx(a, rel=1e-9, abs=1e-12), path

    compare(committed["summary"], fresh["summary"], "summary")
    assert [c["reproduced"] for c in fresh["conclusions"]] == [c["reproduced"] for c in committed["conclusions"]]
