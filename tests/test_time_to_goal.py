"""benchmarks/time_to_goal.py --from-csv: earlier tables merged run by run, the goal re-judged, and a table
played on other episodes refused by name."""

from __future__ import annotations

import csv
import re
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.time_to_goal import main

FIELDS = ["run", "minutes", "iteration", "env_steps", "falls", "episodes", "velocity_error", "yaw_rate_error", "goal"]


def _table(path: Path, rows: list[tuple], seeds: str = "500–699") -> Path:
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([*FIELDS, "seeds"])
        for r in rows:
            w.writerow([*r, seeds])
    return path


def test_from_csv_merges_runs_and_rejudges_the_goal(tmp_path: Path) -> None:
    a = _table(
        tmp_path / "a.csv", [("A", 5.0, 100, 1000, 7, 200, 0.05, 0.1, 0), ("B", 5.0, 90, 900, 3, 200, 0.04, 0.1, 0)]
    )
    b = _table(
        tmp_path / "b.csv", [("B", 5.0, 95, 950, 0, 200, 0.02, 0.1, 1), ("C", 10.0, 200, 2000, 1, 200, 0.02, 0.1, 0)]
    )
    out = tmp_path / "m.csv"
    assert main(["--from-csv", str(a), str(b), "--out", str(out), "--max-falls", "1"]) == 0
    with open(out, newline="") as fh:
        rows = list(csv.DictReader(fh))
    # A from a.csv; B from the later table only; C judged again: 1 fall ≤ --max-falls 1, 0.02 ≤ 0.03 m/s
    assert [(r["run"], r["iteration"], r["goal"]) for r in rows] == [
        ("A", "100", "0"),
        ("B", "95", "1"),
        ("C", "200", "1"),
    ]
    assert {r["seeds"] for r in rows} == {"500–699"}


def test_from_csv_refuses_tables_on_other_episodes(tmp_path: Path, capsys) -> None:
    """Tables on other seeds cannot be merged (the later one is named, with both seed ranges); no input at all
    is argparse's usage error with its message."""
    a = _table(tmp_path / "a.csv", [("A", 5.0, 100, 1000, 7, 200, 0.05, 0.1, 0)])
    b = _table(tmp_path / "b.csv", [("B", 5.0, 95, 950, 0, 200, 0.02, 0.1, 1)], seeds="11000–11199")
    with pytest.raises(
        ValueError, match=rf"^{re.escape(str(b))}: rows on seeds 11000–11199 \(200 episodes\), not 500–699$"
    ):
        main(["--from-csv", str(a), str(b)])
    with pytest.raises(SystemExit) as info:  # neither runs nor tables
        main([])
    assert info.value.code == 2  # argparse's usage error
    last = capsys.readouterr().err.splitlines()[-1]
    assert last.endswith(": error: give run folders or --from-csv tables (one of the two)"), last
