"""Time parametrisation of a joint-space path: minimum-jerk (quintic) time scaling along it.

The path is followed as q(s), s in [0, 1] its normalised joint-space arc length, with
s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 (zero velocity and acceleration at both ends). The
duration is the shortest for which no joint exceeds its velocity limit (peak ds/dtau = 15/8)
nor the acceleration limit (peak d2s/dtau2 = 10/sqrt(3)), using each segment's dq/ds.
"""

import numpy as np

_TAU = np.linspace(0.0, 1.0, 2001)
_S = 10 * _TAU ** 3 - 15 * _TAU ** 4 + 6 * _TAU ** 5


def time_parameterize(traj, max_velocity, max_acceleration, min_duration=0.2):
    """(times (K,), velocities (K, dof)) for waypoints traj (K, dof)."""
    traj = np.asarray(traj, float)
    seg = np.linalg.norm(np.diff(traj, axis=0), axis=1)
    total = seg.sum()
    K = len(traj)
    if total < 1e-9:
        return np.linspace(0.0, min_duration, K), np.zeros_like(traj)
    s = np.r_[0.0, np.cumsum(seg)] / total
    dqds = np.abs(np.diff(traj, axis=0)) / np.maximum(np.diff(s), 1e-12)[:, None]   # per segment
    peak = dqds.max(axis=0)
    T_vel = (15.0 / 8.0) * np.max(peak / np.asarray(max_velocity, float))
    T_acc = np.sqrt((10.0 / np.sqrt(3.0)) * np.max(peak / float(max_acceleration)))
    T = max(T_vel, T_acc, min_duration)
    times = np.interp(s, _S, _TAU) * T
    # velocities: dq/ds * ds/dt at each waypoint (central estimate of dq/ds)
    dsdt = np.interp(times / T, _TAU, 30 * _TAU ** 2 - 60 * _TAU ** 3 + 30 * _TAU ** 4) / T
    g = np.gradient(traj, s, axis=0)
    return times, g * dsdt[:, None]
