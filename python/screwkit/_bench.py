"""`screwkit bench`: screwkit beside the anchors installed here, in one process, as a table.

The anchors: Drake's MultibodyPlant (always, with ``pip install .[test]``), and Pinocchio, EAIK
and IK-Geo when they are importable (``pip install .[bench]``). Each row is one operation on the
same input for every library, timed with the interleaved harness of :mod:`screwkit._timing`
(median µs per call from Python), with the largest disagreement between screwkit and each anchor.
The fuller benchmarks, C++ included, are in bench/ (bench/run.sh).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional

import numpy as np

from ._timing import Op, cycler, run_interleaved, stat

POOL = 256
LIBS = ("screwkit", "Drake", "Pinocchio", "EAIK", "IK-Geo")
KIN_TOL = 1e-9    # relative agreement that kinematics and dynamics must reach, or bench fails
FOUND = 1e-6      # two IK solutions are the same when they agree to this (rad, mod 2 pi)


@dataclass
class Row:
    operation: str
    fns: Dict[str, Callable[[], object]] = field(default_factory=dict)   # library -> timed call
    us: Dict[str, float] = field(default_factory=dict)                   # library -> median µs per call
    agreement: Dict[str, float] = field(default_factory=dict)            # anchor -> max disagreement
    unit: str = "rel"               # what agreement measures: "rel" (relative difference), or a count's unit
    tolerance: Optional[float] = None                                    # disagreement that fails


def relative_difference(a, b) -> float:
    """max |a - b| over max(1, max |b|)."""
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / max(1.0, np.abs(np.asarray(b)).max()))


def _wrapped(x):
    return np.remainder(x + np.pi, 2.0 * np.pi) - np.pi


def _exact_set(chain, T, Q, tol=1e-9):
    """The distinct solutions (mod 2 pi, to FOUND) among Q whose pose matches T to tol."""
    kept = []
    for q in np.asarray(Q, dtype=float).reshape(-1, chain.dof):
        if np.all(np.isfinite(q)) and np.abs(chain.fk(q) - T).max() <= tol \
                and all(np.abs(_wrapped(q - k)).max() > FOUND for k in kept):
            kept.append(q)
    return np.array(kept).reshape(-1, chain.dof)


def _same_set(A, B):
    return len(A) == len(B) and (not len(A) or bool(
        np.all(np.abs(_wrapped(A[:, None, :] - B[None, :, :])).max(axis=2).min(axis=1) <= FOUND)))


def _kinematics_rows(rng) -> List[Row]:
    """fk, space Jacobian, mass matrix and inverse dynamics of the catalogue PUMA 560."""
    from . import dynamics, robots
    from ._anchors import DrakeModel, pinocchio_model

    chain = robots.get("puma560")
    n = chain.dof
    g = np.array([0.0, 0.0, -9.81])
    dyn = dynamics.Dynamics(chain, gravity=g)
    Q = [rng.uniform(-np.pi, np.pi, n) for _ in range(POOL)]
    QD = [rng.normal(size=n) for _ in range(POOL)]
    QDD = [rng.normal(size=n) for _ in range(POOL)]
    states = list(zip(Q, QD, QDD))
    nq, ns = cycler(Q), cycler(states)
    rows = [Row("puma560 fk (end-effector pose)"), Row("puma560 space Jacobian"), Row("puma560 mass matrix"),
            Row("puma560 inverse dynamics (gravity)")]
    fk, jac, mass, inv = rows
    fk.fns["screwkit"] = lambda: chain.fk(nq())
    jac.fns["screwkit"] = lambda: chain.jacobian_space(nq())
    mass.fns["screwkit"] = lambda: dyn.mass_matrix(nq())
    inv.fns["screwkit"] = lambda: dyn.inverse_dynamics(*ns())

    drake = DrakeModel(chain, g)
    anchors = {"Drake": (drake.fk, drake.jacobian_space, drake.mass_matrix, drake.inverse_dynamics)}
    native = {"Drake": (lambda X: X.GetAsMatrix4(), np.asarray, np.asarray, np.asarray)}
    built = pinocchio_model(chain)
    if built is not None:
        import pinocchio as pin

        model, data, frame = built
        model.gravity.linear = g
        last = model.njoints - 1
        WORLD = pin.ReferenceFrame.WORLD

        def p_fk(q):
            pin.forwardKinematics(model, data, q)
            return pin.updateFramePlacement(model, data, frame)

        def p_jac(q):   # WORLD: the space Jacobian, as [v; w]
            pin.computeJointJacobians(model, data, q)
            return pin.getJointJacobian(model, data, last, WORLD)

        anchors["Pinocchio"] = (p_fk, p_jac, lambda q: pin.crba(model, data, q),
                                lambda q, qd, qdd: pin.rnea(model, data, q, qd, qdd))
        # Pinocchio's own forms, converted for the checks only: SE3, [v; w], the upper triangle of M
        native["Pinocchio"] = (lambda X: X.homogeneous, lambda J: np.vstack([J[3:], J[:3]]),
                               lambda M: np.triu(M) + np.triu(M, 1).T, lambda tau: tau)
    for lib, (a_fk, a_jac, a_mass, a_inv) in anchors.items():
        c_fk, c_jac, c_mass, c_inv = native.get(lib, (np.asarray,) * 4)
        fk.fns[lib] = lambda f=a_fk: f(nq())
        jac.fns[lib] = lambda f=a_jac: f(nq())
        mass.fns[lib] = lambda f=a_mass: f(nq())
        inv.fns[lib] = lambda f=a_inv: f(*ns())
        fk.agreement[lib] = max(relative_difference(chain.fk(q), c_fk(a_fk(q))) for q in Q)
        jac.agreement[lib] = max(relative_difference(chain.jacobian_space(q), c_jac(a_jac(q))) for q in Q)
        mass.agreement[lib] = max(relative_difference(dyn.mass_matrix(q), c_mass(a_mass(q))) for q in Q)
        inv.agreement[lib] = max(relative_difference(dyn.inverse_dynamics(*x), c_inv(a_inv(*x))) for x in states)
    for r in rows:
        r.tolerance = KIN_TOL
    return rows


def _ik_rows(rng) -> List[Row]:
    """Closed-form IK, all solutions, of plain-DH PUMA 560 and UR5 arms (what EAIK's DhRobot takes)."""
    from . import ik, robots
    from ._anchors import eaik_dh, ik_geo_robot
    from ._core import Chain

    rows = []
    for name, family in (("puma560", "spherical_two_parallel"), ("ur5", "three_parallel_two_intersecting")):
        t = robots.dh_table(name)
        chain = Chain.from_dh(t.a, t.alpha, t.d, [0.0] * 6, "RRRRRR", convention="standard")
        Ts = [np.ascontiguousarray(chain.fk(rng.uniform(-np.pi, np.pi, 6))) for _ in range(POOL)]
        row = Row(f"{name} closed-form IK (all solutions)", unit=f"/{POOL} poses differ")
        solver = ik.Solver(chain)
        nt = cycler(Ts)
        row.fns["screwkit"] = lambda s=solver.solve, n=nt: s(n(), None, False)
        ours = [_exact_set(chain, T, solver.solve(T, None, False)[0]) for T in Ts]
        er = eaik_dh(t)
        if er is not None:
            calc = er._robot.calculate_IK   # the binding behind DhRobot.IK
            row.fns["EAIK"] = lambda f=calc, n=cycler(Ts): f(n())
            row.agreement["EAIK"] = sum(not _same_set(a, _exact_set(chain, T, calc(T).Q)) for a, T in zip(ours, Ts))
            geo = ik_geo_robot(er, family)
            if geo is not None:
                R_home = chain.fk(np.zeros(6))[:3, :3]
                inputs = [((T[:3, :3] @ R_home.T).T.tolist(), T[:3, 3].tolist()) for T in Ts]
                row.fns["IK-Geo"] = lambda f=geo.get_ik, n=cycler(inputs): f(*n())
                row.agreement["IK-Geo"] = sum(
                    not _same_set(a, _exact_set(chain, T, [q for q, _ in geo.get_ik(*x)]))
                    for a, T, x in zip(ours, Ts, inputs))
        rows.append(row)
    return rows


def _dmoc_row() -> Row:
    """A minimum-effort swing of the two-link arm: DMOC (Newton, N = 50) and Drake's DirectCollocation
    (51 knots, SNOPT); agreement is the relative difference of the optimal costs, O(h^2) apart."""
    from . import dmoc
    from .drake import direct_collocation

    row = Row("two-link minimum effort, 50 steps (one solve)", unit="rel. cost difference")
    row.fns["screwkit"] = lambda: dmoc.two_link(50).solve("newton")   # each library builds its problem too
    row.fns["Drake"] = lambda: direct_collocation(dmoc.two_link_chain(), 51, 1.0, np.zeros(2), np.zeros(2),
                                                  [0.5, -0.5], np.zeros(2), gravity=dmoc.TWO_LINK_GRAVITY)
    ours, theirs = row.fns["screwkit"](), row.fns["Drake"]()
    if not (ours.success and theirs.success):
        raise RuntimeError("a two-link solve failed")
    row.agreement["Drake"] = abs(ours.cost - theirs.cost) / abs(theirs.cost)
    row.tolerance = 1e-2
    return row


SECTIONS = {"kinematics": _kinematics_rows, "ik": _ik_rows, "dmoc": lambda rng: [_dmoc_row()]}


def run(sections=tuple(SECTIONS), rounds: int = 15, batch_ms: float = 5.0, progress=None) -> List[Row]:
    """Builds and checks the rows of ``sections``, then times them: the per-call operations in
    ``rounds`` interleaved rounds, the solves (rows over 10 ms a call) as the median of 3 calls."""
    rng = np.random.default_rng(20261214)
    rows = []
    for name in sections:
        rows += SECTIONS[name](rng)
        if progress:
            progress(1)
    ops, slow = [], []
    for r in rows:
        for lib, fn in r.fns.items():
            t0 = time.perf_counter()
            fn()
            (slow if time.perf_counter() - t0 > 1e-2 else ops).append((r, lib, fn))
    timed = [Op(r.operation, lib, fn) for r, lib, fn in ops]
    run_interleaved(timed, rounds, batch_ms)
    for (r, lib, _), op in zip(ops, timed):
        r.us[lib] = stat(op.results)[0]
    for r, lib, fn in slow:
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            fn()
            times.append((time.perf_counter() - t0) * 1e6)
        r.us[lib] = float(np.median(times))
    if progress:
        progress(1)
    return rows


def failures(rows: List[Row]) -> List[str]:
    return [f"{r.operation} vs {lib}" for r in rows if r.tolerance is not None
            for lib, v in r.agreement.items() if not v <= r.tolerance]


def table(rows: List[Row]) -> str:
    libs = [lib for lib in LIBS if any(lib in r.us for r in rows)]
    head = ["operation"] + [f"{lib} µs" for lib in libs] + ["fastest anchor / screwkit", "agreement"]
    lines = []
    for r in rows:
        cells = [r.operation] + [_us(r.us.get(lib)) for lib in libs]
        anchors = [v for lib, v in r.us.items() if lib != "screwkit"]
        cells.append(f"{min(anchors) / r.us['screwkit']:.2f}" if anchors else "–")
        cells.append(", ".join(f"{lib} {_agree(v, r.unit)}" for lib, v in r.agreement.items()) or "–")
        lines.append(cells)
    widths = [max(len(x[k]) for x in [head] + lines) for k in range(len(head))]
    fmt = "  ".join(f"{{:{'<' if k in (0, len(head) - 1) else '>'}{w}}}" for k, w in enumerate(widths))
    return "\n".join(fmt.format(*x).rstrip() for x in [head] + lines)


def _us(v):
    return "–" if v is None else f"{v:.3g}"


def _agree(v, unit):
    return f"{v:.0e}" if unit.startswith("rel") else f"{int(v)}{unit}"
