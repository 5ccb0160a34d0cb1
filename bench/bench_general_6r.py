"""General 6R inverse kinematics: screwkit ik.general_6r (Raghavan–Roth elimination) vs IK-Geo's
gen_six_dof (a 2D search), same poses, one process, interleaved rounds (bench_harness).

Arms: the Manocha–Canny arm (DH a = (0.3, 1, 0, 1.5, 0, 0), d = (0, 0, 0.2, 0, 0, 0),
α = (π/2, 1, π/2, 1, π/2, 1)) and random general 6R arms (DH a, d uniform in [−1, 1], α uniform).
IK-Geo gets the axes H and offsets P of the same chain (P between points on consecutive axes) and
the rotation R R_homeᵀ transposed, as it expects; its forward kinematics is checked against ours.
Accuracy: a solution is exact when fk(q) matches T to 1e-9 (max |ΔT|); "found" counts poses whose
generating q is among the exact solutions (mod 2π, 1e-6).

  python bench/bench_general_6r.py [--rounds N] [--poses N] [--arms N] [--markdown]
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_harness import Op, cycler, fmt_stat, run_interleaved, stat  # noqa: E402

from screwkit import Chain, ik  # noqa: E402

try:
    import ik_geo
except ImportError:  # the comparison columns are left out
    ik_geo = None


def arms(n_random, rng):
    out = [("Manocha–Canny", [0.3, 1, 0, 1.5, 0, 0], [np.pi / 2, 1, np.pi / 2, 1, np.pi / 2, 1], [0, 0, 0.2, 0, 0, 0])]
    for k in range(n_random):
        out.append((f"random {k + 1}", rng.uniform(-1, 1, 6), rng.uniform(-np.pi, np.pi, 6), rng.uniform(-1, 1, 6)))
    return out


def ik_geo_robot(chain):
    S = chain.screws(np.zeros(6))
    W, V = S[:, :3], S[:, 3:]
    r = np.cross(W, V)  # the point of each axis nearest the origin
    M = chain.fk(np.zeros(6))
    P = np.vstack([r[0], np.diff(r, axis=0), M[:3, 3] - r[5]])
    return ik_geo.Robot.gen_six_dof(W.tolist(), P.tolist()), M[:3, :3]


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
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    rng = np.random.default_rng(20261213)
    ops, rows = [], []
    for name, a, alpha, d in arms(args.arms, rng):
        chain = Chain.from_dh(a, alpha, d, [0.0] * 6, "RRRRRR", convention="standard")
        Q = rng.uniform(-np.pi, np.pi, (args.poses, 6))
        T = chain.fk_batch(Q)
        solver = ik.General6R(chain)
        res = {"screwkit": accuracy(chain, Q, T, [solver.solve(t) for t in T])}
        ops.append(Op(name, "screwkit general_6r", lambda f=solver.solve, n=cycler(list(T)): f(n())))
        if ik_geo is not None:
            g, R_home = ik_geo_robot(chain)
            Rg, pg = g.forward_kinematics(Q[0].tolist())
            fk_check = max(np.abs(np.asarray(Rg).T - T[0][:3, :3] @ R_home.T).max(), np.abs(np.asarray(pg) - T[0][:3, 3]).max())
            assert fk_check < 1e-12, f"IK-Geo's model of {name} differs: {fk_check}"
            gin = [((t[:3, :3] @ R_home.T).T.tolist(), t[:3, 3].tolist()) for t in T]
            res["IK-Geo"] = accuracy(chain, Q, T, [[q for q, _ in g.get_ik(R, p)] for R, p in gin])
            ops.append(Op(name, "IK-Geo gen_six_dof", lambda f=g.get_ik, n=cycler(gin): f(*n())))
        rows.append((name, res))
    run_interleaved(ops, args.rounds, args.batch_ms)
    times = {(op.row, op.lib): op.results for op in ops}
    print(f"- {args.rounds} interleaved rounds, ~{args.batch_ms:g} ms batches; {args.poses} poses per arm; "
          f"ik-geo {'installed' if ik_geo else 'not installed'}\n")
    print("| arm | library | µs per pose, median [p25–p75] | returned per pose | exact per pose | generating q found | max error |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for name, res in rows:
        for lib, r in res.items():
            key = (name, "screwkit general_6r" if lib == "screwkit" else "IK-Geo gen_six_dof")
            print(f"| {name} | {lib} | {fmt_stat(times[key])} | {r['returned']:.2f} | {r['exact']:.2f} | "
                  f"{r['found']:.3f} | {r['worst']:.1e} |")
    if ik_geo is not None:
        ratios = [stat(times[(n, 'IK-Geo gen_six_dof')])[0] / stat(times[(n, 'screwkit general_6r')])[0] for n, _ in rows]
        print(f"\nSpeed-up (IK-Geo median / screwkit median): {min(ratios):.0f}–{max(ratios):.0f}×")


if __name__ == "__main__":
    main()
