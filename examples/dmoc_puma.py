"""A PUMA 560 (with its motors' reflected inertias) moves rest to rest from q = 0 to a goal in 1.5 s
with gravity and torque bounds, minimising int u^T u by DMOC (IPOPT through Drake); the optimal
torques are then replayed open loop in Drake's simulator. Plots the joint angles (DMOC and the
Drake replay), the torques against their bounds, and the replay's miss of the goal for N = 50 ...
400 (order 2).

    python examples/dmoc_puma.py [out_dir]     # writes dmoc_puma.png (matplotlib)
"""

import sys
from pathlib import Path

import numpy as np

from screwkit import dmoc
from screwkit.drake import simulate


def main(out=Path(".")):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    chain = dmoc.puma560_chain()
    limits = np.asarray(dmoc.PUMA560_TORQUE_LIMITS)
    misses, hs, runs = [], [], {}
    for N in (50, 100, 200, 400):
        prob = dmoc.puma560_point_to_point(N)
        sol = prob.solve()
        ts = np.linspace(0.0, prob.T, 151)
        Q, _, _ = simulate(chain, sol.controller(), prob.q0, prob.qd0, ts, accuracy=1e-10, max_step=1e-3)
        misses.append(np.abs(Q[-1] - prob.qT).max())
        hs.append(prob.h)
        runs[N] = (prob, sol, ts, Q)
        print(f"N = {N:3d}: cost {sol.cost:.4f}, {sol.iterations} iterations, {sol.solve_time:.2f} s, "
              f"max |u|/limit {np.abs(sol.u).max(axis=(0, 1)) @ np.diag(1 / limits)}, Drake replay miss {misses[-1]:.2e} rad")
    prob, sol, ts, Q = runs[100]
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    t = np.linspace(0, prob.T, 300)
    q, _ = sol.state(t)
    for i in range(6):
        ax[0].plot(t, q[:, i], f"C{i}", label=f"q{i + 1}")
        ax[0].plot(ts[::5], Q[::5, i], f"C{i}o", ms=3, mfc="none")
        ax[1].plot(sol.u_times.ravel(), sol.u[:, 0, i] / limits[i], f"C{i}", label=f"u{i + 1} / {limits[i]:g} N m")
    ax[0].set_title("joints: DMOC N = 100 (lines), Drake replay (circles)")
    ax[1].axhline(1, color="k", lw=0.8, ls=":")
    ax[1].axhline(-1, color="k", lw=0.8, ls=":")
    ax[1].set_title("torques over their bounds")
    for a in ax[:2]:
        a.set_xlabel("t, s")
        a.legend(fontsize=8, ncol=2)
    ax[2].loglog(hs, misses, "o-", label="Drake replay: max |q(T) - qT|")
    ax[2].loglog(hs, misses[-1] * (np.array(hs) / hs[-1]) ** 2, "k--", lw=0.8, label="h^2")
    ax[2].axhline(1e-3, color="C3", lw=0.8, ls=":", label="1e-3 rad")
    ax[2].xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax[2].set_xlabel("h, s")
    ax[2].set_title("open-loop replay error")
    ax[2].legend()
    fig.tight_layout()
    fig.savefig(out / "dmoc_puma.png", dpi=110)
    print(f"wrote {out / 'dmoc_puma.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("."))
