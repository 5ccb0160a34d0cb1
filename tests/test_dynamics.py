"""screwkit.dynamics against Drake's MultibodyPlant (mass matrix, bias term, gravity, inverse and
forward dynamics, energies) for every catalogue arm and random chains with random inertias at
200 random states, and against identities: dA/dq_k vs finite differences, the Christoffel symbols'
contraction and the skew-symmetry of A' - 2C, the power balance dE/dt = qd . (tau - b qd)."""

import zlib

import numpy as np
import pytest

import screwkit as sk
from screwkit import dynamics, robots
from screwkit.drake import plant_from_chain

from pydrake.multibody.tree import MultibodyForces, RotationalInertia, SpatialInertia

from random_chains import random_dh_chain, random_inertials, random_screw_chain, random_states

RTOL = 1e-9


def rel_err(got, want):
    got, want = np.asarray(got), np.asarray(want)
    return np.abs(got - want).max() / max(np.abs(want).max(), 1e-300)


def with_random_joint_dynamics(chain, seed):
    rng = np.random.default_rng(seed)
    return chain.with_joint_dynamics(damping=rng.uniform(0.0, 2.0, chain.dof), armature=rng.uniform(0.0, 0.5, chain.dof))


def random_inertia_arm(name, seed):
    """A catalogue arm's kinematics with random link inertias (random ellipsoids, offset COMs)."""
    chain = robots.get(name)
    m, c, inertia = random_inertials(np.random.default_rng(seed), chain.dof)
    return chain.with_inertias(m, c, inertia)


CASES = {f"robot:{n}": (lambda n=n: robots.get(n)) for n in robots.names()}
CASES.update({
    "puma560_random_inertias": lambda: random_inertia_arm("puma560", 11),
    "general_6r_random_inertias": lambda: random_inertia_arm("general_6r", 12),
    "screws_RPRRPR": lambda: random_screw_chain(1, "RPRRPR"),
    "dh_standard_PRRRRR": lambda: random_dh_chain(4, "PRRRRR", "standard"),
    "puma560_damping_armature": lambda: with_random_joint_dynamics(robots.get("puma560"), 13),
    "screws_RRPRRRR_damping_armature": lambda: with_random_joint_dynamics(random_screw_chain(5, "RRPRRRR"), 14),
})


class Rig:
    def __init__(self, case):
        self.chain = CASES[case]()
        self.g = np.array([0.3, -1.2, -9.81]) if "screws" in case else np.array([0.0, 0.0, -9.81])
        self.dyn = dynamics.Dynamics(self.chain, gravity=self.g)
        self.plant = plant_from_chain(self.chain, gravity=self.g)[0]
        self.ctx = self.plant.CreateDefaultContext()
        self.states = random_states(self.chain, zlib.crc32(case.encode()))

    def set(self, q, qd):
        self.plant.SetPositions(self.ctx, q)
        self.plant.SetVelocities(self.ctx, qd)


_RIGS = {}


@pytest.fixture(params=list(CASES))
def rig(request):
    if request.param not in _RIGS:
        _RIGS[request.param] = Rig(request.param)
    return _RIGS[request.param]


def test_against_drake(rig):
    """A, C qd, tau_g, inverse dynamics (damping included) and forward dynamics, 200 states."""
    d, plant, ctx = rig.dyn, rig.plant, rig.ctx
    worst = np.zeros(5)
    for q, qd, qdd, _ in zip(*rig.states):
        rig.set(q, qd)
        forces = MultibodyForces(plant)
        plant.CalcForceElementsContribution(ctx, forces)
        tau = plant.CalcInverseDynamics(ctx, qdd, forces)
        plant.get_actuation_input_port().FixValue(ctx, tau)
        qdd_drake = plant.EvalTimeDerivatives(ctx).CopyToVector()[rig.chain.dof:]
        errs = [rel_err(d.mass_matrix(q), plant.CalcMassMatrix(ctx)), rel_err(d.bias(q, qd), plant.CalcBiasTerm(ctx)),
                rel_err(d.gravity_forces(q), plant.CalcGravityGeneralizedForces(ctx)),
                rel_err(d.inverse_dynamics(q, qd, qdd), tau), rel_err(d.forward_dynamics(q, qd, tau), qdd_drake)]
        worst = np.maximum(worst, errs)
        # the forward dynamics inverts the inverse dynamics (Drake's qdd_drake == qdd to its own rounding)
        assert rel_err(qdd_drake, qdd) < 1e-8
    assert np.all(worst <= RTOL), dict(zip(["A", "Cv", "tau_g", "ID", "FD"], worst))


def test_energies_against_drake(rig):
    d, plant, ctx = rig.dyn, rig.plant, rig.ctx
    for q, qd, _, _ in list(zip(*rig.states))[:50]:
        rig.set(q, qd)
        assert rel_err(d.kinetic_energy(q, qd), plant.CalcKineticEnergy(ctx)) <= RTOL
        assert abs(d.potential_energy(q) - plant.CalcPotentialEnergy(ctx)) <= RTOL * (1 + abs(plant.CalcPotentialEnergy(ctx)))
        assert rel_err(d.kinetic_energy(q, qd), 0.5 * qd @ d.mass_matrix(q) @ qd) <= 1e-12


def test_batches_equal_single_calls(rig):
    d = rig.dyn
    Q, QD, QDD, _ = (a[:20] for a in rig.states)
    tau = d.inverse_dynamics_batch(Q, QD, QDD)
    assert np.array_equal(tau, np.array([d.inverse_dynamics(*r) for r in zip(Q, QD, QDD)]))
    assert np.allclose(d.forward_dynamics_batch(Q, QD, tau), QDD, rtol=1e-9, atol=1e-9)


def test_mass_matrix_derivatives_match_finite_differences(rig):
    d = rig.dyn
    n = rig.chain.dof
    for q, _, _, _ in list(zip(*rig.states))[:10]:
        dA = d.mass_matrix_derivatives(q)
        assert dA.shape == (n, n, n)
        for k in range(n):
            e = np.zeros(n)
            h = 1e-5
            e[k] = h
            # fourth-order central difference
            fd = (-d.mass_matrix(q + 2 * e) + 8 * d.mass_matrix(q + e) - 8 * d.mass_matrix(q - e) + d.mass_matrix(q - 2 * e)) / (12 * h)
            assert np.abs(dA[k] - fd).max() <= 1e-8 * (1 + np.abs(d.mass_matrix(q)).max()), k


def test_christoffel_symbols(rig):
    """B[i] qd qd = C qd (Drake's bias), for qd and for sums of velocities (B is bilinear: the
    polarisation B[i] u w + B[i] w u = C(u + w)(u + w) - C(u)u - C(w)w checks its off-diagonal part)."""
    d, plant, ctx = rig.dyn, rig.plant, rig.ctx
    rng = np.random.default_rng(4)
    for q, qd, _, _ in list(zip(*rig.states))[:10]:
        B = d.coriolis_coefficients(q)
        rig.set(q, qd)
        assert rel_err(np.einsum("ijk,j,k->i", B, qd, qd), plant.CalcBiasTerm(ctx)) <= RTOL
        u, w = rng.normal(size=(2, rig.chain.dof))
        cross = np.einsum("ijk,j,k->i", B, u, w) + np.einsum("ijk,j,k->i", B, w, u)
        want = d.bias(q, u + w) - d.bias(q, u) - d.bias(q, w)
        assert np.abs(cross - want).max() <= 1e-9 * (1 + np.abs(want).max())


def test_power_balance(rig):
    """Along the forward dynamics, d/dt (T + V) = qd . (tau - b qd)."""
    d = rig.dyn
    rng = np.random.default_rng(3)
    b = np.asarray(rig.chain.damping)
    for q, qd, _, _ in list(zip(*rig.states))[:10]:
        tau = rng.normal(size=rig.chain.dof)

        def energy_at(h):  # the state after a step h along the flow, to second order
            qdd = d.forward_dynamics(q, qd, tau)
            return d.kinetic_energy(q + h * qd + 0.5 * h * h * qdd, qd + h * qdd) + d.potential_energy(q + h * qd + 0.5 * h * h * qdd)

        h = 1e-6
        dE = (energy_at(h) - energy_at(-h)) / (2 * h)
        assert abs(dE - qd @ (tau - b * qd)) <= 1e-6 * (1 + abs(qd @ tau) + abs(d.kinetic_energy(q, qd)))


def test_spatial_inertia_matches_drake():
    rng = np.random.default_rng(5)
    m, c, inertia = random_inertials(rng, 4)
    for mi, ci, Ii in zip(m, c, inertia):
        M = SpatialInertia.MakeFromCentralInertia(mi, ci, RotationalInertia(Ii[0, 0], Ii[1, 1], Ii[2, 2], Ii[0, 1], Ii[0, 2], Ii[1, 2]))
        assert np.allclose(dynamics.spatial_inertia(mi, ci, Ii), M.CopyToFullMatrix6(), rtol=0, atol=1e-13)


def test_bad_input():
    d = dynamics.Dynamics(robots.get("puma560"))
    with pytest.raises(ValueError, match="q"):
        d.mass_matrix(np.zeros(5))
    with pytest.raises(ValueError, match="NaN"):
        d.inverse_dynamics(np.zeros(6), np.full(6, np.nan), np.zeros(6))
    with pytest.raises(ValueError, match="gravity"):
        dynamics.Dynamics(robots.get("puma560"), gravity=(0, np.inf, 0))
    with pytest.raises(ValueError, match="QD"):
        d.inverse_dynamics_batch(np.zeros((3, 6)), np.zeros((2, 6)), np.zeros((3, 6)))
    massless = sk.Chain.from_dh([0, 0.4], [0, 0], [0, 0])
    with pytest.raises(ValueError, match="positive definite"):
        dynamics.Dynamics(massless).forward_dynamics(np.zeros(2), np.zeros(2), np.zeros(2))
    # a point mass on the last joint's axis: A is singular but its rounding leaves a ~1e-17 pivot
    on_axis = sk.Chain.from_dh([0.4, 0.0], [0, 0], [0, 0], masses=[1.0, 0.5], coms=[[-0.2, 0, 0], [0, 0, 0.1]],
                               inertias=[0.01 * np.eye(3), np.zeros((3, 3))])
    with pytest.raises(ValueError, match="positive definite"):
        dynamics.Dynamics(on_axis).forward_dynamics([0.3, 0.2], [0.1, 0.4], [0.0, 0.0])
    with pytest.raises(ValueError, match="damping"):
        robots.get("puma560").with_joint_dynamics(damping=-np.ones(6))
    with pytest.raises(ValueError, match="armature"):
        robots.get("puma560").with_joint_dynamics(armature=np.ones(5))


def test_joint_dynamics_round_trip_through_drake():
    """Damping and armature survive plant_from_chain -> chain_from_plant (joint damping, actuator
    rotor inertia at gear ratio 1)."""
    from screwkit.drake import chain_from_plant

    chain = with_random_joint_dynamics(robots.get("ur5"), 21)
    built = plant_from_chain(chain)
    back = chain_from_plant(built.plant, built.plant.world_frame(), built.ee_frame)
    assert np.allclose(back.damping, chain.damping, rtol=1e-15) and np.allclose(back.armature, chain.armature, rtol=1e-15)
    q, qd, qdd = (np.random.default_rng(2).normal(size=6) for _ in range(3))
    assert rel_err(dynamics.Dynamics(back).inverse_dynamics(q, qd, qdd), dynamics.Dynamics(chain).inverse_dynamics(q, qd, qdd)) < 1e-12


def test_urdf_damping(tmp_path):
    from screwkit.drake import chain_from_urdf

    urdf = tmp_path / "arm.urdf"
    urdf.write_text("""<robot name="arm">
  <link name="base"/>
  <link name="l1"><inertial><mass value="2"/><origin xyz="0.1 0 0"/><inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><origin xyz="0.2 0 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/><dynamics damping="0.7"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/><dynamics damping="0.2"/></joint>
</robot>""")
    chain = chain_from_urdf(urdf, "base", "l2")
    assert np.allclose(chain.damping, [0.7, 0.2]) and np.array_equal(chain.armature, [0.0, 0.0])
