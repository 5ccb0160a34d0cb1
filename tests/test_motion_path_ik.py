"""Path-following inverse kinematics (Selig & Wu section V, eq. 24 and the second-order form
26-28): a PUMA 560 along a Bishop motion on a cubic spline, from each of its 8 closed-form
branches, matches closed-form IK at 100 sample times to 1e-6 rad open loop (both forms) and 1e-9
with the closed-loop correction; a path out of reach
stops with an error naming the time where the Jacobian becomes singular."""

import numpy as np
import pytest

from screwkit import ik, motion, robots

P = np.array([[0.45, 0.15, 0.1], [0.5, 0.0, 0.25], [0.4, -0.2, 0.35], [0.3, -0.3, 0.2], [0.35, -0.1, 0.05]])


def _nearest(chain, theta, T):
    S = ik.solve(chain, T, limits=False)
    return np.abs(np.angle(np.exp(1j * (S - theta)))).max(axis=1).min()


def test_path_ik_matches_closed_form_ik_on_every_branch():
    chain = robots.get("puma560")
    curve = motion.cubic_spline(P, [0, 1, 2, 3, 4])
    B = motion.BishopMotion(curve)
    ts = np.linspace(0, 4, 100)
    G = B.sample(ts)[0]
    starts = ik.solve(chain, G[0], limits=False)
    assert len(starts) == 8
    for s0 in starts:
        open_loop = motion.follow_path(chain, B, s0, ts)
        closed = motion.follow_path(chain, B, s0, ts, gain=20.0, rtol=1e-12)
        second = motion.follow_path(chain, B, s0, ts, order=2)  # eq. (26)-(28), from theta' = W q
        assert max(_nearest(chain, th, T) for th, T in zip(open_loop, G)) <= 1e-6
        assert max(_nearest(chain, th, T) for th, T in zip(closed, G)) <= 1e-9
        assert max(_nearest(chain, th, T) for th, T in zip(second, G)) <= 1e-6
        # and fk follows the motion: the drift report, open loop vs closed loop
        drift_open, drift_closed = motion.path_drift(chain, B, ts, open_loop), motion.path_drift(chain, B, ts, closed)
        assert drift_open.shape == (100, 2) and drift_closed.max() <= 1e-9 and drift_open.max() <= 1e-6
        assert max(np.abs(chain.fk(th) - T).max() for th, T in zip(closed, G)) <= 1e-9


def test_path_out_of_reach_stops_at_the_singularity():
    chain = robots.get("puma560")
    line = motion.cubic_spline([[0.3, 0.15, 0.2], [0.75, 0.15, 0.2], [1.2, 0.15, 0.2]], [0, 1, 2])
    B = motion.BishopMotion(line, normal0=[0, 0, 1])
    g0 = B.sample([0.0])[0][0]
    s0 = ik.solve(chain, g0, limits=False)[0]
    with pytest.raises(ValueError, match=r"singular.*t = "):
        motion.follow_path(chain, B, s0, np.linspace(0, 2, 50))
    with pytest.raises(ValueError, match="increasing"):
        motion.follow_path(chain, B, s0, [1.0, 0.5])
    with pytest.raises(ValueError):
        motion.follow_path(chain, B, s0[:5], [0.0, 1.0])
    with pytest.raises(ValueError, match="order"):
        motion.follow_path(chain, B, s0, [0.0, 1.0], order=3)
    for bad in ({"rtol": -1e-10}, {"rtol": np.nan, "atol": np.nan}, {"rtol": 0.0, "atol": 0.0}, {"min_sigma": np.nan},
                {"gain": -1.0}):
        with pytest.raises(ValueError, match="rtol|min_sigma"):
            motion.follow_path(chain, B, s0, [0.0, 0.5], **bad)
