"""Interpolated motions (screwkit.motion): µs per sample of pose + velocity screw + its derivative
(Python batch calls, C++ inside) for the Frenet, Bishop and projected motions, and the cost of
path-following IK per second of motion (PUMA 560 along a Bishop motion on a 5-point spline,
4 s, 100 output samples); bench_motion.cpp times the same from C++. No anchor library in the environment implements these motions.

    python bench/bench_motion.py
"""

import time

import numpy as np

from screwkit import ik, lie, motion, robots
from screwkit._timing import splitmix64_uniform


def best_of(f, reps=7):
    out = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return min(out)


def main():
    P = np.array([[0.45, 0.15, 0.1], [0.5, 0.0, 0.25], [0.4, -0.2, 0.35], [0.3, -0.3, 0.2], [0.35, -0.1, 0.05]])
    curve = motion.cubic_spline(P, [0, 1, 2, 3, 4])
    ts = np.linspace(0.05, 3.95, 10000)
    F, B = motion.FrenetMotion(curve), motion.BishopMotion(curve)
    xi = splitmix64_uniform(20261214, 24, -1.0, 1.0).reshape(4, 6)  # the poses of bench_motion.cpp
    xi[:, :3] *= 0.6
    poses = np.array([lie.exp_se3(x) for x in xi])
    proj = {b: motion.ProjectedMotion(poses, b) for b in ("bernstein", "bspline", "lagrange")}
    u = np.linspace(0, 1, 10000)
    print("| motion (10 000 samples per call) | µs per sample |")
    print("|---|---:|")
    print(f"| curve jets (p and 4 derivatives) | {best_of(lambda: curve.jets(ts)) / len(ts) * 1e6:.3f} |")
    print(f"| Frenet–Serret: g, q, q̇ | {best_of(lambda: F.sample(ts)) / len(ts) * 1e6:.3f} |")
    print(f"| Bishop: g, q, q̇ | {best_of(lambda: B.sample(ts)) / len(ts) * 1e6:.3f} |")
    for b, m in proj.items():
        print(f"| projected ({b}, 4 poses): g, q, q̇ | {best_of(lambda: m.sample(u)) / len(u) * 1e6:.3f} |")
    chain = robots.get("puma560")
    out_ts = np.linspace(0, 4, 100)
    s0 = ik.solve(chain, B.sample([0.0])[0][0], limits=False)[0]
    print()
    print("| path-following IK, PUMA 560, 4 s Bishop motion | ms per second of motion |")
    print("|---|---:|")
    for label, kw in (("first order, open loop (rtol 1e-10)", {}), ("first order, closed loop (gain 20, rtol 1e-12)", {"gain": 20.0, "rtol": 1e-12}),
                      ("second order (eq. 26–28, rtol 1e-10)", {"order": 2})):
        print(f"| {label} | {best_of(lambda: motion.follow_path(chain, B, s0, out_ts, **kw), 3) / 4 * 1e3:.2f} |")


if __name__ == "__main__":
    main()
