"""Independent reference formulas shared by the tests (numpy only, nothing from screwkit)."""

import numpy as np


def dh_standard(a, alpha, d, theta):
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])


def dh_modified(a, alpha, d, theta):
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])


def dh_frames(a, alpha, d, theta_offset, joint_types, convention, q, base=None, tool=None):
    """Base-frame poses of DH frames 1..n and of the end frame, by multiplying DH matrices."""
    t = np.eye(4) if base is None else np.asarray(base, float)
    frames = []
    for i, kind in enumerate(joint_types):
        theta = theta_offset[i] + (q[i] if kind == "R" else 0.0)
        di = d[i] + (q[i] if kind == "P" else 0.0)
        step = dh_standard if convention == "standard" else dh_modified
        t = t @ step(a[i], alpha[i], di, theta)
        frames.append(t)
    end = t if tool is None else t @ np.asarray(tool, float)
    return np.array(frames), end


# The Aydın–Kucuk example arms with the catalogue's dimensions and a second, different set each
# (keyword arguments of robots.aydin_kucuk_*), shared by the catalogue and the IK tests.
AK_DIMENSIONS = [
    ("aydin_kucuk_rrp_scara", dict(h=0.40, l1=0.35, l2=0.30)),
    ("aydin_kucuk_rrp_scara", dict(h=0.7, l1=0.5, l2=0.2)),
    ("aydin_kucuk_rrp_spherical", dict(h=0.50, l1=0.15, l2=0.30)),
    ("aydin_kucuk_rrp_spherical", dict(h=0.9, l1=-0.1, l2=0.45)),
    ("aydin_kucuk_rrr", dict(h=0.45, l1=0.30, l2=0.25, l3=0.30)),
    ("aydin_kucuk_rrr", dict(h=0.3, l1=0.4, l2=0.1, l3=0.55)),
]


def fd_twists(pose_at, ts, e=1e-6):
    """[w; v] of the space twist g' g^-1 from central differences of the poses pose_at(ts) (m, 4, 4)."""
    G, Gp, Gm = pose_at(ts), pose_at(ts + e), pose_at(ts - e)
    out = []
    for g, gp, gm in zip(G, Gp, Gm):
        X = (gp - gm) / (2 * e) @ np.linalg.inv(g)
        out.append(np.concatenate([[X[2, 1], X[0, 2], X[1, 0]], X[:3, 3]]))
    return np.array(out)
