"""Selig & Wu's path-following controller (eq. 35, with gravity compensation and a pose term) driving
a PUMA 560 in Drake's simulator along a Frenet-Serret motion on a helix, started off the path;
plots the velocity and pose errors on a log scale, for two values of lambda, and the torques.

    python examples/path_following.py [out_dir]     # writes path_following.png (matplotlib)
"""

import sys
from pathlib import Path

import numpy as np

from screwkit import control, dynamics, ik, lie, motion, robots
from screwkit import drake as skd


def main(out=Path(".")):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    chain = robots.get("puma560")
    model = dynamics.Dynamics(chain)
    path = motion.FrenetMotion(motion.Helix(0.45, 0.05, 0.0, 4.0))  # about the base z axis
    G0, q_path, _ = path.sample([0.0])
    q0 = max(ik.solve(chain, G0[0], limits=False),
             key=lambda q: np.linalg.svd(chain.jacobian_space(q), compute_uv=False)[-1])
    q_start = q0 + 0.02
    qd_start = np.linalg.solve(chain.jacobian_space(q0), q_path[0]) + 0.1
    ts = np.linspace(0.0, 4.0, 201)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4))
    for lam, k_pose in ((4.0, 0.0), (8.0, 0.0), (10.0, 5.0)):
        law = control.PathFollowingController(model, path, lam, k_pose=k_pose)
        Q, QD, TAU = skd.simulate(chain, law, q_start, qd_start, ts)
        v_err = [np.linalg.norm(law.errors(t, q, qd)[0]) for t, q, qd in zip(ts, Q, QD)]
        G = path.sample(ts)[0]
        p_err = [np.linalg.norm(chain.fk(q)[:3, 3] - g[:3, 3]) for q, g in zip(Q, G)]
        label = f"λ = {lam:g}/s, k = {k_pose:g}/s"
        ax[0].semilogy(ts, v_err, label=label)
        if not k_pose:  # without the pose term the velocity error is exactly e^{-λt} on the model
            ax[0].semilogy(ts, v_err[0] * np.exp(-lam * ts), "k:", lw=0.8)
        ax[1].semilogy(ts, p_err, label=label)
        if k_pose:
            ax[2].plot(ts, TAU, label=[f"joint {i + 1}" for i in range(6)])
        print(f"{label}: velocity error {v_err[0]:.2e} -> {v_err[-1]:.2e}, position error {p_err[0]:.2e} -> {p_err[-1]:.2e} m")
    ax[0].set(title="velocity-screw error |q - z| (dotted: e^{-λt})", xlabel="t [s]", ylim=(1e-12, 1))
    ax[1].set(title="position error [m]", xlabel="t [s]", ylim=(1e-12, 1))
    ax[2].set(title="joint torques, λ = 10, k = 5 [N m]", xlabel="t [s]")
    ax[0].legend()
    ax[1].legend()
    ax[2].legend(fontsize=7)
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "path_following.png", dpi=110)
    print(f"wrote {out / 'path_following.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("."))
