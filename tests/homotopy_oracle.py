"""An independent count of a 6R arm's real inverse-kinematics solutions, for the tests: the
Raghavan–Roth reduced equations of one grouping of the joints, built here from the loop's links
(not from screwkit's code), solved by homotopy continuation (screwkit.poly.solve_homotopy).

A grouping is the loop closure Rz(t1) L0 Rz(t2) L1 ... Rz(t6) L5 = I read from one joint on: with
the left side Rz(t3) P0 Rz(t4) P1 Rz(t5) P2 and the right side A Rz(-t2) B Rz(-t1) C, the third
and fourth columns of left = right (free of t6) and the 8 quantities made from them are
A(t3) X45 = B X12; the left null space of B removes X12 and leaves 6 equations in t3, t4, t5."""

import numpy as np

from screwkit import poly


def rz(t):
    c, s = np.cos(t), np.sin(t)
    R = np.eye(4)
    R[:2, :2] = [[c, -s], [s, c]]
    return R


def tz(d):
    T = np.eye(4)
    T[2, 3] = d
    return T


def inv(M):
    out = np.eye(4)
    out[:3, :3] = M[:3, :3].T
    out[:3, 3] = -M[:3, :3].T @ M[:3, 3]
    return out


def _quantities(M):
    l, p = M[:3, 2], M[:3, 3]
    return np.concatenate([l, p, [p @ p, p @ l], np.cross(p, l), (p @ p) * l - 2 * (p @ l) * p])


def _prod(ca, sa, cb, sb):
    return np.array([sa * sb, sa * cb, ca * sb, ca * cb, sa, ca, sb, cb, 1.0])


def reduced_left(P, rng, phi=0.0, slide=False):
    """The left side Rz(t3) P0 Rz(t4) P1 Rz(t5) P2 in (1, c3, s3) x X45 of t_i - phi (i = 3, 4, 5),
    fitted from random samples (least squares); `slide`: t3 a displacement, Tz(t3) P0 ... in
    (1, t3, t3^2) x X45."""
    S = rng.uniform(-np.pi, np.pi, (80, 3))
    first = (lambda t: (1, t, t * t)) if slide else (lambda t: (1, np.cos(t), np.sin(t)))  # noqa: E731
    BL = np.array([np.concatenate([_prod(np.cos(t4), np.sin(t4), np.cos(t5), np.sin(t5)) * f for f in first(t3)])
                   for t3, t4, t5 in S])
    YL = np.array([_quantities((tz(t3) if slide else rz(t3 + phi)) @ P[0] @ rz(t4 + phi) @ P[1] @ rz(t5 + phi) @ P[2])
                   for t3, t4, t5 in S])
    return np.linalg.lstsq(BL, YL, rcond=None)[0].T


def reduced_system(A, B, C, rng, L, slide=False):
    """Sigma(t3) X45 = 0 (6 equations) in half-angle tangents x3, x4, x5 as polynomials (`slide`: in
    t3 itself): the right side A Rz(-t2) B Rz(-t1) C fitted from random samples like the left side L."""
    S2 = rng.uniform(-np.pi, np.pi, (40, 2))
    BR = np.array([_prod(np.cos(t1), np.sin(t1), np.cos(t2), np.sin(t2)) for t1, t2 in S2])
    YR = np.array([_quantities(A @ rz(-t2) @ B @ rz(-t1) @ C) for t1, t2 in S2])
    R = np.linalg.lstsq(BR, YR, rcond=None)[0].T
    A0, A1, A2 = L[:, :9].copy(), L[:, 9:18], L[:, 18:]
    A0[:, 8] -= R[:, 8]
    N = np.linalg.svd(R[:, :8])[0][:, 8:].T
    S0, S1, S2m = N @ A0, N @ A1, N @ A2
    # (1 + x3^2)(1 + x4^2)(1 + x5^2) Sigma X45: c = (1 - x^2), s = 2x, 1 = (1 + x^2) per factor
    s_, c_, o_ = [0, 2, 0], [1, 0, -1], [1, 0, 1]
    pairs = [(s_, s_), (s_, c_), (c_, s_), (c_, c_), (s_, o_), (c_, o_), (o_, s_), (o_, c_), (o_, o_)]
    third = ((([1, 0, 0], S0), ([0, 1, 0], S1), ([0, 0, 1], S2m)) if slide else ((o_, S0), (c_, S1), (s_, S2m)))
    eqs = []
    for r in range(6):
        terms = {}
        for col, (u, v) in enumerate(pairs):
            for f3, Sk in third:
                coef = Sk[r, col]
                for i3, w3 in enumerate(f3):
                    for i4, w4 in enumerate(u):
                        for i5, w5 in enumerate(v):
                            if w3 * w4 * w5:
                                terms[(i3, i4, i5)] = terms.get((i3, i4, i5), 0.0) + coef * w3 * w4 * w5
        eqs.append(terms)
    return eqs


def _as_system(eqs):
    return [(np.array(list(t.values())), np.array(list(t.keys()))) for t in eqs]


def _eval(terms, x):
    return sum(c * np.prod(np.power(x, e)) for e, c in terms.items())


def homotopy_real(eqs, rng, phi=0.0, slide=False):
    """Real (t3, t4, t5) of the 6 equations (in the half-angle tangents of t - phi): three random
    combinations (degree 2 in each of x3, x4, x5: 48 paths from the product start system), the
    real endpoints kept when all 6 equations hold; and whether the chart was conclusive (no path at
    infinity or failed, no tangent beyond 100: t - phi near pi)."""
    W = rng.normal(size=(3, 6))
    combo = []
    for w in W:
        t = {}
        for wk, e in zip(w, eqs):
            for key, c in e.items():
                t[key] = t.get(key, 0.0) + wk * c
        combo.append(t)
    h = poly.solve_homotopy(_as_system(combo), seed=3, start="product")
    size = max(max(abs(c) for c in e.values()) for e in eqs)
    real = []
    for x, is_real in zip(h.solutions, h.real):
        if not is_real:
            continue
        xr = x.real
        scale = size * np.prod(1 + xr ** 2)
        if max(abs(_eval(e, xr)) for e in eqs) <= 1e-7 * scale:
            t = 2 * np.arctan(xr) + phi
            if slide:
                t[0] = xr[0]
            real.append(t)
    conclusive = np.all(h.ends == 0) and np.all(np.abs(h.solutions) <= 100)
    return real, conclusive


def angles(rows):
    return {tuple(np.round(np.angle(np.exp(1j * np.array(r))), 6)) for r in rows}


def count_real(left, right, rng, slide=False):
    """The number of distinct real (t3, t4, t5) of the grouping with left-side links `left` (P0, P1,
    P2) and right-side links `right` (A, B, C): the half-angle chart, and where it is inconclusive
    the chart turned by pi/2 as well, their solutions merged."""
    real, conclusive = homotopy_real(reduced_system(*right, rng, reduced_left(left, rng, 0.0, slide), slide), rng,
                                     0.0, slide)
    got = angles(real)
    if not conclusive:
        real90, _ = homotopy_real(reduced_system(*right, rng, reduced_left(left, rng, np.pi / 2, slide), slide), rng,
                                  np.pi / 2, slide)
        for r in angles(real90):
            if not any(np.abs(np.angle(np.exp(1j * (np.array(r) - np.array(g))))).max() <= 1e-5 for g in got):
                got.add(r)
    return len(got)


def loop_links(chain, T, reversed_loop):
    """The loop's links L0 ... L5 (L5 holds the pose) for Rz(t1) L0 ... Rz(t6) L5 = I, from joint
    frames F_i (z along axis i at home, origin on it): the chain is fk = F0 Rz(q1) F0^-1 F1 ... so
    L_j = F_j^-1 F_{j+1} and L5 = F5^-1 M T^-1 F0, with t_k = q_k. Reversed (from the tool to the
    base, the loop inverted): t_k = -q_{6-k} and L = (L4^-1, L3^-1, L2^-1, L1^-1, L0^-1, L5^-1).
    Lengths in units of the reach (the 14 quantities mix powers of length)."""
    S = chain.screws_home
    F = []
    for w, v in zip(S[:, :3], S[:, 3:]):
        if np.linalg.norm(w) < 0.5:  # a prismatic joint: z along its direction, through the origin
            w, v = v, np.zeros(3)
        x = np.cross(w, [1.0, 0, 0] if abs(w[0]) < 0.9 else [0, 1.0, 0])
        x /= np.linalg.norm(x)
        G = np.eye(4)
        G[:3, :3] = np.column_stack([x, np.cross(w, x), w])
        G[:3, 3] = np.cross(w, v)
        F.append(G)
    M = chain.fk(np.zeros(6))
    L = [inv(F[j]) @ F[j + 1] for j in range(5)] + [inv(F[5]) @ M @ inv(T) @ F[0]]
    reach = sum(np.linalg.norm(L[j][:3, 3]) for j in range(5)) + np.linalg.norm(inv(F[5]) @ M[:, 3])
    for K in L:
        K[:3, 3] /= reach
    if reversed_loop:
        L = [inv(L[j]) for j in (4, 3, 2, 1, 0, 5)]
    return L


def count_for_grouping(chain, T, roles, rng):
    """count_real for the grouping whose roles (General6R.roles: the chain's joint in each role
    t1 ... t6) are given: forward (roles[0] = first, ascending) or reversed."""
    reversed_loop = (roles[1] - roles[0]) % 6 == 5
    first = (5 - roles[0]) if reversed_loop else roles[0]
    L = loop_links(chain, T, reversed_loop)
    k = lambda j: L[(first + j) % 6]  # noqa: E731
    return count_real([k(2), k(3), k(4)], [inv(k(1)), inv(k(0)), inv(k(5))], rng, chain.joint_types[roles[2]] == "P")
