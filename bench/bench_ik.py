#!/usr/bin/env python3
"""Closed-form IK from Python: screwkit vs EAIK vs IK-Geo on the same arms and poses, one process.

Robots: PUMA 560, UR5, KUKA KR 16, ABB IRB 140 and a UR5 with axes 5, 6 skew as plain standard DH (a, α, d of
screwkit.robots.dh_table; zero θ offsets, no base or tool, which is what EAIK's DhRobot can
express), one screwkit.Chain per arm that all three libraries are built from:
  * screwkit: ik.Solver(chain);
  * EAIK:     eaik.IK_DH.DhRobot(alpha, a, d) (its fk is checked against chain.fk);
  * IK-Geo:   ik_geo.Robot.<family>(H, P) with EAIK's remodelled H, P (p45 = p56 = 0, which the
              spherical families need), family spherical_two_parallel (PUMA, KR 16, IRB 140) or
              three_parallel_two_intersecting (UR5) or three_parallel (UR5 offset); its end frame is base-aligned at q = 0, so it is
              given R R_home_dhᵀ (transposed, as IK-Geo wants) and checked through chain.fk.
Poses: T_k = chain.fk(q_k), q_k uniform in [−π, π)^6 from SplitMix64 (seed 20240601 + robot index),
bit for bit the q of bench_ik.cpp. The first 1024 are the timing pool; all --check poses are used for
accuracy. Every input is pre-built in the form its library takes (screwkit / EAIK: C-ordered (4, 4)
ndarrays, the batches a (1024, 4, 4) array / a list of them; IK-Geo: nested lists, its fastest
input), so no conversion is timed. Timing: the interleaved harness of screwkit._timing.

  python bench/bench_ik.py [--rounds N] [--batch-ms T] [--check N] [--pin CPU] [--cxx-json F] [--markdown]
"""

from __future__ import annotations

import argparse
import json
import os
from importlib import metadata
from importlib.util import find_spec
import platform
import sys

import numpy as np

import screwkit
from screwkit import ik, robots

from screwkit._timing import Op, cycler, fmt_stat, run_interleaved, splitmix64_uniform, stat

from screwkit._anchors import eaik_dh, ik_geo_robot

EAIK = find_spec("eaik") is not None
IK_GEO = find_spec("ik_geo") is not None

POOL = 1024
SEED0 = 20240601
EXACT = 1e-9   # a solution is exact when fk(q) matches T to this (m and rad)
FOUND = 1e-6   # the generating q is found when a solution matches it to this (rad, mod 2π)
ARMS = [("puma560", "spherical_two_parallel"), ("ur5", "three_parallel_two_intersecting"),
        ("kuka_kr16", "spherical_two_parallel"), ("abb_irb140", "spherical_two_parallel"),
        ("ur5_offset", "three_parallel")]


def dh_of(name):
    """The catalogue DH table; "ur5_offset" is the UR5 with axes 5 and 6 0.03 m apart (a5), three
    parallel axes and no intersecting pair (bench_ik.cpp has the same arm)."""
    if name == "ur5_offset":
        t = robots.dh_table("ur5")
        a = t.a.copy()
        a[4] = 0.03
        return t._replace(a=a)
    return robots.dh_table(name)


def pose_errors(chain, Q, Tt):
    """Position (m) and rotation (rad) error of fk(Q[i]) against Tt[i]; inf for non-finite q."""
    ok = np.all(np.isfinite(Q), axis=1)
    pe = np.full(len(Q), np.inf)
    re = np.full(len(Q), np.inf)
    if ok.any():
        F = chain.fk_batch(np.ascontiguousarray(Q[ok]))
        G = Tt[ok]
        pe[ok] = np.linalg.norm(F[:, :3, 3] - G[:, :3, 3], axis=1)
        D = np.einsum("kji,kjl->kil", F[:, :3, :3], G[:, :3, :3])  # R_fkᵀ R_target
        s = np.stack([D[:, 2, 1] - D[:, 1, 2], D[:, 0, 2] - D[:, 2, 0], D[:, 1, 0] - D[:, 0, 1]], axis=1)
        re[ok] = np.arctan2(0.5 * np.linalg.norm(s, axis=1), 0.5 * (np.trace(D, axis1=1, axis2=2) - 1.0))
    return pe, re


def wrapped(x):
    return np.remainder(x + np.pi, 2 * np.pi) - np.pi


def accuracy(chain, Qtrue, T, per_pose):
    """per_pose: list over poses of (Q (k, 6), ls flags (k,) bool or None)."""
    n = len(per_pose)
    counts = np.array([len(q) for q, _ in per_pose])
    idx = np.repeat(np.arange(n), counts)
    Qs = np.concatenate([np.asarray(q, float).reshape(-1, 6) for q, _ in per_pose]) if counts.sum() else np.zeros((0, 6))
    ls = np.concatenate([np.zeros(len(q), bool) if f is None else np.asarray(f, bool) for q, f in per_pose]) \
        if counts.sum() else np.zeros(0, bool)
    pe, re = pose_errors(chain, Qs, T[idx])
    exact = (pe <= EXACT) & (re <= EXACT)
    dq = np.abs(wrapped(Qs - Qtrue[idx])).max(axis=1) if len(Qs) else np.zeros(0)
    found = np.zeros(n, bool)
    found[idx[dq <= FOUND]] = True
    distinct = np.zeros(n, int)  # distinct exact solutions per pose (mod 2π, to FOUND)
    sets = []
    start = np.concatenate([[0], np.cumsum(counts)])
    for k in range(n):
        kept = []
        for j in range(start[k], start[k + 1]):
            if exact[j] and all(np.abs(wrapped(Qs[j] - Qs[i])).max() > FOUND for i in kept):
                kept.append(j)
        distinct[k] = len(kept)
        sets.append(Qs[kept])
    fin = np.isfinite(pe)
    return dict(
        returned=counts.mean(), returned_max=int(counts.max()), distinct=distinct.mean(),
        duplicates=int((exact.sum() - distinct.sum())),
        pos=float(pe.max()) if len(pe) else 0.0, rot=float(re.max()) if len(re) else 0.0,
        pos_exact_flagged=float(pe[~ls].max()) if (~ls).any() else 0.0,
        rot_exact_flagged=float(re[~ls].max()) if (~ls).any() else 0.0,
        inexact=int((~exact).sum()), nonfinite=int((~fin).sum()),
        ls=int(ls.sum()), ls_exact=int((ls & exact).sum()), notls_inexact=int((~ls & ~exact).sum()),
        found=found.mean(), no_exact=int((distinct == 0).sum()), n=n, sets=sets)


def same_sets(A, B):
    """Poses whose distinct exact solution sets differ (each solution matched mod 2π, to FOUND)."""
    bad = 0
    for a, b in zip(A, B):
        if len(a) != len(b) or (len(a) and not np.all(
                np.abs(wrapped(a[:, None, :] - b[None, :, :])).max(axis=2).min(axis=1) <= FOUND)):
            bad += 1
    return bad


def _version(dist):
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return "?"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=101)
    ap.add_argument("--batch-ms", type=float, default=5.0)
    ap.add_argument("--check", type=int, default=10_000, help="poses per robot for the accuracy columns")
    ap.add_argument("--pin", type=int, default=None,
                    help="CPU for the single-threaded rows (the multi-threaded rows get every CPU); "
                         "default: CPU 1 when there are several, -1: no pinning")
    ap.add_argument("--cxx-json", default=None, help="bench_ik --json output: adds the screwkit C++ column")
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    n_check = max(args.check, POOL)

    all_cpus = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    if args.pin is None:
        args.pin = 1 if all_cpus and len(all_cpus) > 1 and 1 in all_cpus else -1
    one = [args.pin] if args.pin >= 0 and all_cpus else None
    many = all_cpus if one else None
    nthreads = len(all_cpus) if all_cpus else (os.cpu_count() or 1)
    cxx = None
    if args.cxx_json:
        if os.path.exists(args.cxx_json):
            with open(args.cxx_json) as f:
                cxx = json.load(f)
        else:
            print(f"- (no C++ results: {args.cxx_json} does not exist)")

    checks, acc, ops, arms = [], {}, [], []
    for r, (name, family) in enumerate(ARMS):
        t = dh_of(name)
        chain = screwkit.Chain.from_dh(t.a, t.alpha, t.d, [0.0] * 6, "RRRRRR", convention="standard")
        cat_same = not np.any(t.theta_offset) and t.base is None and t.tool is None and name in robots.names()
        Qt = splitmix64_uniform(SEED0 + r, n_check * 6, -np.pi, np.pi).reshape(n_check, 6)
        T = chain.fk_batch(Qt)
        Tl = [np.ascontiguousarray(x) for x in T]
        TB = np.ascontiguousarray(T[:POOL])
        TL = Tl[:POOL]
        q_sum, T_sum = Qt[:POOL].sum(), T[:POOL].sum()
        msg = f"{name}: pool checksums Σq {q_sum:.12g}, ΣT {T_sum:.12g}"
        if cxx and name in cxx:
            same_q = abs(cxx[name]["q_checksum"] - q_sum) <= 1e-9 * max(1.0, abs(q_sum))  # summation order differs
            msg += " (= bench_ik.cpp)" if same_q else " (**differs from bench_ik.cpp**)"
        if cat_same:
            msg += "; catalogue chain = plain DH"
            cat = robots.get(name)
            checks.append((f"{name} catalogue fk vs plain DH", np.abs(cat.fk_batch(Qt[:256]) - T[:256]).max()))
        elif name in robots.names():
            msg += "; catalogue θ offsets/base/tool dropped (same mechanism)"
        arms.append(msg)

        # ---- screwkit
        s = ik.Solver(chain)
        res = {"screwkit": [s.solve(x, None, False) for x in Tl]}
        per_pose = {"screwkit": [(q, None) for q, _ in res["screwkit"]]}
        sb, sidx = s.solve_batch(T, 0, False)
        single = np.concatenate([q for q, _ in per_pose["screwkit"]])
        same = sb.shape == single.shape and np.array_equal(sidx, np.repeat(np.arange(n_check),
                                                                            [len(q) for q, _ in per_pose["screwkit"]]))
        checks.append((f"{name} screwkit solve_batch vs solve", np.abs(sb - single).max() if same else np.inf))
        solve, solve_batch = s.solve, s.solve_batch
        nt = cycler(TL)
        ops.append(Op(name, "screwkit solve", lambda f=solve, n=nt: f(n(), None, False), cpus=one))
        ops.append(Op(name, "screwkit batch 1 thr", lambda f=solve_batch, B=TB: f(B, 1, False), POOL, cpus=one))
        ops.append(Op(name, f"screwkit batch {nthreads} thr", lambda f=solve_batch, B=TB: f(B, 0, False), POOL, cpus=many))

        # ---- EAIK
        if EAIK:
            er = eaik_dh(t)
            checks.append((f"{name} EAIK fk vs chain.fk", max(np.abs(er.fwdKin(q) - chain.fk(q)).max() for q in Qt[:256])))
            calc, bcalc = er._robot.calculate_IK, er._robot.calculate_IK_batched  # the bindings behind IK / IK_batched
            sols = [calc(x) for x in Tl]
            per_pose["EAIK"] = [(np.asarray(e.Q).reshape(-1, 6), np.asarray(e.is_LS, bool)) for e in sols]
            bat = bcalc(Tl, nthreads)
            checks.append((f"{name} EAIK IK_batched vs IK", max(
                np.abs(np.asarray(b.Q).reshape(-1, 6) - q).max() if np.shape(b.Q) == q.shape else np.inf
                for b, (q, _) in zip(bat, per_pose["EAIK"]) if len(q))))
            ne = cycler(TL)
            ops.append(Op(name, "EAIK IK", lambda f=calc, n=ne: f(n()), cpus=one))
            ops.append(Op(name, "EAIK batched 1 thr", lambda f=bcalc, L=TL: f(L, 1), POOL, cpus=one))
            ops.append(Op(name, f"EAIK batched {nthreads} thr", lambda f=bcalc, L=TL, m=nthreads: f(L, m), POOL, cpus=many))

            # ---- IK-Geo, from EAIK's remodelled axes
            if IK_GEO:
                g = ik_geo_robot(er, family)
                R_home = chain.fk(np.zeros(6))[:3, :3]
                gin = [((x[:3, :3] @ R_home.T).T.tolist(), x[:3, 3].tolist()) for x in Tl]
                Rg, pg = g.forward_kinematics(Qt[0].tolist())  # its fk returns the transposed rotation too
                checks.append((f"{name} IK-Geo fk vs chain.fk", max(
                    np.abs(np.asarray(Rg).T - T[0][:3, :3] @ R_home.T).max(), np.abs(np.asarray(pg) - T[0][:3, 3]).max())))
                gik = g.get_ik
                out = [gik(Rm, p) for Rm, p in gin]
                per_pose["IK-Geo"] = [(np.array([q for q, _ in o], float).reshape(-1, 6), np.array([l for _, l in o], bool))
                                      for o in out]
                ng = cycler(gin[:POOL])
                ops.append(Op(name, "IK-Geo get_ik", lambda f=gik, n=ng: f(*n()), cpus=one))

        for lib, pp in per_pose.items():
            acc[(name, lib)] = accuracy(chain, Qt, T, pp)
            acc[(name, lib)]["differ"] = same_sets(acc[(name, lib)]["sets"], acc[(name, "screwkit")]["sets"])

    nfloor = cycler(list(range(POOL)))
    ops.append(Op("(harness floor)", "lambda + input cycler", lambda n=nfloor: n(), cpus=one))
    run_interleaved(ops, args.rounds, args.batch_ms)
    by = {(op.row, op.lib): op.results for op in ops}
    med = {k: stat(v)[0] for k, v in by.items()}

    # ---- report
    cols = ["screwkit solve", "screwkit batch 1 thr", f"screwkit batch {nthreads} thr", "EAIK IK",
            "EAIK batched 1 thr", f"EAIK batched {nthreads} thr", "IK-Geo get_ik"]
    print(f"- bench_ik.py: Python {platform.python_version()}, numpy {np.__version__}, screwkit {screwkit.__version__} "
          f"({screwkit.__file__}), eaik {_version('eaik') if EAIK else 'not installed'}, "
          f"ik-geo {_version('ik-geo') if IK_GEO else 'not installed'}; {args.rounds} interleaved rounds, ~{args.batch_ms:g} ms "
          f"batches, pool of {POOL} poses per robot; accuracy over {n_check} poses per robot")
    print(f"- CPUs: single-threaded rows pinned to CPU {args.pin}, the {nthreads}-thread rows on CPUs {many}"
          if one else "- CPUs: no pinning")
    for m in arms:
        print(f"- {m}")
    print("- checks (max |diff|): " + ", ".join(f"{k} {v:.1e}" for k, v in checks) + "")
    print(f"- harness floor (lambda + input cycler, in every single-call row): {fmt_stat(by[('(harness floor)', 'lambda + input cycler')])} µs")
    print()
    print("µs per pose, all solutions, median [p25–p75]. Batch rows: one call on the 1024-pose pool, time / 1024."
          + (" The C++ column is bench_ik.cpp (same poses, run just before, its own process)." if cxx else ""))
    print()
    hdr = (["screwkit C++"] if cxx else []) + cols
    print("| robot | " + " | ".join(hdr) + " |")
    print("|---|" + "---:|" * len(hdr))
    for name, _ in ARMS:
        cells = []
        if cxx:
            c = cxx.get(name)
            cells.append(f"{c['median_us']:.3f} [{c['p25_us']:.3f}–{c['p75_us']:.3f}]" if c else "–")
        cells += [fmt_stat(by[(name, c)]) if (name, c) in by else "–" for c in cols]
        print(f"| {name} | " + " | ".join(cells) + " |")
    print()

    # speed-ups: anchor median / screwkit median (> 1: screwkit faster)
    pairs = [("Python single: EAIK IK / screwkit solve", "EAIK IK", "screwkit solve"),
             ("Python single: IK-Geo get_ik / screwkit solve", "IK-Geo get_ik", "screwkit solve"),
             ("batch, 1 thread: EAIK / screwkit", "EAIK batched 1 thr", "screwkit batch 1 thr"),
             (f"batch, {nthreads} threads: EAIK / screwkit", f"EAIK batched {nthreads} thr", f"screwkit batch {nthreads} thr"),
             ("fastest single-thread anchor row / screwkit batch 1 thread", None, "screwkit batch 1 thr")]
    if cxx:
        pairs.append(("fastest single-thread anchor row / screwkit C++", None, "C++"))
    print("Speed-up of screwkit (anchor median / screwkit median; > 1: screwkit faster; the goal is ≥ 2):")
    print()
    print("| comparison | " + " | ".join(n for n, _ in ARMS) + " |")
    print("|---|" + "---:|" * len(ARMS))
    anchors1 = ["EAIK IK", "EAIK batched 1 thr", "IK-Geo get_ik"]
    for label, a, b in pairs:
        cells = []
        for name, _ in ARMS:
            if a is None:
                cand = [(med[(name, x)], x) for x in anchors1 if (name, x) in med]
                if not cand:
                    cells.append("–")
                    continue
                am, an = min(cand)
                an = f" ({an})"
            else:
                am, an = med.get((name, a)), ""
            bm = cxx[name]["median_us"] if b == "C++" and cxx and name in cxx else med.get((name, b))
            cells.append(f"{am / bm:.2f}{an}" if am and bm else "–")
        print(f"| {label} | " + " | ".join(cells) + " |")
    print()

    print(f"Accuracy over {n_check} poses per robot (every returned solution; 'exact': fk(q) matches T to {EXACT:g} m and "
          f"rad; 'found': the generating q is among the solutions, mod 2π, to {FOUND:g} rad; LS: flagged least-squares by "
          "the library):")
    print()
    print("| robot | library | returned per pose (mean, max) | distinct exact per pose | max error, not LS-flagged: "
          "position (m) / rotation (rad) | max error incl. LS-flagged | inexact solutions | LS-flagged (of them exact) | "
          "not LS-flagged but inexact | "
          "poses without an exact solution | poses whose exact set ≠ screwkit's | true q found |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    bad = []
    for name, _ in ARMS:
        for lib in ("screwkit", "EAIK", "IK-Geo"):
            a = acc.get((name, lib))
            if a is None:
                continue
            extra = f" ({a['nonfinite']} non-finite)" if a["nonfinite"] else ""
            print(f"| {name} | {lib} | {a['returned']:.3f}, {a['returned_max']} | {a['distinct']:.3f} | "
                  f"{a['pos_exact_flagged']:.1e} / {a['rot_exact_flagged']:.1e} | {a['pos']:.1e} / {a['rot']:.1e} | {a['inexact']}{extra} | {a['ls']} ({a['ls_exact']}) | {a['notls_inexact']} | "
                  f"{a['no_exact']} | {'–' if lib == 'screwkit' else a['differ']} | {a['found']:.4f} |")
            if lib == "screwkit" and not (a["pos"] <= EXACT and a["rot"] <= EXACT and a["found"] == 1.0):
                bad.append(name)
        if cxx and name in cxx:
            c = cxx[name]
            print(f"| {name} | screwkit C++ | {c['mean_solutions']:.3f} | – | {c['max_pos_err']:.1e} / {c['max_rot_err']:.1e} "
                  f"| {c['max_pos_err']:.1e} / {c['max_rot_err']:.1e} | – | – | – | – | – | {c['found']:.4f} |")
    worst = max(v for _, v in checks)
    if bad or not worst < 1e-9:
        print(f"\n- **check failed**: screwkit accuracy on {bad or 'none'}, largest cross-check difference {worst:.1e}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
