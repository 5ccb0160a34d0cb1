"""`screwkit demo`: the pipeline on a built-in default, with a summary table and an HTML report.

A cubic spline tool path through five waypoints; its Bishop (and, for comparison, Frenet-Serret)
motion; closed-form IK at every sample with the branch kept continuous; path-following IK against
it; Selig & Wu's path-following controller simulated in Drake with gravity, started off the path;
a DMOC minimum-effort point-to-point move between the path's ends (Newton, exact Hessian) with its
convergence in N. Writes out/report.html, its PNG figures and out/animation.html (Meshcat).
"""

from __future__ import annotations

import html
import time
from pathlib import Path

import numpy as np


def _frames(ax, G, every=20, size=0.03):
    """Every `every`-th frame of G as its x, y, z axes (red, green, blue) of length `size`."""
    for g in G[::every]:
        for i, c in enumerate(("r", "g", "b")):
            a, b = g[:3, 3], g[:3, 3] + size * g[:3, i]
            ax.plot([a[0], b[0]], [a[1], b[1]], [a[2], b[2]], color=c, lw=1)


def _twist_about_tangent(ts, G, V) -> float:
    """The integral of |w . t| dt: how far a motion with space twists V = [w; v] turns the tool about
    the path's unit tangent t (the velocity v + w x p of the origin p, normalised)."""
    w = V[:, :3]
    t = V[:, 3:] + np.cross(w, G[:, :3, 3])
    rate = np.abs(np.einsum("ki,ki->k", w, t)) / np.linalg.norm(t, axis=1)
    return float(np.sum(0.5 * (rate[1:] + rate[:-1]) * np.diff(ts)))


STEPS = ("path and frames", "closed-form IK", "path-following IK", "controller in Drake", "Meshcat recording",
         "DMOC", "figures")


def run(chain, robot: str, out: Path = Path("out"), log=print, done=lambda label: None) -> dict:
    """The demo on a 6-joint chain called ``robot``; log(text) reports, done(label) is called as each
    of STEPS ends."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from . import control, dmoc, dynamics, ik, motion
    from . import drake as skd

    out.mkdir(parents=True, exist_ok=True)
    summary = {"robot": robot}
    q_home = np.array([0.0, -0.6, 0.6, 0.0, 0.6, 0.0])[:chain.dof]
    p0 = chain.fk(q_home)[:3, 3]
    offsets = np.array([[0, 0, 0], [0.08, 0.06, 0.04], [0.12, -0.04, 0.10], [0.04, -0.10, 0.06], [0.0, 0.0, 0.12]])
    ts = np.linspace(0.0, 4.0, 201)
    # clamped ends (a start and end velocity), so that the curvature and the Frenet frame exist there
    curve = motion.cubic_spline(p0 + offsets, t=np.linspace(0.0, 4.0, 5), end="clamped",
                                d_begin=[0.0, 0.05, 0.0], d_end=[-0.05, 0.0, 0.0])
    bishop, frenet = motion.BishopMotion(curve), motion.FrenetMotion(curve)
    G, V, _ = bishop.sample(ts)
    GF, VF, _ = frenet.sample(ts)
    summary["tangent_twist_frenet_bishop_rad"] = (_twist_about_tangent(ts, GF, VF), _twist_about_tangent(ts, G, V))
    done("path and frames")
    log(f"path: a cubic spline through 5 waypoints, 4 s, {len(ts)} samples (Bishop motion)")

    # closed-form IK at every sample, the branch kept continuous (nearest to the previous sample)
    t0 = time.perf_counter()
    first = ik.solve(chain, G[0], q_ref=q_home, limits=False)
    if not len(first):
        raise RuntimeError("the demo path's first pose is unreachable for this robot")
    revolute = np.array([t == "R" for t in chain.joint_types])

    def step(sols, q):   # the difference to q, revolute joints taken modulo 2 pi
        d = sols - q
        d[:, revolute] = np.angle(np.exp(1j * d[:, revolute]))
        return d

    Q_ik, counts, q_prev = [], [], first[0]
    for g in G:
        sols = ik.solve(chain, g, limits=False)
        if not len(sols):
            raise RuntimeError("a pose on the demo path is unreachable for this robot")
        counts.append(len(sols))
        d = step(sols, q_prev)
        q_prev = q_prev + d[np.argmin(np.abs(d).max(axis=1))]   # the nearest solution, unwrapped
        Q_ik.append(q_prev)
    Q_ik = np.array(Q_ik)
    summary["ik_us_per_pose"] = (time.perf_counter() - t0) / len(ts) * 1e6
    summary["ik_solutions_min_max"] = (int(min(counts)), int(max(counts)))
    summary["ik_fk_error"] = float(max(np.abs(chain.fk(q) - g).max() for q, g in zip(Q_ik, G)))
    done("closed-form IK")

    # path-following IK (integrating J^-1 of the motion's velocity screw) against it
    t0 = time.perf_counter()
    Q_pf = motion.follow_path(chain, bishop, Q_ik[0], ts)
    summary["path_ik_ms"] = (time.perf_counter() - t0) * 1e3
    summary["path_ik_vs_closed_form"] = float(np.abs(Q_pf - Q_ik).max())
    done("path-following IK")

    # the path-following controller in Drake, with gravity, started 0.02 rad off the path
    model = dynamics.Dynamics(chain)
    law = control.PathFollowingController(model, bishop, 8.0, k_pose=5.0)
    qd0 = np.linalg.solve(chain.jacobian_space(Q_ik[0]), V[0])
    t0 = time.perf_counter()
    Q, QD, TAU = skd.simulate(chain, law, Q_ik[0] + 0.02, qd0, ts)
    summary["drake_sim_s"] = time.perf_counter() - t0
    err = np.array([np.linalg.norm(chain.fk(q)[:3, 3] - g[:3, 3]) for q, g in zip(Q, G)])
    summary["tracking_error_start_end_m"] = (float(err[0]), float(err[-1]))
    done("controller in Drake")
    skd.meshcat_recording(chain, ts, Q, path=G[:, :3, 3], filename=out / "animation.html")
    done("Meshcat recording")

    # DMOC: a minimum-effort rest-to-rest move between the path's end configurations
    Ns, costs = (25, 50, 100), []
    for N in Ns:
        prob = dmoc.Problem(chain, N, 1.5, Q_ik[0], np.zeros(chain.dof), Q_ik[-1], np.zeros(chain.dof))
        t0 = time.perf_counter()
        sol = prob.solve("newton")
        if not sol.success:
            raise RuntimeError(f"DMOC did not converge at N = {N}: {sol.status}")
        costs.append(sol.cost)
        if N == 50:
            summary["dmoc_ms_N50"] = (time.perf_counter() - t0) * 1e3
            summary["dmoc_iterations_N50"] = sol.iterations
            dm = sol
    summary["dmoc_cost_N100"] = costs[-1]
    done("DMOC")

    figs = []

    def save(fig, name):
        fig.tight_layout()
        fig.savefig(out / name, dpi=100)
        plt.close(fig)
        figs.append(name)

    fig = plt.figure(figsize=(11, 5))
    for i, (GG, title) in enumerate(((GF, "Frenet–Serret frames"), (G, "Bishop frames"))):
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        ax.plot(*G[:, :3, 3].T, "k", lw=1)
        ax.plot(*(p0 + offsets).T, "ko", ms=4)
        _frames(ax, GG)
        ax.set_title(title)
    save(fig, "path_frames.png")
    fig, ax = plt.subplots(figsize=(8, 4))
    for i in range(chain.dof):
        ax.plot(ts, Q_ik[:, i], f"C{i}", label=f"q{i + 1}")
        ax.plot(ts[::10], Q_pf[::10, i], f"C{i}o", ms=3, mfc="none")
    ax.set(title="joints: closed-form IK (lines), path-following IK (circles)", xlabel="t [s]")
    ax.legend(ncol=3, fontsize=8)
    save(fig, "joints.png")
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.semilogy(ts, np.maximum(err, 1e-16))
    ax.set(title="controller in Drake: tool position error [m]", xlabel="t [s]")
    save(fig, "tracking_error.png")
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(ts, TAU)
    ax.set(title="controller torques [N m]", xlabel="t [s]")
    save(fig, "torques.png")
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].plot(dm.u_times.ravel(), dm.u[:, 0, :])
    ax[0].set(title="DMOC minimum-effort torques (N = 50)", xlabel="t [s]")
    h = 1.5 / np.array(Ns)
    ax[1].loglog(h[:-1], np.abs(np.diff(costs)), "o-", label="|J(h) − J(h/2)|")
    ax[1].loglog(h[:-1], np.abs(np.diff(costs))[-1] * (h[:-1] / h[-2]) ** 2, "k--", label="h²")
    ax[1].set(title="DMOC cost convergence", xlabel="h [s]")
    ax[1].legend()
    save(fig, "dmoc.png")

    (out / "report.html").write_text(_report(robot, summary, figs), encoding="utf-8")
    done("figures")
    return summary


_SECTIONS = {
    "path_frames.png": (
        "The tool path and its frames",
        "A clamped cubic spline through five waypoints (dots), 4 s long. Left, its Frenet–Serret frames:"
        " the normal points to the centre of curvature, so the frame spins about the tangent at the"
        " curve's torsion (and flips where the curvature vanishes). Right, its Bishop frames, which are"
        " rotation-minimising: their angular velocity has no component along the tangent. Integrated"
        " over the path, the Frenet frame turns {tangent_twist_frenet_bishop_rad[0]} rad about the"
        " tangent and the Bishop frame {tangent_twist_frenet_bishop_rad[1]} rad. The arm follows the"
        " Bishop motion."),
    "joints.png": (
        "Inverse kinematics along the path",
        "Closed-form IK at each of the samples ({ik_solutions_min_max[0]} to {ik_solutions_min_max[1]} solutions per pose,"
        " {ik_us_per_pose} µs per pose; the largest forward-kinematics error is {ik_fk_error}). The"
        " branch is kept continuous by taking the solution nearest to the previous sample, revolute"
        " joints modulo 2π. The circles are path-following IK, which integrates the inverse Jacobian"
        " applied to the Bishop motion's velocity screw ({path_ik_ms} ms); the two agree to"
        " {path_ik_vs_closed_form} rad."),
    "tracking_error.png": (
        "The path-following controller in Drake",
        "Selig and Wu's nonlinear path-following law (eq. 35) drives Drake's MultibodyPlant of the arm,"
        " with gravity, from 0.02 rad off the path. The tool position error falls from"
        " {tracking_error_start_end_m[0]} m to {tracking_error_start_end_m[1]} m ({drake_sim_s} s of simulation). The file animation.html"
        " replays this motion in Meshcat, with the path drawn in blue; it opens in a browser offline."),
    "torques.png": (
        "Controller torques",
        "The joint torques the controller commands, gravity compensation included."),
    "dmoc.png": (
        "DMOC: a minimum-effort move",
        "Discrete mechanics and optimal control: a rest-to-rest move between the path's end"
        " configurations in 1.5 s, minimising the integral of |u|², solved by screwkit's interior-point"
        " Newton method with the exact Hessian ({dmoc_iterations_N50} iterations, {dmoc_ms_N50} ms at"
        " N = 50). Right, the cost converges at second order in the step h; the cost at N = 100 is"
        " {dmoc_cost_N100}."),
}


def _report(robot, summary, figs) -> str:
    rows = "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(_fmt(v))}</td></tr>" for k, v in summary.items())
    values = {k: [html.escape(_fmt(x)) for x in v] if isinstance(v, tuple) else html.escape(_fmt(v))
              for k, v in summary.items()}
    body = "".join(
        f"<section><h2>{title}</h2><p>{text.format(**values)}</p>"
        f'<figure><img src="{name}" alt="{title}"></figure></section>'
        for name in figs for title, text in [_SECTIONS[name]])
    return ("<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>screwkit demo</title>"
            "<style>body{font-family:sans-serif;max-width:60em;margin:auto}img{max-width:100%}</style></head><body>"
            f"<h1>screwkit demo: {html.escape(robot)}</h1><table>{rows}</table>{body}"
            '<p><a href="animation.html">The Meshcat animation</a></p></body></html>')


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.3g}"
    if isinstance(v, tuple):
        return " / ".join(_fmt(x) for x in v)
    return str(v)
