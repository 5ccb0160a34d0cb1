"""screwkit.variational: the Lagrangians' derivatives, and the forced variational integrators'
structure (symplecticity, exact momentum maps, the forced discrete Noether theorem, bounded energy
against RK4's drift), convergence orders (double pendulum by a fine reference, a 6-DOF arm against
Drake's simulator), and the midpoint / trapezoid schemes on separable systems step by step against
the implicit midpoint rule and Stormer-Verlet."""

import functools

import numpy as np
import pytest

from screwkit import control, dynamics, robots
from screwkit import variational as V
from screwkit import drake as skd

from random_chains import random_screw_chain

METHODS = ["midpoint", "trapezoid", "lobatto2", "lobatto3"]
ORDER = {"midpoint": 2, "trapezoid": 2, "lobatto2": 2, "lobatto3": 4}


def puma(gravity=(0.0, 0.0, 0.0)):
    return V.ChainLagrangian(dynamics.Dynamics(robots.get("puma560"), gravity=gravity))


def fd_jacobian(f, x, e=1e-6):
    cols = []
    for i in range(len(x)):
        d = np.zeros(len(x))
        d[i] = e
        cols.append((f(x + d) - f(x - d)) / (2 * e))
    return np.array(cols).T


SYSTEMS = {
    "puma_gravity_armature": lambda: V.ChainLagrangian(dynamics.Dynamics(
        robots.get("puma560").with_joint_dynamics(armature=np.linspace(0.1, 0.6, 6)), gravity=(0.3, -0.2, -9.81))),
    "screws_RPRRPR": lambda: V.ChainLagrangian(dynamics.Dynamics(random_screw_chain(1, "RPRRPR"), gravity=(0.0, 1.0, -9.0))),
    "oscillator": lambda: V.HarmonicOscillator(1.5, 0.8, 3),
    "pendulum": lambda: V.Pendulum(1.5, 0.8),
    "double_pendulum": lambda: V.DoublePendulum(1.0, 2.0, 0.7, 1.3),
    "kepler": lambda: V.KeplerPolar(1.5, 2.0),
}


@pytest.mark.parametrize("name", list(SYSTEMS))
def test_lagrangian_derivatives(name):
    L = SYSTEMS[name]()
    n = L.dof
    rng = np.random.default_rng(3)
    for _ in range(3):
        q, v = rng.uniform(-1.0, 1.0, n), rng.normal(size=n)
        if name == "kepler":
            q[0] = 1.0 + abs(q[0])
        Lq, Lv = L.gradients(q, v)
        Lqq, Lqv, Lvv = L.hessians(q, v)
        scale = 1 + abs(L.value(q, v))
        assert np.allclose(Lq, fd_jacobian(lambda x: np.array([L.value(x, v)]), q)[0], atol=1e-7 * scale)
        assert np.allclose(Lv, fd_jacobian(lambda x: np.array([L.value(q, x)]), v)[0], atol=1e-7 * scale)
        assert np.allclose(Lqq, fd_jacobian(lambda x: L.gradients(x, v)[0], q), atol=1e-7 * scale)
        assert np.allclose(Lqv, fd_jacobian(lambda x: L.gradients(q, x)[0], v), atol=1e-7 * scale)
        assert np.allclose(Lvv, fd_jacobian(lambda x: L.gradients(q, x)[1], v), atol=1e-7 * scale)
        # Legendre transform and its inverse, energy = H
        p = L.momentum(q, v)
        assert np.allclose(L.velocity(q, p), v, atol=1e-12 * (1 + np.abs(v).max()))
        assert abs(L.energy(q, v) - L.hamiltonian(q, p)) <= 1e-12 * scale


def test_chain_lagrangian_matches_the_dynamics():
    """Euler-Lagrange from L (d/dt L_v - L_q = tau) is the chain's inverse dynamics: with
    d/dt L_v = L_vq qd + L_vv qdd."""
    d = dynamics.Dynamics(robots.get("ur5"), gravity=(0.0, 0.0, -9.81))
    L = V.ChainLagrangian(d)
    rng = np.random.default_rng(5)
    for _ in range(5):
        q, qd, qdd = rng.normal(size=(3, 6))
        Lq, _ = L.gradients(q, qd)
        _, Lqv, Lvv = L.hessians(q, qd)
        tau = Lqv.T @ qd + Lvv @ qdd - Lq
        assert np.allclose(tau, d.inverse_dynamics(q, qd, qdd), rtol=1e-12, atol=1e-10)


def symplecticity_defect(step, z, n):
    """max |J^T Omega J - Omega| of the map step at z (J by central differences), and max |J|."""
    J = fd_jacobian(step, z, e=1e-5)
    Omega = np.block([[np.zeros((n, n)), np.eye(n)], [-np.eye(n), np.zeros((n, n))]])
    return np.abs(J.T @ Omega @ J - Omega).max(), np.abs(J).max()


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", ["double_pendulum", "puma"])
def test_one_step_map_is_symplectic(method, name):
    """J^T Omega J = Omega for the map (q, p) -> (q', p'), to 1e-9 relative to |J|^2 (the arm's
    momenta of light wrist links make |J| ~ 300); RK4 on the same arm misses it by orders."""
    L = V.DoublePendulum() if name == "double_pendulum" else puma(gravity=(0.0, 0.5, -9.81))
    n, h = L.dof, 0.01
    vi = V.VariationalIntegrator(L, h, method)
    rng = np.random.default_rng(1)
    q, v = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
    z = np.concatenate([q, L.momentum(q, v)])
    defect, size = symplecticity_defect(lambda x: np.concatenate(vi.step(x[:n], x[n:])), z, n)
    assert defect <= 1e-9 * max(1.0, size) ** 2, (defect, size)
    if name == "puma":  # the same test of one RK4 step (screwkit's closed loop, zero torques)
        d = L.dynamics
        zero = control.OpenLoopController([0.0, h], np.zeros((2, n)))

        def rk4(x):
            v0 = L.velocity(x[:n], x[n:])
            Q, QD, _ = control.simulate(d, zero, x[:n], v0, [0.0, h], dt=h)
            return np.concatenate([Q[-1], L.momentum(Q[-1], QD[-1])])

        rk_defect, _ = symplecticity_defect(rk4, z, n)
        assert rk_defect > 100 * defect, (rk_defect, defect)


@pytest.mark.parametrize("method", METHODS)
def test_momentum_of_the_first_joint_is_conserved(method):
    """No gravity (or gravity along joint 1's axis): L does not depend on q_1, so p_1 is a
    momentum map (the angular momentum about axis 1); 10^5 steps keep it to 1e-12 relative."""
    L = puma(gravity=(0.0, 0.0, -9.81))  # the PUMA's joint 1 axis is the base z axis
    q0 = np.array([0.3, -0.5, 0.4, 0.6, -0.9, 0.2])
    p0 = L.momentum(q0, np.array([1.0, -0.6, 0.8, 1.5, -1.2, 2.0]))
    N = 100_000
    Q, P = V.VariationalIntegrator(L, 0.01, method).simulate(q0, p0, N, every=100)
    assert np.abs(P[:, 0] - p0[0]).max() <= 1e-12 * abs(p0[0])
    assert np.ptp(Q[:, 0]) > 1.0  # joint 1 does turn


@pytest.mark.parametrize("method", METHODS)
def test_forced_noether(method):
    """With joint torques u (random samples at the method's nodes), the change of p_1 equals the
    summed discrete impulse along the symmetry, sum_k (f_k^- + f_k^+)_1 = h sum_k sum_l b_l u_kl,1
    (eq. 1.13), to 1e-12 relative."""
    L = puma()
    n, h, N = 6, 0.01, 2000
    vi = V.VariationalIntegrator(L, h, method, V.JointTorques(n, damping=np.linspace(0.1, 0.6, 6)))
    rng = np.random.default_rng(2)
    U = 0.5 + rng.normal(size=(N, vi.samples, n))  # a mean torque: a large impulse
    q0 = np.array([0.3, -0.5, 0.4, 0.6, -0.9, 0.2])
    p0 = L.momentum(q0, np.zeros(n))
    Q, P = vi.simulate(q0, p0, N, controls=U)
    weights = {"midpoint": [1.0], "trapezoid": [0.5, 0.5], "lobatto2": [0.5, 0.5], "lobatto3": [1 / 6, 2 / 3, 1 / 6]}[method]
    # the damping force -b v acts on joint 1 too: its discrete impulse is -b_1 (q_N - q_0)_1 for
    # every scheme here (v integrates to the displacement with the same weights)
    impulse = h * np.einsum("l,kl->", weights, U[:, :, 0]) - 0.1 * (Q[-1, 0] - Q[0, 0])
    assert abs(P[-1, 0] - p0[0] - impulse) <= 1e-12 * (np.abs(P[:, 0]).max() + np.abs(impulse))
    assert abs(impulse) > 1.0



@pytest.mark.parametrize("method", ["midpoint", "trapezoid"])
def test_forced_noether_kepler_thrust(method):
    """Kepler with tangential thrust f = (0, r u): the angular momentum p_phi changes by the summed
    discrete forces, midpoint h r_mid u_k, trapezoid h/2 (r_k u_k1 + r_k+1 u_k2)."""
    kep = V.KeplerPolar()
    vk = V.VariationalIntegrator(kep, 0.01, method, V.PolarThrust())
    N = 2000
    U = 0.05 * np.random.default_rng(6).normal(size=(N, vk.samples, 1))
    q0 = np.array([1.0, 0.0])
    Q, P = vk.simulate(q0, kep.momentum(q0, np.array([0.0, 1.0])), N, controls=U)
    if method == "midpoint":
        impulse = 0.01 * np.sum(0.5 * (Q[:-1, 0] + Q[1:, 0]) * U[:, 0, 0])
    else:
        impulse = 0.005 * np.sum(Q[:-1, 0] * U[:, 0, 0] + Q[1:, 0] * U[:, 1, 0])
    assert abs(P[-1, 1] - P[0, 1] - impulse) <= 1e-12 * (abs(P[0, 1]) + abs(impulse))
    assert abs(impulse) > 1e-3


@pytest.mark.parametrize("method", METHODS)
def test_forced_motion_converges_to_the_forced_dynamics(method):
    """Constant joint torques and joint damping on a UR5 with gravity, 0.25 s: the forced VI's q(T)
    converges, at the scheme's order, to screwkit's RK4 of the forced Euler-Lagrange equations
    (the chain's own damping in the forward dynamics; an independent code path). The damping is
    light on the light wrist links: b / I there sets a time scale the steps must resolve."""
    b = np.array([0.5, 0.5, 0.2, 0.02, 0.02, 0.01])
    chain = robots.get("ur5").with_joint_dynamics(damping=b)
    d = dynamics.Dynamics(chain)
    L = V.ChainLagrangian(d)
    u = np.array([3.0, -5.0, 2.0, 0.5, -0.3, 0.2])
    T = 0.25
    hold = control.OpenLoopController([0.0, T], np.tile(u, (2, 1)))
    ref = control.simulate(d, hold, ARM_Q0, ARM_V0, [0.0, T], dt=T / 4000)[0][-1]
    Ns = np.array([5, 10, 20]) if method == "lobatto3" else np.array([25, 50, 100])
    err = []
    for N in Ns:
        vi = V.VariationalIntegrator(L, T / N, method, V.JointTorques(6, damping=b))
        U = np.tile(u, (N, vi.samples, 1))
        err.append(np.linalg.norm(vi.simulate(ARM_Q0, L.momentum(ARM_Q0, ARM_V0), N, controls=U)[0][-1] - ref))
    slope = np.polyfit(np.log(T / Ns), np.log(err), 1)[0]
    assert abs(slope - ORDER[method]) < 0.25, (method, slope, err)
    # the same run reports its Newton iterations: at least one per step, and the budget was not hit
    vi = V.VariationalIntegrator(L, 0.01, method, V.JointTorques(6, damping=b))
    _, _, its = vi.simulate(ARM_Q0, L.momentum(ARM_Q0, ARM_V0), 100, controls=np.tile(u, (100, vi.samples, 1)), iterations=True)
    assert 100 <= its < 100 * 30


@pytest.mark.parametrize("method", ["midpoint", "trapezoid"])
def test_discrete_euler_lagrange_equations(method):
    """Along a forced trajectory (q_k, p_k), the discrete Legendre transforms of each step (eq.
    1.10) are p_k = F^-(q_k, q_k+1) and p_k+1 = F^+(q_k, q_k+1); so F^+ of a step equals F^- of the
    next: the forced discrete Euler-Lagrange equations (1.9) hold."""
    L = V.ChainLagrangian(dynamics.Dynamics(robots.get("ur5")))
    vi = V.VariationalIntegrator(L, 0.01, method, V.JointTorques(6, damping=np.full(6, 0.3)))
    U = np.random.default_rng(8).normal(size=(50, vi.samples, 6))
    Q, P = vi.simulate(ARM_Q0, L.momentum(ARM_Q0, ARM_V0), 50, controls=U)
    for k in range(50):
        pm, pp = vi.legendre(Q[k], Q[k + 1], U[k])
        scale = 1 + np.abs(P[k]).max()
        assert np.abs(pm - P[k]).max() <= 1e-12 * scale and np.abs(pp - P[k + 1]).max() <= 1e-12 * scale, k
    with pytest.raises(ValueError, match="implicit"):
        V.VariationalIntegrator(L, 0.01, "lobatto3").legendre(Q[0], Q[1])


@pytest.mark.parametrize("method", ["midpoint", "trapezoid"])
@pytest.mark.parametrize("forced", [False, True])
def test_legendre_jacobians_match_finite_differences(method, forced):
    """The derivatives of the discrete Legendre transforms in q0, q1 and the controls (DMOC's
    constraint Jacobian blocks) against central differences; UR5 with gravity; torques, damping."""
    L = V.ChainLagrangian(dynamics.Dynamics(robots.get("ur5")))
    force = V.JointTorques(6, damping=np.linspace(0.1, 0.6, 6)) if forced else None
    vi = V.VariationalIntegrator(L, 0.02, method, force)
    rng = np.random.default_rng(9)
    q0 = ARM_Q0
    q1 = q0 + 0.02 * ARM_V0 + 1e-3 * rng.normal(size=6)
    u = rng.normal(size=(vi.samples, 6)) if forced else None
    a0, a1, b0, b1, au, bu = vi.legendre_jacobians(q0, q1, u)
    both = lambda x0, x1, uu=u: np.concatenate(vi.legendre(x0, x1, uu))  # noqa: E731
    for got, fd in ((np.vstack([a0, b0]), fd_jacobian(lambda x: both(x, q1), q0)),
                    (np.vstack([a1, b1]), fd_jacobian(lambda x: both(q0, x), q1))):
        assert np.abs(got - fd).max() <= 1e-6 * (1 + np.abs(fd).max())
    if forced:
        fd_u = fd_jacobian(lambda x: both(q0, q1, x.reshape(u.shape)), u.ravel())
        assert np.abs(np.vstack([au, bu]) - fd_u).max() <= 1e-8
    else:
        assert au.shape[1] == 0


def test_energy_is_bounded_where_rk4_drifts():
    """A 6-DOF arm without gravity, 10^6 steps of h = 0.05: the midpoint VI's energy error stays in
    a band with no trend; RK4 (screwkit's closed loop with zero torques) at the same step drifts."""
    d = dynamics.Dynamics(robots.get("puma560"), gravity=(0.0, 0.0, 0.0))
    L = V.ChainLagrangian(d)
    q0 = np.array([0.3, -0.5, 0.4, 0.6, -0.9, 0.2])
    v0 = np.array([1.0, -0.6, 0.8, 1.5, -1.2, 2.0])
    E0 = L.energy(q0, v0)
    h, N, every = 0.05, 1_000_000, 1000
    Q, P = V.VariationalIntegrator(L, h, "midpoint").simulate(q0, L.momentum(q0, v0), N, every=every)
    E = (np.array([L.hamiltonian(a, b) for a, b in zip(Q, P)]) - E0) / E0
    band = np.abs(E).max()
    trend = abs(E[-100:].mean() - E[:100].mean())
    ts = np.arange(0, N + 1, every) * h
    zero = control.OpenLoopController([0.0, ts[-1]], np.zeros((2, 6)))
    Qr, QDr, _ = control.simulate(d, zero, q0, v0, ts, dt=h)
    Er = (np.array([d.kinetic_energy(a, b) for a, b in zip(Qr, QDr)]) - E0) / E0
    # measured: VI band 8.7e-3 with a trend of 2.4e-4; RK4 wanders to 0.3–0.5
    assert band < 2e-2 and trend < 0.1 * band, (band, trend)
    assert abs(Er[-1]) > 10 * band, (Er[-1], band)  # the drift ratio: RK4 ends ten bands away


def reference_double_pendulum(q0, v0, T):
    L = V.DoublePendulum()
    return V.VariationalIntegrator(L, T / 12800, "lobatto3").simulate(q0, L.momentum(q0, v0), 12800)[0][-1]


@pytest.mark.parametrize("method", METHODS)
def test_convergence_order_double_pendulum(method):
    L = V.DoublePendulum()
    q0, v0, T = np.array([0.5, -0.3]), np.array([0.2, 0.4]), 2.0
    ref = reference_double_pendulum(q0, v0, T)
    Ns = np.array([50, 100, 200, 400])
    err = [np.linalg.norm(V.VariationalIntegrator(L, T / N, method).simulate(q0, L.momentum(q0, v0), N)[0][-1] - ref)
           for N in Ns]
    slope = np.polyfit(np.log(T / Ns), np.log(err), 1)[0]
    assert abs(slope - ORDER[method]) < 0.15, (method, slope, err)


@functools.lru_cache(maxsize=None)
def drake_free_motion(T):
    """The UR5 with gravity from (q0, v0), zero torques, in Drake's simulator (the plant alone,
    actuation fixed at zero; Runge-Kutta 5 with error control at 1e-14): q(T)."""
    from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator

    chain = robots.get("ur5")
    plant = skd.plant_from_chain(chain).plant
    sim = Simulator(plant)
    ResetIntegratorFromFlags(sim, "runge_kutta5", 1e-3)
    sim.get_mutable_integrator().set_target_accuracy(1e-14)
    ctx = sim.get_mutable_context()
    plant.get_actuation_input_port().FixValue(ctx, np.zeros(6))
    plant.SetPositions(ctx, ARM_Q0)
    plant.SetVelocities(ctx, ARM_V0)
    sim.AdvanceTo(T)
    return plant.GetPositions(ctx).copy()


ARM_Q0 = np.array([0.3, -1.2, 1.0, -0.5, 0.8, 0.1])
ARM_V0 = np.array([0.5, 0.2, -0.3, 0.4, 0.1, -0.2])


@pytest.mark.parametrize("method", METHODS)
def test_convergence_order_arm_against_drake(method):
    """A UR5 with gravity, 0.25 s from (q0, v0) with zero torques: q(T) against Drake's simulator.
    (Over a second this free arm's wrist tumbles: errors of any integrator then grow ~100x within
    0.3 s, which hides the order.)"""
    L = V.ChainLagrangian(dynamics.Dynamics(robots.get("ur5")))
    T = 0.25
    ref = drake_free_motion(T)
    Ns = np.array([5, 10, 20]) if method == "lobatto3" else np.array([25, 50, 100])
    err = [np.linalg.norm(V.VariationalIntegrator(L, T / N, method).simulate(ARM_Q0, L.momentum(ARM_Q0, ARM_V0), N)[0][-1] - ref)
           for N in Ns]
    slope = np.polyfit(np.log(T / Ns), np.log(err), 1)[0]
    assert abs(slope - ORDER[method]) < 0.2, (method, slope, err)


def implicit_midpoint(grad_V, M, q, p, h):
    """z1 = z0 + h f((z0 + z1) / 2) for H = 1/2 p M^-1 p + V(q), by fixed-point iteration."""
    q1, p1 = q.copy(), p.copy()
    for _ in range(200):
        qm, pm = 0.5 * (q + q1), 0.5 * (p + p1)
        q1, p1 = q + h * np.linalg.solve(M, pm), p - h * grad_V(qm)
    return q1, p1


def stormer_verlet(grad_V, M, q, p, h):
    ph = p - 0.5 * h * grad_V(q)
    q1 = q + h * np.linalg.solve(M, ph)
    return q1, ph - 0.5 * h * grad_V(q1)


@pytest.mark.parametrize("system", ["pendulum", "oscillator"])
def test_separable_systems_equal_implicit_midpoint_and_stormer_verlet(system):
    """For L = 1/2 v M v - V(q): the midpoint VI is the implicit midpoint rule, the trapezoid VI and
    Lobatto IIIA-IIIB with 2 stages are Stormer-Verlet, step by step."""
    if system == "pendulum":
        L, M = V.Pendulum(1.5, 0.8), np.array([[1.5 * 0.64]])
        grad_V = lambda q: 1.5 * 9.81 * 0.8 * np.sin(q)  # noqa: E731
        q, p = np.array([2.5]), np.array([0.3])
    else:
        L, M = V.HarmonicOscillator(1.5, 0.8, 3), 1.5 * np.eye(3)
        grad_V = lambda q: 0.8 * q  # noqa: E731
        q, p = np.array([1.0, -0.5, 0.2]), np.array([0.1, 0.4, -0.3])
    h = 0.1
    for method, reference in (("midpoint", implicit_midpoint), ("trapezoid", stormer_verlet), ("lobatto2", stormer_verlet)):
        Q, P = V.VariationalIntegrator(L, h, method).simulate(q, p, 100)
        for k in range(100):  # each step from the VI's own state, so that no error is carried over
            qk, pk = reference(grad_V, M, Q[k], P[k], h)
            assert np.allclose(Q[k + 1], qk, rtol=0, atol=1e-13) and np.allclose(P[k + 1], pk, rtol=0, atol=1e-13), (method, k)


def test_bad_input():
    L = V.Pendulum()
    with pytest.raises(ValueError, match="h must"):
        V.VariationalIntegrator(L, 0.0)
    with pytest.raises(ValueError, match="method"):
        V.VariationalIntegrator(L, 0.1, "euler")
    vi = V.VariationalIntegrator(L, 0.1)
    with pytest.raises(ValueError, match="q"):
        vi.step(np.zeros(2), np.zeros(1))
    with pytest.raises(ValueError, match="NaN"):
        vi.step(np.array([np.nan]), np.zeros(1))
    with pytest.raises(ValueError, match="coordinates"):
        V.VariationalIntegrator(L, 0.1, force=V.JointTorques(2))
    forced = V.VariationalIntegrator(V.DoublePendulum(), 0.1, "trapezoid", V.JointTorques(2))
    with pytest.raises(ValueError, match="controls"):
        forced.simulate(np.zeros(2), np.zeros(2), 5, controls=np.zeros((5, 1, 2)))  # trapezoid needs 2 samples
    # errors name the step: Newton with one iteration cannot converge
    with pytest.raises(ValueError, match="Newton did not converge in step 0"):
        V.VariationalIntegrator(V.DoublePendulum(), 0.1, max_iterations=1).simulate(np.zeros(2), np.array([0.1, 0.0]), 3)
    # the Kepler orbit falling through the centre: the radius turns negative in some step k > 0
    kep = V.VariationalIntegrator(V.KeplerPolar(), 0.05, "midpoint")
    with pytest.raises(ValueError, match=r"step [1-9]"):
        kep.simulate(np.array([1.0, 0.0]), np.array([-3.0, 0.0]), 200)
