"""The screwkit command line (console script ``screwkit``).

    screwkit demo [--robot puma560] [--out out/]     # the pipeline on a default path; out/report.html
    screwkit robots                                  # the catalogue, with each arm's kinematic family
    screwkit validate [ROBOT]                        # agreement with Drake's MultibodyPlant, per quantity
    screwkit bench [SECTION ...] [--json]            # screwkit beside the anchors installed here
    screwkit fk ROBOT q1 ... qn [--json]             # the end-effector pose
    screwkit ik ROBOT --pose x y z roll pitch yaw    # every inverse-kinematics solution
    screwkit ik ROBOT --matrix FILE [--json]         # FILE: a 4x4 pose (text or .npy)
        [--near q1 ... qn] [--all-copies] [--no-limits] [--max N]

ROBOT is a catalogue name or a URDF file with ``--base`` and ``--tip`` links (read through Drake).
Angles are radians; roll-pitch-yaw is R = Rz(yaw) Ry(pitch) Rx(roll). Exit codes: 0 success, 1
failure (an unreachable pose), 2 bad usage (unknown robot, wrong numbers, unreadable file). Errors
are one line on stderr; ``--debug`` shows the traceback. Work that takes more than a second shows a
progress bar on stderr, when stderr is a terminal (not with ``--quiet``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import List, Optional

import numpy as np


class UsageError(Exception):
    """Bad input: exit code 2."""


class Failure(Exception):
    """A well-posed request that has no answer (an unreachable pose): exit code 1."""


def _chain(args):
    from . import robots

    name = args.robot
    if name.lower().endswith(".urdf"):
        if not (args.base and args.tip):
            raise UsageError("a URDF robot needs --base LINK and --tip LINK")
        if not Path(name).is_file():
            raise UsageError(f"no such URDF file: {name}")
        from .drake import chain_from_urdf

        try:
            return chain_from_urdf(name, args.base, args.tip)
        except Exception as exc:   # Drake's parser errors are RuntimeErrors with long messages
            raise UsageError(f"cannot read {name}: {str(exc).splitlines()[0]}") from exc
    if name not in robots.names():
        raise UsageError(f"unknown robot {name!r}; known: {', '.join(robots.names())} (or a .urdf file)")
    return robots.get(name)


def _rpy(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _rpy_of(R):
    pitch = np.arcsin(-np.clip(R[2, 0], -1.0, 1.0))
    return np.array([np.arctan2(R[2, 1], R[2, 2]), pitch, np.arctan2(R[1, 0], R[0, 0])])


def _print(args, text):
    if not args.quiet:
        print(text)


def _progress(args, total, desc):
    """A tqdm progress bar on stderr, shown after the first second, only on a terminal and not with
    --quiet."""
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, disable=True if args.quiet else None, leave=False, file=sys.stderr,
                delay=1.0, bar_format="{desc}: {bar} {n_fmt}/{total_fmt} [{elapsed}]")


def _log(args, text):
    """Print a line of progress on stdout without breaking a progress bar."""
    from tqdm import tqdm

    if not args.quiet:
        tqdm.write(text, file=sys.stdout)


def _positive(text):
    """argparse type: a positive integer."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return value


def cmd_robots(args) -> int:
    from . import ik, robots

    rows = []
    for name in robots.names():
        chain = robots.get(name)
        rows.append({"name": name, "dof": chain.dof, "joints": chain.joint_types, "family": ik.classify(chain).family})
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        _print(args, f"{'robot':28s} {'dof':>3s}  {'joints':8s} family")
        for r in rows:
            _print(args, f"{r['name']:28s} {r['dof']:3d}  {r['joints']:8s} {r['family']}")
    return 0


def cmd_fk(args) -> int:
    chain = _chain(args)
    if len(args.q) != chain.dof:
        raise UsageError(f"{chain.name or args.robot} has {chain.dof} joints; got {len(args.q)} values")
    T = chain.fk(np.asarray(args.q, float))
    if args.json:
        print(json.dumps({"T": T.tolist(), "position": T[:3, 3].tolist(), "rpy": _rpy_of(T[:3, :3]).tolist()}))
    else:
        _print(args, np.array2string(T, precision=6, suppress_small=True))
        _print(args, f"position {np.round(T[:3, 3], 6).tolist()}  rpy {np.round(_rpy_of(T[:3, :3]), 6).tolist()}")
    return 0


def _pose(args):
    if (args.pose is None) == (args.matrix is None):
        raise UsageError("give the pose as --pose x y z roll pitch yaw or as --matrix FILE")
    if args.pose is not None:
        T = np.eye(4)
        T[:3, :3] = _rpy(*args.pose[3:])
        T[:3, 3] = args.pose[:3]
        return T
    path = Path(args.matrix)
    try:
        T = np.load(path) if path.suffix == ".npy" else np.loadtxt(path, ndmin=2)
    except (OSError, ValueError) as exc:
        raise UsageError(f"cannot read a 4x4 matrix from {path}: {exc}") from exc
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise UsageError(f"{path} must hold a finite 4x4 matrix, got shape {T.shape}")
    return T


def cmd_ik(args) -> int:
    from . import ik

    chain = _chain(args)
    T = _pose(args)
    if args.near is not None and len(args.near) != chain.dof:
        raise UsageError(f"--near takes {chain.dof} joint values for {chain.name or args.robot}; got {len(args.near)}")
    near = None if args.near is None else np.asarray(args.near, float)
    if near is not None and not np.all(np.isfinite(near)):
        raise UsageError("--near values must be finite numbers")
    try:
        sols, why = ik.solve(chain, T, q_ref=near, limits=not args.no_limits, all_copies=args.all_copies,
                             max_solutions=args.max, explain=True)
    except ValueError as exc:   # not a rigid transform, or a chain that cannot be solved
        raise UsageError(str(exc).splitlines()[0]) from exc
    errors = [float(np.abs(chain.fk(q) - T).max()) for q in sols]
    if args.json:
        print(json.dumps({"solutions": np.asarray(sols).tolist(), "fk_error": errors, "status": why.status,
                          "message": why.message}))
    else:
        _print(args, f"{len(sols)} solution(s) for {chain.name or args.robot}"
               + (f", nearest first to {np.round(near, 6).tolist()}" if near is not None else ""))
        for k, (q, e) in enumerate(zip(sols, errors)):
            _print(args, f"{k + 1:3d}  " + " ".join(f"{v: .6f}" for v in q) + f"   |fk - T| {e:.1e}")
    if not len(sols):
        raise Failure(why.message)
    return 0


def cmd_demo(args) -> int:
    from . import _demo, dmoc

    # the catalogue PUMA 560 with its motor inertias, which DMOC's conditioning wants
    chain = dmoc.puma560_chain() if args.robot == "puma560" else _chain(args)
    if chain.dof != 6:
        raise UsageError(f"the demo needs a 6-joint arm; {chain.name or args.robot} has {chain.dof}")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out} is a file, not a directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"cannot create the directory {out}: {exc.strerror}") from exc
    with _progress(args, len(_demo.STEPS), _demo.STEPS[0]) as bar:
        following = iter(_demo.STEPS[1:])

        def step(label):   # the bar names the step under way
            bar.update(1)
            bar.set_description(next(following, "done"))

        try:
            summary = _demo.run(chain, args.robot, out, log=lambda s: _log(args, s), done=step)
        except RuntimeError as exc:
            raise Failure(str(exc)) from exc
    _print(args, f"{'quantity':34s} value")
    for key, value in summary.items():
        _print(args, f"{key:34s} {_demo._fmt(value)}")
    _print(args, f"wrote {out / 'report.html'} and {out / 'animation.html'}")
    return 0


def cmd_validate(args) -> int:
    """screwkit against Drake's MultibodyPlant of the same chain at random states: the largest
    error of each quantity, relative to its size; exit 1 if any exceeds 1e-9."""
    from . import dynamics
    from ._anchors import DrakeModel
    from ._bench import relative_difference

    chain = _chain(args)
    n = chain.dof
    g = np.array([0.0, 0.0, -9.81])
    drake = DrakeModel(chain, g)
    dyn = dynamics.Dynamics(chain, gravity=g)
    rng = np.random.default_rng(0)
    lo = np.where(np.isfinite(chain.lower), chain.lower, -np.pi)
    hi = np.where(np.isfinite(chain.upper), chain.upper, np.pi)
    pairs = {   # quantity: (screwkit, Drake), each of (q, qd, qdd)
        "pose": (lambda q, qd, qdd: chain.fk(q), lambda q, qd, qdd: drake.fk(q).GetAsMatrix4()),
        "space Jacobian": (lambda q, qd, qdd: chain.jacobian_space(q), lambda q, qd, qdd: drake.jacobian_space(q)),
        "mass matrix": (lambda q, qd, qdd: dyn.mass_matrix(q), lambda q, qd, qdd: drake.mass_matrix(q)),
        "bias (Coriolis)": (lambda q, qd, qdd: dyn.bias(q, qd), lambda q, qd, qdd: drake.bias(q, qd)),
        "gravity forces": (lambda q, qd, qdd: dyn.gravity_forces(q), lambda q, qd, qdd: drake.gravity_forces(q)),
        "inverse dynamics": (dyn.inverse_dynamics, drake.inverse_dynamics),
    }
    if not chain.masses.sum() > 0:   # a massless chain: kinematics only
        pairs = {k: pairs[k] for k in ("pose", "space Jacobian")}
    errors = {k: 0.0 for k in pairs}
    with _progress(args, args.samples, "random states") as bar:
        for _ in range(args.samples):
            x = rng.uniform(lo, hi), rng.normal(size=n), rng.normal(size=n)
            for k, (ours, theirs) in pairs.items():
                errors[k] = max(errors[k], relative_difference(ours(*x), theirs(*x)))
            bar.update(1)
    bad = {k: v for k, v in errors.items() if v > 1e-9}
    if args.json:
        print(json.dumps({"robot": args.robot, "samples": args.samples, "relative_error": errors}))
    else:
        _print(args, f"{chain.name or args.robot}: screwkit vs Drake MultibodyPlant, {args.samples} random states")
        for k, v in errors.items():
            _print(args, f"  {k:22s} {v:9.1e}  {'ok' if v <= 1e-9 else 'DISAGREES'}")
    if bad:
        raise Failure(f"disagreement with Drake in {', '.join(bad)}")
    return 0


def cmd_bench(args) -> int:
    """screwkit beside each anchor installed here (Drake; Pinocchio, EAIK, IK-Geo if importable): median
    µs per call and the largest disagreement; exit 1 if a row disagrees beyond its tolerance (1e-9
    relative for kinematics and dynamics, 1e-2 for the DMOC costs of two discretisations)."""
    from . import _bench

    sections = list(dict.fromkeys(args.sections)) or list(_bench.SECTIONS)   # each once, in the order given
    unknown = [x for x in sections if x not in _bench.SECTIONS]
    if unknown:
        raise UsageError(f"unknown bench section {unknown[0]!r}; known: {', '.join(_bench.SECTIONS)}")
    with _progress(args, len(sections) + 1, "bench") as bar:
        rows = _bench.run(sections, rounds=args.rounds, progress=bar.update)
    if args.json:
        print(json.dumps([{"operation": r.operation, "us": r.us, "agreement": r.agreement, "unit": r.unit}
                          for r in rows], indent=2))
    else:
        _print(args, _bench.table(rows))
        _print(args, "µs: median per call from Python over interleaved rounds (solves: median of 3). "
                     "Agreement: largest relative difference from screwkit, or poses whose solution sets differ.")
    bad = _bench.failures(rows)
    if bad:
        raise Failure(f"screwkit disagrees with an anchor: {', '.join(bad)}")
    return 0


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage block), like the command's own."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="screwkit", description="Screw kinematics, IK and mechanics of robot arms.")
    ap.add_argument("--quiet", action="store_true", help="print nothing but errors (and --json output)")
    ap.add_argument("--debug", action="store_true", help="show tracebacks")
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    p = sub.add_parser("demo", help="the whole pipeline on a built-in default path, with an HTML report")
    p.add_argument("--robot", default="puma560", help="a 6-joint catalogue arm or URDF file (default puma560)")
    p.add_argument("--base", help="URDF base link")
    p.add_argument("--tip", help="URDF tip link")
    p.add_argument("--out", default="out", help="the report's directory (default out/)")
    p.set_defaults(run=cmd_demo)
    p = sub.add_parser("robots", help="list the catalogue with the kinematic family of each arm")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=cmd_robots)

    def robot_args(p, optional=False):
        p.add_argument("robot", help="a catalogue name (see `screwkit robots`) or a URDF file",
                       **({"nargs": "?", "default": "puma560"} if optional else {}))
        p.add_argument("--base", help="URDF base link")
        p.add_argument("--tip", help="URDF tip link")
        p.add_argument("--json", action="store_true")

    p = sub.add_parser("validate", help="cross-check kinematics and dynamics against Drake's MultibodyPlant")
    robot_args(p, optional=True)
    p.add_argument("--samples", type=_positive, default=50, help="random states (default 50)")
    p.set_defaults(run=cmd_validate)
    p = sub.add_parser("bench", help="time screwkit beside the anchors installed here (Drake, Pinocchio, EAIK, IK-Geo)")
    p.add_argument("sections", nargs="*", metavar="SECTION", help="kinematics, ik, dmoc (default: all)")
    p.add_argument("--rounds", type=_positive, default=15, help="interleaved timing rounds (default 15)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=cmd_bench)
    p = sub.add_parser("fk", help="forward kinematics: the end-effector pose at q")
    robot_args(p)
    p.add_argument("q", type=float, nargs="+", help="joint values (rad, m)")
    p.set_defaults(run=cmd_fk)
    p = sub.add_parser("ik", help="inverse kinematics: every solution for a pose")
    robot_args(p)
    p.add_argument("--pose", type=float, nargs=6, metavar=("X", "Y", "Z", "ROLL", "PITCH", "YAW"))
    p.add_argument("--matrix", help="a file with the 4x4 pose (whitespace text, or .npy)")
    p.add_argument("--near", type=float, nargs="+", metavar="Q",
                   help="joint values: solutions sorted by distance to them, free angles and 2 pi copies chosen near them")
    p.add_argument("--all-copies", action="store_true", help="every 2 pi copy inside the joint limits (default: one per branch)")
    p.add_argument("--no-limits", action="store_true", help="ignore the joint limits (angles in (-pi, pi])")
    p.add_argument("--max", type=_positive, metavar="N", help="print at most N solutions (with --near, the nearest)")
    p.set_defaults(run=cmd_ik)
    return ap


def main(argv: Optional[List[str]] = None) -> int:
    ap = parser()
    try:
        args = ap.parse_args(argv)
    except SystemExit as exc:   # argparse: 2 for bad usage, 0 for --help
        return int(exc.code or 0)
    try:
        return args.run(args)
    except UsageError as exc:
        if args.debug:
            raise
        print(f"screwkit: error: {exc}", file=sys.stderr)
        return 2
    except Failure as exc:
        if args.debug:
            raise
        print(f"screwkit: {exc}", file=sys.stderr)
        return 1
    except Exception as exc:   # anything else is a failure, in one line
        if args.debug:
            raise
        print(f"screwkit: error: {type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
