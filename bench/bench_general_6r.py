"""General 6R inverse kinematics: screwkit (Raghavan–Roth elimination; Python single calls and
one-thread batches, and the C++ figures of bench_general_6r --json) vs IK-Geo's gen_six_dof (a 2D
search), same arms and poses, one process, interleaved rounds (screwkit._timing).

Arms and poses are those of bench_general_6r.cpp (SplitMix64, bit for bit): the Manocha–Canny arm
(DH a = (0.3, 1, 0, 1.5, 0, 0), d = (0, 0, 0.2, 0, 0, 0), α = (π/2, 1, π/2, 1, π/2, 1)) and random
general 6R arms k = 1…4 (DH a, d uniform in [−1, 1), α in [−π, π), seed 20261213 + k) and arm 5
likewise with a5 = 0 (axes 5 and 6 intersect: IK-Geo's two_intersecting, a 1D search, applies);
the poses of arm r are fk(q), q uniform in [−π, π)^6 (seed 20261313 + r), the first --poses of
the C++ pool.
IK-Geo gets the axes H and offsets P of the same chain (P between points on consecutive axes) and
the rotation R R_homeᵀ transposed, as it expects; its forward kinematics is checked against ours.
Accuracy: a solution is exact when fk(q) matches T to 1e-9 (max |ΔT|); "found" counts poses whose
generating q is among the exact solutions (mod 2π, 1e-6).

  python bench/bench_general_6r.py [--rounds N] [--poses N] [--arms N] [--cxx-json F] [--markdown]
"""

import argparse
import json
import os

import numpy as np

from screwkit import Chain, ik
from screwkit._timing import Op, cycler, fmt_stat, run_interleaved, splitmix64_uniform, stat

try:
    import ik_geo
except ImportError:  # the comparison columns are left out
    ik_geo = None


ARM_SEED, POSE_SEED = 20261213, 20261313


def arms(n_random):
    out = [("Manocha–Canny", [0.3, 1, 0, 1.5, 0, 0], [np.pi / 2, 1, np.pi / 2, 1, np.pi / 2, 1], [0, 0, 0.2, 0, 0, 0])]
    for k in range(1, n_random + 2):
        u = splitmix64_uniform(ARM_SEED + k, 18, 0.0, 1.0).reshape(6, 3)  # per joint: a, alpha, d
        a = 2 * u[:, 0] - 1
        if k == n_random + 1:
            a[4] = 0.0
        out.append((f"random {k}" if k <= n_random else f"random {k}, axes 5–6 intersect", a, np.pi * (2 * u[:, 1] - 1),
                    2 * u[:, 2] - 1))
    return out


def ik_geo_robot(chain, kind="gen_six_dof"):
    S = chain.screws(np.zeros(6))
    W, V = S[:, :3], S[:, 3:]
    r = np.cross(W, V)  # the point of each axis nearest the origin
    if kind == "two_intersecting":  # axes 5 and 6 through their intersection point (p56 = 0)
        A = np.stack([W[4], -W[5]], axis=1)
        t = np.linalg.lstsq(A, r[5] - r[4], rcond=None)[0]
        r[4] = r[5] = r[4] + t[0] * W[4]
    M = chain.fk(np.zeros(6))
    P = np.vstack([r[0], np.diff(r, axis=0), M[:3, 3] - r[5]])
    return getattr(ik_geo.Robot, kind)(W.tolist(), P.tolist()), M[:3, :3]


def accuracy(chain, Q, T, sols):
    exact, found, worst, counts = 0, 0, 0.0, []
    for q, t, s in zip(Q, T, sols):
        s = np.asarray(s, float).reshape(-1, 6)
        err = np.array([np.abs(chain.fk(x) - t).max() for x in s]) if len(s) else np.zeros(0)
        worst = max(worst, err.max(initial=0.0))
        ok = s[err <= 1e-9]
        exact += len(ok)
        counts.append(len(s))
        found += len(ok) > 0 and np.abs(np.angle(np.exp(1j * (ok - q)))).max(axis=1).min() <= 1e-6
    return {"returned": float(np.mean(counts)), "exact": exact / len(Q), "found": found / len(Q), "worst": worst}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=21)
    ap.add_argument("--poses", type=int, default=200)
    ap.add_argument("--arms", type=int, default=4)
    ap.add_argument("--batch-ms", type=float, default=20.0)
    ap.add_argument("--cxx-json", default=None, help="bench_general_6r --json output: adds the screwkit C++ rows")
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    cxx = {}
    if args.cxx_json and os.path.exists(args.cxx_json):
        with open(args.cxx_json) as f:
            cxx = json.load(f)
    ops, rows = [], []
    for r, (name, a, alpha, d) in enumerate(arms(args.arms)):
        chain = Chain.from_dh(a, alpha, d, [0.0] * 6, "RRRRRR", convention="standard")
        Q = splitmix64_uniform(POSE_SEED + r, args.poses * 6, -np.pi, np.pi).reshape(args.poses, 6)
        T = chain.fk_batch(Q)
        solver = ik.General6R(chain)
        res = {"screwkit Python": accuracy(chain, Q, T, [solver.solve(t) for t in T])}
        ops.append(Op(name, "screwkit Python", lambda f=solver.solve, n=cycler(list(T)): f(n())))
        S, idx = ik.solve_batch(chain, T, num_threads=1, limits=False)
        res["screwkit Python batch (1 thread)"] = accuracy(chain, Q, T, [S[idx == k] for k in range(len(T))])
        ops.append(Op(name, "screwkit Python batch (1 thread)",
                      lambda c=chain, Ts=T: ik.solve_batch(c, Ts, num_threads=1, limits=False), len(T)))
        kinds = ["gen_six_dof"] + (["two_intersecting"] if "intersect" in name else [])
        for kind in kinds if ik_geo is not None else []:
            g, R_home = ik_geo_robot(chain, kind)
            Rg, pg = g.forward_kinematics(Q[0].tolist())
            fk_check = max(np.abs(np.asarray(Rg).T - T[0][:3, :3] @ R_home.T).max(), np.abs(np.asarray(pg) - T[0][:3, 3]).max())
            assert fk_check < 1e-12, f"IK-Geo's model of {name} differs: {fk_check}"
            gin = [((t[:3, :3] @ R_home.T).T.tolist(), t[:3, 3].tolist()) for t in T]
            res[f"IK-Geo {kind}"] = accuracy(chain, Q, T, [[q for q, _ in g.get_ik(R, p)] for R, p in gin])
            ops.append(Op(name, f"IK-Geo {kind}", lambda f=g.get_ik, n=cycler(gin): f(*n())))
        rows.append((name, res))
    run_interleaved(ops, args.rounds, args.batch_ms)
    times = {(op.row, op.lib): op.results for op in ops}
    print(f"- {args.rounds} interleaved rounds, ~{args.batch_ms:g} ms batches; {args.poses} poses per arm; "
          f"ik-geo {'installed' if ik_geo else 'not installed'}; C++ rows from {args.cxx_json if cxx else '(none)'} "
          f"(1024 poses per arm, the Python poses first)\n")
    print("| arm | library | µs per pose, median [p25–p75] | returned per pose | exact per pose | generating q found | max error |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for name, res in rows:
        if name in cxx:
            c = cxx[name]
            print(f"| {name} | screwkit C++ | {c['median_us']:.1f} [{c['p25_us']:.1f}–{c['p75_us']:.1f}] | "
                  f"{c['mean_solutions']:.2f} | {c['mean_solutions']:.2f} | {c['found']:.3f} | "
                  f"{max(c['max_pos_err'], c['max_rot_err']):.1e} |")
        for lib, r in res.items():
            print(f"| {name} | {lib} | {fmt_stat(times[(name, lib)])} | {r['returned']:.2f} | {r['exact']:.2f} | "
                  f"{r['found']:.3f} | {r['worst']:.1e} |")
    if ik_geo is not None:
        for kind in ("gen_six_dof", "two_intersecting"):
            names = [n for n, _ in rows if (n, f"IK-Geo {kind}") in times]
            ratios = [stat(times[(n, f'IK-Geo {kind}')])[0] / stat(times[(n, 'screwkit Python')])[0] for n in names]
            line = f"\nSpeed-up, IK-Geo {kind} median / screwkit median: Python single call {min(ratios):.0f}–{max(ratios):.0f}×"
            if cxx:
                ratios = [stat(times[(n, f'IK-Geo {kind}')])[0] / cxx[n]["median_us"] for n in names if n in cxx]
                line += f", C++ {min(ratios):.0f}–{max(ratios):.0f}×"
            print(line + f" ({len(names)} arm{'s' if len(names) > 1 else ''})")


if __name__ == "__main__":
    main()
