"""rh1 eval on Rh1Walk-v1 (agents/eval_v1.py): episodes are independent of the batch they run in, the
tracking metrics against direct measurements, bad arguments."""

from __future__ import annotations

import numpy as np
import pytest

from agents.cli import main as rh1
from agents.eval_v1 import play


def test_an_episode_gives_the_same_numbers_alone_and_in_a_batch() -> None:
    both = play("scripted", [21, 22], seconds=4.0)
    alone = play("scripted", [22], seconds=4.0)
    for key, val in alone.items():
        np.testing.assert_array_equal(both[key][1:], val, err_msg=key)


def test_metrics_on_a_standing_robot() -> None:
    """A zero command for the whole episode: no walking time (no velocity error), the robot stands on its
    reference (COG RMS of millimetres), and the energy is the PD's holding work only."""
    r = play("scripted", [5], seconds=3.0, command_zero_probability=1.0, command_interval=(100.0, 100.0))
    assert not r["fell"][0]
    assert np.isnan(r["velocity_error"][0])
    assert np.sqrt(r["ec"][0] / r["ne"][0]) < 0.01
    assert r["zn"][0] == 0  # never in single support


def test_cli_runs_and_rejects_bad_arguments(tmp_path) -> None:
    assert rh1(["eval", "--policy", "zero", "--episodes", "2", "--seconds", "1", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "results.csv").exists()
    with pytest.raises(SystemExit):
        rh1(["eval", "--policy", "no_such_policy", "--episodes", "1", "--seconds", "1", "--out", str(tmp_path)])
    with pytest.raises(SystemExit):
        rh1(["eval", "--conditions", "moon", "--out", str(tmp_path)])
