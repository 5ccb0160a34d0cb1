"""Illustration geometry on plants from chains, and the self-contained Meshcat recording."""

import numpy as np
import pytest

from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from screwkit import robots
from screwkit.drake import meshcat_recording, plant_from_chain
from offline_html import external_loads
from random_chains import random_screw_chain


def _poses(chain, q):
    """{geometry name: its world pose (4, 4)} of plant_from_chain(visual=True) at q."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    built = plant_from_chain(chain, plant=plant, finalize=False, visual=True, gravity=None)
    plant.Finalize()
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    built.set_state(plant.GetMyMutableContextFromRoot(context), q)
    query = scene_graph.get_query_output_port().Eval(scene_graph.GetMyContextFromRoot(context))
    inspector = query.inspector()
    return {inspector.GetName(g).split("::")[-1]: query.GetPoseInWorld(g).GetAsMatrix4()
            for g in inspector.GetAllGeometryIds()}


@pytest.mark.parametrize("name", ["puma560", "ur5", "general_6r", "random"])
def test_the_geometry_sits_on_the_joint_axes_and_the_tool(name):
    rng = np.random.default_rng(3)
    chain = random_screw_chain(5, "RPRRPRR") if name == "random" else robots.get(name)
    for _ in range(5):
        q = rng.uniform(-np.pi, np.pi, chain.dof)
        X = _poses(chain, q)
        J = chain.jacobian_space(q)
        for i in range(chain.dof):
            G = X[f"joint{i + 1}_axis"]
            w, v = J[:3, i], J[3:, i]
            if chain.joint_types[i] == "R":   # the cylinder's axis is the joint's screw axis
                assert abs(abs(G[:3, 2] @ w) - 1.0) < 1e-12
                assert np.linalg.norm(np.cross(w, G[:3, 3]) + v) < 1e-12   # v = -w x p for p on the axis
            else:
                assert abs(abs(G[:3, 2] @ v) - 1.0) < 1e-12
        # each link's rods run from its joint cylinder to the next one's (or to the tool); the next
        # joint's slide, when it is prismatic, moves its cylinder along its line
        ends = [X[f"joint{i + 1}_axis"][:3, 3] for i in range(chain.dof)] + [chain.fk(q)[:3, 3]]
        for i in range(chain.dof):
            rods = sorted(k for k in X if k.startswith(f"link{i + 1}_rod"))
            point = ends[i]
            for rod in rods:
                G = X[rod]
                half = G[:3, 3] - point
                assert abs(abs(half @ G[:3, 2]) - np.linalg.norm(half)) < 1e-12   # along the rod's axis
                point = G[:3, 3] + half
                assert np.linalg.norm(X[rod.replace("rod", "end")][:3, 3] - point) < 1e-12
            gap = point - ends[i + 1]
            if i + 1 < chain.dof and chain.joint_types[i + 1] == "P":
                gap = np.cross(gap, X[f"joint{i + 2}_axis"][:3, 2])
            assert np.linalg.norm(gap) < 1e-12
        T = chain.fk(q)
        for k, axis in enumerate("xyz"):   # the tool's axes: rods along the end-effector's x, y, z
            G = X[f"ee_{axis}"]
            assert abs(G[:3, 2] @ T[:3, k] - 1.0) < 1e-12
            assert np.linalg.norm(np.cross(G[:3, 3] - T[:3, 3], T[:3, k])) < 1e-12


def test_visual_needs_a_scene_graph():
    with pytest.raises(ValueError, match="SceneGraph"):
        plant_from_chain(robots.get("puma560"), visual=True)


def _listening_ports():
    ports = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = open(table).read().splitlines()[1:]
        except OSError:
            continue
        ports |= {int(f[1].split(":")[1], 16) for f in map(str.split, lines) if f[3] == "0A"}
    return ports


def test_the_recording_is_one_offline_file(tmp_path):
    chain = robots.get("puma560")
    ts = np.linspace(0.0, 2.0, 41)
    qs = np.outer(np.sin(ts), np.linspace(0.2, 1.2, 6))
    path = np.array([chain.fk(q)[:3, 3] for q in qs])
    before = _listening_ports()
    page = meshcat_recording(chain, ts, qs, path=path, filename=tmp_path / "a.html")
    assert _listening_ports() <= before, "the Meshcat server must be shut down"
    assert (tmp_path / "a.html").read_text(encoding="utf-8") == page
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.html"]
    outside, payloads = external_loads(page)
    assert outside == []
    blob = b"".join(payloads)
    assert b"set_animation" in blob and b"/path" in blob
    assert blob.count(b"set_object") >= 6 + 3 + 1 + 1   # joint cylinders, tool axes, base, path (and rods)
    for i in range(1, 7):
        assert f"puma560/link{i}".encode() in blob
    assert blob.count(b"set_animation") == 1
    # a page that did load something would be caught
    assert external_loads('<script src="https://x/y.js"></script>')[0] == ["https://x/y.js"]
    assert external_loads('<script>a</script><script>fetch("http://x/y")</script>')[0] == ['fetch("http://x/y")']
    assert external_loads('<script>a</script><script>viewer.connect();</script>')[0] == ["connect()"]


@pytest.mark.parametrize("ts, qs, path, message", [
    ([0.0, 1.0], np.zeros((3, 6)), None, "qs must be"),
    ([0.0, 1.0], np.full((2, 6), np.nan), None, "qs must be"),
    ([1.0, 0.0], np.zeros((2, 6)), None, "increasing"),
    ([0.0, 1.0], np.zeros((2, 6)), np.zeros((2, 2)), "path must be"),
])
def test_recording_bad_input(ts, qs, path, message):
    with pytest.raises(ValueError, match=message):
        meshcat_recording(robots.get("puma560"), ts, qs, path=path)
