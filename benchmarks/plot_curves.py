"""Training curves of rsl_rl / RLlib runs against wall-clock time: episode return, length and the share
of episodes ended by a fall, from their ``curve.csv`` (``docs/curves/<run>.csv``), drawn by
:func:`agents.train_rsl.plot_curves`.

    python benchmarks/plot_curves.py docs/curves/rsl_residual.csv docs/curves/rsl_residual_b4096.csv \
        --labels "rsl_residual (2048, 5x4)" "rsl_residual_b4096 (4096, 5x4)" --out docs/figures/learning.png

Each curve is a moving mean over ``--smooth`` iterations (the training bar's values are per iteration,
over the few episodes that ended in it). A run folder may stand in for its ``curve.csv``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("curves", type=Path, nargs="+", help="curve CSVs or run folders")
    ap.add_argument("--labels", nargs="+", default=None, help="one per curve (default: the names)")
    ap.add_argument("--out", type=Path, required=True, help="PNG")
    ap.add_argument("--smooth", type=int, default=20, help="iterations per moving mean (default 20)")
    args = ap.parse_args(argv)
    labels = args.labels or [p.stem for p in args.curves]
    if len(labels) != len(args.curves):
        ap.error(f"--labels: {len(labels)} labels for {len(args.curves)} curves")
    if args.smooth < 1:
        ap.error("--smooth must be ≥ 1")
    from agents.train_rsl import plot_curves

    args.out.parent.mkdir(parents=True, exist_ok=True)
    print(plot_curves(dict(zip(labels, args.curves, strict=True)), args.out, args.smooth))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
