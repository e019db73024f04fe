"""The quiet machine's command-line runs quoted in docs/traffic-streams.md are those of
docs/traffic-year/cli_quiet.txt: stream seconds per wall second per core = 3600 hours / "in" /
workers, each run's rate and year projection as recorded."""

from __future__ import annotations

from pathlib import Path

DOCS = Path(__file__).resolve().parents[1] / "docs"
YEAR_S = 365.25 * 86400


def _runs() -> list[dict]:
    text = (DOCS / "traffic-year" / "cli_quiet.txt").read_text()
    out = []
    for line in text.splitlines():
        cells = [c.strip() for c in line.split("|")]
        if len(cells) == 10 and cells[0].isdigit():
            run, tree, workers, hours, took, speed, year = cells[:7]
            out.append({"run": int(run), "tree": tree, "workers": int(workers), "hours": float(hours),
                        "in": float(took), "speed": float(speed), "year": float(year)})  # fmt: skip
    return out


def _per_core(r: dict) -> int:
    return round(3600 * r["hours"] / r["in"] / r["workers"])


def test_the_record_holds_its_own_arithmetic():
    runs = _runs()
    assert len(runs) == 8
    for r in runs:  # the command's year: a year at its per-chunk speed on its workers, to 3 digits
        assert abs(YEAR_S / (r["workers"] * r["speed"]) / 3600 - r["year"]) <= 0.01 * r["year"], r


def test_the_docs_quote_the_records_rates():
    runs = _runs()
    text = " ".join((DOCS / "traffic-streams.md").read_text().split())
    end8 = [r for r in runs if r["tree"] == "end" and r["workers"] == 2 and r["hours"] == 8]
    start8 = [r for r in runs if r["tree"] == "start"]
    one = [r for r in runs if r["workers"] == 1]
    day = [r for r in runs if r["hours"] == 24]
    first_end = [r for r in end8 if r["run"] < 5]
    assert {r["in"] for r in first_end} == {23.0} and len(first_end) == 2
    assert f"twice on this session's code ({_per_core(first_end[0])} stream seconds" in text
    assert f"against {start8[0]['in']:.0f} s and {start8[1]['in']:.0f} s on the session's start" in text
    assert f"({_per_core(start8[0])} and {_per_core(start8[1])})" in text
    ratio = sum(r["in"] for r in start8) / sum(r["in"] for r in first_end)
    assert f"same minutes: {ratio:.1f} times faster" in text
    assert f"One worker ran {_per_core(one[0])} per wall second" in text
    assert f"ran {_per_core(day[0])} and {_per_core(day[1])} per wall second per core" in text
    assert f"projection: {day[0]['year']:g} h and {day[1]['year']:g} h" in text
    assert f"another eight hours {_per_core(end8[-1])}" in text
    # the conclusion drawn: some two-worker runs of this session's code reach 550, not all
    rates = [_per_core(r) for r in runs if r["tree"] == "end" and r["workers"] == 2]
    assert max(rates) >= 550 > min(rates)
    assert "reached on this machine in its faster minutes, not in all of them" in text
