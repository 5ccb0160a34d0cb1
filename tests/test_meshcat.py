"""Illustration geometry on plants from chains, and the self-contained Meshcat recording."""

import numpy as np
import pytest

from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from screwkit import Chain, robots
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


def _nearly_parallel(eps):
    """Joints 2 and 3 about axes eps apart, offset along them: their common normal is ~0.1/eps away."""
    w = [np.array([0.0, 0.0, 1.0]), np.array([0.0, 1.0, 0.0]), np.array([0.0, np.cos(eps), np.sin(eps)])]
    p = [np.zeros(3), np.array([0.0, 0.1, 0.1]), np.array([0.4, 0.25, 0.2])]
    M = np.eye(4)
    M[:3, 3] = [0.8, 0.3, 0.1]
    return Chain.from_screws(np.array([np.r_[a, -np.cross(a, b)] for a, b in zip(w, p)]), M, "RRR")


@pytest.mark.parametrize("name", ["puma560", "ur5", "general_6r", "stanford_arm", "random", "nearly parallel"])
def test_the_geometry_sits_on_the_joint_axes_and_the_tool(name):
    rng = np.random.default_rng(3)
    chain = {"random": lambda: random_screw_chain(5, "RPRRPRR"), "nearly parallel": lambda: _nearly_parallel(1e-6)}.get(
        name, lambda: robots.get(name))()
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
        # link i's rods: from its joint cylinder along axis i to the common normal with axis i+1 (or
        # to the normal through the cylinder, when that lies beyond reach), along it, then along
        # axis i+1 to the next cylinder (which a prismatic joint i+1 slides along the axis), or
        # for the last link along its axis and then to the tool
        ends = [X[f"joint{i + 1}_axis"][:3, 3] for i in range(chain.dof)] + [chain.fk(q)[:3, 3]]
        axes = [X[f"joint{i + 1}_axis"][:3, 2] for i in range(chain.dof)]
        reach = sum(np.linalg.norm(b - a) for a, b in zip(ends[:-1], ends[1:]))

        def off_line(x, i):   # distance of x from joint i's axis
            return np.linalg.norm(np.cross(x - ends[i], axes[i]))

        for i in range(chain.dof):
            last = i + 1 == chain.dof
            route = [ends[i]]
            for k in range(2 if last else 3):   # a rod of zero length is left out
                G = X.get(f"link{i + 1}_rod{k}")
                if G is not None:
                    half = G[:3, 3] - route[-1]
                    assert abs(abs(half @ G[:3, 2]) - np.linalg.norm(half)) < 1e-12   # along the rod's axis
                    assert 2 * np.linalg.norm(half) <= 3 * reach + 1e-9
                    assert np.linalg.norm(X[f"link{i + 1}_end{k}"][:3, 3] - (G[:3, 3] + half)) < 1e-12
                route.append(route[-1] if G is None else G[:3, 3] + half)
            assert off_line(route[1], i) < 1e-12
            if last:
                assert np.linalg.norm(route[2] - ends[i + 1]) < 1e-12 and abs(axes[i] @ (route[2] - route[1])) < 1e-12
                continue
            normal = route[2] - route[1]
            assert off_line(route[2], i + 1) < 1e-12 and abs(normal @ axes[i + 1]) < 1e-12
            assert abs(normal @ axes[i]) < 1e-12 or np.linalg.norm(route[1] - route[0]) < 1e-12
            gap = route[3] - ends[i + 1]
            assert (off_line(route[3], i + 1) if chain.joint_types[i + 1] == "P" else np.linalg.norm(gap)) < 1e-12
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


LIB = "<script>function library() {}</script>"   # the first script: the viewer's library


@pytest.mark.parametrize("page", [
    '<script src="https://x/y.js"></script>', '<img srcset="HTTPS://x/a.png 2x">', '<video poster="//x/p.png">',
    '<input type="image" src="a.png">', '<svg><image href="http://x/i.png"/></svg>', '<base href="http://x/">',
    '<meta http-equiv="refresh" content="0; url=http://x/">', '<link rel="stylesheet" href="s.css">',
    '<style>body { background: URL(HTTPS://x/b.png) }</style>', '<style>@import "s.css";</style>',
    '<div style="background: url(b.png)"></div>',
    LIB + '<script>fetch("http://x/y")</script>', LIB + "<script>fetch (url)</script>",
    LIB + "<script>viewer.connect();</script>", LIB + '<script>new WebSocket("ws://x")</script>',
    LIB + "<script>new XMLHttpRequest()</script>", LIB + '<script>import("./m.js")</script>',
    LIB + '<script type="module">\nimport x from "./m.js"\n</script>', LIB + '<script>new Image().src = "a.png"</script>',
    LIB + '<script>fetch("data:text/plain,see%20https://x/y.png")</script>',
    LIB + '<script>fetch("data:application/octet-binary;base64,aHR0cHM6Ly94L3kucG5n")</script>',
])
def test_the_offline_check_catches_a_load(page):
    outside, _ = external_loads(page)
    assert outside, page


@pytest.mark.parametrize("ts, qs, path, message", [
    ([0.0, 1.0], np.zeros((3, 6)), None, "qs must be"),
    ([0.0, 1.0], np.full((2, 6), np.nan), None, "qs must be"),
    ([1.0, 0.0], np.zeros((2, 6)), None, "increasing"),
    ([0.0, 1.0], np.zeros((2, 6)), np.zeros((2, 2)), "path must be"),
])
def test_recording_bad_input(ts, qs, path, message):
    with pytest.raises(ValueError, match=message):
        meshcat_recording(robots.get("puma560"), ts, qs, path=path)


def test_recording_into_a_missing_directory(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        meshcat_recording(robots.get("puma560"), [0.0, 1.0], np.zeros((2, 6)), filename=tmp_path / "no" / "a.html")
