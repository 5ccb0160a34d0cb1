"""DMOC's low-thrust orbit transfer (Ober-Blöbaum, Junge & Marsden's kind of example): a unit mass
moves from the circular orbit r = 1 to r = 2 in the time of the Hohmann ellipse by tangential
thrust, minimising int u^2. Plots the path in the plane, the thrust, and the log-log convergence
of the cost and of a DOP853 replay of the thrust, both of order 2 in h.

    python examples/dmoc_orbit.py [out_dir]     # writes dmoc_orbit.png (matplotlib, scipy)
"""

import sys
from pathlib import Path

import numpy as np

from screwkit import dmoc


def main(out=Path(".")):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    Ns = [25, 50, 100, 200, 400]
    sols = {N: dmoc.orbit_transfer(N).solve() for N in Ns}
    for N in Ns:
        s = sols[N]
        print(f"N = {N:3d}: cost {s.cost:.10f}, {s.iterations} iterations, {s.solve_time * 1e3:.0f} ms, {s.status}")
    sol = sols[100]
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    th = np.linspace(0, 2 * np.pi, 200)
    for r in (1.0, 2.0):
        ax[0].plot(r * np.cos(th), r * np.sin(th), "k:", lw=0.8)
    t = np.linspace(0, sol.t[-1], 600)
    q, _ = sol.state(t)
    ax[0].plot(q[:, 0] * np.cos(q[:, 1]), q[:, 0] * np.sin(q[:, 1]), "C0", label="transfer (N = 100)")
    ax[0].plot(sol.q[:, 0] * np.cos(sol.q[:, 1]), sol.q[:, 0] * np.sin(sol.q[:, 1]), "C0.", ms=3)
    ax[0].plot(0, 0, "ko")
    ax[0].set_aspect("equal")
    ax[0].set_title("path: r = 1 to r = 2")
    ax[0].legend(loc="lower left")
    ax[1].step(sol.u_times.ravel(), sol.u.ravel(), where="mid", label="u_k (midpoint samples)")
    ax[1].plot(t, sol.control(t)[:, 0], "C1", lw=0.8, label="reconstructed u(t)")
    ax[1].set_xlabel("t")
    ax[1].set_title("tangential thrust")
    ax[1].legend()
    h = np.array([sols[N].t[1] for N in Ns])
    J = np.array([sols[N].cost for N in Ns])
    dJ = np.abs(np.diff(J))
    err = np.array([dmoc.orbit_replay_miss(sols[N]) for N in Ns])
    p_cost = np.polyfit(np.log(h[:-1]), np.log(dJ), 1)[0]
    p_replay = np.polyfit(np.log(h), np.log(err), 1)[0]
    ax[2].loglog(h[:-1], dJ, "o-", label=f"|J(h) - J(h/2)|, slope {p_cost:.2f}")
    ax[2].loglog(h, err, "s-", label=f"replay miss of the orbit, slope {p_replay:.2f}")
    ax[2].loglog(h, 0.5 * err[-1] * (h / h[-1]) ** 2, "k--", lw=0.8, label="h^2")
    ax[2].xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax[2].set_xlabel("h")
    ax[2].set_title("convergence (order 2)")
    ax[2].legend()
    fig.tight_layout()
    fig.savefig(out / "dmoc_orbit.png", dpi=110)
    print(f"cost order {p_cost:.2f}, replay order {p_replay:.2f}; wrote {out / 'dmoc_orbit.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("."))
