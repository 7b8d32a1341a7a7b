"""A policy whose actor is the weight average of an rsl_rl run's last saved checkpoints (stochastic weight averaging
over a stage's end, Izmailov et al. 2018), played like any other checkpoint:

    python benchmarks/average_checkpoints.py runs/rsl_scratch_fine_e3m2_bound4_mixed_kl --last 5 \
        --out runs/avg/bound4/bound4_avg5.pt
    rh1 eval --backend ours mujoco --policy runs/avg/bound4/bound4_avg5.pt --episodes 200 --seed 500 \
        --conditions commands

The last ``--last`` ``model_<iteration>.pt`` of the run (by iteration, ``agents.train_rsl.saved_checkpoints``, so only
those with a ``curve.csv`` row) are read; every floating-point tensor of their ``actor_state_dict`` (the MLP, the
action std and the observation normaliser's mean and variance) is replaced by its mean over them, the normaliser's
std by the square root of the mean variance (as ``EmpiricalNormalization`` derives it), and integer buffers (the
normaliser's count) and everything else (critic, optimiser, iteration) are the newest checkpoint's. The run's
``config.yaml`` is copied beside ``--out``, since a policy plays on the env settings of its run (``rh1 eval``).
The mean of weights is a policy only where the checkpoints lie in one basin of the loss, which nearby checkpoints of
one run with small, KL-limited steps do; ``docs/sim2sim.md`` gives what it did to the from-scratch stages' ends.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from agents.train_rsl import saved_checkpoints


def average_actor(checkpoints: list[dict]) -> dict:
    """The newest (last) checkpoint with its actor's floating-point tensors averaged over ``checkpoints`` (module
    doc). ValueError if their actors differ in keys or shapes."""
    if not checkpoints:
        raise ValueError("average_actor: no checkpoints")
    actors = [c["actor_state_dict"] for c in checkpoints]
    keys = list(actors[-1])
    for k, a in enumerate(actors):
        if list(a) != keys:
            raise ValueError(f"checkpoint {k}: actor keys {sorted(set(a) ^ set(keys))} differ from the newest's")
        bad = [n for n in keys if a[n].shape != actors[-1][n].shape]
        if bad:
            raise ValueError(f"checkpoint {k}: actor tensors {bad} differ in shape from the newest's")
    out = {}
    for n in keys:
        v = actors[-1][n]
        out[n] = sum(a[n] for a in actors) / len(actors) if v.dtype.is_floating_point else v.clone()
    for n in keys:
        if n.endswith("._std") and n[: -len("_std")] + "_var" in out:
            out[n] = out[n[: -len("_std")] + "_var"].sqrt()
    return {**checkpoints[-1], "actor_state_dict": out}


def main(argv: list[str] | None = None) -> int:
    import torch

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", help="an rsl_rl run folder (model_<iteration>.pt, curve.csv, config.yaml)")
    ap.add_argument("--last", type=int, default=5, help="how many of the newest saved checkpoints (default 5)")
    ap.add_argument("--out", required=True, help="the averaged checkpoint (.pt); config.yaml goes beside it")
    args = ap.parse_args(argv)
    if args.last < 1:
        ap.error(f"--last must be at least 1, got {args.last}")
    if not args.out.endswith(".pt"):
        ap.error(f"--out must name a .pt file, got {args.out!r}")
    run, out = Path(args.run), Path(args.out)
    try:
        _, saved = saved_checkpoints(run)
    except ValueError as e:
        ap.error(str(e))
    if not (run / "config.yaml").is_file():
        ap.error(f"{run}: no config.yaml (the env settings its policies play on)")
    if len(saved) < args.last:
        ap.error(f"--last {args.last}: {run} has only {len(saved)} checkpoints with a curve.csv row")
    picked = saved[-args.last :]
    avg = average_actor([torch.load(p, map_location="cpu", weights_only=False) for _, p in picked])
    out.parent.mkdir(parents=True, exist_ok=True)
    if (out.parent / "config.yaml").resolve() != (run / "config.yaml").resolve():
        shutil.copyfile(run / "config.yaml", out.parent / "config.yaml")
    torch.save(avg, out)
    print(f"{out}: the actor averaged over iterations {', '.join(str(it) for it, _ in picked)} of {run}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
