"""A matplotlib picture of a Rerun recording at one instant, laid out as the recorder's blueprint.

    python -m agents.scene runs/demo/episode.rrd --time 8.0 --out docs/figures/rerun_scene.png

Everything drawn is read back from the ``.rrd`` (``rerun.chunk.RrdReader``): the robot's shapes,
the COG and its trail, measured and reference ZMP, the support polygon, the footprints, the
feet's force arrows (3-D view), and the ZMP, COG and force plots (and the commanded and measured
velocity, when recorded) with the instant marked. A quick look without a browser; the real viewer
runs headless too (``../shared/tools/rerun-screenshot``, README "Looking at episodes in Rerun").
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np


def load(path: str | Path) -> tuple[dict, dict]:
    """(static, temporal) components per entity: {entity: {component: value}} and
    {entity: (times in s, {component: list of values})}."""
    from rerun.chunk import RrdReader

    static: dict = {}
    temporal: dict = {}
    for ch in RrdReader(path).stream():
        rb = ch.to_record_batch()
        names = rb.schema.names
        comps = {n: rb.column(i).to_pylist() for i, n in enumerate(names) if ":" in n}
        if ch.is_static:
            static.setdefault(ch.entity_path, {}).update({k: v[-1] for k, v in comps.items()})
        elif "sim_time" in names:
            t = rb.column(names.index("sim_time")).cast("int64").to_numpy() * 1e-9
            old_t, old = temporal.get(ch.entity_path, (np.zeros(0), {}))
            for k, v in comps.items():
                old[k] = old.get(k, []) + v
            temporal[ch.entity_path] = (np.concatenate([old_t, t]), old)
    return static, temporal


def at(temporal: dict, entity: str, component: str, t: float):
    """The latest value of a component at or before t (None if none), to the timeline's resolution: Rerun keeps
    ``sim_time`` in whole nanoseconds, and a logged float time can come back just above itself (rerun-sdk 0.46.1
    stores 3.3799999999997 s as 3.380000000 s), so a time within half a nanosecond after t counts as t."""
    if entity not in temporal:
        return None
    times, comps = temporal[entity]
    k = np.searchsorted(times, t + 0.5e-9, side="right") - 1
    return None if k < 0 else comps[component][k]


def _rot(q) -> np.ndarray:
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def render(path: str | Path, t: float, out: str | Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    static, temporal = load(path)
    fig = plt.figure(figsize=(13, 6.2))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    faces = [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]]
    corners = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)
    polys, colors = [], []
    box = static.get("/world/robot/boxes", {})
    cen, quat = (
        at(temporal, "/world/robot/boxes", "Boxes3D:centers", t),
        at(temporal, "/world/robot/boxes", "Boxes3D:quaternions", t),
    )
    for c, q, hs, col in zip(
        cen or [], quat or [], box.get("Boxes3D:half_sizes", []), box.get("Boxes3D:colors", []), strict=False
    ):
        v = np.array(c) + (corners * np.array(hs)) @ _rot(q).T
        polys += [v[f] for f in faces]
        colors += [((col >> 24 & 255) / 255, (col >> 16 & 255) / 255, (col >> 8 & 255) / 255)] * 6
    cyl = static.get("/world/robot/cylinders", {})
    cen, quat = (
        at(temporal, "/world/robot/cylinders", "Cylinders3D:centers", t),
        at(temporal, "/world/robot/cylinders", "Cylinders3D:quaternions", t),
    )
    ang = np.linspace(0, 2 * np.pi, 13)
    for c, q, r, L in zip(
        cen or [], quat or [], cyl.get("Cylinders3D:radii", []), cyl.get("Cylinders3D:lengths", []), strict=False
    ):
        R = _rot(q)
        ring = np.stack([r * np.cos(ang), r * np.sin(ang), np.zeros_like(ang)], 1)
        half = np.array([0.0, 0.0, L / 2])
        lo, hi = np.array(c) + (ring - half) @ R.T, np.array(c) + (ring + half) @ R.T
        polys += [np.array([lo[i], lo[i + 1], hi[i + 1], hi[i]]) for i in range(12)]
        colors += [(0.62, 0.64, 0.70)] * 12
    ax.add_collection3d(Poly3DCollection(polys, facecolors=colors, edgecolors=(0.3, 0.3, 0.3, 0.4), linewidths=0.3))
    for c in at(temporal, "/world/robot/spheres", "Ellipsoids3D:centers", t) or []:
        ax.scatter(*c, s=260, color=(0.85, 0.7, 0.6))
    steps = static.get("/world/footprints", {}).get("LineStrips3D:strips") or at(
        temporal, "/world/footprints", "LineStrips3D:strips", t
    )  # a ReferenceGait's footprints (static), else the footholds planned by t
    for s in steps or []:
        s = np.array(s)
        ax.plot(s[:, 0], s[:, 1], s[:, 2], color="0.55", lw=0.8)
    zp = static.get("/world/reference/zmp_path", {}).get("LineStrips3D:strips")
    if zp:
        zp = np.array(zp[0])
        ax.plot(zp[:, 0], zp[:, 1], zp[:, 2], color="k", lw=0.8, label="reference ZMP path")
    trail = at(temporal, "/world/cog_trail", "LineStrips3D:strips", t)
    if trail:
        tr = np.array(trail[0])
        ax.plot(tr[:, 0], tr[:, 1], tr[:, 2], color="tab:blue", lw=1.5, label="COG trail")
    for ent, col, lab in (
        ("/world/cog", "tab:blue", "COG"),
        ("/world/zmp", "tab:red", "ZMP"),
        ("/world/zmp_ref", "k", "ZMP reference"),
    ):
        p = at(temporal, ent, "Points3D:positions", t)
        if p:
            ax.scatter(*np.array(p).T, color=col, s=30, label=lab, depthshade=False)
    poly = at(temporal, "/world/support_polygon", "LineStrips3D:strips", t)
    if poly:
        pg = np.array(poly[0])
        ax.plot(pg[:, 0], pg[:, 1], pg[:, 2], color="tab:green", lw=1.5, label="support polygon")
    for foot in ("l_sole", "r_sole"):
        o, v = (
            at(temporal, f"/world/forces/{foot}", "Arrows3D:origins", t),
            at(temporal, f"/world/forces/{foot}", "Arrows3D:vectors", t),
        )
        if o:
            ax.quiver(*np.array(o).T, *np.array(v).T, color="tab:orange", lw=2, arrow_length_ratio=0.15)
    c = np.array(at(temporal, "/world/cog", "Points3D:positions", t)[0])
    ax.set_xlim(c[0] - 0.6, c[0] + 0.6)
    ax.set_ylim(c[1] - 0.6, c[1] + 0.6)
    ax.set_zlim(0.0, 1.2)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=18, azim=-60)
    ax.set_title(f"Rh-1 at t = {t:.2f} s (3-D view; orange: foot forces, 1 mm/N)", fontsize=9)
    ax.legend(loc="upper left", fontsize=7)
    panels = [("/plots/zmp", "ZMP (m)"), ("/plots/cog", "COG (m)"), ("/plots/force", "vertical reaction force (N)")]
    if "/plots/velocity" in temporal:
        panels.insert(0, ("/plots/velocity", "commanded (light, wide) vs measured velocity (m/s, rad/s)"))
    for row, (ent, title) in enumerate(panels):
        a = fig.add_subplot(len(panels), 2, 2 * row + 2)
        if ent in temporal:
            times, comps = temporal[ent]
            vals = np.array(comps["Scalars:scalars"], dtype=float)
            names = static.get(ent, {}).get("SeriesLines:names", [f"{k}" for k in range(vals.shape[1])])
            paired = ent == "/plots/velocity"  # command and measurement in the recorded colours, as in the viewer
            rgba = static.get(ent, {}).get("SeriesLines:colors") or []
            for k in range(vals.shape[1]):
                cmd = names[k].startswith("cmd ")
                col = [(rgba[k] >> sh & 255) / 255 for sh in (24, 16, 8)] if paired and k < len(rgba) else None
                a.plot(
                    times,
                    vals[:, k],
                    lw=3.0 if cmd else 1.0,
                    color=col,
                    ls="--" if "reference" in names[k] else "-",
                    label=names[k],
                )
        a.axvline(t, color="0.3", lw=0.8)
        a.set_title(title, fontsize=9)
        a.tick_params(labelsize=7)
        a.legend(fontsize=6, ncol=4, loc="upper right")
    fig.tight_layout()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rrd", type=Path)
    ap.add_argument("--time", type=float, default=5.0, help="instant to draw (s of sim_time)")
    ap.add_argument("--out", type=Path, default=Path("runs/demo/scene.png"))
    args = ap.parse_args(argv)
    print(render(args.rrd, args.time, args.out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
