"""screwkit.drake: chains against Drake's MultibodyPlant (an independent multibody implementation).

For every catalogue robot and a few random chains (prismatic joints, random link frames, base and
tool offsets) the chain is turned into a plant (plant_from_chain) and at 200 seeded random states
the PoE kinematics are compared with Drake's: poses, space and body Jacobians, point velocities and
accelerations, and the Jacobian derivative (via Drake's bias accelerations and, for the full
matrix, Drake's AutoDiffXd). Then chain -> plant -> chain round trips, plants with several chains,
URDF import, and the errors for paths Drake cannot express as a chain.

Frames: W = world = the chain's base, E = end-effector frame ("ee"). Drake's spatial velocity
V_ABp_E = [w; v] is the motion of frame B in frame A, v being the velocity of the point Bp fixed
in B, both expressed in E.
"""

import zlib

import numpy as np
import pytest

import screwkit as sk
from screwkit import robots
from screwkit.drake import chain_from_plant, chain_from_urdf, chain_joints, plant_from_chain

from pydrake.autodiffutils import ExtractGradient, ExtractValue, InitializeAutoDiff
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.multibody.parsing import Parser
from pydrake.multibody.tree import (BallRpyJoint, FixedOffsetFrame, JacobianWrtVariable, PrismaticJoint,
                                    RevoluteJoint, RotationalInertia, SpatialInertia, WeldJoint)
from pydrake.systems.framework import DiagramBuilder

from random_chains import N_STATES, pose, random_dh_chain, random_inertials, random_screw_chain, random_states

kV = JacobianWrtVariable.kV
RTOL = 1e-10


# ------------------------------------------------------------------------------------------------
# helpers


def close(got, want, tol=RTOL):
    """Scale-aware agreement: |got - want| <= tol (1 + |want|) elementwise."""
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    assert got.shape == want.shape, (got.shape, want.shape)
    err = np.abs(got - want)
    bound = tol * (1.0 + np.abs(want))
    assert np.all(err <= bound), f"max error {err.max():.3e} (max ratio {np.max(err / bound):.3g})"
    return err.max()


def hat(p):
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def inv(T):
    Ti = np.eye(4)
    Ti[:3, :3] = T[:3, :3].T
    Ti[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return Ti


EXTRA_CHAINS = {
    "screws_RPRRPR": lambda: random_screw_chain(1, "RPRRPR"),
    "screws_PRPRRRR_default_frames_massless": lambda: random_screw_chain(2, "PRPRRRR", True, True),
    "dh_modified_RRPRR": lambda: random_dh_chain(3, "RRPRR", "modified"),
    "dh_standard_PRRRRR": lambda: random_dh_chain(4, "PRRRRR", "standard"),
}
ROBOTS = list(robots.names())
CASES = [f"robot:{name}" for name in ROBOTS] + list(EXTRA_CHAINS)


def make_chain(case):
    if case.startswith("robot:"):
        return robots.get(case[len("robot:"):])
    return EXTRA_CHAINS[case]()


class Rig:
    """A chain, its plant and one reused plant context."""

    def __init__(self, case):
        self.case = case
        self.chain = make_chain(case)
        self.built = plant_from_chain(self.chain)
        self.plant, self.ee = self.built
        self.W = self.plant.world_frame()
        self.ctx = self.plant.CreateDefaultContext()
        self.states = random_states(self.chain, zlib.crc32(case.encode()))

    def set(self, q, qd=None):
        self.plant.SetPositions(self.ctx, q)
        if qd is not None:
            self.plant.SetVelocities(self.ctx, qd)

    def pose(self, frame):
        return self.plant.CalcRelativeTransform(self.ctx, self.W, frame).GetAsMatrix4()


_RIGS = {}


@pytest.fixture(params=CASES)
def rig(request):
    if request.param not in _RIGS:
        _RIGS[request.param] = Rig(request.param)
    return _RIGS[request.param]


# ------------------------------------------------------------------------------------------------
# kinematics against Drake, state by state


def test_catalogue_is_covered():
    assert len(ROBOTS) >= 8


def test_plant_layout(rig):
    chain, plant, built = rig.chain, rig.plant, rig.built
    n = chain.dof
    assert plant.num_positions() == plant.num_velocities() == plant.num_actuators() == n
    assert list(built.q_indices()) == list(range(n)) == list(built.v_indices())
    assert [j.type_name() for j in built.joints] == ["revolute" if t == "R" else "prismatic" for t in chain.joint_types]
    assert [j.name() for j in chain_joints(plant, rig.W, rig.ee)] == [j.name() for j in built.joints]
    assert np.array_equal(plant.GetPositionLowerLimits(), chain.lower)
    assert np.array_equal(plant.GetPositionUpperLimits(), chain.upper)
    for body, m, c, inertia in zip(built.bodies, chain.masses, chain.coms, chain.inertias):
        M = body.default_spatial_inertia()
        assert M.get_mass() == pytest.approx(m, rel=1e-14, abs=0)
        if m > 0:
            close(M.get_com(), c, 1e-14)
            close(M.Shift(M.get_com()).CalcRotationalInertia().CopyToFullMatrix3(), inertia, 1e-13)
    close(plant.gravity_field().gravity_vector(), [0.0, 0.0, -9.81], 0.0)


def test_fk_and_link_poses(rig):
    chain = rig.chain
    for q in rig.states[0]:
        rig.set(q)
        close(rig.pose(rig.ee), chain.fk(q))
        for T, body in zip(chain.link_poses(q), rig.built.bodies):
            close(rig.pose(body.body_frame()), T)


def test_jacobians(rig):
    """J_s: Drake's V_W(Bp)_W with Bp = the point of E at the world origin (p_EoWo_E = -R^T p).
    J_b: V_WE_E at E's origin (hat(V_b) = T^-1 dT: w_b = R^T w, v_b = R^T dp/dt)."""
    chain, plant, ctx, ee, W = rig.chain, rig.plant, rig.ctx, rig.ee, rig.W
    for q in rig.states[0]:
        rig.set(q)
        T = chain.fk(q)
        p_EoWo_E = -T[:3, :3].T @ T[:3, 3]
        Js = plant.CalcJacobianSpatialVelocity(ctx, kV, ee, p_EoWo_E, W, W)
        close(chain.jacobian_space(q), Js)
        # the same through the shift v_Wo = v_Eo - w x p_WoEo
        J_Eo = plant.CalcJacobianSpatialVelocity(ctx, kV, ee, np.zeros(3), W, W)
        close(chain.jacobian_space(q), np.vstack([J_Eo[:3], J_Eo[3:] + hat(T[:3, 3]) @ J_Eo[:3]]))
        close(chain.jacobian_body(q), plant.CalcJacobianSpatialVelocity(ctx, kV, ee, np.zeros(3), W, ee))
        close(chain.screws(q), Js.T)


def test_point_velocity_and_acceleration(rig):
    """Point p fixed in E: v = J_v(p) qd and a = J_v(p) qdd + Drake's bias acceleration a_bias(q, qd)."""
    chain, plant, ctx, ee, W = rig.chain, rig.plant, rig.ctx, rig.ee, rig.W
    for q, qd, qdd, p in zip(*rig.states):
        rig.set(q, qd)
        Jv = plant.CalcJacobianTranslationalVelocity(ctx, kV, ee, p, W, W)
        close(chain.point_velocity(q, qd, p), Jv @ qd)
        a_bias = plant.CalcBiasTranslationalAcceleration(ctx, kV, ee, p.reshape(3, 1), W, W)[:, 0]
        close(chain.point_acceleration(q, qd, qdd, p), a_bias + Jv @ qdd)
        # zero-p default: the end-effector origin
        close(chain.point_velocity(q, qd), plant.CalcJacobianTranslationalVelocity(
            ctx, kV, ee, np.zeros(3), W, W) @ qd)


def test_jacobian_dot_times_qd(rig):
    """J̇_s(q, qd) qd = dV_s/dt at qdd = 0, V_s = [w; v_o] the spatial twist, v_o(t) the velocity
    of the point of E *instantaneously* at the world origin Wo (a different material point at
    every instant). Derivation: the velocity field of E is v(x) = v_o + w x x. A material point
    P of E has a_P = d/dt(v_o + w x p_P) = dv_o/dt + dw/dt x p_P + w x v_P, so

      dv_o/dt = a_P - alpha x p_P - w x v_P            for any point P of E.

    P = Eo, with Drake's bias A = CalcBiasSpatialAcceleration(E, 0, W, W) = [alpha; a_Eo] at qdd = 0:
      J̇_s qd = [alpha;  a_Eo - alpha x p_Eo - w x v_Eo].
    P = the point of E at Wo (p_P = 0, v_P = v_o), bias of that point:
      J̇_s qd = [alpha;  a_P - w x v_o].
    So J̇_s qd is *not* the bias acceleration of the point at the origin: it lacks w x v_o."""
    chain, plant, ctx, ee, W = rig.chain, rig.plant, rig.ctx, rig.ee, rig.W
    for q, qd, _, _ in zip(*rig.states):
        rig.set(q, qd)
        T = chain.fk(q)
        p_E = T[:3, 3]
        got = chain.jacobian_dot(q, qd) @ qd
        Vs = chain.jacobian_space(q) @ qd
        w, v_o = Vs[:3], Vs[3:]
        A = plant.CalcBiasSpatialAcceleration(ctx, kV, ee, np.zeros(3), W, W)
        alpha, a_Eo = A.rotational(), A.translational()
        v_Eo = v_o + np.cross(w, p_E)
        close(got, np.r_[alpha, a_Eo - np.cross(alpha, p_E) - np.cross(w, v_Eo)])
        A0 = plant.CalcBiasSpatialAcceleration(ctx, kV, ee, -T[:3, :3].T @ p_E, W, W)
        close(got, np.r_[A0.rotational(), A0.translational() - np.cross(w, v_o)])
        # columns of J̇_s are the screw rates dS_j/dt
        close(chain.jacobian_dot(q, qd), chain.screw_rates(q, qd).T, 1e-14)


def test_jacobian_dot_full_matrix_autodiff(rig):
    """All of J̇_s(q, qd) = d/dt J_s(q + t qd) at t = 0, from Drake's AutoDiffXd plant (exact
    forward-mode derivative; 20 states, AutoDiffXd from Python is slow)."""
    chain = rig.chain
    plant_ad = rig.plant.ToAutoDiffXd()
    ctx = plant_ad.CreateDefaultContext()
    ee, W = plant_ad.GetFrameByName(rig.ee.name(), rig.built.model_instance), plant_ad.world_frame()
    for q, qd, _, _ in list(zip(*rig.states))[:20]:
        plant_ad.SetPositions(ctx, InitializeAutoDiff(q, qd.reshape(-1, 1)))
        X = plant_ad.CalcRelativeTransform(ctx, W, ee)
        p_E = X.translation()
        J = plant_ad.CalcJacobianSpatialVelocity(ctx, kV, ee, np.zeros(3), W, W)
        Js = np.vstack([J[:3], J[3:] + hat(p_E) @ J[:3]])
        close(ExtractValue(Js.reshape(-1)).reshape(Js.shape), chain.jacobian_space(q))
        close(ExtractGradient(Js.reshape(-1)).reshape(Js.shape), chain.jacobian_dot(q, qd))


# ------------------------------------------------------------------------------------------------
# plant -> chain


def assert_same_chain(a, b, tol=1e-12):
    assert a.dof == b.dof and a.joint_types == b.joint_types
    close(a.screws_home, b.screws_home, tol)
    close(a.home, b.home, tol)
    close(a.link_frames_home, b.link_frames_home, tol)
    close(a.masses, b.masses, tol)
    close(a.coms, b.coms, tol)
    close(a.inertias, b.inertias, tol)
    assert np.array_equal(a.lower, b.lower) and np.array_equal(a.upper, b.upper)


def test_round_trip(rig):
    chain = rig.chain
    back = chain_from_plant(rig.plant, rig.W, rig.ee)
    assert_same_chain(back, chain)
    assert back.name == chain.name or (not chain.name and back.name == "chain")
    for q in rig.states[0][:50]:
        close(back.fk(q), chain.fk(q))
        close(back.link_poses(q), chain.link_poses(q))
    # a context holding other positions: chain_from_plant still works at q = 0
    ctx = rig.plant.CreateDefaultContext()
    rig.plant.SetPositions(ctx, rig.states[0][0])
    assert_same_chain(chain_from_plant(rig.plant, rig.W, rig.ee, ctx), chain)


def test_sub_chain_between_links(rig):
    """Base and tip on intermediate bodies: the chain from link 1 to link n-1."""
    chain, plant, bodies = rig.chain, rig.plant, rig.built.bodies
    if chain.dof < 3:
        pytest.skip("needs three joints")
    sub = chain_from_plant(plant, bodies[0].body_frame(), bodies[-2].body_frame())
    assert sub.dof == chain.dof - 2 and sub.joint_types == chain.joint_types[1:-1]
    for q in rig.states[0][:50]:
        P = chain.link_poses(q)
        close(sub.fk(q[1:-1]), inv(P[0]) @ P[-2])


def test_several_chains_in_one_diagram():
    """Two chains in one plant of a diagram (finalize=False), the second on an offset frame."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    c1, c2 = random_screw_chain(11, "RRPR"), random_dh_chain(12, "RPRRR", "standard")
    X_WB = pose(np.random.default_rng(13), 1.0)
    base2 = plant.AddFrame(FixedOffsetFrame("base2", plant.world_frame(), RigidTransform(X_WB)))
    d1 = plant_from_chain(c1, plant=plant, name_prefix="a_", finalize=False)
    d2 = plant_from_chain(c2, plant=plant, name_prefix="b_", finalize=False, parent_frame=base2)
    with pytest.raises(ValueError):
        plant_from_chain(c1, plant=plant, name_prefix="a_", finalize=False)
    plant.Finalize()
    diagram = builder.Build()
    root = diagram.CreateDefaultContext()
    ctx = plant.GetMyMutableContextFromRoot(root)
    rng = np.random.default_rng(14)
    W = plant.world_frame()
    for _ in range(50):
        q1, q2 = rng.uniform(-1, 1, c1.dof), rng.uniform(-1, 1, c2.dof)
        d1.set_state(ctx, q1)
        d2.set_state(root, q2)  # a root (diagram) context works too
        assert np.array_equal(plant.GetPositions(ctx)[d1.q_indices()], q1)
        close(plant.CalcRelativeTransform(ctx, W, d1.ee_frame).GetAsMatrix4(), c1.fk(q1))
        close(plant.CalcRelativeTransform(ctx, W, d2.ee_frame).GetAsMatrix4(), X_WB @ c2.fk(q2))
        close(plant.CalcRelativeTransform(ctx, base2, d2.ee_frame).GetAsMatrix4(), c2.fk(q2))
    # back from the shared plant, with a root (diagram) context holding arbitrary positions
    assert_same_chain(chain_from_plant(plant, W, d1.ee_frame, root), c1)
    assert_same_chain(chain_from_plant(plant, base2, d2.ee_frame, ctx), c2)
    assert [j.position_start() for j in chain_joints(plant, base2, d2.ee_frame)] == list(d2.q_indices())
    # siblings: neither is downstream of the other
    with pytest.raises(ValueError, match="downstream"):
        chain_from_plant(plant, d1.ee_frame, d2.ee_frame)


def test_welds_reversed_joints_and_composite_inertia():
    """A hand-built plant: a weld in the middle with a welded side body (folded into the link's
    inertia), and a revolute joint declared child-to-parent (Drake allows reversed joints)."""
    plant = MultibodyPlant(0.0)
    rng = np.random.default_rng(21)
    W = plant.world_frame()

    def inertia():
        m, c, (I,) = random_inertials(rng, 1)
        return SpatialInertia.MakeFromCentralInertia(
            m[0], c[0], RotationalInertia(I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]))

    A, B, C, S, D = (plant.AddRigidBody(name, inertia()) for name in "ABCSD")

    def offset(name, body_or_frame):
        frame = body_or_frame if hasattr(body_or_frame, "body") else body_or_frame.body_frame()
        return plant.AddFrame(FixedOffsetFrame(name, frame, RigidTransform(pose(rng, 0.5))))

    plant.AddJoint(RevoluteJoint("jA", offset("fA", W), offset("mA", A), [0, 0, 1.0]))
    plant.AddJoint(WeldJoint("wB", offset("fB", A), offset("mB", B), RigidTransform(pose(rng, 0.3))))
    plant.AddJoint(WeldJoint("wS", offset("fS", B), offset("mS", S), RigidTransform(pose(rng, 0.3))))
    # reversed: parent is the outboard body C
    plant.AddJoint(RevoluteJoint("jC", offset("mC", C), offset("fC", B), [0.3, -0.4, 0.5]))
    jD = plant.AddJoint(PrismaticJoint("jD", offset("fD", C), offset("mD", D), [1.0, 2.0, -1.0]))
    jD.set_position_limits([-0.2], [0.4])
    tip = offset("tip", D)
    plant.Finalize()
    ctx = plant.CreateDefaultContext()
    chain = chain_from_plant(plant, W, tip)
    assert chain.joint_types == "RRP" and [j.name() for j in chain_joints(plant, W, tip)] == ["jA", "jC", "jD"]
    assert chain.lower[2] == -0.2 and chain.upper[2] == 0.4 and np.all(np.isinf(chain.lower[:2]))
    idx = [plant.GetJointByName(n).position_start() for n in ("jA", "jC", "jD")]
    for _ in range(100):
        q = rng.uniform(-np.pi, np.pi, 3)
        q[2] = rng.uniform(-0.2, 0.4)
        full = np.zeros(plant.num_positions())
        full[idx] = q
        plant.SetPositions(ctx, full)
        close(chain.fk(q), plant.CalcRelativeTransform(ctx, W, tip).GetAsMatrix4())
        poses = chain.link_poses(q)
        for T, body in zip(poses, (A, C, D)):  # link frames are the downstream bodies' frames
            close(T, plant.CalcRelativeTransform(ctx, W, body.body_frame()).GetAsMatrix4())
        qd = rng.uniform(-1, 1, 3)
        vfull = np.zeros(plant.num_velocities())
        vfull[idx] = qd
        plant.SetVelocities(ctx, vfull)
        J = plant.CalcJacobianSpatialVelocity(ctx, kV, tip, np.zeros(3), W, tip)[:, idx]
        close(chain.jacobian_body(q), J)
    # link 1 = A + B + S rigidly: spatial inertia about A's origin, in A, from Drake
    plant.SetPositions(ctx, np.zeros(plant.num_positions()))
    M = plant.CalcSpatialInertia(ctx, A.body_frame(), [A.index(), B.index(), S.index()])
    assert chain.masses[0] == pytest.approx(M.get_mass(), rel=1e-14)
    close(chain.coms[0], M.get_com(), 1e-13)
    close(chain.inertias[0], M.Shift(M.get_com()).CalcRotationalInertia().CopyToFullMatrix3(), 1e-12)
    # tip body -> base: not downstream
    with pytest.raises(ValueError, match="downstream"):
        chain_from_plant(plant, tip, W)


def test_bad_paths():
    chain = random_screw_chain(31, "RRR")
    built = plant_from_chain(chain, finalize=False)
    plant = built.plant
    with pytest.raises(ValueError, match="finalized"):
        chain_from_plant(plant, plant.world_frame(), built.ee_frame)
    free = plant.AddRigidBody("free", built.model_instance, SpatialInertia.SolidSphereWithMass(1.0, 0.1))
    ball = plant.AddRigidBody("ball", built.model_instance, SpatialInertia.SolidSphereWithMass(1.0, 0.1))
    plant.AddJoint(BallRpyJoint("ball_joint", built.bodies[-1].body_frame(), ball.body_frame()))
    plant.Finalize()
    W = plant.world_frame()
    with pytest.raises(ValueError, match="downstream"):
        chain_from_plant(plant, built.ee_frame, W)
    with pytest.raises(ValueError, match="downstream"):
        chain_from_plant(plant, built.bodies[2].body_frame(), built.bodies[0].body_frame())
    with pytest.raises(ValueError, match="quaternion_floating"):
        chain_from_plant(plant, W, free.body_frame())
    with pytest.raises(ValueError, match="ball_rpy"):
        chain_from_plant(plant, W, ball.body_frame())
    with pytest.raises(ValueError, match="no revolute or prismatic"):
        chain_from_plant(plant, built.bodies[2].body_frame(), built.ee_frame)  # same body
    with pytest.raises(ValueError, match="finalized"):
        plant_from_chain(chain, plant=plant)


def test_inertia_validation():
    """The chain accepts inertias a hair outside the triangle inequality that Drake's strict
    IsPhysicallyValid() rejects: built unchecked by default, ValueError with check_inertia=True.
    A massless link with non-zero inertia is refused by the Chain itself."""
    good = random_screw_chain(61, "RRP")
    inertias = good.inertias.copy()
    inertias[1] = np.diag([0.1, 0.1, 0.2 + 1e-10])
    kw = dict(link_frames=good.link_frames_home, masses=good.masses, coms=good.coms)
    edge = sk.Chain.from_screws(good.screws_home, good.home, "RRP", inertias=inertias, **kw)
    with pytest.raises(ValueError, match="link 2"):
        plant_from_chain(edge, check_inertia=True)
    plant, ee = plant_from_chain(edge)
    assert_same_chain(chain_from_plant(plant, plant.world_frame(), ee), edge, 1e-12)
    kw["masses"] = np.r_[good.masses[0], 0.0, good.masses[2]]
    with pytest.raises(ValueError, match="zero mass but a non-zero rotational inertia"):
        sk.Chain.from_screws(good.screws_home, good.home, "RRP", inertias=inertias, **kw)


# ------------------------------------------------------------------------------------------------
# URDF


def rpy(R):
    """URDF roll-pitch-yaw of R = Rz(y) Ry(p) Rx(r)."""
    return np.array([np.arctan2(R[2, 1], R[2, 2]), np.arcsin(np.clip(-R[2, 0], -1, 1)), np.arctan2(R[1, 0], R[0, 0])])


def rot_rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def vec(x):
    return " ".join(repr(float(v)) for v in x)


def urdf_text(name, links, joints):
    """links: [(name, mass, com (3,), inertia (3,3) about com in the link frame)];
    joints: [(name, type, parent, child, xyz, rpy, axis, lower, upper)]."""
    out = [f'<?xml version="1.0"?>\n<robot name="{name}">']
    for lname, m, com, inertia in links:
        out.append(f'  <link name="{lname}">')
        if m is not None:
            f = lambda x: repr(float(x))  # noqa: E731
            out.append(f'    <inertial><origin xyz="{vec(com)}" rpy="0 0 0"/><mass value="{f(m)}"/>'
                       f'<inertia ixx="{f(inertia[0, 0])}" ixy="{f(inertia[0, 1])}" ixz="{f(inertia[0, 2])}" '
                       f'iyy="{f(inertia[1, 1])}" iyz="{f(inertia[1, 2])}" izz="{f(inertia[2, 2])}"/></inertial>')
        out.append("  </link>")
    for jname, jtype, parent, child, xyz, rpy_, axis, lower, upper in joints:
        out.append(f'  <joint name="{jname}" type="{jtype}"><parent link="{parent}"/><child link="{child}"/>'
                   f'<origin xyz="{vec(xyz)}" rpy="{vec(rpy_)}"/>')
        if jtype != "fixed":
            out.append(f'    <axis xyz="{vec(axis)}"/>')
        if jtype in ("revolute", "prismatic"):
            out.append(f'    <limit lower="{float(lower)!r}" upper="{float(upper)!r}" effort="100" velocity="10"/>')
        out.append("  </joint>")
    out.append("</robot>\n")
    return "\n".join(out)


def urdf_from_chain(chain):
    """URDF of a chain. URDF link frames must be joint frames, so link i's URDF frame J_i has the
    orientation of L_i(0) and its origin on joint axis i; the inertial origin is the COM in J_i
    (same orientation as L_i, so the inertia tensor is the chain's). A fixed joint to "tool"
    carries the home pose. Finite limits are required (continuous joints otherwise)."""
    links, joints = [("base", None, None, None)], []
    T_prev = np.eye(4)
    for i, (s, T_L, t) in enumerate(zip(chain.screws_home, chain.link_frames_home, chain.joint_types)):
        w, v = s[:3], s[3:]
        T_J = T_L.copy()
        if t == "R":
            p0 = np.cross(w, v)
            T_J[:3, 3] = p0 + np.dot(w, T_L[:3, 3] - p0) * w
        axis = T_J[:3, :3].T @ (w if t == "R" else v)
        com = (inv(T_J) @ T_L @ np.r_[chain.coms[i], 1.0])[:3]
        links.append((f"l{i + 1}", chain.masses[i], com, chain.inertias[i]))
        X = inv(T_prev) @ T_J
        lo, hi = chain.lower[i], chain.upper[i]
        jtype = ("revolute" if t == "R" else "prismatic") if np.isfinite(lo) and np.isfinite(hi) else (
            "continuous" if t == "R" else "prismatic")
        if jtype == "prismatic" and not (np.isfinite(lo) and np.isfinite(hi)):
            lo, hi = -1.0, 1.0
        joints.append((f"j{i + 1}", jtype, links[-2][0], f"l{i + 1}", X[:3, 3], rpy(X[:3, :3]), axis, lo, hi))
        T_prev = T_J
    links.append(("tool", None, None, None))
    X = inv(T_prev) @ chain.home
    joints.append(("jtool", "fixed", links[-2][0], "tool", X[:3, 3], rpy(X[:3, :3]), None, None, None))
    return urdf_text(chain.name or "arm", links, joints)


def home_spatial_inertias(chain):
    """(n,6,6) link spatial inertias at home, about the base origin, in base coordinates."""
    out = []
    for T, m, c, inertia in zip(chain.link_frames_home, chain.masses, chain.coms, chain.inertias):
        R = T[:3, :3]
        p = T[:3, :3] @ c + T[:3, 3]
        Ic = R @ inertia @ R.T
        out.append(np.block([[Ic - m * hat(p) @ hat(p), m * hat(p)], [-m * hat(p), m * np.eye(3)]]))
    return np.array(out)


URDF_CASES = ([f"robot:{n}" for n in ROBOTS if n in ("stanford_arm", "puma560", "ur5")] +
              ["screws_RPRRPR", "dh_modified_RRPRR"])


@pytest.mark.parametrize("case", URDF_CASES)
def test_urdf_from_chain(case, tmp_path):
    chain = make_chain(case)
    path = tmp_path / "arm.urdf"
    path.write_text(urdf_from_chain(chain))
    got = chain_from_urdf(path, "base", "tool")
    assert got.dof == chain.dof and got.joint_types == chain.joint_types
    lim = np.isfinite(chain.lower) & np.isfinite(chain.upper)
    assert np.array_equal(got.lower[lim], chain.lower[lim]) and np.array_equal(got.upper[lim], chain.upper[lim])
    close(got.masses, chain.masses, 1e-14)
    close(home_spatial_inertias(got), home_spatial_inertias(chain), 1e-12)
    close(got.screws_home, chain.screws_home, 1e-12)
    # Drake's own FK on the URDF plant, and the source chain
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(path))
    plant.Finalize()
    ctx = plant.CreateDefaultContext()
    base, tool = plant.GetFrameByName("base"), plant.GetFrameByName("tool")
    idx = [plant.GetJointByName(f"j{i + 1}").position_start() for i in range(chain.dof)]
    full = plant.GetPositions(ctx).copy()
    for q in random_states(chain, 41)[0]:
        full[idx] = q
        plant.SetPositions(ctx, full)
        close(got.fk(q), plant.CalcRelativeTransform(ctx, base, tool).GetAsMatrix4())
        close(got.fk(q), chain.fk(q))


def test_urdf_hand_written(tmp_path):
    """A 5-joint arm "RRPRR" with a fixed joint mid-way, a welded side link (camera), rpy origins
    and a continuous joint; fk against a direct product of URDF joint transforms."""
    I3 = np.eye(3)
    links = [("base_link", 5.0, [0, 0, 0.05], 0.1 * I3), ("shoulder", 2.0, [0, 0, 0.1], np.diag([0.02, 0.02, 0.01])),
             ("upper", 3.0, [0.2, 0, 0], np.diag([0.01, 0.05, 0.05])), ("bracket", 0.5, [0.01, 0.02, 0], 0.001 * I3),
             ("camera", 0.2, [0, 0, 0.02], 0.0005 * I3), ("slider", 1.0, [0, 0, -0.1], np.diag([0.01, 0.01, 0.002])),
             ("wrist", 0.8, [0, 0.01, 0], 0.002 * I3), ("hand", 0.4, [0, 0, 0.03], 0.001 * I3), ("flange", None, None, None)]
    joints = [  # name, type, parent, child, xyz, rpy, axis, lower, upper
        ("j1", "continuous", "base_link", "shoulder", [0, 0, 0.3], [0, 0, 0.2], [0, 0, 1], None, None),
        ("j2", "revolute", "shoulder", "upper", [0.05, 0, 0.2], [np.pi / 2, 0, 0], [0, 0, 1], -2.0, 2.0),
        ("fix", "fixed", "upper", "bracket", [0.4, 0, 0], [0, 0.3, -0.1], None, None, None),
        ("cam", "fixed", "upper", "camera", [0.1, 0.05, 0.02], [0.1, 0.2, 0.3], None, None, None),
        ("j3", "prismatic", "bracket", "slider", [0.05, 0, 0], [0, np.pi / 2, 0], [0, 0, 1], -0.1, 0.3),
        ("j4", "revolute", "slider", "wrist", [0, 0, 0.1], [0, 0, 0], [0.6, 0.8, 0], -3.0, 3.0),
        ("j5", "revolute", "wrist", "hand", [0, 0.02, 0.08], [-0.4, 0.1, 0.7], [1, -1, 2], -3.0, 3.0),
        ("jf", "fixed", "hand", "flange", [0, 0, 0.05], [0.5, 0, 0], None, None, None),
    ]
    path = tmp_path / "hand_arm.urdf"
    path.write_text(urdf_text("hand_arm", links, joints))
    chain = chain_from_urdf(path, "base_link", "flange")
    assert chain.dof == 5 and chain.joint_types == "RRPRR" and chain.name == "hand_arm"
    assert np.isinf(chain.lower[0]) and chain.lower[2] == -0.1 and chain.upper[2] == 0.3
    # link 2 = upper + bracket + camera; link masses
    close(chain.masses, [2.0, 3.0 + 0.5 + 0.2, 1.0, 0.8, 0.4], 1e-14)

    def urdf_fk(q, upto="flange"):
        by_child = {j[3]: j for j in joints}
        names = ["j1", "j2", "j3", "j4", "j5"]
        chain_links, link = [], upto
        while link != "base_link":
            chain_links.append(by_child[link])
            link = by_child[link][2]
        T = np.eye(4)
        for jname, jtype, _, _, xyz, rpy_, axis, _, _ in reversed(chain_links):
            X = np.eye(4)
            X[:3, :3], X[:3, 3] = rot_rpy(*rpy_), xyz
            T = T @ X
            if jtype != "fixed":
                a = np.asarray(axis, float) / np.linalg.norm(axis)
                x = q[names.index(jname)]
                Q = np.eye(4)
                if jtype == "prismatic":
                    Q[:3, 3] = x * a
                else:
                    K = hat(a)
                    Q[:3, :3] = I3 + np.sin(x) * K + (1 - np.cos(x)) * K @ K
                T = T @ Q
        return T

    rng = np.random.default_rng(51)
    for _ in range(N_STATES):
        q = rng.uniform(-2, 2, 5)
        q[2] = rng.uniform(-0.1, 0.3)
        close(chain.fk(q), urdf_fk(q))
        close(chain.link_poses(q), np.array([urdf_fk(q, n) for n in ("shoulder", "upper", "slider", "wrist", "hand")]))
    # a sub-chain starting at a middle link, and a tip not downstream of the base
    sub = chain_from_urdf(path, "upper", "hand")
    assert sub.joint_types == "PRR"
    q = rng.uniform(-0.1, 0.3, 5)
    close(sub.fk(q[2:]), inv(urdf_fk(q, "upper")) @ urdf_fk(q, "hand"))
    with pytest.raises(ValueError, match="downstream"):
        chain_from_urdf(path, "camera", "hand")
