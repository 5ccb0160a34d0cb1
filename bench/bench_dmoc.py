"""DMOC (screwkit.dmoc, IPOPT through Drake) on its three standard problems at N = 50, 100, 200,
with Drake's DirectCollocation (SNOPT, N + 1 knots) on the same problems as the anchor where Drake
has the plant (the two-link arm and the PUMA 560; the orbit is no MultibodyPlant):

* wall time of the whole ``solve()`` (building the program, solving, the KKT report), median of
  ``--reps`` runs; the solver's iterations; the optimal cost; the KKT residuals;
* DMOC with SNOPT, and DirectCollocation's wall time and cost (one run each: they are slow).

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
    print("- DMOC midpoint, IPOPT (L-BFGS, SPRAL) through Drake's MathematicalProgram; wall time of `solve()` "
          f"(median of {args.reps}); anchor: Drake `DirectCollocation` with N + 1 knots, SNOPT, one run\n")
    print("| problem | N | variables | DMOC IPOPT ms | iterations | cost | KKT primal / dual | DMOC SNOPT ms "
          "| DirectCollocation ms | its cost | DirCol / DMOC time |")
    print("|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|")
    for name, make in problems:
        for N in args.sizes:
            prob = make(N)
            reps = args.reps if name != "PUMA 560" or N <= 100 else 1
            t, sol = timed(prob.solve, reps)
            t_sn, sn = timed(lambda: prob.solve("snopt"), 1)
            sn_cell = f"{t_sn * 1e3:.0f}" + ("" if sn.success else " (failed)")
            dc = anchor(name, N)
            if dc is None:
                dc_cells = "– | – | –"
            else:
                dc_cells = f"{dc.solve_time * 1e3:.0f}{'' if dc.success else ' (failed)'} | {dc.cost:.6g} | {dc.solve_time / t:.1f}×"
            ok = "" if sol.success else " (failed)"
            print(f"| {name} | {N} | {prob.transcription.num_variables} | {t * 1e3:.0f}{ok} | {sol.iterations} | "
                  f"{sol.cost:.8g} | {sol.kkt['primal']:.0e} / {sol.kkt['dual']:.0e} | {sn_cell} | {dc_cells} |")


if __name__ == "__main__":
    main()
