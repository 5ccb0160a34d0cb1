"""Variational integrators against the anchors at equal accuracy: the PUMA 560 (catalogue inertias,
gravity) from (q0, v0) with zero torques over T = 0.25 s, q(T) to within 1e-6 rad (max over the
joints) of a reference (Drake, Runge-Kutta 5 with error control at 1e-14, the plant alone). For each
integrator the coarsest setting that reaches the target is found (steps N = 2^k, or Drake's target
accuracy 10^-k), then timed (median of 5):

* screwkit midpoint and Lobatto IIIA-IIIB (3 stages) variational integrators (`simulate`, C++ loop);
* Drake's RK3 and RK5 with error control (`Simulator.AdvanceTo`, the plant alone: no Python in
  the loop);
* Pinocchio's ABA + semi-implicit Euler (a Python loop over `pin.aba`: per-step Python overhead
  included; bench_kinematics times `aba` alone from C++).

    python bench/bench_variational.py [--markdown]
"""

import argparse
import time

import numpy as np

from screwkit import dynamics, robots
from screwkit import variational as V
from screwkit.drake import plant_from_chain

try:
    import pinocchio as pin
except ImportError:  # pragma: no cover
    pin = None

T = 0.25
TARGET = 1e-6
Q0 = np.array([0.3, -0.5, 0.4, 0.6, -0.9, 0.2])
V0 = np.array([0.5, -0.3, 0.4, 0.8, -0.6, 1.0])


def median_time(f, reps=5):
    out = []
    for _ in range(reps):
        t0 = time.perf_counter()
        r = f()
        out.append(time.perf_counter() - t0)
    return float(np.median(out)), r


def drake_run(chain, scheme, accuracy, max_step=1e-2):
    from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator

    plant = plant_from_chain(chain).plant
    sim = Simulator(plant)
    ResetIntegratorFromFlags(sim, scheme, max_step)
    integ = sim.get_mutable_integrator()
    integ.set_target_accuracy(accuracy)
    ctx = sim.get_mutable_context()
    plant.get_actuation_input_port().FixValue(ctx, np.zeros(chain.dof))
    plant.SetPositions(ctx, Q0)
    plant.SetVelocities(ctx, V0)

    def run():
        ctx.SetTime(0.0)
        plant.SetPositions(ctx, Q0)
        plant.SetVelocities(ctx, V0)
        sim.Initialize()
        integ.ResetStatistics()
        sim.AdvanceTo(T)
        return plant.GetPositions(ctx).copy(), integ.get_num_steps_taken()

    return run


def pin_model(chain):
    """The chain's DH frames and inertias as a Pinocchio model (joint i revolute-z in DH frame i-1)."""
    dh = robots.dh_table("puma560")
    model = pin.Model()
    parent, place = 0, pin.SE3.Identity()
    for j in range(6):
        parent = model.addJoint(parent, pin.JointModelRZ(), place, f"joint{j + 1}")
        ct, st = np.cos(dh.theta_offset[j]), np.sin(dh.theta_offset[j])
        ca, sa = np.cos(dh.alpha[j]), np.sin(dh.alpha[j])
        M = np.array([[ct, -st * ca, st * sa, dh.a[j] * ct], [st, ct * ca, -ct * sa, dh.a[j] * st], [0, sa, ca, dh.d[j]]])
        R, p = M[:, :3], M[:, 3]
        model.appendBodyToJoint(parent, pin.Inertia(chain.masses[j], R @ chain.coms[j] + p, R @ chain.inertias[j] @ R.T),
                                pin.SE3.Identity())
        place = pin.SE3(R, p)
    return model, model.createData()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    chain = robots.get("puma560")
    dyn = dynamics.Dynamics(chain)
    L = V.ChainLagrangian(dyn)
    p0 = L.momentum(Q0, V0)
    ref, _ = drake_run(chain, "runge_kutta5", 1e-14, 1e-3)()
    rows = []

    for label, method in (("screwkit midpoint VI", "midpoint"), ("screwkit Lobatto IIIA–IIIB (3 stages) VI", "lobatto3")):
        for k in range(2, 22):
            N = 2 ** k
            vi = V.VariationalIntegrator(L, T / N, method)
            err = np.abs(vi.simulate(Q0, p0, N)[0][-1] - ref).max()
            if err <= TARGET:
                t, _ = median_time(lambda: vi.simulate(Q0, p0, N))
                rows.append((label, f"h = T/{N}", N, err, t))
                break

    for scheme, label in (("runge_kutta3", "Drake RK3 (error control)"), ("runge_kutta5", "Drake RK5 (error control)")):
        for k in range(4, 15):
            run = drake_run(chain, scheme, 10.0 ** -k)
            q, steps = run()
            err = np.abs(q - ref).max()
            if err <= TARGET:
                t, (q, steps) = median_time(run)
                rows.append((label, f"accuracy 1e-{k}", steps, err, t))
                break

    if pin is not None:
        model, data = pin_model(chain)
        tau = np.zeros(6)
        check = np.abs(pin.aba(model, data, Q0, V0, tau) - dyn.forward_dynamics(Q0, V0, tau)).max()
        assert check < 1e-9, f"Pinocchio model disagrees with screwkit's dynamics: {check}"
        aba = pin.aba

        def euler(N):
            h = T / N
            q, v = Q0.copy(), V0.copy()
            for _ in range(N):
                v = v + h * aba(model, data, q, v, tau)
                q = q + h * v
            return q

        for k in range(6, 24):
            N = 2 ** k
            err = np.abs(euler(N) - ref).max()
            if err <= TARGET:
                t, _ = median_time(lambda: euler(N), reps=3)
                rows.append(("Pinocchio ABA + semi-implicit Euler (Python loop)", f"h = T/{N}", N, err, t))
                break

    print(f"- PUMA 560, gravity, zero torques, T = {T} s; target max |q(T) − q_ref(T)| ≤ {TARGET:g} rad; "
          f"reference: Drake Runge–Kutta 5 at accuracy 1e-14\n")
    print("| integrator | coarsest setting reaching the target | steps | error (rad) | ms per run | µs per step |")
    print("|---|---|---:|---:|---:|---:|")
    for label, setting, steps, err, t in rows:
        print(f"| {label} | {setting} | {steps} | {err:.1e} | {t * 1e3:.2f} | {t / steps * 1e6:.2f} |")


if __name__ == "__main__":
    main()
