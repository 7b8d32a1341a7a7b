"""Gait generation speed, in one run: the batch pipeline beside its online peer.

    python benchmarks/bench_gait.py [--repeat R]

configs/gait.yaml's 20-step walk, each figure the best of R runs after a warm-up (compiled kernels loaded):

- plan + preview: ``plan_footsteps`` and ``preview_com`` (footsteps, ZMP reference, cart-table COG);
- batch reference: ``generate_reference`` (the above, the whole-body damped-least-squares IK and the second,
  multibody preview pass), the pattern the scripted controller and Rh1Walk-v0 play;
- online peer: ``OnlineGait(1)`` making as many samples of the same walk (constant command vx = step length /
  step period) four at a time as Rh1Walk-v1 consumes them (footsteps, preview, closed-form leg IK and the
  feed-forward torques on top).

Each is also given as a real-time factor: walk seconds made per wall-clock second.
(The wall-clock asserts that used to sit in tests/test_gait_planning.py and tests/test_walk.py live here.)
"""

from __future__ import annotations

import argparse
import timeit

import dynamics as dyn
from rh1_env.gait import GaitParams, plan_footsteps, preview_com
from rh1_env.gait.online import OnlineGait
from rh1_env.gait.reference import generate_reference


def best_s(fn, repeat: int) -> float:
    """The shortest wall-clock time of ``repeat`` calls of ``fn`` (s), after one warm-up call."""
    fn()
    return min(timeit.repeat(fn, number=1, repeat=repeat))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="runs per figure, the best kept (default 3)")
    args = ap.parse_args(argv)
    if args.repeat < 1:
        ap.error(f"--repeat must be ≥ 1, got {args.repeat}")
    p = GaitParams.from_yaml()
    model = dyn.rh1_model()
    plan = plan_footsteps(p)
    samples, walk_s = plan.n_samples, plan.n_samples * p.dt

    def online() -> None:
        gen = OnlineGait(1, p, model)
        gen.reset(0, command=[p.step_length / p.step_period, 0.0, 0.0])
        for _ in range(samples // 4):
            gen.advance(4)

    plan_preview = best_s(lambda: preview_com(plan_footsteps(p)), args.repeat)
    batch = best_s(lambda: generate_reference(p, model), args.repeat)
    peer = best_s(online, args.repeat)
    print(f"configs/gait.yaml, {p.n_steps} steps: {samples} samples of {p.dt * 1e3:g} ms ({walk_s:.1f} s of walk)")
    print(f"{'':24s} {'wall':>10s} {'real-time ×':>12s} {'÷ online':>9s}")
    for name, t in (("plan + preview", plan_preview), ("batch reference", batch), ("online peer OnlineGait", peer)):
        print(f"{name:24s} {t * 1e3:8.1f} ms {walk_s / t:12.0f} {t / peer:9.2f}")
    print(f"(best of {args.repeat}; the batch reference is {batch / peer:.2f}× the online peer's time)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())


__all__ = ["best_s", "main"]
