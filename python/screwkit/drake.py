"""Bridges between screwkit chains and Drake (pydrake) MultibodyPlants.

Drake is an optional dependency: it is imported by this module only (``pip install drake``).

Frames and conventions
----------------------
* A screwkit :class:`~screwkit.Chain` lives in its *base* frame: ``T_base_ee(q) = exp(q1 S1) ...
  exp(qn Sn) M`` with home screws ``S_i = [w; v]`` in base coordinates (``v`` is the velocity of
  the point at the base origin), link frames ``L_i`` with home poses ``T_base_Li(0)``, and per link
  a mass, a centre of mass (in ``L_i``) and a rotational inertia about the centre of mass
  (expressed in ``L_i``).
* In Drake, ``plant.CalcRelativeTransform(ctx, A, B)`` is ``X_AB`` = screwkit's ``T_A_B``; a
  spatial velocity ``V_ABp_E = [w_AB; v_ABp]`` (Drake also puts the angular part first) is the
  velocity of frame B measured in frame A, with ``v`` the velocity of the point ``Bp`` fixed in B,
  both expressed in frame E. Hence, with ``W`` = world = chain base and ``E`` = end-effector frame:

  - space Jacobian (twist ``V_s``, ``hat(V_s) = dT T^-1``): ``CalcJacobianSpatialVelocity(ctx,
    kV, E, p_EoWo_E, W, W)`` where ``p_EoWo_E`` = end-effector coordinates of the world origin;
  - body Jacobian (``hat(V_b) = T^-1 dT``): ``CalcJacobianSpatialVelocity(ctx, kV, E, 0, W, E)``.

* Joint coordinates: for revolute and prismatic joints Drake's generalized velocities equal the
  time derivatives of the positions (``v = qdot``). Chain joint ``i`` is Drake joint ``joints[i]``
  whose position is entry ``joints[i].position_start()`` of the plant's ``q``; for a plant that
  holds nothing but one chain this is simply ``i``.
"""

from __future__ import annotations

import gc
import logging
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

try:
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.multibody.plant import MultibodyPlant
    from pydrake.multibody.tree import (
        FixedOffsetFrame,
        JacobianWrtVariable,
        PrismaticJoint,
        RevoluteJoint,
        RotationalInertia,
        SpatialInertia,
        UnitInertia,
    )
    from pydrake.systems.framework import LeafSystem
except ImportError as exc:  # pragma: no cover - exercised only without Drake
    raise ImportError(
        "screwkit.drake needs Drake's Python bindings (pydrake), which are not installed; "
        "install them with `pip install drake` (see https://drake.mit.edu/installation.html)."
    ) from exc

from ._core import Chain
from ._frames import joint_frames_home
from .lie import inverse_se3

__all__ = [
    "DrakeChain",
    "plant_from_chain",
    "chain_joints",
    "chain_from_plant",
    "chain_from_urdf",
    "ControllerSystem",
    "meshcat_recording",
    "simulate",
    "DirectCollocationResult",
    "direct_collocation",
]

_MOVING_TYPES = {"revolute": "R", "prismatic": "P"}
_WELD = "weld"


def _transform(T) -> RigidTransform:
    T = np.asarray(T, dtype=float)
    try:
        R = RotationMatrix(T[:3, :3])
    except Exception:  # Drake checks orthonormality tightly; snap rounding noise
        R = RotationMatrix(_orthonormalize(T[:3, :3]))
    return RigidTransform(R, T[:3, 3])


def _orthonormalize(R: np.ndarray) -> np.ndarray:
    """Nearest orthogonal matrix (polar factor); R is a rotation to 1e-9 (the Chain checks it)."""
    U, _, Vt = np.linalg.svd(R)
    return U @ Vt


def _spatial_inertia(m, com, inertia, i, check=True) -> SpatialInertia:
    """M_BBo_B from mass, COM (in B) and rotational inertia about the COM (in B)."""
    m = float(m)
    com = np.asarray(com, dtype=float)
    I_c = 0.5 * (inertia + inertia.T)
    if m == 0.0:  # a massless link (the Chain guarantees zero inertia then)
        return SpatialInertia.Zero()
    try:
        return SpatialInertia.MakeFromCentralInertia(
            m, com, RotationalInertia(I_c[0, 0], I_c[1, 1], I_c[2, 2], I_c[0, 1], I_c[0, 2], I_c[1, 2])
        )
    except RuntimeError as exc:
        if check:
            raise ValueError(
                f"link {i + 1}: Drake deems the inertia not physically valid: {exc}"
            ) from exc
    G = I_c / m + (np.dot(com, com) * np.eye(3) - np.outer(com, com))  # unit inertia about Bo
    return SpatialInertia(
        m, com, UnitInertia(G[0, 0], G[1, 1], G[2, 2], G[0, 1], G[0, 2], G[1, 2]), skip_validity_check=True
    )


class DrakeChain(tuple):
    """What :func:`plant_from_chain` returns: unpacks as ``(plant, ee_frame)``, and records

    * ``plant``, ``ee_frame`` (FixedOffsetFrame ``{prefix}ee`` on the last body, pose ``M`` in the chain's
      base frame at ``q = 0``), ``base_frame`` (the frame the chain's base is fixed to: the
      ``parent_frame`` argument, by default the world frame);
    * ``model_instance`` (a ModelInstanceIndex holding all added elements), ``bodies`` (n rigid
      bodies, body frame of ``bodies[i]`` = the chain's link frame ``L_i``), ``joints`` (n
      RevoluteJoint/PrismaticJoint, in chain order), ``actuators`` (n JointActuators).

    After ``plant.Finalize()``, :meth:`q_indices` / :meth:`v_indices` give where chain joint ``i``
    lives in the plant's ``q`` / ``v`` (``q_plant[q_indices()] = q_chain``), and
    :meth:`set_state` writes chain-ordered ``q`` (and ``qd``) into a plant context.
    """

    def __new__(cls, plant, ee_frame, base_frame, model_instance, bodies, joints, actuators):
        self = super().__new__(cls, (plant, ee_frame))
        self.plant = plant
        self.ee_frame = ee_frame
        self.base_frame = base_frame
        self.model_instance = model_instance
        self.bodies = tuple(bodies)
        self.joints = tuple(joints)
        self.actuators = tuple(actuators)
        return self

    def __getnewargs__(self):  # for copy.copy
        return (self.plant, self.ee_frame, self.base_frame, self.model_instance,
                self.bodies, self.joints, self.actuators)

    def q_indices(self) -> np.ndarray:
        """(n,) indices of the chain's joint positions in the plant's q (needs a finalized plant)."""
        return np.array([j.position_start() for j in self.joints], dtype=int)

    def v_indices(self) -> np.ndarray:
        """(n,) indices of the chain's joint velocities in the plant's v (finalized plant)."""
        return np.array([j.velocity_start() for j in self.joints], dtype=int)

    def set_state(self, context, q, qd=None) -> None:
        """Write chain-ordered joint positions q (and velocities qd) into ``context`` (the plant's
        context, or a root diagram context containing it); other joints are left as they are."""
        try:
            self.plant.ValidateContext(context)
        except Exception:
            context = self.plant.GetMyMutableContextFromRoot(context)
        pos = self.plant.GetPositions(context).copy()
        pos[self.q_indices()] = np.asarray(q, dtype=float)
        self.plant.SetPositions(context, pos)
        if qd is not None:
            vel = self.plant.GetVelocities(context).copy()
            vel[self.v_indices()] = np.asarray(qd, dtype=float)
            self.plant.SetVelocities(context, vel)


def plant_from_chain(
    chain: Chain,
    gravity: Optional[Sequence[float]] = (0.0, 0.0, -9.81),
    time_step: float = 0.0,
    plant: Optional[MultibodyPlant] = None,
    name_prefix: str = "",
    *,
    finalize: bool = True,
    parent_frame=None,
    check_inertia: bool = False,
    visual: bool = False,
) -> DrakeChain:
    """Build a Drake MultibodyPlant with the kinematics and inertias of ``chain``.

    Returns a :class:`DrakeChain`, which unpacks as ``(plant, ee_frame)`` and also records the
    bodies, joints and actuators it added (chain order) and the index maps into the plant's q, v.

    Construction, for link i = 1..n:

    * a RigidBody ``{prefix}link{i}`` whose body frame is the chain's link frame ``L_i``, with
      SpatialInertia about its origin from ``chain.masses[i]``, ``chain.coms[i]`` (in ``L_i``) and
      ``chain.inertias[i]`` (about the centre of mass, expressed in ``L_i``);
    * a joint frame ``J_i`` (orientation of ``L_i(0)``; origin: ``L_i``'s origin, projected onto
      the joint axis for a revolute joint) added twice as FixedOffsetFrames, ``{prefix}joint{i}_parent``
      on link i-1 (or on ``parent_frame`` for i = 1) and ``{prefix}joint{i}_child`` on link i, so
      that the two coincide at ``q_i = 0`` and the plant's home is the chain's home;
    * a RevoluteJoint/PrismaticJoint ``{prefix}joint{i}`` with axis ``w`` / ``v`` of the home screw
      (re-expressed in ``J_i``), limits ``chain.lower[i] .. chain.upper[i]`` (infinite allowed);
      and the chain's viscous damping ``chain.damping[i]``;
    * a JointActuator ``{prefix}joint{i}`` (no effort limit), with rotor inertia ``chain.armature[i]``
      at gear ratio 1 when it is non-zero (Drake's reflected inertia, added to the mass matrix).

    Finally a FixedOffsetFrame ``{prefix}ee`` on the last body at the chain's home pose ``M``.
    Everything goes into a new model instance ``{prefix}{chain.name or "chain"}``.

    Parameters
    ----------
    chain : the screwkit chain; its base frame is ``parent_frame``.
    gravity : (3,) gravity vector in the *world* frame, written into the plant's gravity field;
        None leaves the plant's gravity untouched.
    time_step : time step of a newly created plant (0 = continuous); ignored if ``plant`` is given.
    plant : an un-finalized MultibodyPlant to add the chain into (e.g. from
        ``AddMultibodyPlantSceneGraph``); by default a new plant is created.
    name_prefix : prefix of the model instance and of every element name, to add several chains.
    finalize : call ``plant.Finalize()`` at the end (pass False to keep adding to the plant).
    parent_frame : frame of ``plant`` the chain's base is fixed to (default: the world frame).
    check_inertia : the chain has validated its inertias already, with a tolerance (about 1e-9 on
        the triangle inequality) that Drake's IsPhysicallyValid() does not grant; by default an
        inertia Drake rejects is therefore built unchecked (``skip_validity_check``). True raises
        ValueError instead. (A massless link has zero inertia: the Chain enforces it.)
    visual : also register illustration geometry with the plant's SceneGraph (the plant must come
        from ``AddMultibodyPlantSceneGraph``): per link a cylinder on its joint axis and a rod to the
        next joint, a base disc and the end-effector's axes (see :func:`meshcat_recording`).
    """
    if plant is None:
        plant = MultibodyPlant(time_step=time_step)
    g = None if gravity is None else np.asarray(gravity, dtype=float)
    if g is not None and (g.shape != (3,) or not np.all(np.isfinite(g))):
        raise ValueError(f"gravity must be a finite (3,) vector in the world frame, got {gravity!r}")
    if plant.is_finalized():
        raise ValueError("plant_from_chain: the given plant is already finalized")
    if visual and not plant.geometry_source_is_registered():
        raise ValueError("plant_from_chain(visual=True) needs a plant registered with a SceneGraph "
                         "(from AddMultibodyPlantSceneGraph)")
    if parent_frame is None:
        parent_frame = plant.world_frame()
    n = chain.dof
    types = chain.joint_types
    frames0 = np.asarray(chain.link_frames_home, dtype=float)
    T_J, axes_J = joint_frames_home(chain)
    masses = np.asarray(chain.masses, dtype=float)
    coms = np.asarray(chain.coms, dtype=float)
    inertias = np.asarray(chain.inertias, dtype=float)
    lower = np.asarray(chain.lower, dtype=float)
    upper = np.asarray(chain.upper, dtype=float)
    damping = np.asarray(chain.damping, dtype=float)
    armature = np.asarray(chain.armature, dtype=float)

    instance_name = name_prefix + (chain.name or "chain")
    if plant.HasModelInstanceNamed(instance_name):
        raise ValueError(
            f"plant_from_chain: the plant already has a model instance {instance_name!r}; "
            "pass a distinct name_prefix"
        )
    instance = plant.AddModelInstance(instance_name)

    bodies, joints, actuators, joint_frames = [], [], [], []
    parent = parent_frame
    T_parent0 = np.eye(4)  # home pose of the parent frame in the chain's base frame
    for i in range(n):
        T_L0 = frames0[i]
        M_BBo_B = _spatial_inertia(masses[i], coms[i], inertias[i], i, check_inertia)
        body = plant.AddRigidBody(f"{name_prefix}link{i + 1}", instance, M_BBo_B)

        T_J0, axis_J = T_J[i], axes_J[i]
        joint_frames.append((T_J0[:3, 3], T_J0[:3, :3] @ axis_J))
        X_PF = _transform(inverse_se3(T_parent0) @ T_J0)
        X_BM = _transform(inverse_se3(T_L0) @ T_J0)
        jname = f"{name_prefix}joint{i + 1}"
        frame_F = plant.AddFrame(FixedOffsetFrame(f"{jname}_parent", parent, X_PF, instance))
        frame_M = plant.AddFrame(FixedOffsetFrame(f"{jname}_child", body.body_frame(), X_BM, instance))
        if types[i] == "R":
            joint = RevoluteJoint(jname, frame_F, frame_M, axis_J, damping=float(damping[i]))
        else:
            joint = PrismaticJoint(jname, frame_F, frame_M, axis_J, damping=float(damping[i]))
        joint = plant.AddJoint(joint)
        joint.set_position_limits([lower[i]], [upper[i]])
        actuator = plant.AddJointActuator(jname, joint)
        if armature[i] > 0.0:  # Drake adds the reflected inertia gear_ratio^2 * rotor_inertia to M
            actuator.set_default_gear_ratio(1.0)
            actuator.set_default_rotor_inertia(float(armature[i]))
        actuators.append(actuator)
        bodies.append(body)
        joints.append(joint)
        parent = body.body_frame()
        T_parent0 = T_L0

    ee = plant.AddFrame(
        FixedOffsetFrame(
            f"{name_prefix}ee", parent, _transform(inverse_se3(T_parent0) @ np.asarray(chain.home)), instance
        )
    )
    if visual:
        _register_visuals(plant, chain, parent_frame, bodies, joint_frames, name_prefix)
    if gravity is not None:
        plant.mutable_gravity_field().set_gravity_vector(g)
    if finalize:
        plant.Finalize()
    return DrakeChain(plant, ee, parent_frame, instance, bodies, joints, actuators)


def _times(ts) -> np.ndarray:
    """ts as a float array, checked: (m,), finite, strictly increasing."""
    ts = np.asarray(ts, dtype=float)
    if ts.ndim != 1 or ts.size < 1 or not np.all(np.isfinite(ts)) or np.any(np.diff(ts) <= 0):
        raise ValueError("ts must be a non-empty, finite, strictly increasing (m,) array")
    return ts


def _along(a, b):
    """The pose of a Drake Cylinder (axis z, centred) that spans the segment a-b, and its length."""
    d = b - a
    length = float(np.linalg.norm(d))
    X = RigidTransform(RotationMatrix.MakeFromOneVector(d / length, 2), 0.5 * (a + b))
    return X, length


def _common_normal(o1, w1, o2, w2, far):
    """The feet on the lines o1 + s w1 and o2 + t w2 (unit w) of their common normal; for parallel
    lines, or nearly parallel ones whose feet lie farther than ``far`` from o1 and o2, o1 and its
    foot on the second line."""
    n = np.cross(w1, w2)
    if np.linalg.norm(n) > 1e-9:
        d = o2 - o1
        c = np.dot(w1, w2)
        s = (np.dot(d, w1) - c * np.dot(d, w2)) / (1.0 - c * c)
        t = (c * np.dot(d, w1) - np.dot(d, w2)) / (1.0 - c * c)
        if max(abs(s), abs(t)) <= far:
            return o1 + s * w1, o2 + t * w2
    return o1, o2 + np.dot(o1 - o2, w2) * w2


def _register_visuals(plant, chain, parent_frame, bodies, joint_frames, prefix) -> None:
    """Illustration geometry for :func:`plant_from_chain`. On link i: a cylinder of radius r on
    joint i's axis at its joint origin, and rods from there along the axis to the common normal with
    joint i+1's axis, along that normal, then along axis i+1 to its joint origin (for nearly
    parallel axes whose normal lies farther away than the arm's reach, the normal through joint i's
    origin; the last link's rods run along its axis and then to the end-effector origin). A disc at the base; red, green
    and blue rods on the end-effector's x, y, z axes. r is 3.5% of the length of the joint-origin
    polyline at home, at least 5 mm."""
    from pydrake.geometry import Cylinder, Sphere

    home = np.asarray(chain.home, dtype=float)
    frames0 = np.asarray(chain.link_frames_home, dtype=float)
    n = len(bodies)
    origins = [o for o, _ in joint_frames] + [home[:3, 3]]
    reach = sum(float(np.linalg.norm(b - a)) for a, b in zip(origins[:-1], origins[1:]))
    r = max(0.005, 0.035 * reach)
    grey, orange = np.array([0.7, 0.7, 0.72, 1.0]), np.array([0.95, 0.55, 0.1, 1.0])

    base = parent_frame.body()
    X_base = parent_frame.GetFixedPoseInBodyFrame()
    plant.RegisterVisualGeometry(base, X_base.multiply(RigidTransform([0.0, 0.0, -0.25 * r])),
                                 Cylinder(2.0 * r, 0.5 * r), f"{prefix}base", np.array([0.25, 0.25, 0.3, 1.0]))
    for i, body in enumerate(bodies):
        T_Li = inverse_se3(frames0[i])   # home base-frame coordinates -> link i's
        o, w = joint_frames[i]
        if i + 1 < n:
            route = [o, *_common_normal(o, w, *joint_frames[i + 1], reach), origins[i + 1]]
        else:
            route = [o, o + np.dot(origins[n] - o, w) * w, origins[n]]
        route = [T_Li[:3, :3] @ x + T_Li[:3, 3] for x in route]
        R_axis = RotationMatrix.MakeFromOneVector(T_Li[:3, :3] @ w, 2)
        plant.RegisterVisualGeometry(body, RigidTransform(R_axis, route[0]), Cylinder(1.2 * r, 3.0 * r),
                                     f"{prefix}joint{i + 1}_axis", orange)
        for k, (a, b) in enumerate(zip(route[:-1], route[1:])):
            if np.linalg.norm(b - a) > 1e-9:
                X, length = _along(a, b)
                plant.RegisterVisualGeometry(body, X, Cylinder(0.7 * r, length), f"{prefix}link{i + 1}_rod{k}", grey)
                plant.RegisterVisualGeometry(body, RigidTransform(b), Sphere(0.7 * r), f"{prefix}link{i + 1}_end{k}", grey)
    T_ee = inverse_se3(frames0[n - 1]) @ home    # the end-effector frame in the last link's frame
    for k, name in enumerate("xyz"):
        colour = np.zeros(4)
        colour[k] = colour[3] = 1.0
        X, length = _along(T_ee[:3, 3], T_ee[:3, 3] + 3.0 * r * T_ee[:3, k])
        plant.RegisterVisualGeometry(bodies[-1], X, Cylinder(0.2 * r, length), f"{prefix}ee_{name}", colour)


def _record(chain, ts, qs, path) -> str:
    """meshcat_recording's Drake part: its Meshcat (and so its server) lives only in this call."""
    from pydrake.geometry import Meshcat, MeshcatParams, MeshcatVisualizer, Rgba
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.systems.framework import DiagramBuilder

    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    built = plant_from_chain(chain, gravity=None, plant=plant, finalize=False, visual=True)
    plant.Finalize()
    drake_log = logging.getLogger("drake")
    level = drake_log.level
    drake_log.setLevel(logging.WARNING)   # not Meshcat's "listening at <url>": nothing will connect
    try:
        meshcat = Meshcat(MeshcatParams(host="localhost"))
    finally:
        drake_log.setLevel(level)
    MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    fps = min(60.0, max(1.0, (ts.size - 1) / max(ts[-1] - ts[0], 1e-9)))
    meshcat.StartRecording(frames_per_second=fps, set_visualizations_while_recording=False)
    for t, q in zip(ts, qs):
        context.SetTime(t - ts[0])
        built.set_state(plant_context, q)
        diagram.ForcedPublish(context)
    meshcat.StopRecording()
    meshcat.PublishRecording()
    if path is not None:
        meshcat.SetLine("/path", np.asfortranarray(path.T), 2.0, Rgba(0.1, 0.3, 0.9, 1.0))
    return meshcat.StaticHtml()


def meshcat_recording(chain: Chain, ts, qs, *, path=None, filename=None) -> str:
    """A self-contained HTML page that replays the motion ``qs`` (m, n) at the times ``ts`` (m,) of
    ``chain`` (with the geometry of ``plant_from_chain(visual=True)``) in Drake's Meshcat viewer,
    with an optional tool ``path`` (k, 3) drawn as a line. It is Meshcat's static-HTML export of a
    recorded animation: one file, which opens in a browser without a server or a network
    connection. The Meshcat server this needs listens on localhost only and is shut down before
    returning. Writes the page to ``filename`` too, if given; returns it.
    """
    ts = _times(ts)
    qs = np.asarray(qs, dtype=float)
    n = chain.dof
    if qs.shape != (ts.size, n) or not np.all(np.isfinite(qs)):
        raise ValueError(f"qs must be a finite ({ts.size}, {n}) array (a row per time), got shape {qs.shape}")
    if path is not None:
        path = np.asarray(path, dtype=float)
        if path.ndim != 2 or path.shape[1] != 3 or len(path) < 2 or not np.all(np.isfinite(path)):
            raise ValueError(f"path must be a finite (k, 3) array of points, k >= 2, got shape {path.shape}")
    if filename is not None and not Path(filename).parent.is_dir():
        raise ValueError(f"cannot write {filename}: its directory does not exist")
    page = _record(chain, ts, qs, path)
    gc.collect()   # the diagram's Python objects hold the Meshcat in a reference cycle: its server stops now
    if filename is not None:
        Path(filename).write_text(page, encoding="utf-8")
    return page


# ----------------------------------------------------------------------------------------------
# plant -> chain


def _tree_parents(plant):
    """{body index: (inboard joint, inboard body index)} over the tree rooted at the world body.

    Works on the undirected joint graph, so a joint declared with parent/child reversed
    (Drake allows that) is handled too. Free bodies are reached through their ephemeral floating
    joints once the plant is finalized.
    """
    adjacency = {}
    for ji in plant.GetJointIndices():
        joint = plant.get_joint(ji)
        a, b = joint.parent_body().index(), joint.child_body().index()
        adjacency.setdefault(a, []).append((joint, b))
        adjacency.setdefault(b, []).append((joint, a))
    world = plant.world_body().index()
    parents = {world: (None, None)}
    queue = deque([world])
    while queue:
        body = queue.popleft()
        for joint, other in adjacency.get(body, ()):
            if other not in parents:
                parents[other] = (joint, body)
                queue.append(other)
    return parents


def _path(plant, base_frame, tip_frame):
    """Joints from base_frame's body down to tip_frame's body, with the downstream body of each."""
    base = base_frame.body().index()
    tip = tip_frame.body().index()
    parents = _tree_parents(plant)
    steps = []  # (joint, downstream body index), tip first
    body = tip
    while body != base:
        if body not in parents:
            raise ValueError(f"body {plant.get_body(body).name()!r} is not connected to the world")
        joint, up = parents[body]
        if joint is None:  # reached the world without meeting base
            raise ValueError(
                f"tip frame {tip_frame.name()!r} (body {plant.get_body(tip).name()!r}) is not "
                f"downstream of base frame {base_frame.name()!r} (body "
                f"{plant.get_body(base).name()!r}) in the plant's kinematic tree"
            )
        steps.append((joint, body))
        body = up
    steps.reverse()
    for joint, _ in steps:
        kind = joint.type_name()
        if kind != _WELD and (kind not in _MOVING_TYPES or joint.num_velocities() != 1):
            raise ValueError(
                f"joint {joint.name()!r} between {base_frame.name()!r} and {tip_frame.name()!r} "
                f"is of type {kind!r}; only revolute, prismatic and weld joints are supported"
            )
    return steps


def chain_joints(plant, base_frame, tip_frame) -> list:
    """The revolute/prismatic joints of ``plant`` from ``base_frame`` to ``tip_frame``, in chain order.

    Welds are skipped. Raises ValueError if the tip is not downstream of the base or a joint on the
    path is of another type. ``[j.position_start() for j in chain_joints(...)]`` maps chain order
    to the plant's q (needs a finalized plant).
    """
    return [joint for joint, _ in _path(plant, base_frame, tip_frame) if joint.type_name() != _WELD]


def _plant_context(plant, context):
    """A fresh context of ``plant`` holding the parameters and state of ``context``, which may be
    a context of the plant (standalone or inside a diagram) or a root context containing it."""
    ctx = plant.CreateDefaultContext()
    if context is not None:
        try:
            plant.ValidateContext(context)
        except Exception:
            context = plant.GetMyContextFromRoot(context)
        ctx.SetTimeStateAndParametersFrom(context)
    return ctx


def chain_from_plant(plant, base_frame, tip_frame, context=None, *, name: Optional[str] = None) -> Chain:
    """A screwkit Chain for the serial path of ``plant`` from ``base_frame`` to ``tip_frame``.

    The chain's base frame is ``base_frame``, its end-effector frame ``tip_frame``; chain joint i is
    the i-th revolute/prismatic joint met going from the base body down to the tip body (see
    :func:`chain_joints`), and chain q_i is that joint's Drake position (angle / translation),
    so ``q = 0`` is Drake's zero configuration of those joints. Weld joints on the path are folded
    in; any other joint type, or a tip that is not downstream of the base in the kinematic tree,
    raises ValueError.

    Computed at q = 0 (path joints set to zero in a copy of ``context``, which supplies the
    parameters - masses, frame offsets - and the other joints' positions; default: the plant's
    default context):

    * home screws ``S_i = [w; v]`` in base_frame coordinates (v: velocity of the point at
      base_frame's origin) = columns of Drake's spatial-velocity Jacobian of tip_frame relative to
      base_frame at the point at base_frame's origin, expressed in base_frame;
    * the home pose ``M = X_base_tip``, link frames ``L_i`` = body frame of the body just
      downstream of joint i, ``T_base_Li(0)``;
    * per link the mass, centre of mass (in ``L_i``) and rotational inertia about it (in ``L_i``)
      of the rigid group of all bodies welded to that body (``plant.GetBodiesWeldedTo``);
    * joint limits from the joints' position limits;
    * joint damping from the joints' damping, armature from the reflected inertia (gear ratio² ×
      rotor inertia) of the actuators driving them (0 without one), both as parameters of ``context``.

    ``plant`` must be finalized. ``context`` may be the plant's context or a root (diagram)
    context containing it.
    """
    if not plant.is_finalized():
        raise ValueError("chain_from_plant needs a finalized plant")
    steps = _path(plant, base_frame, tip_frame)
    moving = [(joint, body) for joint, body in steps if joint.type_name() != _WELD]
    if not moving:
        raise ValueError(
            f"no revolute or prismatic joint between {base_frame.name()!r} and {tip_frame.name()!r}"
        )
    ctx = _plant_context(plant, context)
    q = plant.GetPositions(ctx).copy()
    for joint, _ in moving:
        q[joint.position_start()] = 0.0
    plant.SetPositions(ctx, q)

    M = plant.CalcRelativeTransform(ctx, base_frame, tip_frame).GetAsMatrix4()
    p_TipBase = inverse_se3(M)[:3, 3]  # base origin in tip coordinates
    J = plant.CalcJacobianSpatialVelocity(
        ctx, JacobianWrtVariable.kV, tip_frame, p_TipBase, base_frame, base_frame
    )
    types = ""
    screws, frames, lower, upper, damping, armature = [], [], [], [], [], []
    reflected = {}
    for a in plant.GetJointActuatorIndices():
        act = plant.get_joint_actuator(a)
        reflected[act.joint().index()] = act.calc_reflected_inertia(ctx)
    masses, coms, inertias = [], [], []
    for joint, body_index in moving:
        kind = _MOVING_TYPES[joint.type_name()]
        types += kind
        s = J[:, joint.velocity_start()].copy()
        w, v = s[:3], s[3:]
        if kind == "R":
            nw = np.linalg.norm(w)
            if abs(nw - 1.0) > 1e-9:
                raise ValueError(f"joint {joint.name()!r}: revolute screw with |w| = {nw}")
            w = w / nw
            v = v - np.dot(v, w) * w
        else:
            nv = np.linalg.norm(v)
            if abs(nv - 1.0) > 1e-9 or np.linalg.norm(w) > 1e-9:
                raise ValueError(f"joint {joint.name()!r}: prismatic screw {s}")
            w = np.zeros(3)
            v = v / nv
        screws.append(np.concatenate([w, v]))
        body = plant.get_body(body_index)
        L = body.body_frame()
        frames.append(plant.CalcRelativeTransform(ctx, base_frame, L).GetAsMatrix4())
        lower.append(float(joint.position_lower_limits()[0]))
        upper.append(float(joint.position_upper_limits()[0]))
        damping.append(float(joint.GetDampingVector(ctx)[0]))
        armature.append(float(reflected.get(joint.index(), 0.0)))

        # composite inertia of the rigid group, about L's origin, in L
        m_tot, first, I_o = 0.0, np.zeros(3), np.zeros((3, 3))
        for member in plant.GetBodiesWeldedTo(body):
            M_b = member.CalcSpatialInertiaInBodyFrame(ctx)
            X_LB = plant.CalcRelativeTransform(ctx, L, member.body_frame())
            M_BLo_L = M_b.ReExpress(X_LB.rotation()).Shift(-X_LB.translation())
            m_b = M_BLo_L.get_mass()
            m_tot += m_b
            if m_b != 0.0:
                first += m_b * np.asarray(M_BLo_L.get_com())
            I_o += M_BLo_L.CalcRotationalInertia().CopyToFullMatrix3()
        com = first / m_tot if m_tot > 0.0 else np.zeros(3)
        I_c = I_o - m_tot * (np.dot(com, com) * np.eye(3) - np.outer(com, com))
        masses.append(m_tot)
        coms.append(com)
        inertias.append(0.5 * (I_c + I_c.T))

    if name is None:
        name = plant.GetModelInstanceName(tip_frame.body().model_instance())
    return Chain.from_screws(
        np.array(screws),
        M,
        types,
        link_frames=np.array(frames),
        lower=np.array(lower),
        upper=np.array(upper),
        masses=np.array(masses),
        coms=np.array(coms),
        inertias=np.array(inertias),
        damping=np.array(damping),
        armature=np.array(armature),
        name=name,
    )


def chain_from_urdf(path, base_link: str, tip_link: str, *, name: Optional[str] = None) -> Chain:
    """Chain from a URDF file: the serial path from link ``base_link`` to link (or frame) ``tip_link``.

    The file is parsed with ``pydrake.multibody.parsing.Parser`` into a fresh continuous plant and
    handed to :func:`chain_from_plant`: the chain's base frame is ``base_link``'s frame, its end
    effector ``tip_link``'s frame, q_i is the URDF joint position (q = 0 = URDF zero pose), fixed
    joints are folded in, ``continuous`` joints get infinite limits. Chain link frames are the URDF
    link frames (= joint frames of their inboard joints); masses, centres of mass and inertias come
    from the links' ``<inertial>`` elements (combined over links joined by fixed joints).
    """
    from pydrake.multibody.parsing import Parser

    path = Path(path)
    plant = MultibodyPlant(time_step=0.0)
    models = Parser(plant).AddModels(str(path))
    plant.Finalize()

    def frame(frame_name):
        if len(models) == 1 and plant.HasFrameNamed(frame_name, models[0]):
            return plant.GetFrameByName(frame_name, models[0])
        if not plant.HasFrameNamed(frame_name):
            raise ValueError(f"{path}: no link or frame named {frame_name!r}")
        return plant.GetFrameByName(frame_name)

    if name is None:
        name = plant.GetModelInstanceName(models[0]) if models else path.stem
    return chain_from_plant(plant, frame(base_link), frame(tip_link), name=name)


# ----------------------------------------------------------------------------------------------
# closed loop: a screwkit controller driving a plant in Drake's simulator


class ControllerSystem(LeafSystem):
    """A Drake system wrapping a screwkit controller (:mod:`screwkit.control`): input port ``state``
    ([q; qd], 2n, chain order), output port ``torque`` (n) = ``controller.torque(t, q, qd)``."""

    def __init__(self, controller):
        LeafSystem.__init__(self)
        self._controller = controller
        self._n = n = controller.dof
        self._state = self.DeclareVectorInputPort("state", 2 * n)
        self.DeclareVectorOutputPort("torque", n, self._calc_torque)

    @property
    def controller(self):
        return self._controller

    def _calc_torque(self, context, output):
        x = self._state.Eval(context)
        output.SetFromVector(self._controller.torque(context.get_time(), x[: self._n], x[self._n:]))


def simulate(
    chain: Chain,
    controller,
    q0,
    qd0,
    ts,
    *,
    gravity: Sequence[float] = (0.0, 0.0, -9.81),
    integrator: str = "runge_kutta3",
    accuracy: float = 1e-9,
    max_step: float = 1e-2,
):
    """Simulate ``controller`` driving the plant :func:`plant_from_chain` builds from ``chain``
    (its inertias, damping and armature; gravity in the world frame) with Drake's ``Simulator``.

    The plant's state output feeds a :class:`ControllerSystem`, whose torques feed the plant's
    actuation input. ``integrator`` is a Drake integration scheme (``"runge_kutta3"``: third order
    with error control at the target ``accuracy``; ``"runge_kutta2"``, ``"runge_kutta5"``,
    ``"implicit_euler"``, …), steps at most ``max_step``. From (q0, qd0) at ``ts[0]``, returns
    ``(q, qd, tau)`` at the increasing times ``ts``, each (m, n) in chain order. The controller may
    use a different model than ``chain`` (a model mismatch).
    """
    from pydrake.systems.analysis import ResetIntegratorFromFlags, Simulator
    from pydrake.systems.framework import DiagramBuilder

    ts = _times(ts)
    n = chain.dof
    if controller.dof != n:
        raise ValueError(f"the controller has {controller.dof} joints, the chain {n}")
    q0, qd0 = (np.asarray(x, dtype=float) for x in (q0, qd0))
    if q0.shape != (n,) or qd0.shape != (n,) or not (np.all(np.isfinite(q0)) and np.all(np.isfinite(qd0))):
        raise ValueError(f"q0 and qd0 must be finite ({n},) arrays")
    builder = DiagramBuilder()
    built = plant_from_chain(chain, gravity=gravity, finalize=False)
    plant = builder.AddSystem(built.plant)
    plant.Finalize()
    ctrl = builder.AddSystem(ControllerSystem(controller))
    qi, vi = built.q_indices(), built.v_indices()
    if not (np.array_equal(qi, np.arange(n)) and np.array_equal(vi, np.arange(n))):
        raise AssertionError("plant_from_chain: a plant holding one chain has q, v in chain order")
    builder.Connect(plant.get_state_output_port(built.model_instance), ctrl.get_input_port(0))
    builder.Connect(ctrl.get_output_port(0), plant.get_actuation_input_port(built.model_instance))
    diagram = builder.Build()
    sim = Simulator(diagram)
    ResetIntegratorFromFlags(sim, integrator, max_step)
    sim.get_mutable_integrator().set_target_accuracy(accuracy)  # ignored by fixed-step schemes
    root = sim.get_mutable_context()
    root.SetTime(ts[0])
    built.set_state(root, q0, qd0)
    pctx = plant.GetMyContextFromRoot(root)
    cctx = ctrl.GetMyContextFromRoot(root)
    Q, QD, TAU = (np.empty((ts.size, n)) for _ in range(3))
    sim.Initialize()
    for k, t in enumerate(ts):
        if k:
            sim.AdvanceTo(t)
        x = plant.GetPositionsAndVelocities(pctx)
        Q[k], QD[k] = x[:n], x[n:]
        TAU[k] = ctrl.get_output_port(0).Eval(cctx)
    return Q, QD, TAU


@dataclass
class DirectCollocationResult:
    """What :func:`direct_collocation` found, at the knots ``t`` (K,)."""

    cost: float
    variables: int          # decision variables
    success: bool
    solve_time: float       # s
    t: np.ndarray
    q: np.ndarray           # (K, n)
    qd: np.ndarray          # (K, n)
    u: np.ndarray           # (K, n)


def direct_collocation(
    chain: Chain,
    knots: int,
    T: float,
    q0,
    qd0,
    qT,
    qdT,
    *,
    gravity: Sequence[float] = (0.0, 0.0, -9.81),
    torque_limits=None,
    joint_limits: bool = False,
    solver: str = "snopt",
) -> DirectCollocationResult:
    """Drake's ``DirectCollocation`` (cubic states, first-order-hold inputs, collocation at the
    interval midpoints) on the minimum-effort problem DMOC solves: the plant
    :func:`plant_from_chain` builds, ``knots`` equally spaced knots over [0, T], fixed boundary
    states, cost int u^T u (Drake's trapezoid over the knots), optional symmetric
    ``torque_limits`` (n,) and the chain's joint limits at the knots. The anchor for
    :mod:`screwkit.dmoc`."""
    import time

    from pydrake.planning import DirectCollocation
    from pydrake.solvers import IpoptSolver, SnoptSolver

    n = chain.dof
    if knots < 2:
        raise ValueError(f"knots must be >= 2, got {knots}")
    if not (np.isfinite(T) and T > 0):
        raise ValueError(f"T must be finite and > 0, got {T!r}")
    if solver not in ("snopt", "ipopt"):
        raise ValueError(f"solver must be 'snopt' or 'ipopt', got {solver!r}")
    boundary = [np.asarray(x, dtype=float) for x in (q0, qd0, qT, qdT)]
    if any(x.shape != (n,) or not np.all(np.isfinite(x)) for x in boundary):
        raise ValueError(f"q0, qd0, qT and qdT must be finite ({n},) arrays")
    plant = plant_from_chain(chain, gravity=gravity).plant
    h = T / (knots - 1)
    dc = DirectCollocation(plant, plant.CreateDefaultContext(), knots, h, h,
                           input_port_index=plant.get_actuation_input_port().get_index())
    dc.AddEqualTimeIntervalsConstraints()
    u = dc.input()
    dc.AddRunningCost(sum(u[i] * u[i] for i in range(n)))
    prog = dc.prog()
    x0, xT = np.r_[boundary[0], boundary[1]], np.r_[boundary[2], boundary[3]]
    prog.AddBoundingBoxConstraint(x0, x0, dc.initial_state())
    prog.AddBoundingBoxConstraint(xT, xT, dc.final_state())
    lim = None if torque_limits is None else np.broadcast_to(np.asarray(torque_limits, dtype=float), (n,))
    for k in range(knots):
        if lim is not None:
            prog.AddBoundingBoxConstraint(-lim, lim, dc.input(k))
        if joint_limits:
            prog.AddBoundingBoxConstraint(np.asarray(chain.lower), np.asarray(chain.upper), dc.state(k)[:n])
    s = {"snopt": SnoptSolver, "ipopt": IpoptSolver}[solver]()
    start = time.perf_counter()
    res = s.Solve(prog)
    elapsed = time.perf_counter() - start
    X, U = dc.GetStateSamples(res), dc.GetInputSamples(res)
    return DirectCollocationResult(float(res.get_optimal_cost()), int(prog.num_vars()), bool(res.is_success()),
                                   elapsed, np.asarray(dc.GetSampleTimes(res)), X[:n].T, X[n:].T, U.T)
