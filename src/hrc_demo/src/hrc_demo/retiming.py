"""Re-timing a verified replan so that it starts at the arm's current speed.

chomp_lite times every plan from rest (minimum-jerk, zero velocity at both ends). A replan made
while the arm moves would then brake the arm to a stop where the new obstacle appeared, typically
in the person's way, and every further obstacle update that cuts the motion would stop it again.
Here the geometry of the plan (its verified waypoints) is kept and only its timing changes: a
quintic time scaling s(tau) of the same path with s(0) = 0, ds/dt(0) = the current joint velocity
projected on the path's first tangent, zero acceleration at the start, and rest at the goal. The
duration is the shortest on a grid for which no joint exceeds the same velocity and
acceleration limits as chomp_lite's timing, with s monotonic in [0, 1] (the arm never runs past
the goal nor backs along the path: it stays on the verified waypoints). When the current motion
points away from the new path (or nothing fits) the plan keeps its timing from rest.
"""
import numpy as np

_TAU = np.linspace(0.0, 1.0, 801)
MIN_ALIGNMENT = 0.5     # cosine between the current joint velocity and the path's first tangent


def _profile(v):
    """Coefficients (a3, a4, a5) of s = v tau + a3 tau^3 + a4 tau^4 + a5 tau^5 with s(1) = 1,
    s'(1) = 0, s''(1) = 0 (s(0) = 0, s'(0) = v, s''(0) = 0 by construction)."""
    A = np.array([[1.0, 1.0, 1.0], [3.0, 4.0, 5.0], [6.0, 12.0, 20.0]])
    return np.linalg.solve(A, np.array([1.0 - v, -v, 0.0]))


def retime_from_velocity(positions, dq0, max_velocity, max_acceleration, t_rest,
                         min_duration=0.2):
    """(times, velocities) for the waypoints `positions` (K, dof) started at joint velocity dq0,
    or None when it does not apply (the arm at rest, moving away from the path, no duration up
    to t_rest fits the limits)."""
    Q = np.asarray(positions, float)
    dq0 = np.asarray(dq0, float)
    seg = np.linalg.norm(np.diff(Q, axis=0), axis=1)
    total = seg.sum()
    if total < 1e-9 or len(Q) < 2 or not np.all(np.isfinite(dq0)):
        return None
    s = np.r_[0.0, np.cumsum(seg)] / total
    g = np.gradient(Q, s, axis=0)                         # dq/ds at each waypoint
    g0 = g[0]
    speed = float(np.linalg.norm(dq0))
    if speed < 1e-3 or float(dq0 @ g0) <= MIN_ALIGNMENT * speed * float(np.linalg.norm(g0)):
        return None
    sd0 = float(dq0 @ g0) / float(g0 @ g0)                 # ds/dt now
    dqds = np.abs(np.diff(Q, axis=0)) / np.maximum(np.diff(s), 1e-12)[:, None]
    vmax = np.asarray(max_velocity, float)
    tau = _TAU
    for T in np.linspace(min_duration, t_rest, 40):
        v = sd0 * T                                        # ds/dtau at tau = 0
        a3, a4, a5 = _profile(v)
        S = v * tau + a3 * tau ** 3 + a4 * tau ** 4 + a5 * tau ** 5
        dS = v + 3 * a3 * tau ** 2 + 4 * a4 * tau ** 3 + 5 * a5 * tau ** 4
        ddS = 6 * a3 * tau + 12 * a4 * tau ** 2 + 20 * a5 * tau ** 3
        if np.any(dS[:-1] <= 0.0) or S.max() > 1.0 + 1e-9:
            continue                                       # would stop, back up or overshoot
        k = np.clip(np.searchsorted(s, S, side="right") - 1, 0, len(seg) - 1)
        d = dqds[k]
        if np.any(d * (dS / T)[:, None] > vmax * (1 + 1e-6)) or \
                np.any(d * (np.abs(ddS) / T ** 2)[:, None] > max_acceleration * (1 + 1e-6)):
            continue
        times = np.interp(s, S, tau) * T
        if np.any(np.diff(times) <= 0.0):
            continue
        vel = g * (np.interp(times / T, tau, dS) / T)[:, None]
        vel[0] = g0 * sd0
        return times, vel
    return None
