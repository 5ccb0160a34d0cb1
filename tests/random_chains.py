"""Random chains and states shared by the Drake cross-checks (test_drake.py, test_dynamics.py)."""

import numpy as np

import screwkit as sk

N_STATES = 200


def rotation(rng):
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    Q = Q @ np.diag(np.sign(np.diag(R)))
    if np.linalg.det(Q) < 0:
        Q[:, 0] *= -1
    return Q


def pose(rng, spread=0.5):
    T = np.eye(4)
    T[:3, :3] = rotation(rng)
    T[:3, 3] = rng.uniform(-spread, spread, 3)
    return T


def random_inertials(rng, n):
    """Physically valid masses, COMs and central inertias (a random solid ellipsoid per link)."""
    masses = rng.uniform(0.5, 5.0, n)
    coms = rng.uniform(-0.2, 0.2, (n, 3))
    inertias = []
    for m in masses:
        a, b, c = rng.uniform(0.05, 0.4, 3)
        R = rotation(rng)
        inertias.append(R @ np.diag(m / 5 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])) @ R.T)
    return masses, coms, np.array(inertias)


def random_screw_chain(seed, types, default_frames=False, massless=False):
    """Random axes anywhere (not through the base origin), random home, random link frames."""
    rng = np.random.default_rng(seed)
    n = len(types)
    screws = []
    for t in types:
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        if t == "R":
            screws.append(np.r_[d, -np.cross(d, rng.uniform(-0.8, 0.8, 3))])
        else:
            screws.append(np.r_[np.zeros(3), d])
    kw = {}
    if not default_frames:
        kw["link_frames"] = np.array([pose(rng, 0.8) for _ in range(n)])
    if not massless:
        kw["masses"], kw["coms"], kw["inertias"] = random_inertials(rng, n)
    lower = np.where(np.array(list(types)) == "R", rng.uniform(-3.0, -0.5, n), rng.uniform(-0.6, -0.1, n))
    upper = np.where(np.array(list(types)) == "R", rng.uniform(0.5, 3.0, n), rng.uniform(0.1, 0.6, n))
    lower[0], upper[0] = -np.inf, np.inf  # an unlimited joint too
    return sk.Chain.from_screws(np.array(screws), pose(rng, 1.0), types, lower=lower, upper=upper,
                                name=f"random_{types}_{seed}", **kw)


def random_dh_chain(seed, types, convention):
    rng = np.random.default_rng(seed)
    n = len(types)
    m, c, inertia = random_inertials(rng, n)
    return sk.Chain.from_dh(rng.uniform(-0.5, 0.5, n), rng.uniform(-np.pi, np.pi, n), rng.uniform(-0.5, 0.5, n),
                            rng.uniform(-np.pi, np.pi, n), types, convention=convention, base=pose(rng, 1.0),
                            tool=pose(rng, 0.3), masses=m, coms=c, inertias=inertia,
                            name=f"dh_{convention}_{types}")


def random_states(chain, seed, k=N_STATES):
    """q within finite limits (else uniform in +-pi, +-0.5 m for prismatic), qd, qdd, p (in E)."""
    rng = np.random.default_rng(seed)
    n = chain.dof
    lo, hi = np.array(chain.lower, dtype=float), np.array(chain.upper, dtype=float)
    span = np.where(np.array(list(chain.joint_types)) == "R", np.pi, 0.5)
    lo = np.where(np.isfinite(lo), lo, -span)
    hi = np.where(np.isfinite(hi), hi, span)
    q = rng.uniform(lo, hi, (k, n))
    qd = rng.uniform(-2.0, 2.0, (k, n))
    qdd = rng.uniform(-5.0, 5.0, (k, n))
    p = rng.uniform(-0.3, 0.3, (k, 3))
    return q, qd, qdd, p
