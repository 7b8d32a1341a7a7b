"""The checkpoint protocol of the from-scratch runs in ``docs/sim2sim.md``: which checkpoints of a stage are played on
the tuning seeds, and which of them is then played once on the held-out ones.

    python benchmarks/pick_checkpoint.py candidates runs/rsl_scratch_fine_e3m2_bound_mixed_kl25 \
        --stage-start runs/rsl_scratch_fine_e3m2_bound [--minutes 50 60]
    rh1 eval --backend ours mujoco --policy $(…candidates…) --episodes 200 --seed 500 --conditions commands --out DIR
    python benchmarks/pick_checkpoint.py pick DIR/results.json --run runs/rsl_scratch_fine_e3m2_bound_mixed_kl25

``candidates`` prints the run's ``final_model.pt`` and, for each of ``--minutes``, the saved ``model_<it>.pt`` whose
``curve.csv`` wall clock is nearest that many minutes after the stage's start. The start is ``--stage-start``: seconds,
or the folder of the run the stage was resumed from (the last wall clock of its ``curve.csv``). ``pick`` applies the
rule to an ``rh1 eval`` results file: among the controllers that fall in at most ``--max-fall-rate`` of their episodes
on every simulator, the one with the lowest velocity error on ours; if none does, the one with the fewest falls summed
over the simulators. Ties go to the controller listed first. Both are fixed before any candidate is played, so that
the held-out figure of the pick is not chosen on the held-out seeds.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from agents.train_rsl import saved_checkpoints


def stage_start_s(value: str) -> float:
    """``--stage-start``: a number of seconds, or a run folder whose ``curve.csv`` ends where the stage began."""
    try:
        return float(value)
    except ValueError:
        pass
    curve = Path(value) / "curve.csv"
    if not curve.is_file():
        raise ValueError(f"--stage-start: {value!r} is neither seconds nor a run folder with a curve.csv")
    with open(curve) as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        raise ValueError(f"--stage-start: {curve} has no rows")
    return float(rows[-1]["wall_s"])


def candidates(run: str | Path, start_s: float, minutes: tuple[float, ...] = (50.0, 60.0)) -> list[Path]:
    """``run``'s final model, then for each mark the saved checkpoint nearest ``start_s + 60 * mark`` seconds of the
    run's wall clock (``curve.csv``); a checkpoint with no curve row is never nearest."""
    run = Path(run)
    final = run / "final_model.pt"
    if not final.is_file():
        raise ValueError(f"{run}: no final_model.pt")
    rows, saved = saved_checkpoints(run)
    out = [final]
    for m in minutes:
        _, path = min(saved, key=lambda s: abs(float(rows[s[0]]["wall_s"]) - start_s - 60.0 * m))
        out.append(path)
    return out


def pick(rows: list[dict], max_fall_rate: float = 0.05) -> str:
    """The controller the rule picks from ``rh1 eval``'s result rows (``controller``, ``simulator``, ``falls``,
    ``episodes``, ``velocity_error``); ``simulator`` starts with ``ours`` or ``mujoco``."""
    by: dict[str, dict[str, dict]] = {}
    for r in rows:
        by.setdefault(r["controller"], {})[r["simulator"].split()[0]] = r
    if not by:
        raise ValueError("pick: no result rows")
    ok = [c for c, d in by.items() if all(x["falls"] <= max_fall_rate * x["episodes"] for x in d.values())]
    if ok:
        missing = [c for c in ok if "ours" not in by[c]]
        if missing:
            raise ValueError(f"pick: no row on ours for {missing}")
        return min(ok, key=lambda c: by[c]["ours"]["velocity_error"])
    return min(by, key=lambda c: sum(x["falls"] for x in by[c].values()))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("candidates", help="the checkpoints to play on the tuning seeds")
    c.add_argument("run")
    c.add_argument("--stage-start", required=True, help="seconds, or the run folder the stage was resumed from")
    c.add_argument("--minutes", type=float, nargs="+", default=[50.0, 60.0])
    p = sub.add_parser("pick", help="the candidate to play on the held-out seeds")
    p.add_argument("results", help="an rh1 eval results.json")
    p.add_argument("--max-fall-rate", type=float, default=0.05)
    p.add_argument("--run", help="print the pick as a checkpoint path in this run folder")
    args = ap.parse_args(argv)
    try:
        if args.cmd == "candidates":
            print(" ".join(str(x) for x in candidates(args.run, stage_start_s(args.stage_start), tuple(args.minutes))))
        else:
            with open(args.results) as fh:
                label = pick(json.load(fh), args.max_fall_rate)
            print(Path(args.run) / f"{label}.pt" if args.run else label)
    except ValueError as err:
        ap.error(str(err))
    return 0


if __name__ == "__main__":
    sys.exit(main())
