#!/usr/bin/env python3
"""screwkit vs Pinocchio from Python, on the same 6-DOF arm (PUMA 560, standard DH), same process.

Every operation is a zero-argument callable timed with timeit in batches of `number` calls
(calibrated to ~--batch-ms per batch); the batches of all operations are interleaved in shuffled
order over --rounds rounds so machine drift hits both libraries alike. Reported: per-call median
over the rounds [25th-75th percentile], in microseconds. Inputs are pre-generated numpy arrays
(pin.SE3 objects for log6), cycled through a pool of 1024 so no call sees the same input twice in
a row. See bench/README.md for exactly what each row calls.

  python bench/bench_python.py [--rounds N] [--batch-ms T] [--markdown]
"""

from __future__ import annotations

import argparse
import platform
import sys

import numpy as np

import screwkit
from screwkit import lie

from screwkit._timing import Op, cycler, fmt_stat, run_interleaved, stat

try:
    import pinocchio as pin
except ImportError:  # the screwkit rows still run
    pin = None

POOL = 1024
A = [0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0]
ALPHA = [np.pi / 2, 0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, 0.0]
D = [0.0, 0.0, 0.15005, 0.4318, 0.0, 0.0]


def dh_std(a, alpha, d, theta):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def pin_model():
    """Joint i is revolute-z in DH frame i-1; joint i+1 sits at Rz(θoff) Tz(d) Tx(a) Rx(α) in it."""
    model = pin.Model()
    parent, place = 0, pin.SE3.Identity()
    for j in range(6):
        parent = model.addJoint(parent, pin.JointModelRZ(), place, f"joint{j + 1}")
        M = dh_std(A[j], ALPHA[j], D[j], 0.0)
        place = pin.SE3(M[:3, :3], M[:3, 3])
    ee = model.addFrame(pin.Frame("ee", parent, place, pin.FrameType.OP_FRAME))
    return model, model.createData(), parent, ee


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=101)
    ap.add_argument("--batch-ms", type=float, default=5.0)
    ap.add_argument("--batch-poses", type=int, default=10_000, help="poses per fk_batch call")
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()

    rng = np.random.default_rng(20240601)
    chain = screwkit.Chain.from_dh(A, ALPHA, D, [0.0] * 6, "RRRRRR", convention="standard")
    Q = [np.ascontiguousarray(rng.uniform(-np.pi, np.pi, 6)) for _ in range(POOL)]
    S = []
    for _ in range(POOL):
        w = rng.uniform(-1, 1, 3)
        w *= (0.05 + 0.9 * np.pi * abs(rng.uniform(-1, 1))) / np.linalg.norm(w)
        S.append(np.concatenate([w, rng.uniform(-1, 1, 3)]))  # [ω; v]
    T = [lie.exp_se3(s) for s in S]  # C-ordered (4,4) arrays, exactly as screwkit returns them
    QB = rng.uniform(-np.pi, np.pi, (args.batch_poses, 6))

    checks = {"screwkit fk vs DH product": max(
        np.abs(chain.fk(q) - np.linalg.multi_dot([dh_std(A[j], ALPHA[j], D[j], q[j]) for j in range(6)])).max()
        for q in Q[:64])}
    checks["fk_batch vs fk"] = np.abs(chain.fk_batch(QB[:64]) - np.array([chain.fk(q) for q in QB[:64]])).max()

    ops: list[Op] = []

    def add(row, lib, fn, per=1):
        ops.append(Op(row, lib, fn, per))

    nq, ns, nt = cycler(Q), cycler(S), cycler(T)
    add("exp SE(3)", "screwkit", lambda: lie.exp_se3(ns()))
    add("log SE(3)", "screwkit", lambda: lie.log_se3(nt()))
    add("fk: end-effector pose", "screwkit", lambda: chain.fk(nq()))
    add("space Jacobian (base frame)", "screwkit", lambda: chain.jacobian_space(nq()))
    add(f"fk, {args.batch_poses} poses (per pose)", "screwkit", lambda: chain.fk_batch(QB), args.batch_poses)

    if pin is not None:
        model, data, jlast, ee = pin_model()
        Sp = [np.concatenate([s[3:], s[:3]]) for s in S]  # Pinocchio motions are [v; ω]
        Tp = [pin.SE3(t[:3, :3].copy(), t[:3, 3].copy()) for t in T]  # for the check only
        e = {"ee pose": 0.0, "space/WORLD Jacobian": 0.0, "exp6": 0.0, "log6": 0.0}
        for k in range(POOL):
            pin.forwardKinematics(model, data, Q[k])
            e["ee pose"] = max(e["ee pose"], np.abs(pin.updateFramePlacement(model, data, ee).homogeneous - chain.fk(Q[k])).max())
            pin.computeJointJacobians(model, data, Q[k])
            Jw = pin.getJointJacobian(model, data, jlast, pin.ReferenceFrame.WORLD)
            e["space/WORLD Jacobian"] = max(e["space/WORLD Jacobian"], np.abs(np.vstack([Jw[3:], Jw[:3]]) - chain.jacobian_space(Q[k])).max())
            e["exp6"] = max(e["exp6"], np.abs(pin.exp6(Sp[k]).homogeneous - T[k]).max())
            for m in (pin.log6(Tp[k]), pin.log6(T[k])):
                e["log6"] = max(e["log6"], np.abs(np.concatenate([m.angular, m.linear]) - lie.log_se3(T[k])).max())
        checks.update({f"vs Pinocchio {k}": v for k, v in e.items()})

        nsp = cycler(Sp)
        WORLD = pin.ReferenceFrame.WORLD
        fk, ufp, cjj, gjj = pin.forwardKinematics, pin.updateFramePlacement, pin.computeJointJacobians, pin.getJointJacobian
        exp6, log6 = pin.exp6, pin.log6

        def pin_fk():
            q = nq()
            fk(model, data, q)
            return ufp(model, data, ee)

        def pin_jac():
            cjj(model, data, nq())
            return gjj(model, data, jlast, WORLD)

        def pin_fk_loop():
            for q in QB:
                fk(model, data, q)
                ufp(model, data, ee)

        add("exp SE(3)", "pinocchio", lambda: exp6(nsp()))
        add("log SE(3)", "pinocchio", lambda: log6(nt()))  # pin.log6 of a (4,4) ndarray -> pin.Motion
        add("fk: end-effector pose", "pinocchio", pin_fk)
        add("space Jacobian (base frame)", "pinocchio", pin_jac)
        add(f"fk, {args.batch_poses} poses (per pose)", "pinocchio", pin_fk_loop, args.batch_poses)

    # Harness floor: a lambda that only advances an input cycler (the same overhead every row has).
    add("(harness floor: lambda + input cycler)", "screwkit", lambda: nq())

    run_interleaved(ops, args.rounds, args.batch_ms)

    rows = list(dict.fromkeys(op.row for op in ops))
    by = {(op.row, op.lib): op.results for op in ops}
    print(f"- bench_python: Python {platform.python_version()}, numpy {np.__version__}, "
          f"screwkit {screwkit.__version__} ({screwkit.__file__}), "
          f"pin {pin.__version__ if pin else 'not installed'}; {args.rounds} interleaved rounds, "
          f"~{args.batch_ms:g} ms batches, pool of {POOL} random inputs; median [p25–p75] per call")
    print("- checks (max |diff|): " + ", ".join(f"{k} {v:.2e}" for k, v in checks.items()) + "\n")
    if args.markdown:
        print("| operation | screwkit (µs) | Pinocchio (µs) | ratio screwkit/Pinocchio |")
        print("|---|---:|---:|---:|")
    for row in rows:
        cells, meds = [], []
        for lib in ("screwkit", "pinocchio"):
            res = by.get((row, lib))
            if res is None:
                cells.append("–")
                meds.append(None)
            else:
                cells.append(fmt_stat(res))
                meds.append(stat(res)[0])
        ratio = f"{meds[0] / meds[1]:.2f}" if None not in meds else "–"
        if args.markdown:
            print(f"| {row} | {cells[0]} | {cells[1]} | {ratio} |")
        else:
            print(f"{row:45s} screwkit {cells[0]:28s} pinocchio {cells[1]:28s} ratio {ratio}")
    worst = max(checks.values())
    if not worst < 1e-9:
        print(f"bench_python: screwkit and Pinocchio disagree (max |diff| {worst:.3e})", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
