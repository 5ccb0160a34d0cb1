"""Plain CMake build + install of the C++ library, then the example controller that consumes it
with find_package(screwkit); its printed results are checked against the Python API."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import screwkit as sk

ROOT = Path(__file__).resolve().parents[1]


def run(cmd, **kw):
    res = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert res.returncode == 0, f"{' '.join(map(str, cmd))} failed:\n{res.stdout[-3000:]}\n{res.stderr[-3000:]}"
    return res.stdout


def configure_and_build(src, build, prefix, env):
    cmake = shutil.which("cmake")
    assert cmake, "cmake is a test dependency (pip install '.[test]')"
    run([cmake, "-S", src, "-B", build, "-DCMAKE_BUILD_TYPE=Release", f"-DCMAKE_PREFIX_PATH={prefix}",
         f"-DPython_EXECUTABLE={sys.executable}"], env=env)
    run([cmake, "--build", build], env=env)
    return cmake


@pytest.fixture(scope="module")
def build(tmp_path_factory):
    """Builds and installs screwkit with plain CMake; returns a function building a consumer."""
    tmp = tmp_path_factory.mktemp("cpp")
    prefix = tmp / "prefix"
    env = dict(os.environ, CMAKE_BUILD_PARALLEL_LEVEL="2")
    cmake = configure_and_build(ROOT, tmp / "screwkit", tmp / "none", env)
    run([cmake, "--install", tmp / "screwkit", "--prefix", prefix], env=env)
    assert (prefix / "include" / "screwkit" / "lie" / "se3.hpp").exists()
    assert list(prefix.glob("lib*/cmake/screwkit/screwkitConfig.cmake"))

    def consumer(src, target):
        configure_and_build(src, tmp / target, prefix, env)
        return tmp / target / target

    return consumer


@pytest.fixture(scope="module")
def controller_output(build):
    out = run([build(ROOT / "examples" / "cpp_controller", "cpp_controller")])
    rows = {}
    for line in out.splitlines():
        key, *vals = line.split()
        rows[key] = np.array([float(v) for v in vals])
    return rows


def test_hot_paths_do_not_allocate_and_cpp_batch_ik_matches(build):
    res = subprocess.run([build(ROOT / "tests" / "cpp", "test_no_alloc")], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "allocations 0" in res.stdout      # fk, Jacobians, accelerations, lie, closed-form IK
    assert "batch mismatches 0" in res.stdout  # and fk_cos_sin matches fk, J_s


def test_internal_atan2_within_2_ulp_of_libm(build):
    res = subprocess.run([build(ROOT / "tests" / "cpp", "test_atan2")], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "beyond 2 ulp 0 special mismatches 0" in res.stdout


def puma():
    return sk.Chain.from_dh([0, 0.4318, 0.0203, 0, 0, 0], [np.pi / 2, 0, -np.pi / 2, np.pi / 2, -np.pi / 2, 0],
                            [0, 0, 0.15005, 0.4318, 0, 0])


def test_cpp_jacobian_matches_python(controller_output):
    J0 = controller_output["J0"].reshape(6, 6)
    np.testing.assert_allclose(J0, puma().jacobian_space([0.1, -0.4, 0.3, 0.2, 0.5, -0.3]), atol=1e-15)


def test_cpp_controller_reaches_goal_and_agrees_with_python_fk(controller_output):
    chain = puma()
    q, T = controller_output["q"], controller_output["T"].reshape(4, 4)
    np.testing.assert_allclose(T, chain.fk(q), atol=1e-15)
    goal = chain.fk([0.6, -0.1, 0.5, -0.4, 0.9, 0.2])
    np.testing.assert_allclose(T, goal, atol=1e-11)
    assert controller_output["steps"][0] < 2000


def test_cpp_path_following_torque_loop(controller_output):
    """The example's 1 kHz torque loop ends on the path, and its last torque is what the Python API
    computes for the same model, motion and state."""
    from screwkit import control, dynamics, motion

    pos, rot = controller_output["path_error"]
    assert pos < 1e-4 and rot < 1e-4
    m = np.array([10.0, 8.0, 4.0, 1.0, 0.5, 0.2])
    chain = puma().with_inertias(m, np.tile([0.0, 0.0, 0.02], (6, 1)), 0.002 * m[:, None, None] * np.eye(3))
    path = motion.FrenetMotion(motion.Helix(0.45, 0.05, 0.0, 4.0))
    law = control.PathFollowingController(dynamics.Dynamics(chain), path, 20.0, 10.0)
    t = controller_output["path_t"][0]
    tau = law.torque(t, controller_output["path_q"], controller_output["path_qd"])
    np.testing.assert_allclose(tau, controller_output["path_tau"], rtol=1e-12, atol=1e-12)
