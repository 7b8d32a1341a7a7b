"""benchmarks/pick_checkpoint.py: the candidates nearest the marks of a stage's wall clock, and the selection rule,
against hand-worked cases; bad input refused by name."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.pick_checkpoint import candidates, main, pick, stage_start_s


def _run(path: Path, walls: dict[int, float], saved: list[int]) -> Path:
    path.mkdir()
    with open(path / "curve.csv", "w") as fh:
        fh.write("iteration,wall_s,env_steps,mean_return,mean_length,fell,episodes\n")
        for it, w in walls.items():
            fh.write(f"{it},{w},{4096 * (it + 1)},1.0,10.0,0.0,1\n")
    for it in saved:
        (path / f"model_{it}.pt").write_bytes(b"")
    (path / "final_model.pt").write_bytes(b"")
    return path


def test_candidates_are_the_final_model_and_the_checkpoints_nearest_the_marks(tmp_path: Path) -> None:
    # The stage starts at 1000 s: 50 min lands at 4000 s, 60 min at 4600 s. Iteration 300 (3950 s, 50 s early) is
    # nearer 4000 than 400 (4080 s); 500 (4700 s) is nearer 4600 than 400 (520 s off); 450 has no curve row.
    walls = {100: 900.0, 200: 2000.0, 300: 3950.0, 400: 4080.0, 500: 4700.0}
    run = _run(tmp_path / "r", walls, [100, 200, 300, 400, 450, 500])
    got = candidates(run, 1000.0)
    assert got == [run / "final_model.pt", run / "model_300.pt", run / "model_500.pt"]
    stage1 = _run(tmp_path / "s1", {0: 10.0, 7: 1000.0}, [])
    assert stage_start_s(str(stage1)) == 1000.0 and stage_start_s("2940.1") == 2940.1


def _rows(marks: dict[str, tuple[int, float, int, float]]) -> list[dict]:
    out = []
    for c, (f_ours, v_ours, f_mj, v_mj) in marks.items():
        out.append(
            {
                "controller": c,
                "simulator": "ours (dt 0.5 ms)",
                "falls": f_ours,
                "episodes": 200,
                "velocity_error": v_ours,
            }
        )
        out.append(
            {"controller": c, "simulator": "mujoco (dt 0.5 ms)", "falls": f_mj, "episodes": 200, "velocity_error": v_mj}
        )
    return out


def test_pick_follows_the_rule() -> None:
    # Two within 5 % on both (10 / 200 is exactly 5 %, and counts): the lower velocity error on ours wins, even
    # though the other is lower on MuJoCo and falls less.
    rows = _rows(
        {
            "final_model": (9, 0.0463, 10, 0.0467),
            "model_9900": (33, 0.0575, 27, 0.0556),
            "model_10500": (5, 0.0525, 6, 0.0400),
        }
    )
    assert pick(rows) == "final_model"
    # None within 5 % on both: the fewest falls summed over both simulators (12 + 11 = 23 against 5 + 19 = 24).
    rows = _rows({"final_model": (12, 0.04, 11, 0.04), "model_1": (5, 0.03, 19, 0.03)})
    assert pick(rows) == "final_model"
    # Within 5 % on ours but not on MuJoCo is not within.
    rows = _rows({"a": (1, 0.03, 11, 0.03), "b": (10, 0.05, 10, 0.05)})
    assert pick(rows) == "b"


def test_cli_prints_the_pick_and_refuses_bad_input(tmp_path: Path, capsys) -> None:
    """``pick`` prints the rule's choice as a checkpoint path in --run; a bad --stage-start and a run without
    final_model.pt are argparse's usage errors (status 2) with their exact messages."""
    res = tmp_path / "results.json"
    res.write_text(json.dumps(_rows({"final_model": (6, 0.0437, 7, 0.0439), "model_9500": (9, 0.0401, 18, 0.0423)})))
    assert main(["pick", str(res), "--run", "runs/x"]) == 0
    assert capsys.readouterr().out.strip() == str(Path("runs/x/final_model.pt"))
    for argv, message in (
        (
            ["candidates", str(tmp_path), "--stage-start", "not_a_run"],
            "--stage-start: 'not_a_run' is neither seconds nor a run folder with a curve.csv",
        ),
        (
            ["candidates", str(tmp_path / "missing"), "--stage-start", "10"],
            f"{tmp_path / 'missing'}: no final_model.pt",
        ),
    ):
        with pytest.raises(SystemExit) as info:
            main(argv)
        assert info.value.code == 2  # argparse's usage error
        last = capsys.readouterr().err.splitlines()[-1]
        assert last.endswith(f": error: {message}") and " " not in last.partition(": error: ")[0], last
