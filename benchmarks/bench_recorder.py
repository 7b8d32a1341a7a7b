"""Rerun logging overhead: the scripted ZMP walk with and without the recorder, in one run.

    python benchmarks/bench_recorder.py [--steps 20] [--repeats 3]

Times the whole episode (the controller's run; with the recorder also its ``close``, which
writes the ``.rrd``) after a warm-up of both, and prints the medians and their ratio
(goal: ≤ 1.2, i.e. at most 20 % slower than the unlogged episode).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import dynamics as dyn
from agents.scripted import ScriptedZMPController
from rh1_env.gait import GaitParams
from rh1_env.gait.reference import generate_reference
from rh1_env.recorder import EpisodeRecorder, record_controller


def episode(ref, path: Path | None) -> tuple[float, float]:
    """(wall time of the episode, of which writing the .rrd at the end)."""
    sim = dyn.Simulator()
    ctl = ScriptedZMPController(sim, ref)
    ctl.reset_simulator()
    t0 = time.perf_counter()
    if path is None:
        ctl.run()
        return time.perf_counter() - t0, 0.0
    rec = EpisodeRecorder(path, reference=ref)
    record_controller(ctl, rec)
    t1 = time.perf_counter()
    rec.close()
    t2 = time.perf_counter()
    return t2 - t0, t2 - t1


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    ref = generate_reference(GaitParams.from_yaml(None).replace(n_steps=args.steps))
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "episode.rrd"
        episode(ref, None), episode(ref, path)  # warm up (compiled kernels, imports)
        plain, logged, write = [], [], []
        for _ in range(args.repeats):
            plain.append(episode(ref, None)[0])
            total, w = episode(ref, path)
            logged.append(total)
            write.append(w)
        size = path.stat().st_size
    p, g, w = statistics.median(plain), statistics.median(logged), statistics.median(write)
    frames = round(ref.duration / ref.dt)
    print(f"scripted walk, {args.steps} steps, {ref.duration:.1f} s simulated, {frames} frames logged")
    print(f"  unlogged episode   {p:7.3f} s")
    print(f"  logged to .rrd     {g:7.3f} s   (of which writing {w:.3f} s; {size / 1e6:.1f} MB)")
    print(f"  ratio              {g / p:7.3f}×   (goal ≤ 1.2×)")


if __name__ == "__main__":
    main()
