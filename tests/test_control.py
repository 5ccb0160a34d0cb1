"""screwkit.control: Selig & Wu's path-following law (eq. 35) against an independent evaluation of
the formula, in closed loop in Drake's simulator (PUMA 560 and a general 6R, a Bishop motion on a
spline and a Frenet motion on a helix): the velocity error decays at the rate lambda, the pose
converges with the pose term, a +-10% payload keeps the error bounded; screwkit's own RK4 closed
loop agrees with Drake's; computed-torque tracking of the IK-derived joint trajectory; the quintic
joint trajectories."""

import functools

import numpy as np
import pytest

import screwkit as sk
from screwkit import control, dynamics, ik, lie, motion, robots
from screwkit import drake as skd

ARMS = ["puma560", "general_6r"]


# ------------------------------------------------------------------------------------------------
# the paths: both reachable and away from singularities (smallest singular value of J_s > 0.1)


def spline_bishop():
    base = 0.1 * np.array([[-2, 0, 0], [-1, 0.4, 0.2], [0, 0.6, 0.3], [1, 0.4, 0.1], [2, 0, 0]])
    R = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    curve = motion.cubic_spline(np.array([0.3, -0.4, -0.3]) + base @ R.T, np.arange(5.0))
    return curve, motion.BishopMotion(curve)


def helix_frenet():
    curve = motion.Helix(0.45, 0.05, 0.0, 4.0)  # about the base z axis: joint 1 does most of the turning
    return curve, motion.FrenetMotion(curve)


MOTIONS = {"bishop_spline": spline_bishop, "frenet_helix": helix_frenet}
KNOTS = np.linspace(0.0, 4.0, 81)


@functools.lru_cache(maxsize=None)
def setup(arm, path):
    """(chain, motion, curve, q_start, joint trajectory): of the IK branches at t = 0, the one whose
    closed-form joint path stays farthest from singularities."""
    chain = robots.get(arm)
    curve, mo = MOTIONS[path]()
    best = None
    for q0 in ik.solve(chain, mo.sample([0.0])[0][0], limits=False):
        try:
            tr = control.JointTrajectory.from_motion(chain, mo, KNOTS, q0)
        except ValueError:
            continue
        sigma = min(np.linalg.svd(chain.jacobian_space(q), compute_uv=False)[-1] for q in tr.sample(KNOTS)[0])
        if best is None or sigma > best[0]:
            best = (sigma, q0, tr)
    assert best is not None and best[0] > 0.1, (arm, path, best and best[0])
    return chain, mo, curve, best[1], best[2]


def start_state(chain, mo, q0, dq=0.01, dqd=0.05):
    """A start off the path: joint offsets dq (a pose error) and dqd (a velocity error)."""
    qd0 = np.linalg.solve(chain.jacobian_space(q0), mo.sample([0.0])[1][0])
    signs = np.array([1.0, -1.0, 1.0, 1.0, -1.0, 1.0])
    return q0 + dq * signs, qd0 + dqd * signs[::-1]


def pose_errors(chain, mo, ts, Q):
    """(position error (m), rotation angle (rad)) of fk(q(t)) against the motion's g(t)."""
    G = mo.sample(ts)[0]
    pos, rot = [], []
    for g, q in zip(G, Q):
        T = chain.fk(q)
        pos.append(np.linalg.norm(T[:3, 3] - g[:3, 3]))
        rot.append(np.linalg.norm(lie.log_so3(g[:3, :3].T @ T[:3, :3])))
    return np.array(pos), np.array(rot)


def puma_kinematics():
    """The PUMA 560's kinematics without inertias."""
    return sk.Chain.from_dh([0, 0.4318, 0.0203, 0, 0, 0], [np.pi / 2, 0, -np.pi / 2, np.pi / 2, -np.pi / 2, 0],
                            [0, 0, 0.15005, 0.4318, 0, 0])


def bracket(a, b):
    w1, v1, w2, v2 = a[:3], a[3:], b[:3], b[3:]
    return np.r_[np.cross(w1, w2), np.cross(w1, v2) - np.cross(w2, v1)]


# ------------------------------------------------------------------------------------------------
# the law itself


@pytest.mark.parametrize("arm", ARMS)
def test_torque_is_equation_35(arm):
    """k_pose = 0, no gravity, no damping: tau = B qd qd - A Gamma qd qd + A W q' + lam A (W q - qd),
    with A, B from the dynamics, W = J_s^-1 (the wrenches W_i of eq. 22) and Gamma qd qd =
    W sum_{j<k} qd_j qd_k [s_j, s_k] (eq. 27), evaluated here in numpy."""
    chain, mo, _, q0, tr = setup(arm, "bishop_spline")
    model0 = dynamics.Dynamics(chain, gravity=(0.0, 0.0, 0.0))
    model = dynamics.Dynamics(chain)
    rng = np.random.default_rng(7)
    for lam in (0.0, 3.0):
        c0 = control.PathFollowingController(model0, mo, lam)
        cg = control.PathFollowingController(model, mo, lam)
        for t in rng.uniform(0.0, 4.0, 5):
            q = tr.sample([t])[0][0] + rng.normal(scale=0.05, size=6)
            qd = rng.normal(size=6)
            _, qdes, qdes_dot = (a[0] for a in mo.sample([t]))
            S = chain.screws(q)
            W = np.linalg.inv(S.T)
            A = model0.mass_matrix(q)
            B = model0.coriolis_coefficients(q)
            Jdot_qd = sum(qd[j] * qd[k] * bracket(S[j], S[k]) for j in range(6) for k in range(j + 1, 6))
            tau35 = (np.einsum("ijk,j,k->i", B, qd, qd) - A @ (W @ Jdot_qd) + A @ (W @ qdes_dot)
                     + lam * A @ (W @ qdes - qd))
            got = c0.torque(t, q, qd)
            assert np.abs(got - tau35).max() <= 1e-9 * (1 + np.abs(tau35).max())
            # gravity compensation adds -tau_g
            assert np.allclose(cg.torque(t, q, qd) - got, -model.gravity_forces(q), rtol=0, atol=1e-9)
            # the reported errors: q - z with z = J_s qd, and the pose error zeta with exp(zeta) = g T^-1
            v, r, zeta = c0.errors(t, q, qd)
            assert np.allclose(v, qdes - S.T @ qd, atol=1e-12) and np.array_equal(v, r)
            assert np.allclose(lie.exp_se3(zeta), mo.sample([t])[0][0] @ np.linalg.inv(chain.fk(q)), atol=1e-12)


# ------------------------------------------------------------------------------------------------
# closed loop in Drake


def fitted_rate(ts, e, floor=1e-9):
    """Decay rate of |e(t)|: the slope of log|e| over the samples above floor (least squares)."""
    keep = e > floor
    return -np.polyfit(ts[keep], np.log(e[keep]), 1)[0], keep.sum()


@pytest.mark.parametrize("path", list(MOTIONS))
@pytest.mark.parametrize("arm", ARMS)
def test_drake_velocity_error_decays_at_lambda(arm, path):
    chain, mo, _, q0, _ = setup(arm, path)
    model = dynamics.Dynamics(chain)
    q, qd = start_state(chain, mo, q0)
    for lam in (4.0, 8.0):
        c = control.PathFollowingController(model, mo, lam)
        ts = np.linspace(0.0, 7.0 / lam, 36)  # |e| falls by e^-7
        Q, QD, _ = skd.simulate(chain, c, q, qd, ts, accuracy=1e-10)
        e = np.array([np.linalg.norm(c.errors(t, a, b)[0]) for t, a, b in zip(ts, Q, QD)])
        rate, used = fitted_rate(ts, e)
        assert used >= 30 and abs(rate - lam) <= 0.1 * lam, (lam, rate, used)
        assert e[-1] < 2e-3 * e[0]


@pytest.mark.parametrize("path", list(MOTIONS))
@pytest.mark.parametrize("arm", ARMS)
def test_drake_pose_converges_with_pose_term(arm, path):
    chain, mo, _, q0, _ = setup(arm, path)
    c = control.PathFollowingController(dynamics.Dynamics(chain), mo, 10.0, k_pose=5.0)
    q, qd = start_state(chain, mo, q0, dq=0.02, dqd=0.1)
    ts = np.linspace(0.0, 4.0, 81)
    Q, QD, TAU = skd.simulate(chain, c, q, qd, ts, accuracy=1e-10)
    pos, rot = pose_errors(chain, mo, ts, Q)
    assert pos[0] > 5e-3 and rot[0] > 5e-3  # a real initial pose error
    after = ts >= 2.5
    assert pos[after].max() < 1e-4 and rot[after].max() < 1e-4, (pos[after].max(), rot[after].max())
    assert np.all(np.isfinite(TAU))
    # the reference error z_ref - z (z_ref = q + k zeta, its derivative by dexp_zeta^-1) decays at
    # exactly lambda: an approximate zeta' (e.g. 0, or q - z) would break this, not the pose test
    ts = np.linspace(0.0, 0.7, 36)
    Q, QD, _ = skd.simulate(chain, c, q, qd, ts, accuracy=1e-11)
    e = np.array([np.linalg.norm(c.errors(t, a, b)[1]) for t, a, b in zip(ts, Q, QD)])
    rate, used = fitted_rate(ts, e)
    assert used >= 30 and abs(rate - 10.0) <= 0.01 * 10.0, (rate, used)


@pytest.mark.parametrize("scale", [0.9, 1.1])
@pytest.mark.parametrize("arm", ARMS)
def test_drake_payload_mismatch_stays_bounded(arm, scale):
    """The plant's last link (the payload) 10% lighter or heavier than the controller's model: a
    steady error ~ (A^-1 delta tau) / (lam k_pose), bounded (measured here: PUMA 0.2 mm / 5 mrad,
    the general 6R, whose last link weighs 2.2 kg, 7 mm / 17 mrad)."""
    chain, mo, _, q0, _ = setup(arm, "bishop_spline")
    m, coms, inertias = (np.array(x, dtype=float) for x in (chain.masses, chain.coms, chain.inertias))
    m[-1] *= scale
    inertias[-1] *= scale
    plant_chain = chain.with_inertias(m, coms, inertias)
    c = control.PathFollowingController(dynamics.Dynamics(chain), mo, 20.0, k_pose=10.0)
    q, qd = start_state(chain, mo, q0)
    ts = np.linspace(0.0, 4.0, 81)
    Q, _, _ = skd.simulate(plant_chain, c, q, qd, ts, accuracy=1e-9)
    pos, rot = pose_errors(chain, mo, ts, Q)
    after = ts >= 1.5
    assert pos[after].max() < 2e-2 and rot[after].max() < 5e-2, (pos[after].max(), rot[after].max())
    # bounded, not growing: the last second is no worse than the second before it
    for e in (pos, rot):
        assert e[ts >= 3.0].max() <= 1.5 * e[(ts >= 2.0) & (ts < 3.0)].max() + 1e-6
    # and it is a real mismatch: the error is larger than with the exact model
    Qx, _, _ = skd.simulate(chain, c, q, qd, ts, accuracy=1e-9)
    assert pos[after].max() > 10 * pose_errors(chain, mo, ts, Qx)[0][after].max()


@pytest.mark.parametrize("path", list(MOTIONS))
@pytest.mark.parametrize("arm", ARMS)
def test_screwkit_closed_loop_agrees_with_drake(arm, path):
    """The same closed loop on screwkit's forward dynamics (RK4, steps landing on the spline knots)
    and in Drake (RK3, error control at 1e-10)."""
    chain, mo, _, q0, _ = setup(arm, path)
    model = dynamics.Dynamics(chain)
    c = control.PathFollowingController(model, mo, 8.0, k_pose=4.0)
    q, qd = start_state(chain, mo, q0)
    ts = np.linspace(0.0, 4.0, 41)
    Qs, QDs, TAUs = control.simulate(model, c, q, qd, ts, dt=1e-3)
    Qd, QDd, TAUd = skd.simulate(chain, c, q, qd, ts, accuracy=1e-10)
    assert np.abs(Qs - Qd).max() < 1e-8 and np.abs(QDs - QDd).max() < 1e-7
    assert np.abs(TAUs - TAUd).max() < 1e-6 * (1 + np.abs(TAUd).max())


def test_computed_torque_tracks_the_ik_trajectory():
    chain, mo, _, q0, tr = setup("puma560", "bishop_spline")
    model = dynamics.Dynamics(chain)
    c = control.ComputedTorqueController(model, tr, kp=100.0, kd=20.0)
    q, qd = start_state(chain, mo, q0)
    ts = np.linspace(0.0, 4.0, 81)
    Qs, QDs, _ = control.simulate(model, c, q, qd, ts, dt=1e-3)
    Qd, _, _ = skd.simulate(chain, c, q, qd, ts, accuracy=1e-10)
    assert np.abs(Qs - Qd).max() < 1e-8
    Qref = tr.sample(ts)[0]
    after = ts >= 2.0
    assert np.abs(Qd - Qref)[after].max() < 1e-6  # e'' + 20 e' + 100 e = 0: e ~ t e^-10t
    pos, rot = pose_errors(chain, mo, ts, Qd)
    assert pos[after].max() < 1e-6 and rot[after].max() < 1e-5  # the quintic joint path vs the motion


# ------------------------------------------------------------------------------------------------
# joint trajectories


def test_quintic_hermite_is_exact_on_quintics_and_c2():
    rng = np.random.default_rng(3)
    coef = rng.normal(size=(6, 3))  # a quintic per joint, 3 joints
    P = np.polynomial.polynomial
    t = np.array([0.0, 0.4, 1.1, 2.0])
    vals = [np.array([P.polyval(t, P.polyder(coef[:, j], d)) for j in range(3)]).T for d in range(3)]
    tr = control.JointTrajectory(t, *vals)
    ts = np.linspace(0.0, 2.0, 57)
    got = tr.sample(ts)
    for d in range(3):
        want = np.array([P.polyval(ts, P.polyder(coef[:, j], d)) for j in range(3)]).T
        assert np.allclose(got[d], want, rtol=0, atol=1e-11 * (1 + np.abs(want).max()))
    # random knot data: C2 at the inner knots, the knot values at the ends, nothing outside
    Qk, QDk, QDDk = rng.normal(size=(4, 2)), rng.normal(size=(4, 2)), rng.normal(size=(4, 2))
    tr = control.JointTrajectory(t, Qk, QDk, QDDk)
    for tk in t[1:-1]:
        left, right = tr.sample([tk - 1e-9]), tr.sample([tk + 1e-9])
        for d in range(3):
            assert np.allclose(left[d], right[d], atol=1e-6)
    q, qd, qdd = tr.sample(t)
    assert np.allclose(q, Qk, atol=1e-14) and np.allclose(qd, QDk, atol=1e-13) and np.allclose(qdd, QDDk, atol=1e-12)
    for bad in (-1.0, 2.5):
        with pytest.raises(ValueError, match="outside"):
            tr.sample([bad])
    with pytest.raises(ValueError, match="NaN"):
        tr.sample([np.nan])


def test_trajectory_from_motion():
    chain, mo, _, q0, tr = setup("general_6r", "frenet_helix")
    G, qs, qdots = mo.sample(KNOTS)
    Q, QD, QDD = tr.sample(KNOTS)
    assert np.allclose(Q[0], q0)
    for g, q, qd, s in zip(G, Q, QD, qs):
        assert np.abs(chain.fk(q) - g).max() < 1e-10
        assert np.allclose(chain.jacobian_space(q) @ qd, s, atol=1e-10)
    assert np.abs(np.diff(Q, axis=0)).max() < 0.2  # one continuous branch
    # qdd: the derivative of J_s qd is q'
    k = 40
    Jdot = chain.jacobian_dot(Q[k], QD[k])
    assert np.allclose(chain.jacobian_space(Q[k]) @ QDD[k] + Jdot @ QD[k], qdots[k], atol=1e-9)


def test_bad_input():
    chain, mo, _, q0, tr = setup("puma560", "bishop_spline")
    model = dynamics.Dynamics(chain)
    with pytest.raises(ValueError, match="6-joint"):
        seven = sk.Chain.from_dh(np.zeros(7), np.full(7, 0.5), np.full(7, 0.2))
        control.PathFollowingController(dynamics.Dynamics(seven), mo, 1.0)
    with pytest.raises(ValueError, match="lambda"):
        control.PathFollowingController(model, mo, -1.0)
    c = control.PathFollowingController(model, mo, 5.0)
    with pytest.raises(ValueError, match="singular"):
        c.torque(0.0, np.zeros(6), np.zeros(6))  # PUMA at q = 0: wrist singular (theta5 = 0)
    with pytest.raises(ValueError, match="q"):
        c.torque(0.0, np.zeros(5), np.zeros(6))
    with pytest.raises(ValueError, match="NaN"):
        c.torque(0.0, np.full(6, np.nan), np.zeros(6))
    with pytest.raises(ValueError, match="increasing"):
        control.JointTrajectory([0.0, 0.0], np.zeros((2, 1)), np.zeros((2, 1)), np.zeros((2, 1)))
    with pytest.raises(ValueError, match="unreachable"):
        far = motion.FrenetMotion(motion.Helix(3.0, 0.1, 0.0, 1.0))
        control.JointTrajectory.from_motion(chain, far, [0.0, 0.5], q0)
    with pytest.raises(ValueError, match="increasing"):
        control.simulate(model, c, q0, np.zeros(6), [0.0, 1.0, 0.5])
    with pytest.raises(ValueError, match="joints"):
        control.ComputedTorqueController(model, control.JointTrajectory([0, 1], np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((2, 2))), 1.0, 1.0)
    with pytest.raises(ValueError, match="increasing"):
        skd.simulate(chain, c, q0, np.zeros(6), [0.0, 0.0])
    with pytest.raises(ValueError, match="t must be finite"):
        c.torque(np.nan, q0, np.zeros(6))
    with pytest.raises(ValueError, match="outside"):  # past the end of the path
        c.torque(mo.t_end + 0.5, q0, np.zeros(6))
    with pytest.raises(ValueError, match="no mass"):
        control.PathFollowingController(dynamics.Dynamics(puma_kinematics()), mo, 1.0)
    with pytest.raises(ValueError, match="no mass"):
        control.ComputedTorqueController(dynamics.Dynamics(puma_kinematics()), tr, 1.0, 1.0)
    with pytest.raises(ValueError, match="1e8 steps"):  # not one giant step, not hours of RK4
        control.simulate(model, c, q0, np.zeros(6), [0.0, 1.0], dt=1e-300)
    ctc = control.ComputedTorqueController(model, tr, 1.0, 1.0)
    with pytest.raises(ValueError, match="outside"):
        ctc.torque(tr.knots[-1] + 1.0, q0, np.zeros(6))
