"""DMOC against Drake's DirectCollocation on the hanging two-link arm (uniform rods, m = 1, l = 1),
rest to rest from q = (0, 0) to (0.5, -0.5) in T = 1, minimising int u^T u. Plots the optimal
joint angles and torques of both, and the error of the optimal cost against a fine reference
(Richardson extrapolation of DMOC) versus the number of decision variables.

    python examples/dmoc_two_link.py [out_dir]     # writes dmoc_two_link.png (matplotlib)
"""

import sys
from pathlib import Path

import numpy as np

from screwkit import dmoc
from screwkit.drake import direct_collocation


def main(out=Path(".")):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    Ns, Ks = [10, 20, 40, 80, 160], [6, 11, 21, 41, 81]
    dm = {N: dmoc.two_link(N).solve() for N in Ns}
    chain = dmoc.two_link_chain()
    dc = {K: direct_collocation(chain, K, 1.0, np.zeros(2), np.zeros(2), [0.5, -0.5], np.zeros(2),
                                gravity=dmoc.TWO_LINK_GRAVITY) for K in Ks}
    reference = (4 * dm[160].cost - dm[80].cost) / 3
    print(f"reference cost {reference:.6f} (Richardson of DMOC N = 80, 160)")
    print(f"{'DMOC N':>8} {'vars':>6} {'cost':>10} {'error':>9} {'ms':>7}    {'DirCol K':>8} {'vars':>6} {'cost':>10} {'error':>9} {'ms':>7}")
    v_dm = [dmoc.two_link(N).transcription.num_variables for N in Ns]
    for N, v, K in zip(Ns, v_dm, Ks):
        a, b = dm[N], dc[K]
        print(f"{N:8d} {v:6d} {a.cost:10.6f} {abs(a.cost - reference):9.2e} {a.solve_time * 1e3:7.0f}    "
              f"{K:8d} {b.variables:6d} {b.cost:10.6f} {abs(b.cost - reference):9.2e} {b.solve_time * 1e3:7.0f}")
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    sol, col = dm[80], dc[41]
    t = np.linspace(0, 1, 300)
    q, _ = sol.state(t)
    for i in range(2):
        ax[0].plot(t, q[:, i], f"C{i}", label=f"DMOC q{i + 1} (N = 80)")
        ax[0].plot(col.t, col.q[:, i], f"C{i}o", ms=3, mfc="none", label=f"DirectCollocation q{i + 1} (K = 41)")
        ax[1].plot(sol.u_times.ravel(), sol.u[:, 0, i], f"C{i}", label=f"DMOC u{i + 1}")
        ax[1].plot(col.t, col.u[:, i], f"C{i}o", ms=3, mfc="none", label=f"DirectCollocation u{i + 1}")
    ax[0].set_title("joint angles")
    ax[1].set_title("torques, N m")
    for a in ax[:2]:
        a.set_xlabel("t, s")
        a.legend(fontsize=8)
    e_dm = [abs(dm[N].cost - reference) for N in Ns[:-1]]
    e_dc = [abs(dc[K].cost - reference) for K in Ks]
    ax[2].loglog(v_dm[:-1], e_dm, "o-", label="DMOC (midpoint)")
    ax[2].loglog([dc[K].variables for K in Ks], e_dc, "s-", label="Drake DirectCollocation")
    ax[2].xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax[2].set_xlabel("decision variables")
    ax[2].set_ylabel("|cost - reference|")
    ax[2].set_title("error at equal size")
    ax[2].legend()
    fig.tight_layout()
    fig.savefig(out / "dmoc_two_link.png", dpi=110)
    print(f"wrote {out / 'dmoc_two_link.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("."))
