"""DMOC (Ober-Blöbaum, Junge & Marsden, section 2): the transcription's equations and Jacobians,
and the three standard problems solved with IPOPT (and SNOPT) through Drake: the low-thrust orbit
transfer (forced Noether, order-2 convergence, replay), the two-link arm against Drake's
DirectCollocation, and a PUMA 560 point-to-point move replayed in Drake's simulator."""

import numpy as np
import pytest

from screwkit import dmoc, dynamics, robots, variational

from random_chains import random_screw_chain


def slope(h, err):
    return np.polyfit(np.log(h), np.log(err), 1)[0]


@pytest.fixture(scope="module")
def orbit_solutions():
    return {N: dmoc.orbit_transfer(N).solve() for N in (25, 50, 100, 200, 400)}


@pytest.mark.parametrize("free_time", [False, True])
@pytest.mark.parametrize("method", ["midpoint", "trapezoid"])
@pytest.mark.parametrize("system", ["kepler", "chain"])
def test_jacobian_blocks_match_central_differences_and_the_sparsity(method, system, free_time):
    rng = np.random.default_rng(3)
    if system == "kepler":
        L, force, n, N = variational.KeplerPolar(), variational.PolarThrust(), 2, 7
    else:
        chain = random_screw_chain(11, "RRPR").with_joint_dynamics(damping=rng.uniform(0.1, 1, 4), armature=rng.uniform(0, 0.1, 4))
        L, n, N = variational.ChainLagrangian(dynamics.Dynamics(chain)), 4, 6
        force = variational.JointTorques(n, chain.damping)
    vi = variational.VariationalIntegrator(L, 0.05, method, force)
    tr = dmoc.Transcription(vi, N, rng.normal(size=n), rng.normal(size=n), free_time)
    assert tr.num_variables == (N + 1) * n + N * vi.samples * force.controls + free_time
    assert tr.num_equations == (N + 1) * n
    for e0, e1 in [(0, N + 1), (0, 1), (0, 3), (2, 5), (N - 1, N + 1), (N, N + 1)]:
        b = tr.block(e0, e1)
        rows, cols = tr.shape(b)
        x = 0.3 * rng.normal(size=cols)
        if system == "kepler":
            x[:(b.q_end - b.q_begin) * n:2] += 2.0   # radii near 2
        if free_time:
            x[-1] = 0.07                             # the step h
        c, J = tr.evaluate(b, x, True)
        assert np.array_equal(c, tr.evaluate(b, x))
        eps = 1e-6
        Jn = np.column_stack([(tr.evaluate(b, x + eps * e) - tr.evaluate(b, x - eps * e)) / (2 * eps) for e in np.eye(cols)])
        assert np.abs(J - Jn).max() < 1e-7 * max(1.0, np.abs(J).max())
        nz = tr.sparsity(b)
        mask = np.zeros((rows, cols), bool)
        mask[nz[:, 0], nz[:, 1]] = True
        assert len(nz) == mask.sum()                     # no duplicates
        assert not np.any(J[~mask])                      # every non-zero is in the pattern
        assert np.abs(Jn[~mask]).max(initial=0.0) < 1e-8  # which the differences confirm
        # each p- sees only its step's first control sample, each p+ its last: an interior equation
        # has 2 m control columns (midpoint: one sample of each of two steps; trapezoid: not 4 m)
        q_cols = (b.q_end - b.q_begin) * n
        e = max(e0, 1)
        if e < N and e < e1:
            row = (e - e0) * n
            assert (mask[row, q_cols:q_cols + (b.u_end - b.u_begin) * vi.samples * force.controls].sum()
                    == 2 * force.controls)


@pytest.mark.parametrize("name, kw", [("orbit_transfer", {}), ("two_link", {"method": "trapezoid"}),
                                      ("puma560_point_to_point", {}), ("two_link", {"free": True})])
def test_lagrangian_hessian_matches_differences_of_the_jacobian(name, kw):
    """The step blocks of the Hessian of lam^T c, assembled, equal central differences of J^T lam."""
    if kw.get("free"):
        p = dmoc.Problem(dmoc.two_link_chain(), 6, 1.0, np.zeros(2), np.zeros(2), [0.5, -0.5], np.zeros(2),
                         gravity=dmoc.TWO_LINK_GRAVITY, free_time=True)
    else:
        p = getattr(dmoc, name)(6, **kw)
    tr, N, n, sm = p.transcription, p.N, p.dof, p.transcription.step_controls
    rng = np.random.default_rng(1)
    q, u = p.initial_guess()
    q, u, lam = q + 0.01 * rng.normal(size=q.shape), u + rng.normal(size=u.shape), rng.normal(size=(N + 1, n))
    h = 0.2 if p.free_time else 0.0
    blocks = tr.lagrangian_hessian(q, u.reshape(N, sm), h, lam)
    nv, d = tr.num_variables, tr.step_variables
    assert blocks.shape == (N, d, d) and np.allclose(blocks, blocks.transpose(0, 2, 1), rtol=0, atol=1e-12)
    H = np.zeros((nv, nv))
    for k in range(N):
        idx = np.r_[np.arange(k * n, (k + 2) * n), (N + 1) * n + np.arange(k * sm, (k + 1) * sm),
                    np.full(int(p.free_time), nv - 1)].astype(int)
        H[np.ix_(idx, idx)] += blocks[k]
    b = tr.block(0, N + 1)
    x = np.r_[q.ravel(), u.ravel(), [h] * p.free_time]
    grad = lambda x: tr.evaluate(b, x, True)[1].T @ lam.ravel()   # noqa: E731
    Hn = np.column_stack([(grad(x + 1e-6 * e) - grad(x - 1e-6 * e)) / 2e-6 for e in np.eye(nv)])
    assert np.abs(H - Hn).max() < 1e-7 * max(1.0, np.abs(Hn).max())


@pytest.mark.parametrize("name", ["orbit_transfer", "two_link", "puma560_point_to_point"])
def test_newton_with_the_exact_hessian_finds_ipopts_optimum(name, orbit_solutions, puma_solutions):
    """screwkit's interior-point Newton method (exact Lagrangian Hessian) reaches the optimum
    IPOPT's quasi-Newton finds, in a few dozen iterations, bounds and all."""
    N = 100
    prob = getattr(dmoc, name)(N)
    ref = {"orbit_transfer": orbit_solutions[N], "puma560_point_to_point": puma_solutions[N][1]}.get(name)
    if ref is None:
        ref = prob.solve()
    sol = prob.solve("newton")
    assert sol.success and sol.solver == "newton" and sol.iterations <= 40
    assert sol.kkt["primal"] < 1e-9 and sol.kkt["dual"] < 1e-8 and sol.kkt["bounds"] < 1e-6
    assert np.abs(prob.residuals(sol.q, sol.u)).max() == sol.kkt["primal"]     # of the point returned
    if name == "puma560_point_to_point":   # on its bounds, to IPOPT's relaxation 1e-8 |bound|
        limit = np.asarray(dmoc.PUMA560_TORQUE_LIMITS)
        assert np.all(np.abs(sol.u) <= limit * (1 + 1e-8)) and np.any(np.abs(sol.u) >= limit * (1 - 1e-6))
    assert abs(sol.cost - ref.cost) < 1e-7 * ref.cost
    assert np.abs(sol.q - ref.q).max() < 1e-4 * max(1.0, np.abs(ref.q).max())


def test_newton_reports_an_infeasible_problem():
    """Torques of at most 0.3 N m cannot hold the two-link at rest at (0.5, -0.5) against gravity:
    Newton stops with success False, quickly, and says why."""
    prob = dmoc.Problem(dmoc.two_link_chain(), 50, 1.0, np.zeros(2), np.zeros(2), [0.5, -0.5], np.zeros(2),
                        gravity=dmoc.TWO_LINK_GRAVITY, bounds={"u": (-0.3, 0.3)})
    sol = prob.solve("newton")
    assert not sol.success and sol.status != "optimal" and sol.iterations < 200
    assert sol.kkt["primal"] > 1e-3


def test_newton_free_final_time_agrees_with_ipopt():
    prob = dmoc.Problem(dmoc.two_link_chain(), 50, 1.0, np.zeros(2), np.zeros(2), [0.5, -0.5], np.zeros(2),
                        gravity=dmoc.TWO_LINK_GRAVITY, free_time=True, time_weight=2.0, T_bounds=(0.3, 3.0))
    a, b = prob.solve(), prob.solve("newton")
    assert a.success and b.success
    assert abs(a.t[-1] - b.t[-1]) < 1e-4 and abs(a.cost - b.cost) < 1e-8 * a.cost   # IPOPT: "acceptable" 1e-6
    assert b.kkt["dual"] < 1e-10


def test_a_force_free_transcription_is_a_boundary_value_problem():
    vi = variational.VariationalIntegrator(variational.DoublePendulum(), 0.05, "midpoint")
    tr = dmoc.Transcription(vi, 5, [0.1, 0.2], [0.0, 0.3])
    b = tr.block(0, 6)
    assert tr.step_controls == 0 and tr.shape(b) == (12, 12)
    x = np.random.default_rng(2).normal(size=12)
    c, J = tr.evaluate(b, x, True)
    Jn = np.column_stack([(tr.evaluate(b, x + 1e-6 * e) - tr.evaluate(b, x - 1e-6 * e)) / 2e-6 for e in np.eye(12)])
    assert np.abs(J - Jn).max() < 1e-7 * np.abs(J).max()


@pytest.mark.parametrize("method", ["midpoint", "trapezoid"])
def test_a_forward_simulation_satisfies_the_equations(method):
    """The equations are the paper's conditions: a trajectory of the forced variational integrator
    from (q0, p0 = D2 L(q0, qd0)) with any controls satisfies 2.8, 2.10d and 2.9 (with qdT its own
    final velocity) to rounding."""
    rng = np.random.default_rng(5)
    chain = robots.get("ur5").with_joint_dynamics(damping=np.full(6, 0.2))
    L = variational.ChainLagrangian(dynamics.Dynamics(chain))
    force = variational.JointTorques(6, chain.damping)
    vi = variational.VariationalIntegrator(L, 0.01, method, force)
    N = 40
    q0, qd0 = rng.uniform(-1, 1, 6), rng.normal(size=6)
    U = rng.normal(size=(N, vi.samples, 6))
    Q, P = vi.simulate(q0, L.momentum(q0, qd0), N, U)
    prob = dmoc.Problem(L, N, N * 0.01, q0, qd0, Q[-1], L.velocity(Q[-1], P[-1]), force=force, method=method)
    assert np.abs(prob.residuals(Q, U)).max() < 1e-10 * np.abs(P).max()
    assert np.abs(prob.residuals(Q + 1e-4, U)).max() > 1e-7      # and they can fail


def test_orbit_transfer_forced_noether_and_boundary_momenta(orbit_solutions):
    prob, sol = dmoc.orbit_transfer(100), orbit_solutions[100]
    assert sol.success and sol.iterations > 0 and sol.evaluations > 0
    assert sol.kkt["primal"] < 1e-10 and sol.kkt["dual"] < 1e-6
    L = variational.KeplerPolar()
    assert np.abs(sol.q[0] - [1.0, 0.0]).max() == 0 and sol.q[-1, 0] == 2.0
    # 2.8 and 2.9: the discrete momenta at the ends are the continuous ones of the circular orbits
    assert np.allclose(sol.p[0], L.momentum([1, 0], [0, 1]), rtol=0, atol=1e-12)
    assert np.allclose(sol.p[-1], L.momentum(sol.q[-1], [0, 8**-0.5]), rtol=0, atol=1e-12)
    # forced Noether: the change of the angular momentum p_phi is the summed discrete control
    # torque f^- + f^+ = h r_mid u (midpoint), step by step and in total
    r_mid = 0.5 * (sol.q[1:, 0] + sol.q[:-1, 0])
    impulse = prob.h * r_mid * sol.u[:, 0, 0]
    assert abs((sol.p[-1, 1] - sol.p[0, 1]) - impulse.sum()) <= 1e-10 * abs(sol.p[-1, 1] - sol.p[0, 1])
    assert np.abs(np.diff(sol.p[:, 1]) - impulse).max() <= 1e-10 * np.abs(impulse).max()
    # the solution is a true discrete trajectory: the integrator driven by sol.u reproduces it
    vi = variational.VariationalIntegrator(L, prob.h, "midpoint", variational.PolarThrust())
    Q, P = vi.simulate(sol.q[0], sol.p[0], prob.N, sol.u)
    assert np.abs(Q - sol.q).max() < 1e-8
    # reconstructions: at the knots and samples they give the discrete values
    q, qd = sol.state(sol.t)
    assert np.allclose(q, sol.q, atol=1e-14) and np.allclose(qd, sol.qd, atol=1e-13)
    assert np.allclose(sol.control(sol.u_times.ravel()), sol.u.reshape(-1, 1), atol=1e-15)


def test_orbit_transfer_cost_converges_at_order_2(orbit_solutions):
    Ns = sorted(orbit_solutions)
    J = np.array([orbit_solutions[N].cost for N in Ns])
    h = np.array([orbit_solutions[N].t[1] for N in Ns])
    diffs = np.abs(np.diff(J))
    assert np.all(diffs[1:] < diffs[:-1])
    assert abs(slope(h[:-1], diffs) - 2.0) < 0.15                # N = 25 is not yet asymptotic
    assert abs(np.log2(diffs[-2] / diffs[-1]) - 2.0) < 0.05      # the finest pair: order 1.99


def test_orbit_transfer_replay_reaches_the_target_orbit_at_order_2(orbit_solutions):
    """A tight DOP853 of the continuous Kepler equations under the reconstructed control lands on
    the circular orbit r = 2 with an error O(h^2)."""
    Ns = (25, 50, 100, 200)
    errors = [dmoc.orbit_replay_miss(orbit_solutions[N]) for N in Ns]
    hs = [orbit_solutions[N].t[1] for N in Ns]
    assert errors[-1] < 2e-4
    assert abs(slope(hs, errors) - 2.0) < 0.15


def test_snopt_and_trapezoid_agree(orbit_solutions):
    sn = dmoc.orbit_transfer(50).solve("snopt")
    assert sn.success and sn.iterations is None and sn.kkt["primal"] < 1e-10
    assert abs(sn.cost - orbit_solutions[50].cost) < 1e-8 * orbit_solutions[50].cost
    tz = {N: dmoc.orbit_transfer(N, method="trapezoid").solve() for N in (50, 100, 200)}
    assert all(s.success for s in tz.values()) and tz[100].u.shape == (100, 2, 1)
    d1, d2 = tz[50].cost - tz[100].cost, tz[100].cost - tz[200].cost
    assert abs(np.log2(d1 / d2) - 2.0) < 0.1                      # order 2 too, another constant
    mid = {N: orbit_solutions[N].cost for N in (200, 400)}
    limit_mid, limit_tz = (4 * mid[400] - mid[200]) / 3, (4 * tz[200].cost - tz[100].cost) / 3
    assert abs(limit_tz - limit_mid) < 1e-5 * limit_mid           # the same continuous optimum


def _direct_collocation(knots):
    from screwkit.drake import direct_collocation

    res = direct_collocation(dmoc.two_link_chain(), knots, 1.0, np.zeros(2), np.zeros(2), [0.5, -0.5], np.zeros(2),
                             gravity=dmoc.TWO_LINK_GRAVITY)
    assert res.success
    return res.cost, res.variables


def test_two_link_agrees_with_direct_collocation_and_is_as_accurate_per_variable():
    dm = {N: dmoc.two_link(N).solve() for N in (20, 40, 80, 160)}
    assert all(s.success for s in dm.values())
    reference = (4 * dm[160].cost - dm[80].cost) / 3                  # Richardson, order 2
    dc = {K: _direct_collocation(K) for K in (11, 21, 41, 81)}
    assert abs(dc[21][0] - 9.0238) < 1e-4                             # FIELD-NOTES: Drake's own figure
    assert abs(dm[160].cost - dc[81][0]) < 0.01 * dc[81][0]           # within 1% at fine N (it is 0.02%)
    # error against the reference as a function of the number of decision variables, both of
    # order 2 in h. Counted as Drake counts them (prog.num_vars(): DirectCollocation's K - 1 time
    # steps included, though fixed), DMOC's line lies below DirectCollocation's; counting only the
    # free variables (DMOC without q_0, q_N; DirectCollocation without its steps and end states)
    # the two are level: within 25%, DMOC ahead at the finest size
    Ns, Ks = (20, 40, 80), (11, 21, 41, 81)
    e_dm = np.array([abs(dm[N].cost - reference) for N in Ns])
    e_dc = np.array([abs(dc[K][0] - reference) for K in Ks])
    raw_dm = np.array([dmoc.two_link(N).transcription.num_variables for N in Ns], float)
    raw_dc = np.array([dc[K][1] for K in Ks], float)
    free_dm, free_dc = raw_dm - 4, raw_dc - (np.array(Ks) - 1) - 8
    assert abs(slope(raw_dm, e_dm) + 2) < 0.15 and abs(slope(raw_dc, e_dc) + 2) < 0.2
    line = np.polyfit(np.log(raw_dc), np.log(e_dc), 1)
    assert np.all(e_dm < np.exp(np.polyval(line, np.log(raw_dm))))
    line = np.polyfit(np.log(free_dc), np.log(e_dc), 1)
    ratio = e_dm / np.exp(np.polyval(line, np.log(free_dm)))
    assert np.all(ratio < 1.25) and ratio[-1] < 1.0


@pytest.fixture(scope="module")
def puma_solutions():
    return {N: (dmoc.puma560_point_to_point(N), dmoc.puma560_point_to_point(N).solve()) for N in (100, 200, 400)}


def test_puma_point_to_point_respects_the_bounds(puma_solutions):
    prob, sol = puma_solutions[100]
    assert sol.success and sol.kkt["primal"] < 1e-9 and sol.kkt["dual"] < 1e-6 and sol.kkt["bounds"] < 1e-6
    limit = np.asarray(dmoc.PUMA560_TORQUE_LIMITS)
    assert np.all(np.abs(sol.u) <= limit * (1 + 1e-7))
    assert np.any(np.abs(sol.u) >= limit * (1 - 1e-6))              # and some are active
    chain = dmoc.puma560_chain()
    assert np.all(sol.q >= chain.lower - 1e-7) and np.all(sol.q <= chain.upper + 1e-7)
    assert np.abs(sol.q[-1] - prob.qT).max() < 1e-14 and np.abs(sol.qd[[0, -1]]).max() < 1e-9


def test_puma_replay_in_drake_reaches_the_goal(puma_solutions):
    """Drake's simulator (RK3, error-controlled) replays the optimal torques open loop from rest:
    the final error shrinks as O(h^2) and is below 1e-3 rad at N = 400."""
    from screwkit.drake import simulate

    chain = dmoc.puma560_chain()
    errors, hs = [], []
    for N, (prob, sol) in sorted(puma_solutions.items()):
        Q, QD, _ = simulate(chain, sol.controller(), np.zeros(6), np.zeros(6), [0.0, prob.T], accuracy=1e-10,
                            max_step=1e-3)
        errors.append(np.abs(Q[-1] - prob.qT).max())
        hs.append(prob.h)
    assert errors[-1] < 1e-3
    assert abs(slope(hs, errors) - 2.0) < 0.2


def test_free_final_time_is_optimal_in_T():
    """With T free and the objective int u^T u + rho T, the optimum T* is a minimum over T: the
    fixed-time problems at T* reproduce its cost, and those at T* (1 +- 3%) cost more."""
    rho, chain = 2.0, dmoc.two_link_chain()

    def problem(T, **kw):
        return dmoc.Problem(chain, 50, T, np.zeros(2), np.zeros(2), [0.5, -0.5], np.zeros(2),
                            gravity=dmoc.TWO_LINK_GRAVITY, **kw)

    free = problem(1.0, free_time=True, time_weight=rho, T_bounds=(0.3, 3.0)).solve()
    T = free.t[-1]
    assert free.success and free.kkt["primal"] < 1e-10 and free.kkt["dual"] < 1e-6
    assert 0.3 < T < 3.0 and abs(T - 1.0) > 1e-3                    # it moved, and not onto a bound
    assert abs(free.u_times[-1, 0] - (T - T / 100)) < 1e-12          # sample times on the optimal grid
    at = problem(T).solve()
    assert abs(at.cost + rho * T - free.cost) < 1e-6 * free.cost
    assert np.abs(at.q - free.q).max() < 1e-4
    for f in (0.97, 1.03):
        assert problem(T * f).solve().cost + rho * T * f > free.cost * (1 + 1e-3)


def test_velocity_bounds_bind_and_cost_more():
    free = dmoc.two_link(40).solve()
    vmax = 0.8 * np.abs(np.diff(free.q, axis=0)).max() / free.t[1]
    prob = dmoc.Problem(dmoc.two_link_chain(), 40, 1.0, np.zeros(2), np.zeros(2), [0.5, -0.5], np.zeros(2),
                        gravity=dmoc.TWO_LINK_GRAVITY, bounds={"v": (-vmax, vmax)})
    sol = prob.solve()
    assert sol.success and sol.kkt["primal"] < 1e-10 and sol.kkt["dual"] < 1e-6 and sol.kkt["bounds"] < 1e-7
    with pytest.raises(ValueError, match="no velocity bounds"):
        prob.solve("newton")
    v = np.abs(np.diff(sol.q, axis=0)).max() / sol.t[1]
    assert v <= vmax * (1 + 1e-7) and v >= vmax * (1 - 1e-6)
    assert sol.cost > free.cost * (1 + 1e-3)


def test_bad_input_is_refused():
    L, F = variational.KeplerPolar(), variational.PolarThrust()
    args = (L, 10, 5.0, [1, 0], [0, 1], [2, np.nan], [0, 0.35])
    with pytest.raises(ValueError, match="method"):
        dmoc.Problem(*args, force=F, method="lobatto3")
    with pytest.raises(ValueError, match="N must"):
        dmoc.Problem(L, 0, 5.0, *args[3:], force=F)
    with pytest.raises(ValueError, match="T must"):
        dmoc.Problem(L, 10, -1.0, *args[3:], force=F)
    with pytest.raises(ValueError, match="q0 must"):
        dmoc.Problem(L, 10, 5.0, [1, 0, 0], *args[4:], force=F)
    with pytest.raises(ValueError, match="qd0 must be finite"):
        dmoc.Problem(L, 10, 5.0, [1, 0], [np.nan, 1], *args[5:], force=F)
    with pytest.raises(ValueError, match="unknown bounds"):
        dmoc.Problem(*args, force=F, bounds={"torque": (-1, 1)})
    with pytest.raises(ValueError, match="lower <= upper"):
        dmoc.Problem(*args, force=F, bounds={"u": (1, -1)})
    with pytest.raises(ValueError, match="violates the q bounds"):
        dmoc.Problem(*args, force=F, bounds={"q": ([1.5, -10], [3, 10])})
    with pytest.raises(ValueError, match="effort"):
        dmoc.Problem(*args, force=F, effort=[-1.0])
    with pytest.raises(ValueError, match="system"):
        dmoc.Problem("kepler", *args[1:], force=F)
    with pytest.raises(ValueError, match="solver"):
        dmoc.Problem(*args, force=F).solve("cplex")
    with pytest.raises(ValueError, match="options"):
        dmoc.Problem(*args, force=F).solve("newton", options={"tol": 1})
    with pytest.raises(ValueError, match="free_time"):
        dmoc.Problem(*args, force=F, time_weight=1.0)
    with pytest.raises(ValueError, match="T_bounds"):
        dmoc.Problem(*args, force=F, free_time=True, T_bounds=(6.0, 9.0))
    with pytest.raises(ValueError, match="time_weight"):
        dmoc.Problem(*args, force=F, free_time=True, time_weight=-1.0)
    with pytest.raises(ValueError, match="free final time"):
        dmoc.Problem(*args, force=F, free_time=True, bounds={"v": (-1, 1)})
    with pytest.raises(ValueError, match="take more steps"):
        dmoc.two_link(1)
    prob = dmoc.Problem(*args, force=F)
    q, u = prob.initial_guess()
    with pytest.raises(ValueError, match="initial_guess must be"):
        prob.solve(initial_guess=(q, u.reshape(1, 10, 1)))
    with pytest.raises(ValueError, match="finite"):
        prob.solve(initial_guess=(np.where(q == q[3], np.nan, q), u))
    vi = variational.VariationalIntegrator(L, 0.1, "lobatto3", F)
    with pytest.raises(ValueError, match="midpoint or trapezoid"):
        dmoc.Transcription(vi, 5, [0, 1], [0, 1])
    tr = dmoc.Transcription(variational.VariationalIntegrator(L, 0.1, "midpoint", F), 5, [0, 1], [0, 1])
    with pytest.raises(ValueError, match="e_begin"):
        tr.block(3, 3)
    with pytest.raises(ValueError, match="x"):
        tr.evaluate(tr.block(0, 6), np.zeros(3))
    with pytest.raises(ValueError, match="radius"):
        tr.evaluate(tr.block(0, 6), np.zeros(tr.shape(tr.block(0, 6))[1]))


def test_effort_weights_are_the_quadrature():
    prob = dmoc.orbit_transfer(20, method="trapezoid")
    w = prob.weights.reshape(20, 2)
    assert np.allclose(w, prob.h / 2) and abs(w.sum() - prob.T) < 1e-12
    weighted = dmoc.two_link(10, method="midpoint")
    R = dmoc.Problem(weighted.system, 10, 1.0, np.zeros(2), np.zeros(2), [0.5, -0.5], np.zeros(2), effort=[1.0, 4.0])
    assert np.allclose(R.weights.reshape(10, 2), [[0.1, 0.4]] * 10)
