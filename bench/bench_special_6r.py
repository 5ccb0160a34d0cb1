"""Inverse kinematics of 6R arms with special axes and no closed-form family (the six commercial
arms of tests/commercial_arms.py, from their makers' URDFs) and of calibrated arms (catalogue DH
tables perturbed by N(0, size²) in every parameter): µs per pose, solutions per pose and the rate
at which the generating q is found, from one process.

Per arm: the poses fk(q), q uniform inside the limits (numpy default_rng(seed), --poses of them);
"C++ (1-thread batch)" is ik.solve_batch(num_threads=1) divided by the poses: the C++ solver's
time plus one Python call per batch (the per-pose C++ cost); "Python" is one ik.solve call per
pose (median over interleaved rounds, screwkit._timing). A solution is exact when it reproduces T
to 1e-10 (position relative to the reach, rotation in rad); "found" is the fraction of poses
whose generating q is among the solutions (mod 2π, 1e-6). With --cxx BIN (the bench_general_6r
executable) the same arms and poses are also timed from C++ alone: this writes them to a file,
BIN --arms FILE --json OUT times General6R(chain).solve on them, and its medians fill the column
"C++ µs per pose (General6R::solve)".

  python bench/bench_special_6r.py [--rounds N] [--poses N] [--markdown] [--cxx BIN]
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

import screwkit as sk
from screwkit import ik, robots
from screwkit._timing import Op, cycler, fmt_stat, run_interleaved

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests"))
from commercial_arms import ARMS, arm  # noqa: E402

CALIBRATED = ("puma560", "ur5", "kuka_kr16", "abb_irb140", "stanford_arm")
SIZES = (1e-6, 1e-4, 1e-2)


def calibrated(name, size, seed):
    t = robots.dh_table(name)
    rng = np.random.default_rng(seed)
    p = lambda x: x + size * rng.normal(size=6)  # noqa: E731
    return sk.Chain.from_dh(p(t.a), p(t.alpha), p(t.d), p(t.theta_offset), t.joint_types, convention=t.convention)


def poses(chain, n, seed):
    lo = np.where(np.isfinite(chain.lower), np.maximum(chain.lower, -np.pi), -np.pi)
    hi = np.where(np.isfinite(chain.upper), np.minimum(chain.upper, np.pi), np.pi)
    slide = np.array([t == "P" for t in chain.joint_types]) & ~np.isfinite(chain.lower)
    lo, hi = np.where(slide, 0.3, lo), np.where(slide, 0.8, hi)  # an unlimited prismatic joint: 0.3 … 0.8 m
    Q = np.random.default_rng(seed).uniform(lo, hi, (n, 6))
    return Q, chain.fk_batch(Q)


def accuracy(chain, Q, T, S, idx):
    frames = [np.eye(4)] + list(chain.link_poses(np.zeros(6))) + [chain.fk(np.zeros(6))]
    reach = sum(np.linalg.norm(b[:3, 3] - a[:3, 3]) for a, b in zip(frames, frames[1:]))
    found, worst = 0, 0.0
    for i, q in enumerate(Q):
        s = S[idx == i]
        for x in s:
            F = chain.fk(x)
            dR = F[:3, :3].T @ T[i][:3, :3]
            w = 0.5 * np.array([dR[2, 1] - dR[1, 2], dR[0, 2] - dR[2, 0], dR[1, 0] - dR[0, 1]])
            worst = max(worst, np.linalg.norm(F[:3, 3] - T[i][:3, 3]) / reach,
                        np.arctan2(np.linalg.norm(w), (np.trace(dR) - 1) / 2))
        found += len(s) > 0 and np.abs(np.angle(np.exp(1j * (s - q)))).max(axis=1).min() <= 1e-6
    return len(S) / len(Q), found / len(Q), worst


def eliminated(chain):
    """The joint the elimination's grouping eliminates, or what solves the chain instead."""
    route = ik.Solver(chain).route
    return ik.General6R(chain).roles[5] if route == "elimination" else f"({route})"


def cxx_times(binary, cases, Qs, rounds):
    """{arm name: C++ median µs per pose} from bench_general_6r --arms (the same arms and poses)."""
    with tempfile.TemporaryDirectory() as tmp:
        arms, out = os.path.join(tmp, "arms.txt"), os.path.join(tmp, "times.json")
        with open(arms, "w") as f:
            for (name, chain), Q in zip(cases, Qs):
                if ik.Solver(chain).route != "elimination":
                    continue
                f.write(f"arm {name.replace(' ', '')} {chain.joint_types}\n")
                f.write(" ".join(repr(float(x)) for x in np.ravel(chain.screws_home)) + "\n")
                f.write(" ".join(repr(float(x)) for x in np.ravel(chain.fk(np.zeros(6)))) + "\n")
                f.write(f"poses {len(Q)}\n" + "\n".join(" ".join(repr(float(x)) for x in q) for q in Q) + "\n")
        # a batch covers every pose (~100 µs each at most): per-pose costs differ 4-fold between poses
        # the determinant resolves and those it redoes, so shorter batches' medians depend on the mix
        batch_us = 100.0 * max(len(Q) for Q in Qs)
        run = subprocess.run([binary, "--arms", arms, "--json", out, "--rounds", str(rounds), "--batch-us",
                              str(batch_us)], stdout=subprocess.DEVNULL)
        if run.returncode != 0 or not os.path.exists(out):
            print(f"- {binary} --arms exited with status {run.returncode}: no C++-alone column\n")
            return {}
        with open(out) as f:
            times = json.load(f)
    return {name: times[name.replace(" ", "")] for name, _ in cases if name.replace(" ", "") in times}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--poses", type=int, default=1000)
    ap.add_argument("--batch-ms", type=float, default=20.0)
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--cxx", help="the bench_general_6r executable: also time the arms from C++ alone")
    args = ap.parse_args()
    cases = [(name, arm(name)) for name in ARMS]
    cases += [(f"{n} + {s:.0e}", calibrated(n, s, 9000 + k)) for k, (n, s) in
              enumerate((n, s) for n in CALIBRATED for s in SIZES)]
    ops, rows, Qs = [], [], []
    for r, (name, chain) in enumerate(cases):
        Q, T = poses(chain, args.poses, 700 + r)
        Qs.append(Q)
        t0 = time.perf_counter()
        solver = ik.Solver(chain)
        build_ms = (time.perf_counter() - t0) * 1e3
        S, idx = ik.solve_batch(chain, T, num_threads=1, limits=False)
        rows.append((name, eliminated(chain), build_ms,
                     accuracy(chain, Q, T, S, idx)))
        ops.append(Op(name, "batch", lambda c=chain, Ts=T: ik.solve_batch(c, Ts, num_threads=1, limits=False), len(T)))
        ops.append(Op(name, "single", lambda f=solver.solve, n=cycler(list(T)): f(n(), None, False)))
    run_interleaved(ops, args.rounds, args.batch_ms)
    times = {(op.row, op.lib): op.results for op in ops}
    cxx = cxx_times(args.cxx, cases, Qs, args.rounds) if args.cxx else {}
    print(f"- {args.rounds} interleaved rounds, ~{args.batch_ms:g} ms batches; {args.poses} poses per arm, "
          "limits off\n")
    print("| arm | eliminated joint | solver built (ms) | C++ µs per pose (General6R::solve) | "
          "C++ µs per pose (1-thread batch) | Python µs per call | solutions per pose | generating q found | "
          "max error |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name, elim, build_ms, (per_pose, found, worst) in rows:
        c = cxx.get(name)
        direct = f"{c['median_us']:.1f} [{c['p25_us']:.1f}–{c['p75_us']:.1f}] ({c['method']})" if c else "—"
        print(f"| {name} | {elim} | {build_ms:.2f} | {direct} | "
              f"{fmt_stat(times[(name, 'batch')])} | {fmt_stat(times[(name, 'single')])} | {per_pose:.2f} | "
              f"{found:.4f} | {worst:.1e} |")


if __name__ == "__main__":
    main()
