"""benchmarks/average_checkpoints.py: the averaged actor against hand-worked means, and its CLI's choice of
checkpoints and its errors."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
import torch

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.average_checkpoints import average_actor, main

CURVE = "iteration,wall_s,env_steps,mean_return,mean_length,fell,episodes\n"


def _ckpt(w: float, var: float, count: int, it: int) -> dict:
    actor = {
        "obs_normalizer._mean": torch.full((1, 3), w),
        "obs_normalizer._var": torch.full((1, 3), var),
        "obs_normalizer._std": torch.full((1, 3), var**0.5),
        "obs_normalizer.count": torch.tensor(count),
        "mlp.0.weight": torch.full((2, 3), w),
    }
    return {"actor_state_dict": actor, "critic_state_dict": {"w": torch.tensor([float(it)])}, "iter": it}


def test_the_actor_is_the_mean_and_the_rest_the_newest() -> None:
    """Three hand-made checkpoints: the actor's float tensors are their means (worked by hand: weights 1, 2, 6
    give 3; variances 1, 4, 16 give 7 and the std its root, not the mean std), the counter, the critic and the
    iteration the newest's; a tensor of another shape or a missing key is refused, named."""
    out = average_actor([_ckpt(1.0, 1.0, 10, 1), _ckpt(2.0, 4.0, 20, 2), _ckpt(6.0, 16.0, 30, 3)])
    a = out["actor_state_dict"]
    torch.testing.assert_close(a["mlp.0.weight"], torch.full((2, 3), 3.0))
    torch.testing.assert_close(a["obs_normalizer._var"], torch.full((1, 3), 7.0))
    torch.testing.assert_close(a["obs_normalizer._std"], torch.full((1, 3), 7.0**0.5))  # not the mean std, 7/3
    assert int(a["obs_normalizer.count"]) == 30 and out["iter"] == 3 and float(out["critic_state_dict"]["w"]) == 3.0
    bad = _ckpt(1.0, 1.0, 10, 4)
    bad["actor_state_dict"]["mlp.0.weight"] = torch.zeros(3, 3)
    with pytest.raises(ValueError, match=r"mlp\.0\.weight"):
        average_actor([bad, _ckpt(1.0, 1.0, 10, 5)])
    bad["actor_state_dict"].pop("mlp.0.weight")
    with pytest.raises(ValueError, match="keys"):
        average_actor([bad, _ckpt(1.0, 1.0, 10, 5)])


def test_cli_averages_the_newest_saved_checkpoints(tmp_path: Path, capsys) -> None:
    """The CLI takes the newest ``--last`` checkpoints by curve iteration (not by name; one without a curve row
    skipped): weights 1 and 3 average to 2; config.yaml is copied beside; each bad input is argparse's error
    (status 2) with its exact message."""
    run = tmp_path / "run"
    run.mkdir()
    (run / "curve.csv").write_text(CURVE + "".join(f"{i},{i},{i * 64},,,,0\n" for i in (5, 9, 100)))
    (run / "config.yaml").write_text("seed: 0\n")
    # 7 has no curve row; by iteration 9 is older than 100 (by name it would sort after it)
    for it, w in ((5, 100.0), (7, 1000.0), (9, 1.0), (100, 3.0)):
        torch.save(_ckpt(w, 1.0, it, it), run / f"model_{it}.pt")
    out = tmp_path / "avg" / "a.pt"
    assert main([str(run), "--last", "2", "--out", str(out)]) == 0
    assert "iterations 9, 100" in capsys.readouterr().out
    a = torch.load(out, weights_only=False)
    torch.testing.assert_close(a["actor_state_dict"]["mlp.0.weight"], torch.full((2, 3), 2.0))
    assert a["iter"] == 100 and (out.parent / "config.yaml").read_text() == "seed: 0\n"
    txt = tmp_path / "a.txt"
    for args, err in (
        (["--last", "4"], f"--last 4: {run} has only 3 checkpoints with a curve.csv row"),
        (["--last", "0"], "--last must be at least 1, got 0"),
        (["--out", str(txt)], f"--out must name a .pt file, got {str(txt)!r}"),
    ):
        assert _usage_error(capsys, [str(run), "--out", str(out), *args]) == err
    (run / "config.yaml").unlink()
    assert _usage_error(capsys, [str(run), "--out", str(out)]) == (
        f"{run}: no config.yaml (the env settings its policies play on)"
    )
    assert (
        _usage_error(capsys, [str(tmp_path / "missing"), "--out", str(out)]) == f"{tmp_path / 'missing'}: no curve.csv"
    )


def _usage_error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    """``main(argv)`` must stop with argparse's usage error (status 2): the message of its last line."""
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    last = capsys.readouterr().err.splitlines()[-1]
    prog, sep, message = last.partition(": error: ")
    assert sep and " " not in prog, last
    return message
