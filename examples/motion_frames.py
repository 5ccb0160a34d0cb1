"""Frenet vs Bishop frames along the same cubic spline (like Selig & Wu's Fig. 1), and a cubic
projection-interpolated motion between the Bishop motion's end poses (like their Fig. 2).

    python examples/motion_frames.py [out_dir]     # writes frames.png and projected.png (matplotlib)
"""

import sys
from pathlib import Path

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from screwkit import motion  # noqa: E402


def draw_frames(ax, G, length, title):
    p = G[:, :3, 3]
    ax.plot(p[:, 0], p[:, 1], p[:, 2], "k-", lw=1)
    for g in G[::6]:
        for col, colour in ((0, "r"), (1, "g"), (2, "b")):
            d = length * g[:3, col]
            ax.quiver(*g[:3, 3], *d, color=colour, lw=0.8)
    ax.set_title(title)
    ax.set_box_aspect((1, 1, 1))


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    # a spline along which the Frenet binormal turns ~165 deg and the Bishop normal ~84 deg (as in Fig. 1)
    points = np.array([[0.0, 0.0, 0.0], [0.21, 1.5, -0.84], [0.27, 1.18, -1.96], [0.67, 0.34, -0.3], [0.69, 0.13, -0.26]])
    curve = motion.cubic_spline(points, [0, 1, 2, 3, 4])
    ts = np.linspace(0.05, 3.95, 160)  # the natural ends have p'' = 0: no Frenet frame there
    frenet = motion.FrenetMotion(curve).sample(ts)[0]
    bishop = motion.BishopMotion(curve, normal0=frenet[0][:3, 1]).sample(ts)[0]
    # how far each frame's normals turn along the path (Fig. 1: binormal ~180 deg, Bishop normal ~90)
    turn = lambda G, k: np.degrees(np.arccos(np.clip(G[0][:3, k] @ G[-1][:3, k], -1, 1)))
    print(f"Frenet binormal turns {turn(frenet, 2):.0f} deg, Bishop normal n1 {turn(bishop, 1):.0f} deg")
    fig = plt.figure(figsize=(10, 5))
    draw_frames(fig.add_subplot(1, 2, 1, projection="3d"), frenet, 0.3, "Frenet-Serret frame [t n b]")
    draw_frames(fig.add_subplot(1, 2, 2, projection="3d"), bishop, 0.3, "Bishop frame [t n1 n2]")
    fig.savefig(out / "frames.png", dpi=120)
    # Fig. 2: a cubic (4 poses: the ends and two in between) projected interpolation vs the Bishop motion
    key = motion.BishopMotion(curve, normal0=frenet[0][:3, 1]).sample(np.linspace(0.05, 3.95, 4))[0]
    proj = motion.ProjectedMotion(key, "bernstein").sample(np.linspace(0, 1, 160))[0]
    fig = plt.figure(figsize=(10, 5))
    draw_frames(fig.add_subplot(1, 2, 1, projection="3d"), proj, 0.3, "cubic projected interpolation")
    draw_frames(fig.add_subplot(1, 2, 2, projection="3d"), bishop, 0.3, "Bishop motion")
    fig.savefig(out / "projected.png", dpi=120)
    print(f"wrote {out / 'frames.png'} and {out / 'projected.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out"))
