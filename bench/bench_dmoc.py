"""DMOC (screwkit.dmoc) on its three standard problems at N = 50, 100, 200, solved by screwkit's
interior-point Newton method with the exact Hessian and by IPOPT and SNOPT through Drake (quasi-
Newton), with Drake's DirectCollocation (SNOPT, N + 1 knots) on the same problems as the anchor
where Drake has the plant (the two-link arm and the PUMA 560; the orbit is no MultibodyPlant):

* wall time of the whole ``solve()`` (building the program, solving, the KKT report), median of
  ``--reps`` runs (one for the PUMA at N = 200); iterations; the optimal cost; the KKT residuals;
* DMOC with SNOPT, and DirectCollocation's `Solve` time and cost (one run each: they are slow).

    python bench/bench_dmoc.py [--reps 3] [--sizes 50 100 200]
"""

import argparse
import time

import numpy as np

from screwkit import dmoc
from screwkit.drake import direct_collocation


def timed(f, reps):
    out, r = [], None
    for _ in range(reps):
        t0 = time.perf_counter()
        r = f()
        out.append(time.perf_counter() - t0)
    return float(np.median(out)), r


def anchor(name, N):
    if name == "two-link":
        return direct_collocation(dmoc.two_link_chain(), N + 1, 1.0, np.zeros(2), np.zeros(2), [0.5, -0.5],
                                  np.zeros(2), gravity=dmoc.TWO_LINK_GRAVITY)
    if name == "PUMA 560":
        p = dmoc.puma560_point_to_point(N)
        return direct_collocation(dmoc.puma560_chain(), N + 1, p.T, p.q0, p.qd0, p.qT, p.qdT,
                                  torque_limits=dmoc.PUMA560_TORQUE_LIMITS, joint_limits=True)
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--sizes", type=int, nargs="+", default=[50, 100, 200])
    args = ap.parse_args()
    problems = [("orbit transfer", dmoc.orbit_transfer), ("two-link", dmoc.two_link),
                ("PUMA 560", dmoc.puma560_point_to_point)]
    print("- DMOC midpoint; Newton: screwkit's interior point with the exact Hessian; IPOPT (L-BFGS, SPRAL) and SNOPT "
          f"through Drake's MathematicalProgram; wall time of `solve()` (median of {args.reps}); anchor: Drake "
          "`DirectCollocation` with N + 1 knots, SNOPT, one run\n")
    print("| problem | N | variables | Newton ms | its | IPOPT ms | its | SNOPT ms | cost | KKT primal / dual (Newton) "
          "| DirectCollocation ms | its cost | DirCol / Newton time |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|")
    for name, make in problems:
        for N in args.sizes:
            prob = make(N)
            reps = args.reps if name != "PUMA 560" or N <= 100 else 1
            t_nt, nt = timed(lambda: prob.solve("newton"), reps)
            t, sol = timed(prob.solve, reps)
            t_sn, sn = timed(lambda: prob.solve("snopt"), 1)
            assert abs(nt.cost - sol.cost) < 1e-6 * sol.cost, (name, N, nt.cost, sol.cost)

            def cell(t, s):
                return f"{t * 1e3:.0f}" + ("" if s.success else " (failed)")

            dc = anchor(name, N)
            if dc is None:
                dc_cells = "– | – | –"
            else:
                dc_cells = f"{dc.solve_time * 1e3:.0f}{'' if dc.success else ' (failed)'} | {dc.cost:.6g} | {dc.solve_time / t_nt:.0f}×"
            print(f"| {name} | {N} | {prob.transcription.num_variables} | {cell(t_nt, nt)} | {nt.iterations} | "
                  f"{cell(t, sol)} | {sol.iterations} | {cell(t_sn, sn)} | {nt.cost:.8g} | "
                  f"{nt.kkt['primal']:.0e} / {nt.kkt['dual']:.0e} | {dc_cells} |")


if __name__ == "__main__":
    main()
