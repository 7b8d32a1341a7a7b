"""Training curves of rsl_rl / RLlib runs against wall-clock time: episode return, length and the share
of episodes ended by a fall, from their ``curve.csv`` (``docs/curves/<run>.csv``).

    python benchmarks/plot_curves.py docs/curves/rsl_residual.csv docs/curves/rsl_residual_b4096.csv \
        --labels "rsl_residual (2048, 5x4)" "rsl_residual_b4096 (4096, 5x4)" --out docs/figures/learning.png

Each curve is a moving mean over ``--smooth`` iterations (the training bar's values are per iteration,
over the few episodes that ended in it). ``--from-minutes`` drops what a resumed run inherited (stage 1).
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import numpy as np


def read_curve(path: Path) -> dict[str, np.ndarray]:
    """A ``curve.csv`` as float columns; ValueError naming the file if a column is missing."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    need = ("wall_s", "mean_return", "mean_length", "fell")
    if not rows or any(k not in rows[0] for k in need):
        raise ValueError(f"{path}: not a training curve (needs columns {', '.join(need)})")
    return {k: np.array([float(r[k]) if r[k] not in ("", "nan") else np.nan for r in rows]) for k in need}


def _smooth(x: np.ndarray, n: int) -> np.ndarray:
    if n <= 1 or len(x) < n:
        return x
    ok = np.isfinite(x)
    num = np.convolve(np.where(ok, x, 0.0), np.ones(n), "same")
    den = np.convolve(ok.astype(float), np.ones(n), "same")
    return np.where(den > 0, num / np.maximum(den, 1), np.nan)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("curves", type=Path, nargs="+", help="curve.csv files")
    ap.add_argument("--labels", nargs="+", default=None, help="one per curve (default: the file names)")
    ap.add_argument("--out", type=Path, required=True, help="PNG")
    ap.add_argument("--smooth", type=int, default=20, help="iterations per moving mean (default 20)")
    ap.add_argument("--from-minutes", type=float, default=0.0, help="plot from this training minute on")
    ap.add_argument("--title", default="rsl_rl PPO on Rh1Walk-v1 (training episodes)")
    args = ap.parse_args(argv)
    labels = args.labels or [p.stem for p in args.curves]
    if len(labels) != len(args.curves):
        ap.error(f"--labels: {len(labels)} labels for {len(args.curves)} curves")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for path, label in zip(args.curves, labels, strict=True):
        c = read_curve(path)
        t = c["wall_s"] / 60.0
        keep = t >= args.from_minutes
        for ax, key in zip(axes, ("mean_return", "mean_length", "fell"), strict=True):
            ax.plot(t[keep], _smooth(c[key], args.smooth)[keep], lw=1.2, label=label)
    axes[0].set_ylabel("episode return")
    axes[1].set_ylabel("episode length (steps)")
    axes[2].set_ylabel("ended by a fall")
    axes[2].set_xlabel("wall-clock training time (min), this 2-core machine")
    axes[0].set_title(args.title)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=100)
    plt.close(fig)
    print(args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
