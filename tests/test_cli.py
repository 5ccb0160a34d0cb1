"""The `screwkit` command line: each subcommand run as a subprocess, on good and bad input (exit codes
0 / 1 / 2, one-line errors, JSON that agrees with the library)."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from screwkit import ik, robots
from offline_html import external_loads


def run(*args, cwd=None):
    res = subprocess.run([sys.executable, "-m", "screwkit.cli", *map(str, args)], capture_output=True, text=True,
                         timeout=300, cwd=cwd)
    return res.returncode, res.stdout, res.stderr


def test_console_script_is_installed():
    script = Path(sys.executable).with_name("screwkit")
    assert script.exists(), "pip install should create the `screwkit` console script"
    res = subprocess.run([str(script), "robots"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0 and "puma560" in res.stdout


def test_robots_lists_the_catalogue_with_families():
    rc, out, err = run("robots", "--json")
    assert rc == 0 and err == ""
    rows = json.loads(out)
    assert [r["name"] for r in rows] == robots.names()
    for r in rows:
        chain = robots.get(r["name"])
        assert r["dof"] == chain.dof and r["family"] == ik.classify(chain).family
    rc, out, _ = run("robots")
    assert rc == 0 and all(name in out for name in robots.names()) and "three_parallel" in out


def test_fk_agrees_with_the_library():
    q = [0.3, -0.5, 0.4, 0.6, -0.9, 0.2]
    rc, out, _ = run("fk", "puma560", *q, "--json")
    assert rc == 0
    T = np.array(json.loads(out)["T"])
    assert np.abs(T - robots.get("puma560").fk(q)).max() < 1e-15
    rc, out, err = run("--quiet", "fk", "puma560", *q)
    assert rc == 0 and out == "" and err == ""


@pytest.mark.parametrize("robot", ["puma560", "ur5"])
def test_ik_finds_the_configuration_back(tmp_path, robot):
    chain = robots.get(robot)
    q = np.array([0.3, -0.5, 0.4, 0.6, -0.9, 0.2])
    T = chain.fk(q)
    x, y, z = T[:3, 3]
    yaw, pitch, roll = np.arctan2(T[1, 0], T[0, 0]), -np.arcsin(T[2, 0]), np.arctan2(T[2, 1], T[2, 2])
    rc, out, _ = run("ik", robot, "--pose", x, y, z, roll, pitch, yaw, "--json")
    assert rc == 0
    res = json.loads(out)
    sols = np.array(res["solutions"])
    assert max(res["fk_error"]) < 1e-9
    assert np.min(np.abs(np.angle(np.exp(1j * (sols - q)))).max(axis=1)) < 1e-9   # q is among them (mod 2 pi)
    np.savetxt(tmp_path / "T.txt", T)
    np.save(tmp_path / "T.npy", T)
    for f in ("T.txt", "T.npy"):
        rc, out2, _ = run("ik", robot, "--matrix", tmp_path / f, "--json")
        assert rc == 0 and len(json.loads(out2)["solutions"]) == len(sols)
    rc, out, _ = run("ik", robot, "--matrix", tmp_path / "T.txt")
    assert rc == 0 and f"{len(sols)} solution(s)" in out


def test_ik_options_near_copies_limits_max(tmp_path):
    """--near sorts by distance and picks 2 pi copies near it, --all-copies gives every copy
    inside the limits (UR5: +-2 pi, 64 per branch), --no-limits angles in (-pi, pi], --max N the
    first N (with --near the nearest); outside the limits the message names the joint."""
    chain = robots.get("ur5")
    q = np.array([0.3, -0.5, 0.4, 0.6, -0.9, 0.2])
    np.savetxt(tmp_path / "T.txt", chain.fk(q))
    T = str(tmp_path / "T.txt")

    def sols(*extra):
        rc, out, err = run("ik", "ur5", "--matrix", T, "--json", *extra)
        assert rc == 0, err
        return np.array(json.loads(out)["solutions"])

    one, every, free = sols(), sols("--all-copies"), sols("--no-limits")
    assert len(one) == len(free) == 8 and len(every) == 64 * 8
    assert np.all(np.abs(free) <= np.pi + 1e-12)
    near = q + 2 * np.pi * np.array([-1, 1, 0, -1, 0, -1])  # inside the +-2 pi limits
    ranked = sols("--near", *near)
    assert np.allclose(ranked[0], near, atol=1e-9)   # the generating q in the copy nearest --near
    d = np.linalg.norm(ranked - near, axis=1)
    assert np.all(np.diff(d) >= -1e-12)
    top = sols("--near", *near, "--all-copies", "--max", 3)
    assert len(top) == 3 and np.allclose(top[0], near, atol=1e-9)
    assert np.all(np.diff(np.linalg.norm(top - near, axis=1)) >= -1e-12)
    rc, out, err = run("ik", "ur5", "--matrix", T, "--near", 0, 0)
    assert rc == 2 and "6 joint values" in err
    rc, out, err = run("ik", "ur5", "--matrix", T, "--max", 0)
    assert rc == 2 and "positive integer" in err
    # a PUMA pose whose every solution has a joint outside its limits: exit 1, the joints named
    puma = robots.get("puma560")
    rng = np.random.default_rng(4)
    while True:
        Tq = puma.fk(rng.uniform(-np.pi, np.pi, 6))
        if len(ik.solve(puma, Tq)) == 0 and len(ik.solve(puma, Tq, limits=False)):
            break
    np.savetxt(tmp_path / "out.txt", Tq)
    rc, _, err = run("ik", "puma560", "--matrix", tmp_path / "out.txt")
    assert rc == 1 and "none inside them: joint" in err and len(err.strip().splitlines()) == 1


def test_ik_from_a_urdf(tmp_path):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text("""<robot name="arm">
  <link name="base"/>
  <link name="l1"><inertial><mass value="2"/><inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
</robot>""")
    rc, out, _ = run("fk", urdf, "--base", "base", "--tip", "l2", 0.5, 0.0, "--json")
    assert rc == 0 and np.allclose(json.loads(out)["position"], [0.3 * np.cos(0.5), 0.3 * np.sin(0.5), 0.0])
    rc, _, err = run("fk", urdf, 0.5, 0.0)
    assert rc == 2 and "--base" in err
    rc, _, err = run("demo", "--robot", urdf, "--base", "base", "--tip", "l2", "--out", tmp_path / "out")
    assert rc == 2 and "needs a 6-joint arm" in err and "has 2" in err


@pytest.mark.parametrize("args, code, message", [
    (("fk", "nosuch", 0), 2, "unknown robot"),
    (("fk", "puma560", 0, 0), 2, "has 6 joints"),
    (("ik", "puma560"), 2, "--pose"),
    (("ik", "puma560", "--matrix", "/nonexistent/T.txt"), 2, "cannot read"),
    (("ik", "puma560", "--pose", 9, 9, 9, 0, 0, 0), 1, "unreachable"),
    (("fk", "puma560", "x", 0, 0, 0, 0, 0), 2, "invalid float"),
    (("frobnicate",), 2, "invalid choice"),
    (("fk", "missing.urdf", "--base", "a", "--tip", "b", 0), 2, "no such URDF"),
    (("validate", "nosuch"), 2, "unknown robot"),
    (("validate", "--samples", 0), 2, "positive integer"),
    (("robots", "--bogus"), 2, "unrecognized arguments"),
    (("bench", "--rounds", "many"), 2, "must be a positive integer, got 'many'"),
])
def test_bad_input_gives_one_line_and_the_exit_code(args, code, message):
    rc, out, err = run(*args)
    assert rc == code and message in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_a_non_rigid_matrix_and_debug(tmp_path):
    np.savetxt(tmp_path / "bad.txt", 2.0 * np.eye(4))
    rc, _, err = run("ik", "puma560", "--matrix", tmp_path / "bad.txt")
    assert rc == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1
    rc, _, err = run("--debug", "fk", "nosuch", 0)
    assert rc != 0 and "Traceback" in err


def values_of(out, key):
    """The value column of the summary table's row `key`."""
    rows = dict(line.split(None, 1) for line in out.splitlines() if line.strip())
    return rows[key].strip()


def test_demo_writes_a_report_whose_figures_exist(tmp_path):
    from html.parser import HTMLParser

    rc, out, err = run("demo", "--out", tmp_path / "out")
    assert rc == 0, err
    for field in ("ik_solutions_min_max", "path_ik_vs_closed_form", "tracking_error_start_end_m", "dmoc_cost_N100"):
        assert field in out
    assert float(values_of(out, "path_ik_vs_closed_form")) < 1e-6 and float(values_of(out, "ik_fk_error")) < 1e-9

    class Images(HTMLParser):
        srcs = []

        def handle_starttag(self, tag, attrs):
            if tag == "img":
                self.srcs.append(dict(attrs)["src"])

    parser = Images()
    parser.feed((tmp_path / "out" / "report.html").read_text())
    assert len(parser.srcs) == 5
    for src in parser.srcs:
        png = tmp_path / "out" / src
        assert png.exists() and png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"
    page = (tmp_path / "out" / "animation.html").read_text(encoding="utf-8")
    outside, payloads = external_loads(page)
    assert outside == [] and any(b"set_animation" in p for p in payloads)
    assert float(values_of(out, "tangent_twist_frenet_bishop_rad").split(" / ")[1]) < 1e-9  # Bishop: no twist
    rc, _, err = run("demo", "--robot", "nosuch")
    assert rc == 2 and "unknown robot" in err
    rc, _, err = run("demo", "--out", tmp_path / "out" / "report.html")
    assert rc == 2 and "is a file" in err


@pytest.mark.parametrize("robot", ["puma560", "general_6r"])
def test_validate_agrees_with_drake(robot):
    rc, out, err = run("validate", robot, "--samples", 10, "--json")
    assert rc == 0, err
    res = json.loads(out)
    assert set(res["relative_error"]) == {"pose", "space Jacobian", "mass matrix", "bias (Coriolis)", "gravity forces",
                                         "inverse dynamics"}
    assert max(res["relative_error"].values()) < 1e-12
    rc, out, _ = run("validate")
    assert rc == 0 and "puma560" in out and out.count(" ok") == 6


def test_bench_times_screwkit_beside_the_anchors():
    rc, out, err = run("bench", "--json", "--rounds", 3)
    assert rc == 0, err
    rows = {r["operation"]: r for r in json.loads(out)}
    kinematics = [k for k in rows if k.startswith("puma560 ") and "IK" not in k]
    assert len(kinematics) == 4 and any("IK" in k for k in rows) and any("minimum effort" in k for k in rows)
    for name, r in rows.items():
        assert all(np.isfinite(v) and v > 0 for v in r["us"].values()) and "screwkit" in r["us"]
        if name in kinematics:   # Drake is always there; Pinocchio when installed
            assert "Drake" in r["us"] and max(r["agreement"].values()) < 1e-12
        elif "IK" in name:       # EAIK and IK-Geo when installed: the same solution sets
            assert all(v == 0 for v in r["agreement"].values())
        else:                    # DMOC vs DirectCollocation: the same optimum, to discretisation
            assert 0 < r["agreement"]["Drake"] < 1e-2
    rc, out, _ = run("bench", "ik", "--rounds", 3)
    assert rc == 0 and "closed-form IK" in out and "mass matrix" not in out
    rc, _, err = run("bench", "nosuch")
    assert rc == 2 and "unknown bench section" in err and len(err.strip().splitlines()) == 1
    rc, _, err = run("bench", "--rounds", 0)
    assert rc == 2 and "positive integer" in err and "Traceback" not in err


def test_progress_bars_only_on_a_terminal():
    import fcntl
    import os
    import pty
    import struct
    import termios

    def stderr_on_a_terminal(*args):
        master, slave = pty.openpty()
        fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))   # 24 x 100 characters
        proc = subprocess.Popen([sys.executable, "-m", "screwkit.cli", *map(str, args)], stdout=subprocess.DEVNULL,
                                stderr=slave)
        os.close(slave)
        chunks = []
        while True:
            try:
                data = os.read(master, 4096)
            except OSError:   # the child closed the terminal
                break
            if not data:
                break
            chunks.append(data)
        assert proc.wait(timeout=300) == 0
        os.close(master)
        return b"".join(chunks).decode(errors="replace")

    assert stderr_on_a_terminal("validate", "--samples", 20) == ""   # under a second: no bar
    long = 30_000   # about 2 s
    shown = stderr_on_a_terminal("validate", "--samples", long)
    assert "random states" in shown and f"/{long} [" in shown
    assert stderr_on_a_terminal("--quiet", "validate", "--samples", long) == ""
    rc, _, err = run("validate", "--samples", long)   # stderr a pipe: no bar
    assert rc == 0 and err == ""
