"""The ``rh1`` command's errors (agents/cli.py): a bad input to any subcommand ends it with one line that names
the culprit (the file, the field, the option) and a non-zero status, never a traceback.

Oracle: the expected line is written out here from the input the test gives (the file's path, the field's
name, the option's value) and the documented format, ``rh1 COMMAND: error: …`` (status 1) for the command's
own errors and argparse's ``PROG: error: …`` after its usage (status 2). Most run ``main()`` in-process (a
``SystemExit`` carries the line Python prints); the subprocess tests check what a user's terminal gets.
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from agents.cli import main as rh1

REPO = Path(__file__).resolve().parents[1]


def _fails(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int | str | None, str]:
    """``rh1 argv`` must exit: its exit code (a string is the one line printed, status 1) and its stderr."""
    with pytest.raises(SystemExit) as info:
        rh1(argv)
    return info.value.code, capsys.readouterr().err


# --------------------------------------------------------------------------------------------- argparse's


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (
            ["bogus"],
            "rh1: error: argument command: invalid choice: 'bogus' (choose from 'demo', 'view', 'train', 'eval')",
        ),
        (["demo", "--bogus"], "rh1: error: unrecognized arguments: --bogus"),
        (["demo", "--seed", "x"], "rh1 demo: error: argument --seed: invalid int value: 'x'"),
        (["view", "--seed", "abc"], "rh1 view: error: argument --seed: invalid int value: 'abc'"),
        (["view", "--env", "v2"], "rh1 view: error: argument --env: invalid choice: 'v2' (choose from 'v1', 'v0')"),
        (["view", "--bogus", "1"], "rh1: error: unrecognized arguments: --bogus 1"),
        (["train", "--seed", "1.5"], "rh1 train: error: argument --seed: invalid int value: '1.5'"),
        (
            ["train", "--trainer", "ppo"],
            "rh1 train: error: argument --trainer/--engine: invalid choice: 'ppo' "
            "(choose from 'rsl_rl', 'sb3', 'rllib')",
        ),
        (["eval", "--seed", "abc"], "rh1 eval --env v1: error: argument --seed: invalid int value: 'abc'"),
        (["eval", "--bogus"], "rh1 eval --env v1: error: unrecognized arguments: --bogus"),
        (["eval", "--env", "v0", "--bogus"], "rh1 eval --env v0: error: unrecognized arguments: --bogus"),
    ],
)
def test_argparse_errors_end_with_the_option_named(argv: list[str], line: str, capsys) -> None:
    """An unknown option or a bad value: status 2, stderr the usage then exactly the error line."""
    code, err = _fails(argv, capsys)
    assert code == 2
    assert err.startswith("usage: ") and err.endswith("\n")
    assert err.splitlines()[-1] == line


# ------------------------------------------------------------------------------------------- the command's


def _config(path: Path, content: dict) -> Path:
    path.write_text(yaml.safe_dump(content))
    return path


def test_missing_policy_files_are_named(tmp_path: Path, capsys) -> None:
    """``--policy`` a checkpoint that is not there: view and eval (v1), and eval --env v0's ``--ppo``."""
    pt, zp = tmp_path / "missing.pt", tmp_path / "missing.zip"
    code, err = _fails(["view", "--policy", str(pt), "--out", str(tmp_path)], capsys)
    assert code == f"rh1 view: error: {pt}: no such checkpoint" and err == ""
    code, err = _fails(
        ["eval", "--policy", str(pt), "--episodes", "1", "--seconds", "1", "--out", str(tmp_path)], capsys
    )
    assert code == f"rh1 eval: error: {pt}: no such checkpoint"
    assert err.endswith("\n")  # the progress bar was closed: the line is printed on a line of its own
    argv = ["eval", "--env", "v0", "--ppo", str(zp), "--no-baselines", "--episodes", "1", "--out", str(tmp_path)]
    code, err = _fails(argv, capsys)
    assert code == (
        f"rh1 eval: error: --policy: {str(zp)!r} is neither zero, scripted, scripted:GAINS, random nor an existing "
        "checkpoint file"
    )
    assert err == "" or err.endswith("\n")


def test_bad_env_configs_are_named(tmp_path: Path, capsys) -> None:
    """``rh1 view --config``: a missing file, a bad value (v1 and v0), an unknown reward term; the field named."""
    missing = tmp_path / "none.yaml"
    code, _ = _fails(["view", "--config", str(missing)], capsys)
    assert code == f"rh1 view: error: cannot read {str(missing)!r}: No such file or directory"
    mode = _config(tmp_path / "mode.yaml", {"action_mode": "bogus"})
    code, _ = _fails(["view", "--config", str(mode)], capsys)
    assert re.fullmatch(r"rh1 view: error: action_mode must be one of \(.*'residual'.*\), got 'bogus'", code)
    tilt = _config(tmp_path / "tilt.yaml", {"max_tilt": -1})
    code, _ = _fails(["view", "--env", "v0", "--config", str(tilt)], capsys)
    assert code == "rh1 view: error: max_tilt must be ≥ 0.0, got -1.0"
    term = _config(tmp_path / "term.yaml", {"reward": {"bogus_term": 1.0}})
    code, _ = _fails(["view", "--config", str(term)], capsys)
    assert re.fullmatch(r"rh1 view: error: reward\.bogus_term: unknown term; terms: .*\bvelocity\b.*", code)


def test_bad_env_options_on_the_command_line_are_named(tmp_path: Path, capsys) -> None:
    """``rh1 eval --set``: an unknown setting, a malformed one; and out-of-range counts and lengths."""
    base = ["eval", "--episodes", "1", "--seconds", "1", "--out", str(tmp_path)]
    code, err = _fails([*base, "--set", "bogus=1"], capsys)
    assert re.fullmatch(r"rh1 eval: error: unknown argument\(s\) \['bogus'\]; known: \[.*'action_mode'.*\]", code)
    assert err == "" or err.endswith("\n")
    code, _ = _fails([*base, "--set", "nonsense"], capsys)
    assert code == "rh1 eval: error: --set 'nonsense': expected NAME=VALUE"
    code, _ = _fails(["eval", "--seconds", "-1", "--out", str(tmp_path)], capsys)
    assert code == "rh1 eval: error: --seconds must be > 0, got -1"
    code, _ = _fails(["eval", "--episodes", "0", "--out", str(tmp_path)], capsys)
    assert code == "rh1 eval: error: --episodes and --batch must be ≥ 1"
    code, _ = _fails(["view", "--episodes", "0", "--out", str(tmp_path)], capsys)
    assert code == "rh1 view: error: --episodes must be ≥ 1, got 0"


def test_demo_errors_are_named(tmp_path: Path, capsys) -> None:
    """``rh1 demo``: a gait YAML with a misspelt field, a turn beyond the per-step limit, bad lengths."""
    out = ["--out", str(tmp_path / "demo")]
    typo = _config(tmp_path / "gait.yaml", {"step_lenght": 0.1})
    code, _ = _fails(["demo", "--fixed-gait", "--gait", str(typo), "--steps", "2", *out], capsys)
    assert re.fullmatch(
        r"rh1 demo: error: gait: unknown field\(s\) \['step_lenght'\]; known fields: \[.*'step_length'.*", code
    )
    code, _ = _fails(["demo", "--fixed-gait", "--steps", "2", "--turn-deg", "400", *out], capsys)
    per_step = math.radians(400.0) / 2
    assert code == f"rh1 demo: error: gait.turn_per_step must be within ±{math.pi / 4:.4f} rad (45°), got {per_step:g}"
    code, _ = _fails(["demo", "--fixed-gait", "--steps", "0", *out], capsys)
    assert code == "rh1 demo: error: --steps must be ≥ 1, got 0"
    code, _ = _fails(["demo", "--seconds", "0", *out], capsys)
    assert code == "rh1 demo: error: --seconds must be > 0, got 0"
    assert not (tmp_path / "demo").exists()  # refused before anything was written


def test_train_errors_are_named(tmp_path: Path, capsys) -> None:
    """``rh1 train``: a missing config, an unknown field, a bad env field inside a config, options of another
    trainer."""
    out = ["--out", str(tmp_path / "runs")]
    missing = tmp_path / "none.yaml"
    code, _ = _fails(["train", "--trainer", "sb3", "--config", str(missing), *out], capsys)
    assert code == f"rh1 train: error: {missing}: No such file or directory"
    (tmp_path / "rsl_rl").mkdir()
    top = _config(tmp_path / "rsl_rl" / "top.yaml", {"bogus": 1})
    code, _ = _fails(["train", "--config", str(top), *out], capsys)  # the trainer from the config's folder
    assert re.fullmatch(rf"rh1 train: error: {re.escape(str(top))}: unknown field\(s\) \['bogus'\]; known: \[.*", code)
    cfg = yaml.safe_load((REPO / "configs" / "rsl_rl" / "scratch.yaml").read_text())
    cfg["env"] = {**(cfg.get("env") or {}), "action_mode": "bogus"}
    bad_env = _config(tmp_path / "env.yaml", cfg)
    code, _ = _fails(["train", "--trainer", "rsl_rl", "--config", str(bad_env), *out], capsys)
    assert re.fullmatch(
        rf"rh1 train: error: {re.escape(str(bad_env))}: env: action_mode must be one of .*'bogus'", code
    )
    for argv, line in (
        (["--trainer", "sb3", "--minutes", "1"], "--minutes is for --trainer rsl_rl"),
        (["--trainer", "rsl_rl", "--timesteps", "5"], "--timesteps is for sb3; rsl_rl runs --iterations"),
        (["--trainer", "sb3", "--iterations", "5"], "--iterations is for rsl_rl; sb3 runs --timesteps"),
        (["--trainer", "sb3", "--num-env-runners", "2"], "--num-env-runners and --address are for --engine rllib"),
    ):
        code, _ = _fails(["train", *argv, *out], capsys)
        assert code == f"rh1 train: error: {line}"
    assert not (tmp_path / "runs").exists()


def test_rh1_traceback_shows_the_traceback(tmp_path: Path, monkeypatch) -> None:
    """``RH1_TRACEBACK=1``: the original exception, for debugging."""
    monkeypatch.setenv("RH1_TRACEBACK", "1")
    with pytest.raises(FileNotFoundError, match=r"missing\.pt: no such checkpoint$"):
        rh1(["view", "--policy", str(tmp_path / "missing.pt")])


# ----------------------------------------------------------------------------------------- as a user sees it


def test_a_terminal_gets_one_line_and_no_traceback(tmp_path: Path) -> None:
    """``python -m agents.cli`` in subprocesses (run at once): a missing checkpoint (view: stderr is exactly the
    line; eval: the line after the closed progress bar), a missing train config (exactly the line), a bad
    --seed (argparse: the usage, then the line)."""
    runs = {
        "view": (["view", "--policy", "missing.pt"], 1, "rh1 view: error: missing.pt: no such checkpoint"),
        "eval": (
            ["eval", "--policy", "missing.pt", "--episodes", "1", "--seconds", "1", "--out", "o"],
            1,
            "rh1 eval: error: missing.pt: no such checkpoint",
        ),
        "train": (
            ["train", "--trainer", "sb3", "--config", "none.yaml"],
            1,
            "rh1 train: error: none.yaml: No such file or directory",
        ),
        "seed": (["view", "--seed", "abc"], 2, "rh1 view: error: argument --seed: invalid int value: 'abc'"),
    }
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")])}
    env.pop("RH1_TRACEBACK", None)
    procs = {
        k: subprocess.Popen(
            [sys.executable, "-W", "ignore", "-m", "agents.cli", *argv],
            cwd=tmp_path,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for k, (argv, _, _) in runs.items()
    }
    for k, p in procs.items():
        out, err = p.communicate(timeout=300)
        _, status, line = runs[k]
        assert p.returncode == status, (k, err)
        assert "Traceback" not in err, (k, err)
        assert out == "", (k, out)
        assert err.splitlines()[-1] == line, (k, err)
        if k in ("view", "train"):
            assert err == line + "\n", (k, err)  # nothing else: one line
